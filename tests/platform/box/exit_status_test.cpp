// aca run's exit status from how the run ended (platform/box/exit_status.hpp): every stop reason
// the supervisor has, and the final state before it.
#include "platform/box/exit_status.hpp"

#include <gtest/gtest.h>

namespace aca::box {
namespace {

report::RunReport ended(const char* state, const char* reason) {
  report::RunReport r;
  r.final_state = state;
  r.stop_reason = reason;
  return r;
}

TEST(ExitStatus, EachWayARunEndsHasItsCode) {
  EXPECT_EQ(exit_status(ended("SAFE_STOP", "stop_commanded"), true), kExitClean);
  EXPECT_EQ(exit_status(ended("SAFE_STOP", ""), true), kExitClean);
  EXPECT_EQ(exit_status(ended("FAULT", "drive_fault"), true), kExitFault);
  EXPECT_EQ(exit_status(ended("FAULT", "bus_off"), true), kExitFault);
  EXPECT_EQ(exit_status(ended("SAFE_STOP", "camera_lost"), true), kExitCameraLost);
  EXPECT_EQ(exit_status(ended("SAFE_STOP", "camera_stalled"), true), kExitCameraLost);
  EXPECT_EQ(exit_status(ended("SAFE_STOP", "deadline_missed"), true), kExitDeadlineMissed);
  EXPECT_EQ(exit_status(ended("SAFE_STOP", "invalid_input"), true), kExitInvalidInput);
  // The final state wins: a camera loss that ended in FAULT is a fault.
  EXPECT_EQ(exit_status(ended("FAULT", "camera_lost"), true), kExitFault);
  // A shutdown that did not end (the drives never confirmed) is no clean stop.
  EXPECT_EQ(exit_status(ended("SAFE_STOP", "stop_commanded"), false), kExitFault);
  // Distinct codes, none of them the bad-input code.
  const int codes[] = {kExitClean,      kExitRunTimeError,   kExitFault,
                       kExitCameraLost, kExitDeadlineMissed, kExitInvalidInput};
  for (int a : codes) {
    EXPECT_NE(a, kExitBadInput);
    int same = 0;
    for (int b : codes) same += a == b ? 1 : 0;
    EXPECT_EQ(same, 1);
  }
}

}  // namespace
}  // namespace aca::box
