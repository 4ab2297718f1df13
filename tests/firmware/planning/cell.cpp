#include "cell.hpp"

#include "firmware/robot/ik.hpp"

namespace aca::test {

void move_person(HumanEstimate& h, const Eigen::Vector3d& v, double dt) {
  for (int i = 0; i < kJointCount; ++i) {
    h.joint_base_m[static_cast<std::size_t>(i)] += v * dt;
    h.velocity_base_mps[static_cast<std::size_t>(i)] = v;
  }
  // Rigid motion: shift the cylinders (keeps hand-placed ones).
  for (auto& c : h.cylinders) c.a_base_m += v * dt, c.b_base_m += v * dt;
}

Cell::Cell(Strategy s) : strategy(s), model_(RobotConfig{}), path_(RobotConfig{}.path) {
  controller_.configure(safety, planning, s);
  const PathSample start = path_.sample(0.0);
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.translation() = start.p_base_m;
  target.linear() = start.r_base.toRotationMatrix();
  q_ = solve_ik(model_, model_.config().home_q_rad, target).q_rad;
  in_.scene.model = &model_;
}

void Cell::reconfigure() {
  controller_.configure(safety, planning, strategy);
}

Eigen::Vector3d Cell::flange() const {
  return flange_pose(model_, q_).translation();
}

PlanStep Cell::cycle(HumanEstimate* human) {
  const AvoidanceCycle& c = controller_.step(model_, path_, path_state_, q_, human, t_, kDt);
  in_ = controller_.input();
  decision_ = c.decision;
  last_ = c.step;
  q_ = last_.q_next_rad;
  t_ += kDt;
  return last_;
}

}  // namespace aca::test
