#include "firmware/robot/ik.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "firmware/common/section_timer.hpp"
#include "firmware/robot/pose_error.hpp"

namespace aca {
namespace {

using TaskJacobian = Eigen::Matrix<double, 3, kArmJoints>;
using TaskPinv = Eigen::Matrix<double, kArmJoints, 3>;
using JointMatrix = Eigen::Matrix<double, kArmJoints, kArmJoints>;

// Iterative solve: orientation errors weigh like position errors at this lever arm, and the full
// DLS damping applies from this combined error up.
constexpr double kSolveLengthM = 0.1;
constexpr double kSolveFullDampingM = 0.01;

// Damped pseudo-inverse A^T (A A^T + lambda^2 I)^-1 with lambda from A's smallest singular value.
// damping_scale (<= 1) shrinks lambda near a solution (the iterative solve).
TaskPinv damped_pinv(const TaskJacobian& a, const IkParams& p, double damping_scale,
                     double* sigma_min) {
  const Eigen::Matrix3d aat = a * a.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(aat, Eigen::EigenvaluesOnly);
  const double smin = std::sqrt(std::max(0.0, eig.eigenvalues()(0)));
  if (sigma_min != nullptr) *sigma_min = smin;
  double lambda2 = 0.0;
  if (smin < p.singular_threshold) {
    const double r = smin / p.singular_threshold;
    lambda2 = (1.0 - r * r) * p.damping_max * p.damping_max * damping_scale;
  }
  // The floor keeps the 3x3 invertible when a task has lost every joint.
  const Eigen::Matrix3d m = aat + std::max(lambda2, 1e-14) * Eigen::Matrix3d::Identity();
  return a.transpose() * m.inverse();
}

// Position first, orientation in its null space, using only the joints marked active (1.0).
JointVector task_priority(const Jacobian6& j, const JointVector& active, const Eigen::Vector3d& xp,
                          const Eigen::Vector3d& xo, const IkParams& p, double damping_scale,
                          double* sigma_min) {
  const TaskJacobian jp = j.topRows<3>() * active.asDiagonal();
  const TaskJacobian jo = j.bottomRows<3>() * active.asDiagonal();
  const TaskPinv jp_pinv = damped_pinv(jp, p, damping_scale, sigma_min);
  const JointVector qd1 = jp_pinv * xp;
  const JointMatrix n1 = JointMatrix::Identity() - jp_pinv * jp;
  const TaskJacobian jo_hat = jo * n1;
  return qd1 + damped_pinv(jo_hat, p, damping_scale, nullptr) * (xo - jo * qd1);
}

struct Resolved {
  JointVector qd = JointVector::Zero();
  double scale = 1.0;
  unsigned clamped = 0;
  double sigma_min = 0.0;
};

// Task-priority rates under box bounds [lo, hi] (from the position limits) and a per-joint cap
// |qd| <= cap met by uniform scaling.
Resolved resolve_rates(const Jacobian6& j, const Eigen::Vector3d& xp, const Eigen::Vector3d& xo,
                       const JointVector& lo, const JointVector& hi, const JointVector& cap,
                       const IkParams& p, double damping_scale) {
  Resolved r;
  JointVector active = JointVector::Ones();
  JointVector qd_fixed = JointVector::Zero();
  for (int pass = 0; pass <= kArmJoints; ++pass) {
    const Eigen::Vector3d xp_free = xp - j.topRows<3>() * qd_fixed;
    const Eigen::Vector3d xo_free = xo - j.bottomRows<3>() * qd_fixed;
    double sigma = 0.0;
    r.qd = qd_fixed + task_priority(j, active, xp_free, xo_free, p, damping_scale, &sigma);
    if (pass == 0) r.sigma_min = sigma;
    int worst = -1;
    double worst_excess = 1e-12;
    for (int i = 0; i < kArmJoints; ++i) {
      if (active(i) == 0.0) continue;
      const double excess = std::max(lo(i) - r.qd(i), r.qd(i) - hi(i));
      if (excess > worst_excess) {
        worst = i;
        worst_excess = excess;
      }
    }
    if (worst < 0) break;
    qd_fixed(worst) = std::clamp(r.qd(worst), lo(worst), hi(worst));
    active(worst) = 0.0;
    r.clamped |= 1u << static_cast<unsigned>(worst);
  }
  r.qd = r.qd.cwiseMax(lo).cwiseMin(hi);
  for (int i = 0; i < kArmJoints; ++i) {
    const double v = std::abs(r.qd(i));
    if (v * r.scale > cap(i)) r.scale = cap(i) / v;
  }
  r.qd *= r.scale;
  return r;
}

// Bounds on qd that keep q + qd dt inside the position limits (less the margin); a joint already
// outside is driven back, at most at its cap.
void position_bounds(const RobotModel& model, const JointVector& q, double dt,
                     const JointVector& cap, JointVector& lo, JointVector& hi) {
  const JointLimits& l = model.limits();
  const double margin = model.config().ik.joint_limit_margin_rad;
  lo = ((l.q_min_rad.array() + margin - q.array()) / dt).matrix().cwiseMin(cap);
  hi = ((l.q_max_rad.array() - margin - q.array()) / dt).matrix().cwiseMax(-cap);
  hi = hi.cwiseMax(lo);  // a band narrower than twice the margin: hold its middle side
}

struct FlangeState {
  Jacobian6 j;
  Eigen::Vector3d e_p;
  Eigen::Vector3d e_o;
};

FlangeState flange_state(const RobotModel& model, const JointVector& q, const Eigen::Vector3d& p_d,
                         const Eigen::Quaterniond& r_d) {
  LinkFrames frames;
  forward_kinematics(model, q, frames);
  const Eigen::Isometry3d& flange = frames[kFlangeLink];
  FlangeState s;
  point_jacobian(frames, kFlangeLink, flange.translation(), s.j);
  s.e_p = p_d - flange.translation();
  s.e_o = orientation_error(r_d, Eigen::Quaterniond(flange.linear()));
  return s;
}

}  // namespace

IkStepResult ik_step(const RobotModel& model, const JointVector& q, const PoseTarget& target,
                     double dt_s) {
  const SectionTimer::Scope timed(ik_section_timer());
  const IkParams& p = model.config().ik;
  const FlangeState s = flange_state(model, q, target.p_base_m, target.r_base);
  const JointVector& cap = model.limits().qd_max_radps;
  JointVector lo, hi;
  position_bounds(model, q, dt_s, cap, lo, hi);
  const Resolved r =
      resolve_rates(s.j, target.v_base_mps + p.position_gain_per_s * s.e_p,
                    target.w_base_radps + p.orientation_gain_per_s * s.e_o, lo, hi, cap, p, 1.0);
  IkStepResult out;
  out.qd_radps = r.qd;
  out.q_next_rad = q + r.qd * dt_s;
  out.position_error_m = s.e_p.norm();
  out.orientation_error_rad = s.e_o.norm();
  out.velocity_scale = r.scale;
  out.clamped_joints = r.clamped;
  out.sigma_min_position = r.sigma_min;
  return out;
}

IkSolveResult solve_ik(const RobotModel& model, const JointVector& seed,
                       const Eigen::Isometry3d& target) {
  const IkParams& p = model.config().ik;
  const Eigen::Vector3d p_d = target.translation();
  const Eigen::Quaterniond r_d(target.linear());
  const JointVector cap = JointVector::Constant(p.solve_max_step_rad);
  IkSolveResult out;
  out.q_rad = seed;
  for (out.iterations = 0;; ++out.iterations) {
    const FlangeState s = flange_state(model, out.q_rad, p_d, r_d);
    out.position_error_m = s.e_p.norm();
    out.orientation_error_rad = s.e_o.norm();
    out.converged = out.position_error_m <= p.solve_tolerance_m &&
                    out.orientation_error_rad <= p.solve_tolerance_rad;
    if (out.converged || out.iterations >= p.solve_max_iterations) break;
    // Unit gain and unit "dt": a damped Newton step on the pose error. Near the solution the
    // damping fades with the error (Levenberg-Marquardt style, as in Sugihara 2011), so targets
    // close to a singularity still converge quadratically instead of crawling.
    JointVector lo, hi;
    position_bounds(model, out.q_rad, 1.0, cap, lo, hi);
    const double e2 = s.e_p.squaredNorm() + kSolveLengthM * kSolveLengthM * s.e_o.squaredNorm();
    const double damping_scale = std::min(1.0, e2 / (kSolveFullDampingM * kSolveFullDampingM));
    out.q_rad += resolve_rates(s.j, s.e_p, s.e_o, lo, hi, cap, p, damping_scale).qd;
  }
  return out;
}

}  // namespace aca
