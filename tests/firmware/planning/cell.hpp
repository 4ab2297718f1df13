#pragma once
// A kinematic test cell for the planners: the arm integrates q += qd dt at 4 ms, a scripted
// standing person moves rigidly, the rule engine and plan_step run as the control loop will run
// them. No simulator, no heap in the loop.
#include <Eigen/Core>
#include <vector>

#include "firmware/planning/avoidance_controller.hpp"
#include "firmware/planning/plan.hpp"
#include "firmware/robot/path.hpp"
#include "firmware/safety/rule_table.hpp"
#include "tests/support/standing_person.hpp"

namespace aca::test {

// Moves every joint and cylinder by v dt (rigidly).
void move_person(HumanEstimate& h, const Eigen::Vector3d& v_mps, double dt_s);

struct CellLog {
  std::vector<AvoidAction> actions;  // distinct consecutive actions (filled outside the loop)
  double min_separation_m = 1e9;
  double min_separation_avoiding_m = 1e9;  // while the rule table avoids
  int cycles = 0;
};

class Cell {
 public:
  explicit Cell(Strategy strategy);
  // Takes `safety` and `planning` as changed after construction (before the first cycle).
  void reconfigure();
  // One control cycle; returns the step.
  PlanStep cycle(HumanEstimate* human);
  double now_s() const { return t_; }
  const JointVector& q() const { return q_; }
  const RobotModel& model() const { return model_; }
  const PlanInput& last_input() const { return in_; }
  const RuleDecision& last_decision() const { return decision_; }
  Eigen::Vector3d flange() const;
  SafetyConfig safety;
  PlanningConfig planning;
  Strategy strategy;
  const PlannerState& planner() const { return controller_.planner(); }
  static constexpr double kDt = 0.004;

 private:
  AvoidanceController controller_;
  RobotModel model_;
  WorkingPath path_;
  PathState path_state_;
  JointVector q_ = JointVector::Zero();
  PlanInput in_;
  PlanStep last_;
  RuleDecision decision_;
  double t_ = 0.0;
};

}  // namespace aca::test
