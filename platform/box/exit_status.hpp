#pragma once
// The exit status of `aca run`: how the run ended, for a service manager or a script. Every code
// is listed by `aca run --help` (platform/app/cmd_run.cpp) and in README.md.
#include "platform/report/run_report.hpp"

namespace aca::box {

inline constexpr int kExitClean = 0;           // stopped on request (duration, SIGINT, SIGTERM)
inline constexpr int kExitRunTimeError = 1;    // could not run: a device, a file
inline constexpr int kExitBadInput = 2;        // bad command line or config
inline constexpr int kExitFault = 3;           // ended in FAULT (a drive, the bus, a timeout)
inline constexpr int kExitCameraLost = 4;      // stopped by a camera loss (lost or stalled)
inline constexpr int kExitDeadlineMissed = 5;  // stopped by missed deadlines (cycle overruns)
inline constexpr int kExitInvalidInput = 6;    // stopped by input the estimator cannot use

// The code for a finished run: its final state first (FAULT), then why it stopped; a run whose
// shutdown did not complete did not end cleanly (FAULT).
int exit_status(const report::RunReport& report, bool shutdown_complete);

}  // namespace aca::box
