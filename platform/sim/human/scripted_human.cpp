#include "platform/sim/human/scripted_human.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace aca::sim {
namespace {

// Standing body of a 1.75 m adult, facing +x, origin on the floor under the hip centre; right
// is -y. Proportions after the NASA anthropometric tables also used by the tracker's body model.
const std::array<Eigen::Vector3d, kJointCount> kStanding = {{
    {0.0, 0.0, 1.62},    // head
    {0.0, 0.0, 1.42},    // shoulder centre
    {0.0, -0.19, 1.40},  // right shoulder
    {0.0, -0.21, 1.10},  // right elbow
    {0.0, -0.22, 0.84},  // right wrist
    {0.0, 0.19, 1.40},   // left shoulder
    {0.0, 0.21, 1.10},   // left elbow
    {0.0, 0.22, 0.84},   // left wrist
    {0.0, 0.0, 0.95},    // hip centre
    {0.0, -0.10, 0.92},  // right hip
    {0.0, -0.10, 0.50},  // right knee
    {0.0, -0.10, 0.07},  // right foot (ankle)
    {0.0, 0.10, 0.92},   // left hip
    {0.0, 0.10, 0.50},   // left knee
    {0.0, 0.10, 0.07},   // left foot
}};

constexpr double kStrideM = 1.4;      // one gait cycle (two steps) at walking speed
constexpr double kArmLengthM = 0.56;  // shoulder to wrist, straight

// A person turns round in about half a second, not at once: an instant 180 degree turn flings
// the hands 0.4 m in one frame, which no tracker (and no person) follows.
constexpr double kTurnS = 0.5;

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

// Reach profile: 0 -> 1 over the first third, hold, 1 -> 0 over the last third.
double reach_weight(const HumanReach& r, double t_s) {
  const double u = (t_s - r.start_s) / r.duration_s;
  if (u <= 0.0 || u >= 1.0) return 0.0;
  if (u < 1.0 / 3.0) return smoothstep(3.0 * u);
  if (u > 2.0 / 3.0) return smoothstep(3.0 * (1.0 - u));
  return 1.0;
}

// Heading `since_s` after starting a leg: from the last leg's heading to this one's, the short
// way round, over kTurnS.
double turned_heading(double from_rad, double to_rad, double since_s) {
  const double turn = std::remainder(to_rad - from_rad, 2.0 * M_PI);
  return from_rad + turn * smoothstep(since_s / kTurnS);
}

}  // namespace

ScriptedHuman::ScriptedHuman(ScriptedHumanSpec spec) : spec_(std::move(spec)) {
  Eigen::Vector2d from = spec_.start_base_m;
  double t = spec_.enter_s;
  double distance = 0.0;
  for (const HumanWaypoint& w : spec_.waypoints) {
    const double length = (w.to_base_m - from).norm();
    const double speed = std::max(w.speed_mps, 1e-3);
    Leg leg{from,  w.to_base_m, t, t + length / speed, t + length / speed + w.pause_s,
            speed, distance};
    legs_.push_back(leg);
    t = leg.leave_s;
    distance += length;
    from = w.to_base_m;
  }
}

ScriptedHuman::Pose ScriptedHuman::pose_at(double t_s) const {
  Pose pose{spec_.start_base_m, 0.0, 0.0, 0.0};
  double heading_before = 0.0;  // the previous leg's heading: the turn starts from it
  bool first = true;
  double distance = 0.0;
  for (const Leg& leg : legs_) {
    const Eigen::Vector2d d = leg.to - leg.from;
    const double length = d.norm();
    const double heading = length > 1e-9 ? std::atan2(d.y(), d.x()) : heading_before;
    if (first) heading_before = pose.heading_rad = heading, first = false;
    if (t_s < leg.start_s) break;
    pose.heading_rad = turned_heading(heading_before, heading, t_s - leg.start_s);
    if (t_s < leg.arrive_s) {
      const double walked = (t_s - leg.start_s) * leg.speed_mps;
      pose.position = leg.from + d * (walked / length);
      pose.speed_mps = leg.speed_mps;
      distance = leg.distance_at_start_m + walked;
      pose.gait_phase_rad = 2.0 * M_PI * distance / kStrideM;
      return pose;
    }
    pose.position = leg.to;
    distance = leg.distance_at_start_m + length;
    heading_before = heading;
  }
  pose.gait_phase_rad = 2.0 * M_PI * distance / kStrideM;
  return pose;
}

void ScriptedHuman::joints_at(double t_s, std::array<Eigen::Vector3d, kJointCount>& out) const {
  const Pose pose = pose_at(t_s);
  const double scale = spec_.height_m / 1.75;
  // Gait amplitude grows with speed (standing still: none), saturating at a brisk walk.
  const double swing = 0.22 * std::min(pose.speed_mps / 1.2, 1.3);
  const double s = std::sin(pose.gait_phase_rad);
  const double lift = 0.06 * std::min(pose.speed_mps / 1.2, 1.3);
  std::array<Eigen::Vector3d, kJointCount> local = kStanding;
  auto leg = [&](int knee, int foot, double phase_sign) {
    const double x = phase_sign * swing * s;
    local[static_cast<std::size_t>(knee)].x() += 0.5 * x;
    local[static_cast<std::size_t>(foot)].x() += x;
    local[static_cast<std::size_t>(foot)].z() +=
        lift * std::max(0.0, phase_sign * std::cos(pose.gait_phase_rad));
  };
  leg(index(Joint::kRightKnee), index(Joint::kRightFoot), 1.0);
  leg(index(Joint::kLeftKnee), index(Joint::kLeftFoot), -1.0);
  // Arms swing against the legs.
  local[static_cast<std::size_t>(index(Joint::kRightElbow))].x() -= 0.25 * swing * s;
  local[static_cast<std::size_t>(index(Joint::kRightWrist))].x() -= 0.5 * swing * s;
  local[static_cast<std::size_t>(index(Joint::kLeftElbow))].x() += 0.25 * swing * s;
  local[static_cast<std::size_t>(index(Joint::kLeftWrist))].x() += 0.5 * swing * s;

  const Eigen::Rotation2D<double> turn(pose.heading_rad);
  for (int j = 0; j < kJointCount; ++j) {
    const Eigen::Vector3d& p = local[static_cast<std::size_t>(j)];
    const Eigen::Vector2d xy = turn * (scale * p.head<2>()) + pose.position;
    out[static_cast<std::size_t>(j)] = Eigen::Vector3d(xy.x(), xy.y(), scale * p.z());
  }
  // Reaches: the arm straightens towards the target (elbow halfway), blended with the gait pose.
  for (const HumanReach& r : spec_.reaches) {
    const double w = reach_weight(r, t_s);
    if (w <= 0.0) continue;
    const int shoulder = index(r.right_arm ? Joint::kRightShoulder : Joint::kLeftShoulder);
    const Eigen::Vector3d& ps = out[static_cast<std::size_t>(shoulder)];
    const Eigen::Vector3d to = r.target_base_m - ps;
    const double reach = std::min(to.norm(), kArmLengthM * scale);
    const Eigen::Vector3d wrist = ps + (to.norm() > 1e-9 ? to.normalized() * reach : to);
    const Eigen::Vector3d elbow = 0.5 * (ps + wrist);
    auto blend = [&](int j, const Eigen::Vector3d& p) {
      out[static_cast<std::size_t>(j)] = (1.0 - w) * out[static_cast<std::size_t>(j)] + w * p;
    };
    blend(shoulder + 1, elbow);
    blend(shoulder + 2, wrist);
  }
}

HumanTruth ScriptedHuman::at(double t_s) const {
  HumanTruth truth;
  if (spec_.repeat_s > 0.0 && t_s > spec_.enter_s) {
    t_s = spec_.enter_s + std::fmod(t_s - spec_.enter_s, spec_.repeat_s);
  }
  truth.present = t_s >= spec_.enter_s && (spec_.leave_s < 0.0 || t_s < spec_.leave_s);
  if (!truth.present) return truth;
  // Velocities by central difference of the (smooth, deterministic) motion.
  constexpr double kDt = 1e-3;
  std::array<Eigen::Vector3d, kJointCount> before, after;
  joints_at(t_s, truth.joint_base_m);
  joints_at(t_s - kDt, before);
  joints_at(t_s + kDt, after);
  for (int j = 0; j < kJointCount; ++j) {
    truth.velocity_base_mps[static_cast<std::size_t>(j)] =
        (after[static_cast<std::size_t>(j)] - before[static_cast<std::size_t>(j)]) / (2.0 * kDt);
  }
  return truth;
}

}  // namespace aca::sim
