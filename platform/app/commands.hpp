#pragma once
// Entry points of the aca subcommands; each returns the process exit status
// (0 success, 1 run-time failure, 2 bad input; aca run has more, platform/box/exit_status.hpp).
// Each has its usage text (printed by `aca COMMAND --help`, exit 0).

#include <cstdint>
#include <string>

#include "firmware/control/config.hpp"
#include "platform/sim/scenario.hpp"
#include "platform/suite/suite_report.hpp"

namespace aca::app {

// Loads the config at path into config; false (the reason on stderr) when it cannot be used.
bool load_config_or_report(const std::string& path, Config& config);

int cmd_check_config(int argc, char** argv);
int cmd_track_eval(int argc, char** argv);
int cmd_sim(int argc, char** argv);
// The suite half of aca sim (cmd_sim_suite.cpp). only: run scenario `only` of the suite alone
// (its telemetry to telemetry_csv when given), to look into one run of the statistic; shard: the
// runs of one shard only; jobs: worker processes.
struct SuiteRequest {
  std::uint64_t count = 0, seed = 1;
  std::string config_path;
  std::string report_path;
  std::int64_t only = -1;
  std::string telemetry_csv;
  sim::SimCamera camera = sim::SimCamera::kFromConfig;
  suite::Shard shard;
  unsigned jobs = 1;
};
int run_suite(const Config& config, const SuiteRequest& request);
// aca suite-merge REPORT... [--report FILE]: shard reports into the suite's report.
int cmd_suite_merge(int argc, char** argv);
int cmd_run(int argc, char** argv);
int cmd_ctl(int argc, char** argv);
int cmd_cycletime(int argc, char** argv);
int cmd_perceive(int argc, char** argv);
int cmd_calibrate(int argc, char** argv);
int cmd_commission(int argc, char** argv);
// "VERSION (git HASH)", as aca --version prints it (main.cpp: CMake's project() and git).
const char* aca_version();
int cmd_fault_campaign(int argc, char** argv);

extern const char* const kCheckConfigUsage;
extern const char* const kTrackEvalUsage;
extern const char* const kSimUsage;
extern const char* const kSuiteMergeUsage;
extern const char* const kRunUsage;
extern const char* const kCycletimeUsage;
extern const char* const kPerceiveUsage;
extern const char* const kCalibrateUsage;
extern const char* const kCtlUsage;
extern const char* const kCommissionUsage;
extern const char* const kFaultCampaignUsage;

}  // namespace aca::app
