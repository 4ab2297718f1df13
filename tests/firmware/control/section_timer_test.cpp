// The SectionTimer that times the planners' IK solves apart from the rest of the plan stage.
#include "firmware/common/section_timer.hpp"

#include <gtest/gtest.h>

namespace aca {
namespace {

// A stopwatch that advances 10 ns on every reading.
class SteppingStopwatch : public hal::StopwatchSource {
 public:
  TimeNs ticks_ns() const override { return now_ += 10; }

 private:
  mutable TimeNs now_ = 0;
};

TEST(SectionTimer, SumsItsScopesOnlyWhileAStopwatchIsInstalled) {
  SectionTimer timer;
  { const SectionTimer::Scope s(timer); }
  EXPECT_EQ(timer.take(), 0);  // nothing installed: nothing timed, nothing read
  SteppingStopwatch watch;
  timer.install(&watch);
  for (int i = 0; i < 3; ++i) {
    const SectionTimer::Scope s(timer);  // start and end readings: 10 ns each
  }
  EXPECT_EQ(timer.take(), 30);
  EXPECT_EQ(timer.take(), 0);  // take() clears
  { const SectionTimer::Scope s(timer); }
  timer.install(nullptr);  // uninstalling drops what was not taken
  EXPECT_EQ(timer.take(), 0);
}

}  // namespace
}  // namespace aca
