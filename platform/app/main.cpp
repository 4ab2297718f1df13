// aca: the controller binary. One executable, one subcommand per user task.
#include <cstdio>
#include <cstring>

#include "platform/app/commands.hpp"

namespace {

struct Command {
  const char* name;
  int (*run)(int argc, char** argv);  // argv[0] is the subcommand
  const char* help;
};

constexpr Command kCommands[] = {
    {"check-config", aca::app::cmd_check_config, "FILE  validate a controller config"},
    {"track-eval", aca::app::cmd_track_eval,
     "--bvh F | --cad60 F | --utkinect F [--json OUT]  tracker accuracy"},
    {"sim", aca::app::cmd_sim, "--scenario FILE ...  run a scenario in the simulated cell"},
    {"suite-merge", aca::app::cmd_suite_merge,
     "SHARD.json... [--report FILE]  merge the shards of a suite"},
    {"run", aca::app::cmd_run, "--config FILE [--dry-run] ...  run the controller in real time"},
    {"ctl", aca::app::cmd_ctl, "COMMAND --config FILE  operator commands to a running aca run"},
    {"cycletime", aca::app::cmd_cycletime, "[--cycles N] [--rt] ...  measure the cycle time"},
#if ACA_WITH_FREENECT
    {"perceive", aca::app::cmd_perceive,
     "--recording DIR [--json OUT] [--png DIR]  depth perception"},
    {"calibrate", aca::app::cmd_calibrate,
     "--views FILE --config FILE  Kinect pose from arm views"},
#endif
};

void usage() {
  std::fprintf(stderr, "usage: aca COMMAND [OPTIONS]\n\ncommands:\n");
  for (const Command& c : kCommands) std::fprintf(stderr, "  %-13s %s\n", c.name, c.help);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    usage();
    return argc < 2 ? 2 : 0;
  }
  for (const Command& c : kCommands) {
    if (std::strcmp(argv[1], c.name) == 0) return c.run(argc - 1, argv + 1);
  }
  std::fprintf(stderr, "aca: unknown command '%s'\n", argv[1]);
  usage();
  return 2;
}
