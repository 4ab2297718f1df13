#pragma once
// One cycle of deciding and moving, as the control loop (and the planners' test cell) run it:
// assess the scene, let the rule table decide, apply the path policy, take the planner's step.
//
// Path policy: the working path moves on while the arm follows, keeps away (in the directions
// keeping away leaves free) or bypasses, and keeps up with it (within kKeepUpM); STOP and
// RETURN hold its point, without feed-forward, as the target to return to. The Flacco baseline
// always tracks the moving path (its repulsion acts on top of it).
#include <limits>

#include "firmware/planning/plan.hpp"
#include "firmware/robot/path.hpp"
#include "firmware/safety/approach_speed.hpp"

namespace aca {

struct AvoidanceCycle {
  RuleDecision decision;
  PlanStep step;
  bool path_followed = false;  // the path's progress moved on this cycle
  bool on_path = true;         // the flange is within tolerance of the path point
};

class AvoidanceController {
 public:
  static constexpr double kKeepUpM = 0.1;

  void configure(const SafetyConfig& safety, const PlanningConfig& planning, Strategy strategy);
  // The two halves of a cycle (the loop times them as its decide and plan stages).
  // human: nullptr or untracked when nobody is seen; second: the second tracked person's
  // (nullptr: none; each has a speed filter of his own).
  const RuleDecision& decide(const RobotModel& model, const WorkingPath& path,
                             const PathState& state, const JointVector& q_rad,
                             const HumanEstimate* human, const HumanEstimate* second, double now_s);
  const RuleDecision& decide(const RobotModel& model, const WorkingPath& path,
                             const PathState& state, const JointVector& q_rad,
                             const HumanEstimate* human, double now_s) {
    return decide(model, path, state, q_rad, human, nullptr, now_s);
  }
  const PlanStep& plan(const RobotModel& model, const WorkingPath& path, PathState& state,
                       const JointVector& q_rad, double now_s, double dt_s);
  // Both, in order.
  const AvoidanceCycle& step(const RobotModel& model, const WorkingPath& path, PathState& state,
                             const JointVector& q_rad, const HumanEstimate* human, double now_s,
                             double dt_s) {
    decide(model, path, state, q_rad, human, now_s);
    plan(model, path, state, q_rad, now_s, dt_s);
    return last_;
  }

  // The tracked person's nearest depth point (skeleton-free, from perception), held for
  // decide(); has = false: none. The safety assessment governs by the smallest distance.
  void set_depth_point(bool has, const Eigen::Vector3d& p_base_m) {
    in_.scene.has_depth_point = has;
    in_.scene.depth_point_base_m = p_base_m;
  }
  // The same of the second tracked person.
  void set_second_depth_point(bool has, const Eigen::Vector3d& p_base_m) {
    in_.scene.has_second_depth_point = has;
    in_.scene.second_depth_point_base_m = p_base_m;
  }
  // The nearest point of each person nobody tracks (other depth candidates, a second skeleton,
  // position-only players), held for decide().
  void set_untracked_points(const UntrackedPoints& points) { in_.scene.untracked = points; }

  // Caps the working path's progress rate (the flange's speed along it), m/s; infinity: none.
  // Reduced speed (ISO 10218-1) sets it; the loop caps any other motion itself.
  void set_path_speed_limit(double v_mps) { path_speed_limit_mps_ = v_mps; }

  const AvoidanceCycle& last() const { return last_; }
  const PlanInput& input() const { return in_; }
  const RuleEngine& rules() const { return rules_; }
  const HumanSpeedFilter& speed_filter() const { return speed_filter_; }
  const PlannerState& planner() const { return planner_; }
  const SafetyConfig& safety() const { return safety_; }
  Strategy strategy() const { return strategy_; }

 private:
  SafetyConfig safety_;
  PlanningConfig planning_;
  Strategy strategy_ = Strategy::kExpert;
  double path_speed_limit_mps_ = std::numeric_limits<double>::infinity();
  RuleEngine rules_;
  HumanSpeedFilter speed_filter_;         // the rule table's speed signals
  HumanSpeedFilter second_speed_filter_;  // ... of the second tracked person
  PlannerState planner_;
  PlanInput in_;
  AvoidanceCycle last_;
};

}  // namespace aca
