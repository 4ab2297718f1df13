#pragma once
// The control loop's view of the human: the paper's 15-joint UKF tracker with outputs in the robot
// base frame.
//
//   static HumanTracker tracker ;  // ACA_RT_STATE, ~0.5 MB: never on the stack
//   tracker.configure(config.tracking, base_from_kinect(config.camera.mount));   // boot
//   every cycle:  if (new measurement) tracker.update(measurement);
//                 const HumanEstimate& h = tracker.predict_to(now);
//   (the loop spreads update() over three cycles: begin_update(), then continue_update() twice)
#include <Eigen/Geometry>
#include <array>

#include "core/skeleton.hpp"
#include "core/time.hpp"
#include "firmware/tracking/body_model.hpp"
#include "firmware/tracking/joint_tracker.hpp"
#include "firmware/tracking/tracking_config.hpp"

namespace aca {

struct HumanEstimate {
  bool tracked = false;            // false: no person, or lost; the other fields are stale
  TimeNs time_ns = 0;              // time the estimate refers to
  TimeNs measurement_time_ns = 0;  // capture time of the last fused measurement
  // The track's consistency (JointTracker): measurements fused in a row without a dropout since
  // it (re)started, the last update's normalised innovation per measured scalar, and the joints
  // its gate rejected.
  int consecutive_updates = 0;
  double last_nis_per_dof = 0.0;
  int last_gated_joints = 0;
  std::array<Eigen::Vector3d, kJointCount> joint_base_m{};
  std::array<Eigen::Vector3d, kJointCount> velocity_base_mps{};
  std::array<Eigen::Matrix3d, kJointCount> joint_cov_base_m2{};
  std::array<Eigen::Matrix3d, kJointCount> velocity_cov_base_m2ps2{};
  std::array<BodyCylinder, kBoneCount> cylinders{};
};

// The loop's filter step in parts, one a cycle (begin_update, then continue_update twice): a
// track's fusion waits kUpdateParts - 1 cycles. The second track's parts follow the first's
// (TwoTrackSchedule, docs/tracking.md "Two tracks"): his frame waits for the first's kUpdateParts
// and at most kUpdateParts - 1 parts of his previous step, and the first's parts of a newer frame
// go first too; his fusion waits kSecondTrackLagCycles more at most (the schedule runs his part
// beside the first's when it would not), which his T_r counts.
inline constexpr int kUpdateParts = 3;
inline constexpr int kSecondTrackLagCycles = 2 * kUpdateParts;

// Tracker joint k is skeleton joint HipRootedTree::kSkeletonJoint[k] (the filter runs rooted at
// the hip centre; inputs and outputs stay in skeleton.hpp order).
using SkeletonTracker15 = tracking::JointTracker<tracking::HipRootedTree>;

class HumanTracker {
 public:
  void configure(const TrackingConfig& config, const Eigen::Isometry3d& base_from_kinect);
  // Fuses a new measurement (joints with visible == false or confidence < min_confidence are
  // left out). Runs one UKF predict + update.
  void update(const SkeletonMeasurement& m);
  // update() in three parts for the control loop (JointTracker::begin_update): the sigma points
  // now, the prior's moments at the next continue_update(), the measurement at the one after
  // (each a no-op when nothing is pending); finish_update() completes what is left.
  void begin_update(const SkeletonMeasurement& m);
  void continue_update();
  void finish_update();
  bool update_pending() const { return tracker_.update_pending(); }
  // A measurement the loop's schedule leaves out (JointTracker::skip_update): no filter work.
  void skip_update(const SkeletonMeasurement& m);
  // Estimate at time t (at most max_predict_ahead_s past the last measurement); cheap: no
  // filter step, one mean extrapolation.
  const HumanEstimate& predict_to(TimeNs t);
  const HumanEstimate& estimate() const { return estimate_; }
  const SkeletonTracker15& tracker() const { return tracker_; }

  // Same selection of usable joints as update(), exposed for tools.
  static tracking::JointObservation<kJointCount> observation(const SkeletonMeasurement& m,
                                                             double min_confidence);

 private:
  void take_observation(const SkeletonMeasurement& m);  // into tracker_obs_, tracker order

  SkeletonTracker15 tracker_;
  tracking::JointObservation<kJointCount> tracker_obs_;
  tracking::JointPrediction<kJointCount> prediction_;
  HumanEstimate estimate_;
  Eigen::Isometry3d base_from_kinect_;
  double min_confidence_;
};

}  // namespace aca
