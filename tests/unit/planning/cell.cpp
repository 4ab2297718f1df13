#include "cell.hpp"

#include "firmware/robot/ik.hpp"

namespace aca::test {

HumanEstimate standing_person(const Eigen::Vector3d& hip, const Eigen::Vector3d& v) {
  HumanEstimate h;
  h.tracked = true;
  // Offsets from the hip centre (m): an upright adult, arms hanging, facing -x (the robot).
  const Eigen::Vector3d offset[kJointCount] = {
      {0, 0, 0.80},     {0, 0, 0.55},     {0, -0.2, 0.52},  {0, -0.23, 0.24}, {0, -0.25, -0.02},
      {0, 0.2, 0.52},   {0, 0.23, 0.24},  {0, 0.25, -0.02}, {0, 0, 0.0},      {0, -0.1, -0.02},
      {0, -0.1, -0.45}, {0, -0.1, -0.88}, {0, 0.1, -0.02},  {0, 0.1, -0.45},  {0, 0.1, -0.88}};
  for (int i = 0; i < kJointCount; ++i) {
    h.joint_base_m[static_cast<std::size_t>(i)] = hip + offset[i];
    h.velocity_base_mps[static_cast<std::size_t>(i)] = v;
    h.joint_cov_base_m2[static_cast<std::size_t>(i)] = 1e-4 * Eigen::Matrix3d::Identity();
    h.velocity_cov_base_m2ps2[static_cast<std::size_t>(i)] = 1e-3 * Eigen::Matrix3d::Identity();
  }
  body_cylinders(h.joint_base_m, h.cylinders);
  return h;
}

void move_person(HumanEstimate& h, const Eigen::Vector3d& v, double dt) {
  for (int i = 0; i < kJointCount; ++i) {
    h.joint_base_m[static_cast<std::size_t>(i)] += v * dt;
    h.velocity_base_mps[static_cast<std::size_t>(i)] = v;
  }
  // Rigid motion: shift the cylinders (keeps hand-placed ones).
  for (auto& c : h.cylinders) c.a_base_m += v * dt, c.b_base_m += v * dt;
}

Cell::Cell(Strategy s) : strategy(s), model_(RobotConfig{}), path_(RobotConfig{}.path) {
  rules.configure(safety);
  planner.configure(safety, planning);
  const PathSample start = path_.sample(0.0);
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.translation() = start.p_base_m;
  target.linear() = start.r_base.toRotationMatrix();
  q_ = solve_ik(model_, model_.config().home_q_rad, target).q_rad;
  in_.scene.model = &model_;
}

Eigen::Vector3d Cell::flange() const {
  return flange_pose(model_, q_).translation();
}

PlanStep Cell::cycle(HumanEstimate* human) {
  in_.scene.q_rad = q_;
  in_.scene.qd_radps = last_.qd_radps;
  in_.scene.human = human;
  // The path ahead: the next 0.4 m of the working path.
  in_.scene.path_ahead_count = kPathAheadPoints;
  for (int i = 0; i < kPathAheadPoints; ++i) {
    in_.scene.path_ahead_base_m[static_cast<std::size_t>(i)] =
        path_.sample(path_state_.s_m + 0.4 * i / (kPathAheadPoints - 1)).p_base_m;
  }
  in_.situation = assess(safety, in_.scene);
  const Eigen::Vector3d path_point = path_.sample(path_state_.s_m).p_base_m;
  const bool back = on_path(model_, q_, path_point, planning.on_path_tolerance_m);
  decision_ = rules.evaluate(in_.situation.facts(last_.blocked, back), t_);
  in_.action = strategy == Strategy::kExpert ? decision_.action : AvoidAction::kContinue;
  // The path moves on while the arm follows or bypasses, as long as the arm keeps up with it
  // (within 0.1 m); KEEP_AWAY, STOP and RETURN hold its point (no feed-forward) as the target
  // to return to.
  const AvoidAction a = in_.action;
  const bool moving_path = strategy == Strategy::kFlacco || a == AvoidAction::kContinue ||
                           a == AvoidAction::kBypassSphere || a == AvoidAction::kBypassBody;
  const bool keeps_up = (flange() - path_point).norm() < 0.1;
  const bool follow = moving_path && keeps_up;
  if (follow) {
    in_.target = path_.target(path_state_);
  } else {
    in_.target = path_.target(PathState{path_state_.s_m, 0.0, 0.0});
    path_state_.s_dot_mps = 0.0;
  }
  in_.dt_s = kDt;
  in_.now_s = t_;
  last_ = plan_step(strategy, in_, planner);
  q_ = last_.q_next_rad;
  if (follow) path_.advance(path_state_, kDt);
  t_ += kDt;
  return last_;
}

}  // namespace aca::test
