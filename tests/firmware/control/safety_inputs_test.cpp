// The enabling and e-stop verdict, case by case: which input state stops the arm, with which
// event, and that a pending input (no message yet) holds the start without a stop.
#include "firmware/control/safety_inputs.hpp"

#include <gtest/gtest.h>

namespace aca {
namespace {

constexpr TimeNs kTimeout = 100 * kNsPerMs;
constexpr TimeNs kBoot = 1'000 * kNsPerMs;

hal::DigitalReading reading(bool active, TimeNs at) {
  return {true, active, at};
}

TEST(SafetyInputs, InputStates) {
  const TimeNs now = kBoot + 500 * kNsPerMs;
  EXPECT_EQ(input_state(reading(true, now - kTimeout), kBoot, now, kTimeout), InputState::kActive);
  EXPECT_EQ(input_state(reading(false, now), kBoot, now, kTimeout), InputState::kInactive);
  EXPECT_EQ(input_state(reading(true, now - kTimeout - 1), kBoot, now, kTimeout),
            InputState::kLost);
  EXPECT_EQ(input_state({}, kBoot, kBoot + kTimeout, kTimeout), InputState::kPending);
  EXPECT_EQ(input_state({}, kBoot, kBoot + kTimeout + 1, kTimeout), InputState::kLost);
}

struct VerdictCase {
  const char* name;
  bool has_enabling;
  hal::DigitalReading enabling;
  bool has_estop;
  hal::DigitalReading estop;
  bool motion_allowed;
  bool stop;
  SupervisorEvent event;
};

TEST(SafetyInputs, Verdicts) {
  const TimeNs now = kBoot + 500 * kNsPerMs;
  const hal::DigitalReading ok = reading(true, now), off = reading(false, now);
  const hal::DigitalReading old = reading(true, now - 2 * kTimeout);
  using E = SupervisorEvent;
  const VerdictCase cases[] = {
      {"none wired", false, {}, false, {}, true, false, E::kStop},
      {"both active", true, ok, true, ok, true, false, E::kStop},
      {"e-stop pressed", true, ok, true, off, false, true, E::kEmergencyStop},
      {"enabling released", true, off, true, ok, false, true, E::kEnablingReleased},
      {"both: the e-stop wins", true, off, true, off, false, true, E::kEmergencyStop},
      {"e-stop lost", true, ok, true, old, false, true, E::kSafetyInputLost},
      {"enabling lost", true, old, true, ok, false, true, E::kSafetyInputLost},
      {"enabling only, released", true, off, false, {}, false, true, E::kEnablingReleased},
  };
  for (const VerdictCase& c : cases) {
    const SafetyInputVerdict v =
        judge_safety_inputs(c.has_enabling ? &c.enabling : nullptr,
                            c.has_estop ? &c.estop : nullptr, kBoot, now, kTimeout);
    EXPECT_EQ(v.motion_allowed, c.motion_allowed) << c.name;
    EXPECT_EQ(v.stop, c.stop) << c.name;
    if (c.stop) {
      EXPECT_EQ(v.event, c.event) << c.name;
    }
  }
  // Just after boot, before the relay's first message: no motion, no stop.
  const hal::DigitalReading none{};
  const SafetyInputVerdict pending =
      judge_safety_inputs(&none, &none, kBoot, kBoot + kTimeout / 2, kTimeout);
  EXPECT_FALSE(pending.motion_allowed);
  EXPECT_FALSE(pending.stop);
}

TEST(SafetyInputs, SupervisorTransitions) {
  Supervisor s;
  s.handle(SupervisorEvent::kBootComplete, 0, 0);
  s.handle(SupervisorEvent::kStart, 0, 1);
  EXPECT_TRUE(s.handle(SupervisorEvent::kEnablingReleased, 0, 2));
  EXPECT_EQ(s.state(), SupervisorState::kSafeStop);
  EXPECT_TRUE(s.handle(SupervisorEvent::kEmergencyStop, 0, 3));
  EXPECT_EQ(s.state(), SupervisorState::kFault);
  EXPECT_STREQ(to_string(s.stop_reason()), "emergency_stop");
  s.handle(SupervisorEvent::kFaultReset, 0, 4);
  EXPECT_TRUE(s.handle(SupervisorEvent::kSafetyInputLost, 0, 5));  // from READY too
  EXPECT_EQ(s.state(), SupervisorState::kFault);
  EXPECT_STREQ(to_string(SupervisorEvent::kEnablingReleased), "enabling_released");
}

}  // namespace
}  // namespace aca
