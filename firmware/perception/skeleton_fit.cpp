#include "firmware/perception/skeleton_fit.hpp"

#include <algorithm>

namespace aca::perception {
namespace {

// Heights below the top of the head, as fractions of the stature (Drillis & Contini 1966:
// shoulder 0.818 H, hip 0.530 H, knee 0.285 H, ankle 0.039 H above the floor).
constexpr float kHeadBelowTop = 0.065f;
constexpr float kShoulderBelowTop = 0.182f;
constexpr float kHipBelowTop = 0.470f;
constexpr float kChestBandTop = 0.25f, kChestBandBottom = 0.45f;
constexpr float kBandHalf = 0.03f;           // half-height of the shoulder and hip bands
constexpr float kShoulderHalfWidth = 0.10f;  // joint centres, fractions of the stature
constexpr float kHipHalfWidth = 0.055f;
constexpr float kArmReach = 0.45f;      // shoulder to fingertips
constexpr float kHandOutside = 0.08f;   // a hand lies beyond this from the spine
constexpr float kHandExtended = 0.20f;  // ... and is clearly seen beyond this
constexpr float kFootBand = 0.08f;
constexpr float kKneeFraction = 0.52f;  // knee between hip and foot
// Joint centres lie behind the visible surface of the torso and the head.
constexpr float kSurfaceToCentreM = 0.10f;
constexpr float kMinStatureM = 1.0f, kMaxStatureM = 2.2f;
// The lowest few centimetres of the legs are within the foreground margin of the floor behind
// them (seen from above, the floor is only a little farther): the blob ends above the soles.
constexpr float kFeetLostM = 0.08f;

constexpr int kRight = 0, kLeft = 1;
constexpr float kSideSign[2] = {-1.0f, 1.0f};  // person facing the camera: right = camera -x
constexpr Joint kShoulder[2] = {Joint::kRightShoulder, Joint::kLeftShoulder};
constexpr Joint kElbow[2] = {Joint::kRightElbow, Joint::kLeftElbow};
constexpr Joint kWrist[2] = {Joint::kRightWrist, Joint::kLeftWrist};
constexpr Joint kHip[2] = {Joint::kRightHip, Joint::kLeftHip};
constexpr Joint kKnee[2] = {Joint::kRightKnee, Joint::kLeftKnee};
constexpr Joint kFoot[2] = {Joint::kRightFoot, Joint::kLeftFoot};

}  // namespace

bool SkeletonFit::mean_in(const Band& band, BodyPoint& mean) const {
  float h = 0, s = 0, f = 0;
  int n = 0;
  for (int i = 0; i < count_; ++i) {
    const BodyPoint& p = points_[i];
    if (p.h < band.h_lo || p.h > band.h_hi || p.s < band.s_lo || p.s > band.s_hi) continue;
    h += p.h;
    s += p.s;
    f += p.f;
    ++n;
  }
  if (n == 0) return false;
  mean = {h / n, s / n, f / n};
  return true;
}

bool SkeletonFit::farthest(const BodyPoint& from, float reach, float s0, float inner, float sign,
                           float h_min, BodyPoint& best) const {
  float best_d2 = -1.0f;
  const float reach2 = reach * reach;
  for (int i = 0; i < count_; ++i) {
    const BodyPoint& p = points_[i];
    if (sign * (p.s - s0) <= inner || p.h < h_min) continue;
    const float dh = p.h - from.h, ds = p.s - from.s, df = p.f - from.f;
    const float d2 = dh * dh + ds * ds + df * df;
    if (d2 > best_d2 && d2 <= reach2) {
      best_d2 = d2;
      best = p;
    }
  }
  return best_d2 >= 0.0f;
}

void SkeletonFit::fit(const std::array<std::uint16_t, kGridCells>& depth_mm,
                      const std::array<std::uint16_t, kGridCells>& labels, const Component& person,
                      const GridRays& rays, const BodyFrame& body, const PerceptionConfig& config,
                      SkeletonMeasurement& out, float stature_m) {
  const Eigen::Vector3f& c = person.centroid_kinect_m;
  count_ = 0;
  for (int cell = 0; cell < kGridCells; ++cell) {
    if (labels[cell] != person.label) continue;
    const Eigen::Vector3f d = rays.point(cell, depth_mm[cell] * 1e-3f) - c;
    points_[count_++] = {d.dot(body.up), d.dot(body.lateral), d.dot(body.forward)};
  }
  const float c_up = c.dot(body.up);
  const bool cut_top = person.row_min == 0;
  const bool cut_bottom = person.row_max == kGridHeight - 1;
  float top = person.up_max_m - c_up;
  const float bottom_seen = person.up_min_m - c_up;
  float stature = stature_m > 0.0f ? stature_m : config.default_stature_m;
  if (!cut_top && !cut_bottom) {
    stature = std::clamp(top - bottom_seen + kFeetLostM, kMinStatureM, kMaxStatureM);
  } else if (cut_top && !cut_bottom) {
    top = bottom_seen - kFeetLostM + stature;  // the feet are the anchor
  }
  const float H = stature;
  const float wide = 10.0f;  // a lateral bound that excludes nothing

  std::array<BodyPoint, kJointCount> joint{};
  std::array<float, kJointCount> conf{};
  auto set = [&](Joint j, const BodyPoint& p, float confidence) {
    joint[index(j)] = p;
    conf[index(j)] = confidence;
  };

  BodyPoint chest{0, 0, 0};
  mean_in({top - kChestBandBottom * H, top - kChestBandTop * H, -wide, wide}, chest);
  const float s0 = chest.s;

  BodyPoint head{top - kHeadBelowTop * H, s0, chest.f};
  const bool head_seen =
      mean_in({top - 2 * kHeadBelowTop * H, top + 1.0f, s0 - 0.1f * H, s0 + 0.1f * H}, head);
  set(Joint::kHead, head, cut_top ? 0.2f : (head_seen ? 0.9f : 0.3f));

  BodyPoint shoulder_c{top - kShoulderBelowTop * H, s0, chest.f};
  const float h_sh = top - kShoulderBelowTop * H;
  const bool shoulders_seen = mean_in({h_sh - kBandHalf * H, h_sh + kBandHalf * H,
                                       s0 - kShoulderHalfWidth * H, s0 + kShoulderHalfWidth * H},
                                      shoulder_c);
  shoulder_c.h = h_sh;
  const float sh_conf = shoulders_seen ? (cut_top ? 0.5f : 0.8f) : 0.3f;
  set(Joint::kShoulderCenter, shoulder_c, sh_conf);

  BodyPoint hip_c{top - kHipBelowTop * H, s0, chest.f};
  const float h_hip = top - kHipBelowTop * H;
  const bool hips_seen = mean_in(
      {h_hip - kBandHalf * H, h_hip + kBandHalf * H, s0 - 0.12f * H, s0 + 0.12f * H}, hip_c);
  hip_c.h = h_hip;
  const float hip_conf = hips_seen ? 0.7f : 0.2f;
  set(Joint::kHipCenter, hip_c, hip_conf);

  const float bottom = top - H;
  for (int side : {kRight, kLeft}) {
    const float sign = kSideSign[side];
    BodyPoint shoulder = shoulder_c;
    shoulder.s += sign * kShoulderHalfWidth * H;
    set(kShoulder[side], shoulder, sh_conf);
    BodyPoint hip = hip_c;
    hip.s += sign * kHipHalfWidth * H;
    set(kHip[side], hip, hip_conf);

    BodyPoint wrist{hip.h, shoulder.s, shoulder.f};
    float wrist_conf = 0.0f;
    if (farthest(shoulder, kArmReach * H, s0, kHandOutside * H, sign, h_hip - 0.1f * H, wrist)) {
      wrist_conf = sign * (wrist.s - s0) > kHandExtended * H ? 0.8f : 0.4f;
    }
    set(kWrist[side], wrist, wrist_conf);
    const BodyPoint elbow{0.5f * (shoulder.h + wrist.h), 0.5f * (shoulder.s + wrist.s),
                          0.5f * (shoulder.f + wrist.f)};
    set(kElbow[side], elbow, 0.5f * std::min(sh_conf, wrist_conf));

    BodyPoint foot{bottom, hip.s, hip.f};
    float foot_conf = 0.0f;
    const float s_lo = sign < 0 ? -wide : s0, s_hi = sign < 0 ? s0 : wide;
    if (mean_in({bottom - 1.0f, bottom + kFootBand * H, s_lo, s_hi}, foot)) {
      foot_conf = cut_bottom ? 0.1f : 0.7f;
    }
    set(kFoot[side], foot, foot_conf);
    const BodyPoint knee{hip.h + kKneeFraction * (foot.h - hip.h),
                         hip.s + kKneeFraction * (foot.s - hip.s),
                         hip.f + kKneeFraction * (foot.f - hip.f)};
    set(kKnee[side], knee, 0.5f * std::min(hip_conf, std::max(foot_conf, 0.2f)));
  }

  for (int j = 0; j < kJointCount; ++j) {
    const bool torso = j <= index(Joint::kShoulderCenter) || j == index(Joint::kRightShoulder) ||
                       j == index(Joint::kLeftShoulder) || j == index(Joint::kHipCenter) ||
                       j == index(Joint::kRightHip) || j == index(Joint::kLeftHip);
    const BodyPoint& p = joint[j];
    const float f = p.f + (torso ? kSurfaceToCentreM : 0.0f);
    const Eigen::Vector3f q = c + p.h * body.up + p.s * body.lateral + f * body.forward;
    out.joint_kinect_m[j] = q.cast<double>();
    out.confidence[j] = conf[j];
    out.visible[j] = conf[j] > 0.0f;
  }
}

}  // namespace aca::perception
