#include "firmware/robot/kinematics.hpp"

#include <cmath>

namespace aca {

Eigen::Isometry3d dh_transform(const DhRow& row, double q_rad) {
  const double theta = q_rad + row.theta_offset_rad;
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(row.alpha_rad), sa = std::sin(row.alpha_rad);
  // Rz(theta) Tz(d) Tx(a) Rx(alpha), multiplied out.
  Eigen::Isometry3d t;
  t.matrix() << ct, -st * ca, st * sa, row.a_m * ct,  //
      st, ct * ca, -ct * sa, row.a_m * st,            //
      0.0, sa, ca, row.d_m,                           //
      0.0, 0.0, 0.0, 1.0;
  return t;
}

void forward_kinematics(const RobotModel& model, const JointVector& q, LinkFrames& frames) {
  frames[0] = Eigen::Isometry3d::Identity();
  for (int i = 0; i < kArmJoints; ++i) {
    frames[static_cast<std::size_t>(i + 1)] =
        frames[static_cast<std::size_t>(i)] *
        dh_transform(model.dh()[static_cast<std::size_t>(i)], q(i));
  }
}

Eigen::Isometry3d flange_pose(const RobotModel& model, const JointVector& q) {
  LinkFrames frames;
  forward_kinematics(model, q, frames);
  return frames[kFlangeLink];
}

void point_jacobian(const LinkFrames& frames, int link, const Eigen::Vector3d& p_base,
                    Jacobian6& jacobian) {
  jacobian.setZero();
  for (int i = 0; i < link && i < kArmJoints; ++i) {
    const Eigen::Isometry3d& f = frames[static_cast<std::size_t>(i)];
    const Eigen::Vector3d z = f.linear().col(2);
    jacobian.block<3, 1>(0, i) = z.cross(p_base - f.translation());
    jacobian.block<3, 1>(3, i) = z;
  }
}

void flange_jacobian(const RobotModel& model, const JointVector& q, Jacobian6& jacobian) {
  LinkFrames frames;
  forward_kinematics(model, q, frames);
  point_jacobian(frames, kFlangeLink, frames[kFlangeLink].translation(), jacobian);
}

}  // namespace aca
