#include "platform/sim/sim_skeleton_sensor.hpp"

#include <cmath>
#include <limits>

namespace aca::sim {
namespace {

constexpr double kHalfFovX = 57.0 * M_PI / 360.0;
constexpr double kHalfFovY = 43.0 * M_PI / 360.0;
constexpr double kMinRangeM = 0.8;
constexpr double kMaxRangeM = 4.0;

// Kinect v1 axial depth noise (design brief section 8).
double depth_sigma_m(double z_m) {
  const double d = z_m - 0.4;
  return 0.0012 + 0.0019 * d * d;
}

}  // namespace

bool in_kinect_view(const Eigen::Vector3d& p) {
  return p.z() >= kMinRangeM && p.z() <= kMaxRangeM &&
         std::abs(std::atan2(p.x(), p.z())) <= kHalfFovX &&
         std::abs(std::atan2(p.y(), p.z())) <= kHalfFovY;
}

void SimSkeletonSensor::reset(std::uint64_t seed, TimeNs first_frame, const SensorSpec& spec,
                              const Eigen::Isometry3d& kinect_from_base) {
  *this = SimSkeletonSensor{};
  next_frame_ = first_frame;
  spec_ = spec;
  kinect_from_base_ = kinect_from_base;
  rng_ = seed == 0 ? 0x9E3779B97F4A7C15ull : seed;
  // Its own stream: the latency leaves the joints' noise as it was without it.
  delay_.reset(seed ^ 0x736b656c6c6174ull, sensor_latency(spec, /*depth_camera=*/false));
}

// xorshift64*: small, fast, and the same stream on every machine.
double SimSkeletonSensor::uniform() {
  rng_ ^= rng_ >> 12;
  rng_ ^= rng_ << 25;
  rng_ ^= rng_ >> 27;
  return static_cast<double>((rng_ * 2685821657736338717ull) >> 11) * 0x1.0p-53;
}

double SimSkeletonSensor::gaussian() {
  const double u1 = uniform() + 1e-300;
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

int SimSkeletonSensor::observe(const HumanTruth& truth,
                               std::array<Eigen::Vector3d, kJointCount>& joint_kinect_m,
                               std::array<bool, kJointCount>& visible) {
  int seen = 0;
  for (int j = 0; j < kJointCount; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    const Eigen::Vector3d p = kinect_from_base_ * truth.joint_base_m[jj];
    const bool in_view = in_kinect_view(p);
    // Draw the noise whether or not the joint is seen, so one joint's visibility does not shift
    // every other joint's random stream.
    const Eigen::Vector3d jitter(gaussian(), gaussian(), gaussian());
    const double axial = gaussian();
    const bool dropped = uniform() < spec_.joint_dropout_probability;
    visible[jj] = in_view && !dropped;
    joint_kinect_m[jj] = p + spec_.joint_noise_m * jitter;
    joint_kinect_m[jj].z() += depth_sigma_m(p.z()) * axial;
    if (visible[jj]) ++seen;
  }
  return seen;
}

// The same noise as a joint: fit jitter and the Kinect's axial depth noise.
bool SimSkeletonSensor::observe_position(const Eigen::Vector3d& p_base_m,
                                         Eigen::Vector3d& p_kinect_m) {
  const Eigen::Vector3d p = kinect_from_base_ * p_base_m;
  const Eigen::Vector3d jitter(gaussian(), gaussian(), gaussian());
  const double axial = gaussian();
  p_kinect_m = p + spec_.joint_noise_m * jitter;
  p_kinect_m.z() += depth_sigma_m(p.z()) * axial;
  return in_kinect_view(p);
}

// The SDK's position-only players: one centre position each (the hip centre here), no joints.
// Their noise is drawn only when there are such people, so a run of one or two people keeps its
// random stream.
void SimSkeletonSensor::observe_position_only(std::span<const HumanTruth* const> people,
                                              SkeletonMeasurement& m) {
  m.position_only_count = 0;
  for (const HumanTruth* h : people) {
    if (h == nullptr || !h->present || m.position_only_count >= kMaxPositionOnlyPlayers) continue;
    const auto hips = static_cast<std::size_t>(index(Joint::kHipCenter));
    Eigen::Vector3d p;
    if (!observe_position(h->joint_base_m[hips], p)) continue;
    m.position_only_kinect_m[static_cast<std::size_t>(m.position_only_count++)] = p;
  }
}

void SimSkeletonSensor::step_to(TimeNs t, const HumanTruth* truth, const HumanTruth* other,
                                std::span<const HumanTruth* const> position_only) {
  if (t >= next_frame_) {
    // A long step (a paced cell stepped late: a slow boot, a stalled host) skips the frames it
    // missed, as a sensor and the simulated depth camera do: it has no truth for their instants,
    // and frames captured that late would reach the loop already older than its stall timeout.
    // The lockstep sim's 4 ms steps never skip one.
    if (t - next_frame_ >= kFramePeriod)
      next_frame_ += (t - next_frame_) / kFramePeriod * kFramePeriod;
    const TimeNs capture_time = next_frame_;
    next_frame_ += kFramePeriod;
    capture(capture_time, truth, other, position_only);
  }
  SkeletonMeasurement arrived;
  while (in_flight_.pop_arrived(t, arrived)) {
    latest_ = arrived;
    has_latest_ = true;
  }
}

void SimSkeletonSensor::capture(TimeNs capture_time, const HumanTruth* truth,
                                const HumanTruth* other,
                                std::span<const HumanTruth* const> position_only) {
  const bool lost = uniform() < spec_.frame_dropout_probability;
  if (dropout_ || lost) return;
  SkeletonMeasurement m;
  if (frozen_ && has_captured_) {
    m = last_captured_;  // a stuck pipeline: the same content delivered again under a new number
  } else {
    if (truth != nullptr && truth->present) {
      m.person_detected = observe(*truth, m.joint_kinect_m, m.visible) >= kMinVisibleJoints;
      for (int j = 0; j < kJointCount; ++j) {
        const auto jj = static_cast<std::size_t>(j);
        m.confidence[jj] = m.visible[jj] ? 1.0f : 0.0f;
      }
    }
    // The second skeleton draws its noise only when there is a second person: a one-person
    // run's random stream is the same with or without this.
    if (other != nullptr && other->present) {
      m.other_detected =
          observe(*other, m.other_joint_kinect_m, m.other_visible) >= kMinVisibleJoints;
    }
    observe_position_only(position_only, m);
  }
  m.time_ns = frozen_ && has_captured_ ? last_captured_.time_ns : capture_time;
  m.sequence = ++sequence_;
  if (nan_joint_ >= 0 && nan_joint_ < kJointCount && m.person_detected) {
    m.joint_kinect_m[static_cast<std::size_t>(nan_joint_)].x() =
        std::numeric_limits<double>::quiet_NaN();
  }
  last_captured_ = m;
  has_captured_ = true;
  in_flight_.push(m, delay_.available_at(capture_time));
}

bool SimSkeletonSensor::latest(SkeletonMeasurement& out) {
  if (!has_latest_) return false;
  out = latest_;
  return true;
}

}  // namespace aca::sim
