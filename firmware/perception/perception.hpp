#pragma once
// Depth perception: one 640x480 depth frame (mm) -> the person's 15-joint skeleton in the Kinect
// frame and the nearest distance from any person to the arm, with no allocation per frame.
//
//   ACA_RT_STATE perception::Perception g_perception;   // ~3 MB: static, never on the stack
//   g_perception.configure(config);                       // boot
//   every new frame (frame->sequence changed):
//     const PerceptionResult& r = g_perception.process(*frame, capsules_base, base_from_kinect);
//     if (r.skeleton.person_detected) tracker.update(r.skeleton);
//     if (r.has_nearest) ... r.nearest_m (m to the arm's surface), r.nearest_kinect_m
//
// Pipeline (docs/perception.md): subsample to 320x240 cells; the first learn_frames frames
// learn the background; foreground = cells in front of the background; the self-filter drops
// foreground within self_filter_margin_m of the arm's capsules; connected components with depth
// continuity; size / extent / width tests -> person candidates; the tracked candidate gets the
// skeleton (SkeletonFit's initialisation, replaced by BodyModelFit's fit of the body model when
// the tracker's prediction is given); the nearest distance is over all candidates, so a second
// person near the arm is never missed.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <span>

#include "core/nearest_slots.hpp"
#include "core/skeleton.hpp"
#include "firmware/perception/arm_distance.hpp"
#include "firmware/perception/background_model.hpp"
#include "firmware/perception/body_model_fit.hpp"
#include "firmware/perception/hidden_people.hpp"
#include "firmware/perception/person_track.hpp"
#include "firmware/perception/segmentation.hpp"
#include "firmware/perception/skeleton_fit.hpp"
#include "firmware/robot/capsule.hpp"
#include "hal/depth_camera.hpp"

namespace aca::perception {

// Where the tracked candidate's skeleton came from.
enum class SkeletonSource : std::uint8_t {
  kNone,            // nobody detected
  kInitialisation,  // first-detection initialisation (skeleton_fit.hpp): no usable prior
  kModelFit,        // body model fitted from the tracker's prediction (body_model_fit.hpp)
};

enum class FrameVerdict : std::uint8_t {
  kLearning,    // background still being learned: nothing is detected yet
  kNoReadings,  // every reading of the frame is missing: nothing can be said (not "no person")
  // After learning, a byte copy of the previous frame: a stuck stream under new sequence numbers
  // (live depth noise makes two real frames differ). It says nothing new: not processed.
  kRepeated,
  kProcessed,
  // Fewer pixels than a whole frame (a short read): its contents say nothing; not processed.
  kTruncated,
  // A stored background being compared with the live scene (config.check_frames frames).
  kChecking,
  // The stored background disagrees with the live scene (a moved camera, a changed cell): it is
  // refused, and so is every later frame until reset().
  kBackgroundRefused,
  // After the check or learning, the scene moved behind everything (the camera was bumped):
  // every later frame too until reset() (a new background is needed).
  kSceneShifted,
  // Most of the view is suddenly near (something in front of the lens): nothing behind it can
  // be seen, so "nobody here" cannot be said.
  kViewBlocked,
};
inline constexpr int kFrameVerdictCount = 9;
const char* to_string(FrameVerdict v);
using VerdictCounts = std::array<std::uint32_t, kFrameVerdictCount>;  // frames per verdict

// A person's nearest point to the arm's surface.
struct NearestPoint {
  bool valid = false;
  double distance_m = 0.0;
  Eigen::Vector3d p_kinect_m = Eigen::Vector3d::Zero();
  // A person held where he was last seen (hidden_people.hpp): how far he may have walked since
  // (the guard's Z_d for him); 0 for a reading of this frame.
  double hidden_reach_m = 0.0;
};

struct PerceptionResult {
  FrameVerdict verdict = FrameVerdict::kLearning;
  // Two tracks (track slots 0 and 1, each the same person from frame to frame while seen, and
  // for track_hold_s while not): skeleton is slot 0's, second_skeleton slot 1's (same time and
  // sequence; person_detected: the slot's person is seen in this frame).
  SkeletonMeasurement skeleton;  // person_detected: the tracked candidate's skeleton
  SkeletonMeasurement second_skeleton;
  int candidates = 0;       // person candidates in this frame
  int tracked = -1;         // which candidate got the skeleton (index into candidate())
  int tracked_second = -1;  // ... and second_skeleton
  SkeletonSource skeleton_source = SkeletonSource::kNone;
  SkeletonSource second_skeleton_source = SkeletonSource::kNone;
  // Each slot's track id (0: the slot is free): a new one whenever a free slot takes a person,
  // kept while the slot holds him (seen, or unseen for at most track_hold_s).
  std::array<std::uint32_t, kMaxTrackedPeople> track_id{};
  bool has_nearest = false;  // a person and an arm capsule were both present
  double nearest_m = 0.0;    // min over all candidates' points of the distance to the arm
  Eigen::Vector3d nearest_kinect_m = Eigen::Vector3d::Zero();  // that point
  NearestPoint tracked_nearest;  // the same, of the tracked candidate alone
  NearestPoint second_nearest;   // ... of the second tracked candidate alone
  // ... and one each of every other candidate and the nearest person-sized piece (each may be
  // a person of his own; more of them than slots: the last slot holds the nearest of the rest).
  NearestSlots<NearestPoint> untracked_nearest;
  int valid_cells = 0;         // cells with a reading
  int foreground_cells = 0;    // after the self-filter
  int robot_cells = 0;         // removed by the self-filter
  float farther_share = 0.0f;  // compared cells farther than the background (agreement())
  // Frames of each verdict since configure() or reset(), this one included.
  VerdictCounts verdict_counts{};
};

class Perception {
 public:
  void configure(const PerceptionConfig& config);
  // Forgets the background and the track (a new scene or a moved camera).
  void reset();
  // A stored background instead of learning one (after configure(), before the first frame):
  // false when check_stored_background() refuses it, and then every frame is refused (it never
  // falls back on learning a person into the background). The first
  // config.check_frames frames then compare it with the live scene.
  bool restore_background(const StoredBackground& stored);
  // prior: the tracker's joints at the frame's capture time (or nullptr); with config.model_fit
  // the body model is fitted from it when it matches the tracked candidate. second_prior: the
  // same for the second track (slot 1).
  const PerceptionResult& process(const hal::DepthFrame& frame,
                                  std::span<const Capsule> capsules_base,
                                  const Eigen::Isometry3d& base_from_kinect,
                                  const SkeletonPrior* prior = nullptr,
                                  const SkeletonPrior* second_prior = nullptr);
  const PerceptionResult& result() const { return result_; }
  const Segmentation& segmentation() const { return segmentation_; }
  const BackgroundModel& background() const { return background_; }
  const PerceptionConfig& config() const { return config_; }
  const BodyModelFit& model_fit() const { return model_fit_; }
  // What track slot k keeps of its person (facing, stature).
  const PersonTrack& person_track(int k) const {
    return slots_[static_cast<std::size_t>(k)].person;
  }

 private:
  // Fills the grid from the frame; sets repeated_ when the grid is the previous one again.
  int subsample(const hal::DepthFrame& frame);
  void classify_cells();
  bool classify_background(int cell);
  void classify_block(int cell, int& foreground, int& robot);
  // Each track slot's candidate this frame (-1: not seen); updates the slots.
  void choose_tracked(TimeNs capture_time, std::array<int, kMaxTrackedPeople>& chosen);
  void find_nearest_points(PerceptionResult& r) const;
  void hold_hidden_people(PerceptionResult& r, TimeNs now_ns);
  void absorb_lasting_changes();
  // A reading outside the fence or on its floor (config.fence_*): scenery, never a person in the
  // cell. base_from_kinect_ must be this frame's.
  bool confirmed_scenery(int cell, std::uint16_t z_mm) const;
  // One learning frame: what stands inside the fence is segmented, and a person candidate's
  // cells are not learned.
  void learn_frame();
  const PerceptionResult& finish(FrameVerdict verdict);
  // After learning: checks the frame against the background; false with the verdict set when the
  // frame must not be processed (the stored background refused, the scene shifted).
  bool scene_agrees();
  // Marks the cells whose background point is within the self-filter margin of the arm now.
  void mark_arm_at_boot();
  void fit_skeleton(const Component& person, const SkeletonPrior* prior, PersonTrack& track,
                    SkeletonMeasurement& out, SkeletonSource& source);
  // Height above the fence's floor of a point at `up_kinect_m` along the body frame's up; false
  // when the base frame's vertical is not the body frame's up (a camera frame used as the base).
  bool height_above_floor(float up_kinect_m, float& height_m) const;

  PerceptionConfig config_;
  KinectIntrinsics intrinsics_;
  GridRays rays_;
  BodyFrame body_;
  BackgroundModel background_;
  ArmDistance arm_;
  Segmentation segmentation_;
  SkeletonFit skeleton_fit_;
  BodyModelFit model_fit_;
  HiddenPeople hidden_;
  std::array<std::uint16_t, kGridCells> depth_mm_;
  std::array<float, kGridCells> depth_f_;  // the same readings as floats (classify_cells)
  std::array<std::uint8_t, kGridCells> mask_;
  std::array<float, kGridCells> arm_distance_m_;
  std::array<std::uint8_t, kGridCells> skip_;  // learn_frame(): a person candidate's cells
  // The arm's cells at boot (learned, or a stored background's under the arm at rest): the arm
  // moving off them shows what is behind, farther, which is no bumped camera.
  std::array<std::uint8_t, kGridCells> arm_at_boot_;
  Eigen::Isometry3f base_from_kinect_;  // this frame's
  PerceptionResult result_;
  // One per track slot: where its person was last seen, and his centroid's velocity.
  struct TrackSlot {
    bool active = false;
    std::uint32_t id = 0;
    TimeNs seen_ns = 0;
    Eigen::Vector3f centroid_kinect_m = Eigen::Vector3f::Zero();
    Eigen::Vector3f velocity_kinect_mps = Eigen::Vector3f::Zero();
    PersonTrack person;  // his facing and stature (reset with the id)
  };
  std::array<TrackSlot, kMaxTrackedPeople> slots_;
  SkeletonPrior oriented_prior_;  // fit_skeleton(): the prediction turned to the facing
  std::uint32_t last_track_id_;
  std::uint32_t sequence_;
  bool has_grid_;   // depth_mm_ holds the previous frame's grid
  bool repeated_;   // this frame's grid equals the previous one
  bool stored_;     // the background was restored, not learned
  int check_left_;  // frames of the stored background's check still to come
  BackgroundModel::Agreement check_sum_;
  FrameVerdict latched_;  // kBackgroundRefused or kSceneShifted once decided, else kProcessed
};

}  // namespace aca::perception
