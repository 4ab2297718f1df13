#include "firmware/tracking/human_tracker.hpp"

namespace aca {

void HumanTracker::configure(const TrackingConfig& config,
                             const Eigen::Isometry3d& base_from_kinect) {
  tracker_.configure(config);
  base_from_kinect_ = base_from_kinect;
  min_confidence_ = config.min_confidence;
  estimate_.tracked = false;
}

namespace {
// Measured joints farther than this from the camera in any axis are left out (the Kinect sees to
// about 8 m; a 16-bit depth in mm ends at 65.5 m).
constexpr double kMaxJointCoordinateM = 100.0;
}  // namespace

tracking::JointObservation<kJointCount> HumanTracker::observation(const SkeletonMeasurement& m,
                                                                  double min_confidence) {
  tracking::JointObservation<kJointCount> obs;
  obs.time_ns = m.time_ns;
  obs.person_detected = m.person_detected;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    obs.position_m[i] = m.joint_kinect_m[i];
    // A finite coordinate beyond kMaxJointCoordinateM is no measurement: 1e300 squared in the
    // covariance algebra overflowed P (fuzzing, issue 18). NaN and inf stay for the tracker,
    // which counts them (nonfinite_inputs).
    const Eigen::Vector3d& p = m.joint_kinect_m[i];
    const bool impossible = p.allFinite() && p.cwiseAbs().maxCoeff() > kMaxJointCoordinateM;
    obs.usable[i] = m.visible[i] && m.confidence[i] >= min_confidence && !impossible;
  }
  return obs;
}

namespace {
std::size_t skeleton_joint(std::size_t tracker_joint) {
  return static_cast<std::size_t>(tracking::HipRootedTree::kSkeletonJoint[tracker_joint]);
}
}  // namespace

void HumanTracker::update(const SkeletonMeasurement& m) {
  begin_update(m);
  finish_update();
}

void HumanTracker::take_observation(const SkeletonMeasurement& m) {
  const tracking::JointObservation<kJointCount> obs = observation(m, min_confidence_);
  tracker_obs_.time_ns = obs.time_ns;
  tracker_obs_.person_detected = obs.person_detected;
  for (std::size_t k = 0; k < kJointCount; ++k) {
    tracker_obs_.position_m[k] = obs.position_m[skeleton_joint(k)];
    tracker_obs_.usable[k] = obs.usable[skeleton_joint(k)];
  }
}

void HumanTracker::begin_update(const SkeletonMeasurement& m) {
  take_observation(m);
  tracker_.begin_update(tracker_obs_);
}

void HumanTracker::skip_update(const SkeletonMeasurement& m) {
  take_observation(m);
  tracker_.skip_update(tracker_obs_);
}

// Out of line on purpose: an inline body here would make every file that includes this header
// instantiate the whole filter step (a minute of compile time each at -O2).
void HumanTracker::continue_update() {
  tracker_.continue_update();
}

void HumanTracker::finish_update() {
  tracker_.finish_update();
}

const HumanEstimate& HumanTracker::predict_to(TimeNs t) {
  tracker_.predict_to(t, prediction_);
  estimate_.tracked = prediction_.tracked;
  estimate_.time_ns = t;
  estimate_.measurement_time_ns = tracker_.posterior_time();
  estimate_.consecutive_updates = tracker_.consecutive_updates();
  estimate_.last_nis_per_dof = tracker_.last_nis_per_dof();
  estimate_.last_gated_joints = tracker_.last_gated_joints();
  if (!tracker_.tracked()) return estimate_;
  const Eigen::Matrix3d rot = base_from_kinect_.linear();
  for (std::size_t k = 0; k < kJointCount; ++k) {
    const std::size_t i = skeleton_joint(k);
    estimate_.joint_base_m[i] = base_from_kinect_ * prediction_.position_m[k];
    estimate_.velocity_base_mps[i] = rot * prediction_.velocity_mps[k];
    estimate_.joint_cov_base_m2[i] = rot * prediction_.position_cov_m2[k] * rot.transpose();
    estimate_.velocity_cov_base_m2ps2[i] =
        rot * prediction_.velocity_cov_m2ps2[k] * rot.transpose();
  }
  body_cylinders(estimate_.joint_base_m, estimate_.cylinders);
  return estimate_;
}

}  // namespace aca
