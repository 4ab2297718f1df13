#include "platform/calibration/kinect_extrinsics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/kinect_intrinsics.hpp"
#include "firmware/robot/capsules.hpp"
#include "firmware/safety/segment_distance.hpp"

namespace aca::calibration {
namespace {

struct ArmPoint {
  Eigen::Vector3d p_kinect_m;
  int view = 0;
};

constexpr int kPixels = 640 * 480;

// The farthest reading of each pixel over all views (0 where no view has one).
std::vector<std::uint16_t> farthest_readings(std::span<const CalibrationView> views) {
  std::vector<std::uint16_t> far(kPixels, 0);
  for (const CalibrationView& v : views) {
    for (int i = 0; i < kPixels; ++i) far[i] = std::max(far[i], v.depth_mm[i]);
  }
  return far;
}

std::vector<ArmPoint> arm_points(std::span<const CalibrationView> views,
                                 const CalibrationOptions& o) {
  const std::vector<std::uint16_t> background = farthest_readings(views);
  const KinectIntrinsics k = kinect_intrinsics();
  std::vector<ArmPoint> points;
  for (std::size_t v = 0; v < views.size(); ++v) {
    for (int row = 0; row < k.height; row += o.pixel_stride) {
      for (int col = 0; col < k.width; col += o.pixel_stride) {
        const int i = row * k.width + col;
        const std::uint16_t mm = views[v].depth_mm[static_cast<std::size_t>(i)];
        if (mm == 0 || background[static_cast<std::size_t>(i)] == 0) continue;
        const double z = mm * 1e-3;
        if (background[static_cast<std::size_t>(i)] * 1e-3 - z < o.foreground_m) continue;
        points.push_back(
            {back_project(k, col, row, static_cast<float>(z)).cast<double>(),
             static_cast<int>(v)});
      }
    }
  }
  return points;
}

// Signed distance of p to the union of the capsules, and the surface normal there.
double surface_distance(std::span<const Capsule> capsules, const Eigen::Vector3d& p,
                        Eigen::Vector3d& normal) {
  double best = std::numeric_limits<double>::infinity();
  for (const Capsule& c : capsules) {
    const double t = closest_parameter(c.a_base_m, c.b_base_m, p);
    const Eigen::Vector3d axis_point = c.a_base_m + t * (c.b_base_m - c.a_base_m);
    const Eigen::Vector3d d = p - axis_point;
    const double norm = d.norm();
    const double dist = norm - c.radius_m;
    if (dist < best && norm > 1e-9) {
      best = dist;
      normal = d / norm;
    }
  }
  return best;
}

Eigen::Isometry3d exp_se3(const Eigen::Matrix<double, 6, 1>& delta) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d w = delta.head<3>();
  if (w.norm() > 0) t.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  t.translation() = delta.tail<3>();
  return t;
}

}  // namespace

CalibrationResult calibrate_kinect_extrinsics(const RobotModel& robot,
                                              std::span<const CalibrationView> views,
                                              const Eigen::Isometry3d& initial,
                                              const CalibrationOptions& o) {
  CalibrationResult out;
  out.base_from_kinect = initial;
  if (views.size() < 2) {
    out.error = "at least 2 views of the arm in different poses are needed";
    return out;
  }
  for (const CalibrationView& v : views) {
    if (v.depth_mm.size() != static_cast<std::size_t>(kPixels)) {
      out.error = "every view must be a 640x480 depth frame";
      return out;
    }
  }
  const std::vector<ArmPoint> points = arm_points(views, o);
  out.points = static_cast<int>(points.size());
  if (points.size() < 200) {
    out.error = "too few arm points (" + std::to_string(points.size()) +
                "): move the arm across the image between views";
    return out;
  }
  std::vector<ArmCapsules> capsules(views.size());
  std::vector<int> counts(views.size());
  for (std::size_t v = 0; v < views.size(); ++v)
    counts[v] = arm_capsules(robot, views[v].q_rad, capsules[v]);

  Eigen::Isometry3d pose = initial;
  for (int it = 0; it < o.iterations; ++it) {
    const double progress = std::min(1.0, 2.0 * it / std::max(1, o.iterations));
    const double gate = o.gate_start_m + progress * (o.gate_end_m - o.gate_start_m);
    Eigen::Matrix<double, 6, 6> jtj = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> jtr = Eigen::Matrix<double, 6, 1>::Zero();
    double sum_sq = 0.0;
    int inliers = 0;
    for (const ArmPoint& ap : points) {
      const auto v = static_cast<std::size_t>(ap.view);
      const Eigen::Vector3d p = pose * ap.p_kinect_m;
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      const double r = surface_distance(
          std::span<const Capsule>(capsules[v].data(), static_cast<std::size_t>(counts[v])), p, n);
      if (!(std::fabs(r) < gate)) continue;
      Eigen::Matrix<double, 6, 1> j;
      j << p.cross(n), n;  // d r / d (rotation, translation) of a left perturbation
      const double w = std::fabs(r) <= o.huber_m ? 1.0 : o.huber_m / std::fabs(r);
      jtj.noalias() += w * j * j.transpose();
      jtr.noalias() += w * r * j;
      sum_sq += r * r;
      ++inliers;
    }
    if (inliers < 100) {
      out.error = "the arm's points do not match its model near the initial pose (" +
                  std::to_string(inliers) + " inliers): check the configured camera pose";
      return out;
    }
    const Eigen::Matrix<double, 6, 1> delta = jtj.ldlt().solve(-jtr);
    pose = exp_se3(delta) * pose;
    out.iterations = it + 1;
    out.inliers = inliers;
    out.rms_m = std::sqrt(sum_sq / inliers);
    if (progress >= 1.0 && delta.norm() < 1e-7) break;
  }
  out.ok = true;
  out.base_from_kinect = pose;
  return out;
}

}  // namespace aca::calibration
