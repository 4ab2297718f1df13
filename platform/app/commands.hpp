#pragma once
// Entry points of the aca subcommands; each returns the process exit status
// (0 success, 1 run-time failure, 2 bad input).

#include <cstdint>
#include <string>

#include "firmware/control/config.hpp"

namespace aca::app {

int cmd_check_config(int argc, char** argv);
int cmd_track_eval(int argc, char** argv);
int cmd_sim(int argc, char** argv);
// The suite half of aca sim (cmd_sim_suite.cpp).
int run_suite(const Config& config, std::uint64_t count, std::uint64_t seed,
              const std::string& report_path);
int cmd_run(int argc, char** argv);
int cmd_cycletime(int argc, char** argv);
int cmd_perceive(int argc, char** argv);
int cmd_calibrate(int argc, char** argv);

}  // namespace aca::app
