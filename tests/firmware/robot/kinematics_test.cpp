// Forward kinematics at hand-computed poses and the Jacobian against finite differences.
//
// Hand computation, standard D-H T_i = Rz(q_i + off_i) Tz(d_i) Tx(a_i) Rx(alpha_i), table 1 in m:
// q = 0:
//   frame 1: theta = 0, Rx(-90): x1 = x0, y1 = -z0, z1 = y0;     o1 = (0.15, 0, 0.25)
//   frame 2: theta = -90 about z1 = y0 turns x toward +z0, Rx(-180):
//            x2 = z0, y2 = -x0, z2 = -y0;                          o2 = o1 + 0.57 z0 = (0.15, 0,
//            0.82)
//   frame 3: Rx(+90): x3 = z0, y3 = -y0, z3 = x0;                 o3 = o2 + 0.15 x2 = (0.15, 0,
//   0.97) frame 4: Tz(0.65) along z3 = x0, Rx(-90): x4 = z0, y4 = -x0, z4 = -y0; o4 = (0.80, 0,
//   0.97) frame 5: theta = -90, Rx(-90): x5 = x0, y5 = y0, z5 = z0;     o5 = o4 frame 6: Tz(-0.2)
//   along z5 = z0: R6 = I;                       o6 = (0.80, 0, 0.77) So at q = 0 the upper arm is
//   vertical, the forearm horizontal (forward, +x), and the flange hangs 0.2 m below the wrist
//   centre (tool down) with base_R_6 = I.
// q2 = +90 deg: joint 2 turns about z1 = +y0 through o1: Ry(+90) maps (x, z) -> (z, -x).
//   o6 - o1 = (0.65, 0, 0.52) -> (0.52, 0, -0.65): o6 = (0.67, 0, -0.40), R6 = Ry(90).
// q3 = +90 deg: about z2 = -y0 through o2, i.e. Ry(-90): (x, z) -> (-z, x).
//   o6 - o2 = (0.65, 0, -0.05) -> (0.05, 0, 0.65): o6 = (0.20, 0, 1.47), R6 = Ry(-90).
// q4 = +90 deg: about z3 = x0 through o3: Rx(90) maps (y, z) -> (-z, y).
//   o6 - o4 = (0, 0, -0.2) -> (0, 0.2, 0): o6 = (0.80, 0.20, 0.97), R6 = Rx(90).
// q5 = +90 deg: about z4 = -y0 through o4, Ry(-90): (0, 0, -0.2) -> (0.2, 0, 0):
//   o6 = (1.00, 0, 0.97) (wrist stretched along the forearm: the wrist singularity), R6 = Ry(-90).
// q1 = +90 deg: everything turns about z0: o6 = (0, 0.80, 0.77), R6 = Rz(90).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "firmware/robot/kinematics.hpp"
#include "firmware/robot/pose_error.hpp"

namespace aca {
namespace {

constexpr double kTol = 1e-12;
const double kHalfPi = M_PI / 2;

Eigen::Matrix3d rot(double angle, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

void expect_near(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, double tol) {
  EXPECT_LT((actual - expected).norm(), tol)
      << "actual " << actual.transpose() << " expected " << expected.transpose();
}

void expect_near(const Eigen::Matrix3d& actual, const Eigen::Matrix3d& expected, double tol) {
  EXPECT_LT((actual - expected).norm(), tol) << "actual\n" << actual << "\nexpected\n" << expected;
}

TEST(Kinematics, EveryFrameAtZeroMatchesTheHandComputation) {
  const RobotModel model{RobotConfig{}};
  LinkFrames f;
  forward_kinematics(model, JointVector::Zero(), f);
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                        z = Eigen::Vector3d::UnitZ();
  struct Expected {
    Eigen::Vector3d o, ax, ay, az;
  };
  const Expected e[kArmLinks] = {
      {{0, 0, 0}, x, y, z},        {{0.15, 0, 0.25}, x, -z, y},  {{0.15, 0, 0.82}, z, -x, -y},
      {{0.15, 0, 0.97}, z, -y, x}, {{0.80, 0, 0.97}, z, -x, -y}, {{0.80, 0, 0.97}, x, y, z},
      {{0.80, 0, 0.77}, x, y, z},
  };
  for (int i = 0; i < kArmLinks; ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    const Eigen::Isometry3d& t = f[static_cast<std::size_t>(i)];
    expect_near(Eigen::Vector3d(t.translation()), e[i].o, kTol);
    expect_near(Eigen::Vector3d(t.linear().col(0)), e[i].ax, kTol);
    expect_near(Eigen::Vector3d(t.linear().col(1)), e[i].ay, kTol);
    expect_near(Eigen::Vector3d(t.linear().col(2)), e[i].az, kTol);
  }
}

TEST(Kinematics, FlangeAtSingleJointPosesMatchesTheHandComputation) {
  const RobotModel model{RobotConfig{}};
  struct Case {
    int joint;
    Eigen::Vector3d p;
    Eigen::Matrix3d r;
  };
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  const Case cases[] = {
      {0, {0.0, 0.80, 0.77}, rot(kHalfPi, Eigen::Vector3d::UnitZ())},
      {1, {0.67, 0.0, -0.40}, rot(kHalfPi, y)},
      {2, {0.20, 0.0, 1.47}, rot(-kHalfPi, y)},
      {3, {0.80, 0.20, 0.97}, rot(kHalfPi, Eigen::Vector3d::UnitX())},
      {4, {1.00, 0.0, 0.97}, rot(-kHalfPi, y)},
      {5, {0.80, 0.0, 0.77}, rot(kHalfPi, Eigen::Vector3d::UnitZ())},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE("q" + std::to_string(c.joint + 1) + " = 90 deg");
    JointVector q = JointVector::Zero();
    q(c.joint) = kHalfPi;
    const Eigen::Isometry3d t = flange_pose(model, q);
    expect_near(Eigen::Vector3d(t.translation()), c.p, kTol);
    expect_near(Eigen::Matrix3d(t.linear()), c.r, kTol);
  }
}

JointVector random_q(std::mt19937_64& rng, const JointLimits& l) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  JointVector q;
  for (int j = 0; j < kArmJoints; ++j)
    q(j) = l.q_min_rad(j) + u(rng) * (l.q_max_rad(j) - l.q_min_rad(j));
  return q;
}

// Central differences of a point fixed to `link` and of the link's orientation.
TEST(Kinematics, PointJacobianMatchesFiniteDifferencesOnEveryLink) {
  const RobotModel model{RobotConfig{}};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  const double h = 1e-6;
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const JointVector q = random_q(rng, model.limits());
    const int link = trial % kArmLinks;
    const Eigen::Vector3d p_link(u(rng), u(rng), u(rng));
    LinkFrames f;
    forward_kinematics(model, q, f);
    const Eigen::Isometry3d& t = f[static_cast<std::size_t>(link)];
    Jacobian6 j;
    point_jacobian(f, link, t * p_link, j);
    for (int k = 0; k < kArmJoints; ++k) {
      JointVector qp = q, qm = q;
      qp(k) += h;
      qm(k) -= h;
      LinkFrames fp, fm;
      forward_kinematics(model, qp, fp);
      forward_kinematics(model, qm, fm);
      const Eigen::Isometry3d& tp = fp[static_cast<std::size_t>(link)];
      const Eigen::Isometry3d& tm = fm[static_cast<std::size_t>(link)];
      const Eigen::Vector3d v = (tp * p_link - tm * p_link) / (2 * h);
      const Eigen::Vector3d w =
          orientation_error(Eigen::Quaterniond(tp.linear()), Eigen::Quaterniond(tm.linear())) /
          (2 * h);
      const double err =
          std::max((v - j.block<3, 1>(0, k)).norm(), (w - j.block<3, 1>(3, k)).norm());
      worst = std::max(worst, err);
    }
  }
  EXPECT_LT(worst, 1e-7);
}

TEST(Kinematics, FlangeJacobianIsThePointJacobianAtTheFlange) {
  const RobotModel model{RobotConfig{}};
  const JointVector q = joint_vector(0.3, 0.4, -0.2, 0.5, 0.6, -0.7);
  Jacobian6 a, b;
  flange_jacobian(model, q, a);
  LinkFrames f;
  forward_kinematics(model, q, f);
  point_jacobian(f, kFlangeLink, f[kFlangeLink].translation(), b);
  EXPECT_LT((a - b).norm(), 1e-15);
  // A point on the base (link 0) does not move.
  point_jacobian(f, 0, Eigen::Vector3d(1, 2, 3), b);
  EXPECT_EQ(b.norm(), 0.0);
}

}  // namespace
}  // namespace aca
