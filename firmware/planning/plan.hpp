#pragma once
// The planners' shared interface: the control loop fills a PlanInput every cycle, calls
// plan_step() with the strategy it runs, and sends PlanStep::q_next_rad to the drives.
//
//   static PlannerState planner;  planner.configure(safety, planning);           // boot
//   every cycle:
//     in.scene = {...};  in.situation = assess(safety, in.scene);
//     RuleDecision d = rules.evaluate(in.situation.facts(last.blocked, on_path), now_s);
//     in.action = d.action;  in.target = path.target(path_state);  in.dt_s = period;
//     PlanStep last = plan_step(Strategy::kExpert, in, planner);   // or kFlacco
//
// Every step ends in the separation guard (firmware/safety/separation_guard.hpp). Fixed-size,
// no heap.
#include <Eigen/Core>
#include <cstdint>

#include "firmware/planning/planning_config.hpp"
#include "firmware/robot/ik.hpp"
#include "firmware/safety/rule_table.hpp"
#include "firmware/safety/situation.hpp"

namespace aca {

struct PlanInput {
  SceneInput scene;                             // robot state, human, depth point, path ahead
  Situation situation;                          // assess(safety, scene) of this cycle
  AvoidAction action = AvoidAction::kContinue;  // the rule table's decision (expert only)
  PoseTarget target;  // the working path's point (RETURN: the rejoin point)
  double dt_s = 0.0;  // the loop period, set by the caller every cycle
  double now_s = 0.0;
};

struct PlanStep {
  JointVector qd_radps = JointVector::Zero();    // commanded velocity (after the guard)
  JointVector q_next_rad = JointVector::Zero();  // set-point: q + qd dt
  double max_point_speed_mps = 0.0;              // fastest capsule end point (>= the flange speed)
  bool blocked = false;        // every motion direction blocked (feeds the rule table)
  bool local_minimum = false;  // escaping a local minimum this cycle
  bool repulsion_active = false;
  int active_constraints = 0;
  double guard_scale = 1.0;  // separation guard's scale (1 = step unchanged)
  bool guard_limited = false;
  std::uint32_t replans = 0;           // cumulative: new paths planned (Table 2's avoidance number)
  double separation_m = 1e9;           // governing separation at q (from the situation)
  double protective_distance_m = 0.0;  // S_p at q
};

class PlannerState {
 public:
  void configure(const SafetyConfig& safety, const PlanningConfig& planning);
  void reset();

  const SafetyConfig& safety() const { return safety_; }
  const PlanningConfig& planning() const { return planning_; }

  // APF bookkeeping.
  AvoidAction last_action = AvoidAction::kContinue;
  double best_goal_distance_m = 1e9;
  double best_goal_time_s = 0.0;
  bool escaping = false;
  double escape_start_s = 0.0;
  double stuck_since_s = -1.0;
  Eigen::Vector3d escape_direction_base = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_normal_base = Eigen::Vector3d::UnitZ();  // nearest active constraint
  bool blocked = false;
  // Flacco bookkeeping.
  bool flacco_active = false;
  std::uint32_t replans = 0;
  JointVector last_qd_radps = JointVector::Zero();

 private:
  SafetyConfig safety_;
  PlanningConfig planning_;
};

PlanStep plan_step(Strategy strategy, const PlanInput& in, PlannerState& state);

// Case 2's bounding sphere of every position the human can reach within horizon_s: the bone
// closest to the arm (the paper's "red ball" region) and everything within v_b * horizon of it,
// v_b = that bone's tracked speed clamped to [min_speed, max_speed]. Centre: the bone's
// midpoint; radius: half its length + its radius + v_b * horizon. max_speed is v_h_danger in
// the planner: case 2 is the human slower than that; a faster approach is case 1, and a person
// walking off fast must not grow a sphere that swallows the arm and blocks its way back (the
// separation guard keeps the worst case at every speed). `velocity_base_mps`: the joint
// velocities to use (the rule table's low-passed ones); nullptr: the estimate's own.
struct BoundingSphere {
  Eigen::Vector3d centre_base_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_base_mps = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
};
struct SphereReach {
  double min_speed_mps = 0.2;
  double max_speed_mps = 0.2;
  double horizon_s = 0.6;
};
BoundingSphere human_bounding_sphere(const HumanEstimate& human, int bone, const SphereReach& reach,
                                     const JointPositions* velocity_base_mps = nullptr);

// Whether the flange is back on the old path: within tolerance of the target point.
bool on_path(const RobotModel& model, const JointVector& q, const Eigen::Vector3d& path_point,
             double tolerance_m);

}  // namespace aca
