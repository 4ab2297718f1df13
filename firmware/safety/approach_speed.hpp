#pragma once
// The human's speed as the rule table sees it: a DECISION signal, smooth enough that a person
// walking at a steady 0.15 m/s is not read as "fast" (> v_H_danger) every few frames.
//
// Two sources of noise in the raw figure (the closest point's velocity . n):
//   - the UKF's joint velocities jitter by several tenths of a m/s frame to frame (limbs most);
//   - the closest bone switches (trunk -> forearm -> hand) and the raw figure jumps to the
//     other bone's (noisier) velocity and direction: spikes of several m/s.
// Remedies, in order:
//   1. every tracked joint velocity goes through a first-order low-pass with time constant tau
//      (HumanSpeedFilter); a true step in speed reaches 63 % of its size after tau, 95 % after
//      3 tau; a one-frame (33 ms) spike is cut to 1 - exp(-0.033 / tau) of its size;
//   2. the approach component is a SOFT minimum over the bones (blended_approach_speed): every
//      bone's closest point to the arm contributes its own approach component, weighted by
//      exp(-(d_bone - d_min) / blend_m), so when two bones trade places as the closest, the
//      figure moves continuously from one's component to the other's instead of jumping.
// Safety does not depend on this signal: the separation guard and S_p use the raw, worst-case
// speeds (fastest tracked joint, ISO 13855 1.6 m/s); only the rule table's choice of action and
// the planner's case-2 sphere use the filtered ones.
#include <array>

#include "firmware/robot/capsules.hpp"
#include "firmware/safety/human_robot_geometry.hpp"
#include "firmware/safety/safety_config.hpp"
#include "firmware/tracking/human_tracker.hpp"

namespace aca {

// Soft-minimum approach speed (m/s, + = closing) of the body to the arm's capsules: per bone,
// the closest point to any capsule, its velocity (bone-end velocities interpolated) along the
// bone's own escape direction n, weighted by exp(-(d_bone - d_min) / blend_m). blend_m -> 0
// gives the single closest pair's figure. 0 when there is no capsule.
double blended_approach_speed(const ArmCapsules& capsules, int capsule_count,
                              const BodyCylinders& body, const JointPositions& velocity_base_mps,
                              double blend_m);

// Speed of the person as a whole: the norm of the mean joint velocity (a stand-in for the
// centre of mass). The rule table's "static human" (case 3) is about the body, not a limb: a
// standing person's joints jitter independently in the estimate and the fastest of 15 of them
// never reads as standing still, while their mean does; a limb reaching towards the arm is
// caught by the approach speed instead.
double body_speed(const JointPositions& velocity_base_mps);

// First-order low-pass of every tracked joint velocity (base frame). Restarts from the raw
// estimate when the person is (re)acquired, so a stale figure of a previous track never leaks.
class HumanSpeedFilter {
 public:
  void configure(const SpeedFilterConfig& config) {
    config_ = config;
    reset();
  }
  void reset() { has_ = false; }
  // Feeds the estimate of this cycle (nullptr or untracked: nobody; the filter restarts).
  // Returns the filtered velocities (zero when nobody is tracked).
  const JointPositions& update(const HumanEstimate* human, double now_s);
  const JointPositions& velocity_base_mps() const { return v_; }
  bool valid() const { return has_; }

 private:
  SpeedFilterConfig config_;
  bool has_ = false;
  double last_s_ = 0.0;
  JointPositions v_{};
};

}  // namespace aca
