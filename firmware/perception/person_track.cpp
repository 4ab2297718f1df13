#include "firmware/perception/person_track.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <utility>

namespace aca::perception {
namespace {

constexpr std::array<std::pair<Joint, Joint>, 6> kSides = {{
    {Joint::kLeftShoulder, Joint::kRightShoulder},
    {Joint::kLeftElbow, Joint::kRightElbow},
    {Joint::kLeftWrist, Joint::kRightWrist},
    {Joint::kLeftHip, Joint::kRightHip},
    {Joint::kLeftKnee, Joint::kRightKnee},
    {Joint::kLeftFoot, Joint::kRightFoot},
}};

Eigen::Vector3f horizontal(const Eigen::Vector3f& v, const Eigen::Vector3f& up) {
  return v - v.dot(up) * up;
}

Eigen::Vector3f joint(const SkeletonMeasurement& m, Joint j) {
  return m.joint_kinect_m[static_cast<std::size_t>(index(j))].cast<float>();
}

}  // namespace

void mirror_sides(std::array<Eigen::Vector3d, kJointCount>& joint_kinect_m,
                  std::array<float, kJointCount>* confidence,
                  std::array<bool, kJointCount>* visible) {
  for (const auto& [left, right] : kSides) {
    const auto l = static_cast<std::size_t>(index(left));
    const auto r = static_cast<std::size_t>(index(right));
    std::swap(joint_kinect_m[l], joint_kinect_m[r]);
    if (confidence != nullptr) std::swap((*confidence)[l], (*confidence)[r]);
    if (visible != nullptr) std::swap((*visible)[l], (*visible)[r]);
  }
}

Eigen::Vector3f left_axis(const std::array<Eigen::Vector3d, kJointCount>& joint_kinect_m,
                          const std::array<bool, kJointCount>& visible, const Eigen::Vector3f& up) {
  Eigen::Vector3f axis = Eigen::Vector3f::Zero();
  for (const auto& [left, right] : {kSides[0], kSides[3]}) {
    const auto l = static_cast<std::size_t>(index(left));
    const auto r = static_cast<std::size_t>(index(right));
    if (!visible[l] || !visible[r]) continue;
    axis += (joint_kinect_m[l] - joint_kinect_m[r]).cast<float>();
  }
  return horizontal(axis, up);
}

void PersonTrack::observe_motion(const Eigen::Vector3f& velocity_kinect_mps,
                                 const Eigen::Vector3f& up) {
  const Eigen::Vector3f v = horizontal(velocity_kinect_mps, up);
  const float speed = v.norm();
  walking_frames_ = speed >= kWalkingMps ? walking_frames_ + 1 : 0;
  walking_ = walking_frames_ >= kWalkingFrames;
  if (walking_) {
    forward_ = v / speed;
    facing_known_ = true;
  }
}

void PersonTrack::observe_skeleton(const SkeletonMeasurement& m, bool from_prediction,
                                   const Eigen::Vector3f& up) {
  if (walking_ || !from_prediction) return;
  const Eigen::Vector3f left = left_axis(m.joint_kinect_m, m.visible, up);
  const float n = left.norm();
  // Across the view (front or back): the track's own left and right say where he faces.
  if (n < 0.1f) return;
  forward_ = (left / n).cross(up);  // left = up x forward
  facing_known_ = true;
}

void PersonTrack::observe_stature(float stature_m) {
  if (!(stature_m >= kMinStatureM && stature_m <= kMaxStatureM)) return;
  samples_[static_cast<std::size_t>(next_sample_)] = stature_m;
  next_sample_ = (next_sample_ + 1) % kStatureSamples;
  samples_count_ = std::min(samples_count_ + 1, kStatureSamples);
  std::array<float, kStatureSamples> sorted = samples_;
  const auto middle = sorted.begin() + samples_count_ / 2;
  std::nth_element(sorted.begin(), middle, sorted.begin() + samples_count_);
  stature_m_ = *middle;
}

bool PersonTrack::disagrees(const std::array<Eigen::Vector3d, kJointCount>& joint_kinect_m,
                            const std::array<bool, kJointCount>& visible,
                            const Eigen::Vector3f& up) const {
  if (!facing_known_) return false;
  const Eigen::Vector3f left = left_axis(joint_kinect_m, visible, up);
  return left.dot(up.cross(forward_)) < -0.25f * left.norm();
}

bool PersonTrack::orient(SkeletonMeasurement& m, const Eigen::Vector3f& up) const {
  if (!disagrees(m.joint_kinect_m, m.visible, up)) return false;
  mirror_sides(m.joint_kinect_m, &m.confidence, &m.visible);
  return true;
}

bool PersonTrack::orient(std::array<Eigen::Vector3d, kJointCount>& joint_kinect_m,
                         const Eigen::Vector3f& up) const {
  std::array<bool, kJointCount> all{};
  all.fill(true);
  if (!disagrees(joint_kinect_m, all, up)) return false;
  mirror_sides(joint_kinect_m);
  return true;
}

bool upright(const SkeletonMeasurement& m, const Eigen::Vector3f& up, float hip_height_m,
             float top_m) {
  const Eigen::Vector3f trunk = joint(m, Joint::kShoulderCenter) - joint(m, Joint::kHipCenter);
  const float n = trunk.norm();
  constexpr float kCos25 = 0.906f;
  return n > 1e-3f && trunk.dot(up) >= kCos25 * n && hip_height_m >= 0.45f * top_m;
}

}  // namespace aca::perception
