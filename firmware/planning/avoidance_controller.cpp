#include "firmware/planning/avoidance_controller.hpp"

namespace aca {

void AvoidanceController::configure(const SafetyConfig& safety, const PlanningConfig& planning,
                                    Strategy strategy) {
  safety_ = safety;
  planning_ = planning;
  strategy_ = strategy;
  path_speed_limit_mps_ = std::numeric_limits<double>::infinity();
  rules_.configure(safety);
  speed_filter_.configure(safety.speed_filter);
  second_speed_filter_.configure(safety.speed_filter);
  planner_.configure(safety, planning);
  in_ = PlanInput{};
  last_ = AvoidanceCycle{};
}

const RuleDecision& AvoidanceController::decide(const RobotModel& model, const WorkingPath& path,
                                                const PathState& state, const JointVector& q_rad,
                                                const HumanEstimate* human,
                                                const HumanEstimate* second, double now_s) {
  in_.scene.model = &model;
  in_.scene.q_rad = q_rad;
  in_.scene.qd_radps = last_.step.qd_radps;
  in_.scene.human = human;
  speed_filter_.update(human, now_s);
  in_.scene.decision_velocity_base_mps =
      speed_filter_.valid() ? &speed_filter_.velocity_base_mps() : nullptr;
  in_.scene.second = second;
  second_speed_filter_.update(second, now_s);
  in_.scene.second_decision_velocity_base_mps =
      second_speed_filter_.valid() ? &second_speed_filter_.velocity_base_mps() : nullptr;
  // The path ahead: the next 0.4 m of the working path ("does the human impede it?").
  in_.scene.path_ahead_count = kPathAheadPoints;
  for (int i = 0; i < kPathAheadPoints; ++i) {
    in_.scene.path_ahead_base_m[static_cast<std::size_t>(i)] =
        path.sample(state.s_m + 0.4 * i / (kPathAheadPoints - 1)).p_base_m;
  }
  in_.situation = assess(safety_, in_.scene);
  const Eigen::Vector3d path_point = path.sample(state.s_m).p_base_m;
  last_.on_path = on_path(model, q_rad, path_point, planning_.on_path_tolerance_m);
  last_.decision = rules_.evaluate(in_.situation.facts(last_.step.blocked, last_.on_path), now_s);
  in_.action = strategy_ == Strategy::kExpert ? last_.decision.action : AvoidAction::kContinue;
  return last_.decision;
}

const PlanStep& AvoidanceController::plan(const RobotModel& model, const WorkingPath& path,
                                          PathState& state, const JointVector& q_rad, double now_s,
                                          double dt_s) {
  const Eigen::Vector3d path_point = path.sample(state.s_m).p_base_m;
  const AvoidAction a = in_.action;
  const bool moving_path = strategy_ == Strategy::kFlacco || a == AvoidAction::kContinue ||
                           a == AvoidAction::kKeepAway || a == AvoidAction::kBypassSphere ||
                           a == AvoidAction::kBypassBody;
  const bool keeps_up = (flange_pose(model, q_rad).translation() - path_point).norm() < kKeepUpM;
  last_.path_followed = moving_path && keeps_up;
  if (last_.path_followed) {
    in_.target = path.target(state);
  } else {
    in_.target = path.target(PathState{state.s_m, 0.0, 0.0});
    state.s_dot_mps = 0.0;
  }
  in_.dt_s = dt_s;
  in_.now_s = now_s;
  last_.step = plan_step(strategy_, in_, planner_);
  if (last_.path_followed) path.advance(state, dt_s, 1.0, path_speed_limit_mps_);
  return last_.step;
}

}  // namespace aca
