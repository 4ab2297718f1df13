#include "firmware/planning/plan.hpp"

#include "firmware/planning/strategies.hpp"

namespace aca {

void PlannerState::configure(const SafetyConfig& safety, const PlanningConfig& planning) {
  safety_ = safety;
  planning_ = planning;
  reset();
}

void PlannerState::reset() {
  last_action = AvoidAction::kContinue;
  best_goal_distance_m = 1e9;
  best_goal_time_s = 0.0;
  escaping = false;
  escape_start_s = 0.0;
  stuck_since_s = -1.0;
  escape_direction_base.setZero();
  last_normal_base = Eigen::Vector3d::UnitZ();
  blocked = false;
  flacco_active = false;
  replans = 0;
  last_qd_radps.setZero();
}

PlanStep plan_step(Strategy strategy, const PlanInput& in, PlannerState& state) {
  return strategy == Strategy::kFlacco ? planning::flacco_step(in, state)
                                       : planning::apf_step(in, state);
}

}  // namespace aca
