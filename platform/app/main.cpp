// aca: the controller binary. One executable, one subcommand per user task.
#include <cstdio>
#include <cstring>

#include "platform/app/commands.hpp"

namespace {

#ifndef ACA_VERSION
#define ACA_VERSION "unknown"
#endif
#ifndef ACA_GIT_HASH
#define ACA_GIT_HASH "unknown"
#endif

struct Command {
  const char* name;
  int (*run)(int argc, char** argv);  // argv[0] is the subcommand
  const char* help;
  const char* const* usage;  // printed by `aca NAME --help`
};

constexpr Command kCommands[] = {
    {"check-config", aca::app::cmd_check_config, "FILE  validate a controller config",
     &aca::app::kCheckConfigUsage},
    {"track-eval", aca::app::cmd_track_eval,
     "--bvh F | --cad60 F | --utkinect F [--json OUT]  tracker accuracy",
     &aca::app::kTrackEvalUsage},
    {"sim", aca::app::cmd_sim, "--scenario FILE ...  run a scenario in the simulated cell",
     &aca::app::kSimUsage},
    {"suite-merge", aca::app::cmd_suite_merge,
     "SHARD.json... [--report FILE]  merge the shards of a suite", &aca::app::kSuiteMergeUsage},
    {"run", aca::app::cmd_run, "--config FILE [--dry-run] ...  run the controller in real time",
     &aca::app::kRunUsage},
    {"ctl", aca::app::cmd_ctl, "COMMAND --config FILE  operator commands to a running aca run",
     &aca::app::kCtlUsage},
    {"commission", aca::app::cmd_commission,
     "--config FILE [--step NAME] ...  commissioning steps into the record aca run needs",
     &aca::app::kCommissionUsage},
    {"cycletime", aca::app::cmd_cycletime, "[--cycles N] [--rt] ...  measure the cycle time",
     &aca::app::kCycletimeUsage},
    {"fault-campaign", aca::app::cmd_fault_campaign,
     "--scenario FILE ...  every fault kind x every phase, reaction table",
     &aca::app::kFaultCampaignUsage},
#if ACA_WITH_FREENECT
    {"perceive", aca::app::cmd_perceive,
     "--recording DIR [--json OUT] [--png DIR]  depth perception", &aca::app::kPerceiveUsage},
    {"calibrate", aca::app::cmd_calibrate, "--views FILE --config FILE  Kinect pose from arm views",
     &aca::app::kCalibrateUsage},
#endif
};

void usage(std::FILE* out) {
  std::fprintf(out,
               "usage: aca COMMAND [OPTIONS]    (aca COMMAND --help: its options)\n"
               "       aca --version\n\ncommands:\n");
  for (const Command& c : kCommands) std::fprintf(out, "  %-13s %s\n", c.name, c.help);
}

bool is_help(const char* arg) {
  return std::strcmp(arg, "--help") == 0 || std::strcmp(arg, "-h") == 0;
}

// --help or -h anywhere after the command: its usage on stdout, exit 0, whatever else is there.
bool wants_help(int argc, char** argv) {
  for (int i = 2; i < argc; ++i) {
    if (is_help(argv[i])) return true;
  }
  return false;
}

}  // namespace

const char* aca::app::aca_version() {
  return ACA_VERSION " (git " ACA_GIT_HASH ")";
}

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  if (is_help(argv[1])) {
    usage(stdout);
    return 0;
  }
  if (std::strcmp(argv[1], "--version") == 0 || std::strcmp(argv[1], "version") == 0) {
    // The version from CMake's project(); the commit from git at configure time.
    std::printf("aca %s (git %s)\n", ACA_VERSION, ACA_GIT_HASH);
    return 0;
  }
  for (const Command& c : kCommands) {
    if (std::strcmp(argv[1], c.name) != 0) continue;
    if (wants_help(argc, argv)) {
      std::fputs(*c.usage, stdout);
      return 0;
    }
    return c.run(argc - 1, argv + 1);
  }
  std::fprintf(stderr, "aca: unknown command '%s'\n", argv[1]);
  usage(stderr);
  return 2;
}
