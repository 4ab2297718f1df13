#include "firmware/tracking/human_tracker.hpp"

namespace aca {

void HumanTracker::configure(const TrackingConfig& config,
                             const Eigen::Isometry3d& base_from_kinect) {
  tracker_.configure(config);
  base_from_kinect_ = base_from_kinect;
  min_confidence_ = config.min_confidence;
  estimate_.tracked = false;
}

tracking::JointObservation<kJointCount> HumanTracker::observation(const SkeletonMeasurement& m,
                                                                  double min_confidence) {
  tracking::JointObservation<kJointCount> obs;
  obs.time_ns = m.time_ns;
  obs.person_detected = m.person_detected;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    obs.position_m[i] = m.joint_kinect_m[i];
    obs.usable[i] = m.visible[i] && m.confidence[i] >= min_confidence;
  }
  return obs;
}

void HumanTracker::update(const SkeletonMeasurement& m) {
  tracker_.update(observation(m, min_confidence_));
}

const HumanEstimate& HumanTracker::predict_to(TimeNs t) {
  tracker_.predict_to(t, prediction_);
  estimate_.tracked = prediction_.tracked;
  estimate_.time_ns = t;
  estimate_.measurement_time_ns = tracker_.posterior_time();
  if (!tracker_.tracked()) return estimate_;
  const Eigen::Matrix3d rot = base_from_kinect_.linear();
  for (std::size_t i = 0; i < kJointCount; ++i) {
    estimate_.joint_base_m[i] = base_from_kinect_ * prediction_.position_m[i];
    estimate_.velocity_base_mps[i] = rot * prediction_.velocity_mps[i];
    estimate_.joint_cov_base_m2[i] = rot * prediction_.position_cov_m2[i] * rot.transpose();
    estimate_.velocity_cov_base_m2ps2[i] =
        rot * prediction_.velocity_cov_m2ps2[i] * rot.transpose();
  }
  body_cylinders(estimate_.joint_base_m, estimate_.cylinders);
  return estimate_;
}

}  // namespace aca
