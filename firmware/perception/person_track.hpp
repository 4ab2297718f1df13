#pragma once
// What perception keeps of one tracked person besides where he is (docs/perception.md,
// "The person's own skeleton", issue 16 part 3), with his track slot and reset with its id:
//  - his facing: a body model of cylinders is the same from the front and from the back, so
//    the depth points cannot tell his left from his right. People walk forwards: while he walks
//    (his centroid's horizontal speed at least kWalkingMps for kWalkingFrames frames) he faces
//    the way he walks; standing, he keeps the facing of his own fitted skeleton (the track's
//    left and right, carried from frame to frame by the fit from the tracker's prediction).
//    Unknown until he has walked or been fitted from a prediction: the initialisation then
//    assumes he faces the camera, as before.
//  - his stature: the top of his silhouette above the floor (the cell's fence floor, in the
//    robot's base frame), in frames where his head is inside the image and his fitted trunk
//    stands upright with the hips at standing height; the median of the last kStatureSamples
//    such frames. His bones are the body model's nominal ones scaled by stature / 1.75 m (the
//    model's 50th-percentile adult).
#include <Eigen/Core>
#include <array>

#include "core/skeleton.hpp"

namespace aca::perception {

// Swaps every left joint with its right one (positions, and confidences and visibility when
// given).
void mirror_sides(std::array<Eigen::Vector3d, kJointCount>& joint_kinect_m,
                  std::array<float, kJointCount>* confidence = nullptr,
                  std::array<bool, kJointCount>* visible = nullptr);

class PersonTrack {
 public:
  static constexpr float kWalkingMps = 0.4f;
  static constexpr int kWalkingFrames = 5;
  static constexpr int kStatureSamples = 31;
  static constexpr float kModelStatureM = 1.75f;  // the body model's nominal lengths' stature
  static constexpr float kMinStatureM = 1.3f, kMaxStatureM = 2.2f;
  // The head joint (its centre) lies 0.065 of the stature below the top (Drillis-Contini); a
  // top farther above it than this share is a raised hand, not the head.
  static constexpr float kHeadBelowTopMax = 0.12f;

  void reset() { *this = PersonTrack{}; }
  // This frame's centroid velocity (Kinect frame) of the person; up: the body frame's up.
  void observe_motion(const Eigen::Vector3f& velocity_kinect_mps, const Eigen::Vector3f& up);
  // The skeleton perception reports for him this frame (after orient()): from_prediction: the
  // fit from the tracker's prediction won (his labels carried from frame to frame).
  void observe_skeleton(const SkeletonMeasurement& m, bool from_prediction,
                        const Eigen::Vector3f& up);
  // A stature sample (m): his top above the floor in a frame whose skeleton is upright (see
  // upright()); samples outside [kMinStatureM, kMaxStatureM] are ignored.
  void observe_stature(float stature_m);

  bool facing_known() const { return facing_known_; }
  const Eigen::Vector3f& forward_kinect() const { return forward_; }
  // Median of the samples; <= 0 while there are none.
  float stature_m() const { return stature_m_; }
  // The factor of his bones over the body model's nominal ones (1 while the stature is unknown).
  float bone_scale() const { return stature_m_ > 0.0f ? stature_m_ / kModelStatureM : 1.0f; }
  // Swaps m's sides when its left-right axis clearly disagrees with his known facing (the
  // horizontal left-right axis of shoulders and hips against the facing's left by more than
  // a quarter of its length: in profile the axis points along the view and nothing is swapped).
  // True when it swapped.
  bool orient(SkeletonMeasurement& m, const Eigen::Vector3f& up) const;
  // The same for joints without visibility (a tracker's prediction: every joint counts).
  bool orient(std::array<Eigen::Vector3d, kJointCount>& joint_kinect_m,
              const Eigen::Vector3f& up) const;

 private:
  // The shared check of both orient()s: true when the sides must be swapped.
  bool disagrees(const std::array<Eigen::Vector3d, kJointCount>& joint_kinect_m,
                 const std::array<bool, kJointCount>& visible, const Eigen::Vector3f& up) const;

  bool facing_known_ = false;
  Eigen::Vector3f forward_ = Eigen::Vector3f::Zero();  // horizontal unit vector, Kinect frame
  int walking_frames_ = 0;
  bool walking_ = false;
  std::array<float, kStatureSamples> samples_{};
  int samples_count_ = 0, next_sample_ = 0;
  float stature_m_ = 0.0f;
};

// The skeleton's horizontal left-right axis (left shoulder minus right shoulder plus left hip
// minus right hip), over the pairs visible on both sides; zero when none is.
Eigen::Vector3f left_axis(const std::array<Eigen::Vector3d, kJointCount>& joint_kinect_m,
                          const std::array<bool, kJointCount>& visible, const Eigen::Vector3f& up);

// An upright standing pose for a stature sample: the trunk (shoulder centre above hip centre)
// within 25 degrees of up and the hip centre at least 0.45 of top_m above the floor (a squat or
// a bow is no stature). hip_height_m: the fitted hip centre's height above the floor.
bool upright(const SkeletonMeasurement& m, const Eigen::Vector3f& up, float hip_height_m,
             float top_m);

}  // namespace aca::perception
