#pragma once
// Entry points of the aca subcommands; each returns the process exit status
// (0 success, 1 run-time failure, 2 bad input).

namespace aca::app {

int cmd_check_config(int argc, char** argv);
int cmd_track_eval(int argc, char** argv);
int cmd_sim(int argc, char** argv);
int cmd_run(int argc, char** argv);
int cmd_cycletime(int argc, char** argv);

}  // namespace aca::app
