// Perception on frames of the simulated Kinect (platform/sim/kinect): the example scene's arm and
// person, seen from the paper's camera pose, with the renderer's sensor noise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <initializer_list>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "core/rt_state.hpp"
#include "firmware/common/camera_pose.hpp"
#include "firmware/perception/perception.hpp"
#include "firmware/tracking/body_model.hpp"
#include "platform/memory/alloc_counter.hpp"
#include "platform/sim/human/scripted_human.hpp"
#include "platform/sim/human/truth_body.hpp"
#include "platform/sim/kinect/example_scene.hpp"

namespace aca::perception {
namespace {

ACA_RT_STATE Perception g_perception;
ACA_RT_STATE hal::DepthFrame g_frame;

class PerceptionSim : public ::testing::Test {
 protected:
  void SetUp() override {
    mount_ = CameraMount{};
    base_from_kinect_ = base_from_kinect(mount_);
    renderer_ = std::make_unique<sim::KinectRenderer>(
        KinectResolution::k640x480, sim::default_cell_background(), base_from_kinect_, 7);
    PerceptionConfig config;
    config.up_kinect =
        (base_from_kinect_.linear().transpose() * Eigen::Vector3d::UnitZ()).cast<float>();
    g_perception.configure(config);
    for (const sim::Capsule& c : scene_.arm)
      arm_.push_back(Capsule{c.a_base_m, c.b_base_m, c.radius_m});
  }

  const hal::DepthFrame& render(std::span<const sim::Capsule> arm,
                                std::span<const sim::Cylinder> human) {
    renderer_->render(sim::KinectScene{arm, human}, g_frame.depth_mm);
    ++g_frame.sequence;
    g_frame.capture_time += 33'333'333;
    return g_frame;
  }
  const PerceptionResult& process(std::span<const sim::Capsule> arm,
                                  std::span<const sim::Cylinder> human,
                                  const SkeletonPrior* prior = nullptr) {
    return g_perception.process(render(arm, human), arm_, base_from_kinect_, prior);
  }
  // The same content again would be a stuck stream (FrameVerdict::kRepeated): change one
  // reading by 1 mm, without allocating, to process "a new frame" of the same scene.
  static void touch_frame() {
    int cell = 0;
    while (g_frame.depth_mm[static_cast<std::size_t>(pixel_of_cell(cell))] == hal::kNoDepth) ++cell;
    g_frame.depth_mm[static_cast<std::size_t>(pixel_of_cell(cell))] ^= 1;
  }
  void learn_empty() {
    for (int i = 0; i < g_perception.config().learn_frames; ++i) {
      EXPECT_EQ(process({}, {}).verdict, FrameVerdict::kLearning);
    }
  }

 public:
  const PerceptionResult& process_frame(const std::vector<sim::Cylinder>& human,
                                        const SkeletonPrior* prior = nullptr) {
    return process(scene_.arm, human, prior);
  }

 protected:
  CameraMount mount_;
  Eigen::Isometry3d base_from_kinect_;
  std::unique_ptr<sim::KinectRenderer> renderer_;
  sim::ExampleScene scene_ = sim::example_scene();
  std::vector<Capsule> arm_;
};

TEST_F(PerceptionSim, EmptySceneIsNeverAPerson) {
  learn_empty();
  for (int i = 0; i < 30; ++i) {
    const PerceptionResult& r = process({}, {});
    ASSERT_EQ(r.verdict, FrameVerdict::kProcessed);
    EXPECT_EQ(r.candidates, 0) << "frame " << i;
    EXPECT_FALSE(r.skeleton.person_detected);
    EXPECT_LT(r.foreground_cells, kGridCells / 200) << "noise must stay in the background";
    EXPECT_TRUE(r.untracked_nearest.empty()) << "frame " << i;
  }
}

TEST_F(PerceptionSim, TheArmAloneIsRemovedBySelfFilter) {
  learn_empty();
  const PerceptionResult& r = process(scene_.arm, {});
  EXPECT_GT(r.robot_cells, 500);
  EXPECT_EQ(r.candidates, 0);
  EXPECT_FALSE(r.has_nearest);
  EXPECT_TRUE(r.untracked_nearest.empty());  // nothing for safety to keep away from
  // Without the arm's capsules the same frame has the arm as a foreground blob.
  const PerceptionResult& unfiltered =
      g_perception.process(render(scene_.arm, {}), {}, base_from_kinect_);
  EXPECT_EQ(unfiltered.robot_cells, 0);
  EXPECT_GT(unfiltered.foreground_cells, 500);
}

// Per-joint error against the scripted human's ground truth, standing and facing the camera at
// a horizontal distance d from it (at 1 m its head is above the image: the camera looks down).
struct JointErrors {
  bool detected = false;
  SkeletonSource source = SkeletonSource::kNone;
  std::array<double, kJointCount> error_m{};
  std::array<float, kJointCount> confidence{};
  std::array<bool, kJointCount> visible{};
  std::array<Eigen::Vector3d, kJointCount> joint_kinect_m{};
};

sim::HumanTruth standing_truth(double d, const Eigen::Isometry3d& base_from_kinect) {
  const Eigen::Vector3d axis = base_from_kinect.linear() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector2d dir = axis.head<2>().normalized();
  const Eigen::Vector2d cam = base_from_kinect.translation().head<2>();
  sim::ScriptedHumanSpec spec;
  spec.start_base_m = cam + (d + 0.3) * dir;
  spec.waypoints.push_back({cam + d * dir, 1.0, 10.0});  // walks towards the camera, then stands
  return sim::ScriptedHuman(spec).at(2.0);
}

// The model fit's own body of the truth (the renderer's person): one cylinder per bone, joint to
// joint, with the body model's radii (the safety model's hands past the wrists are not in the
// fit's model), but for the bones ending at the joints in `hidden` (a part of the body the
// camera does not see). The fit on the cell's fuller body is measured in the sim
// (docs/perception.md).
std::vector<sim::Cylinder> body_of(const sim::HumanTruth& truth,
                                   std::initializer_list<Joint> hidden = {}) {
  std::vector<sim::Cylinder> cylinders;
  for (int child = 1; child < kJointCount; ++child) {
    if (std::find(hidden.begin(), hidden.end(), static_cast<Joint>(child)) != hidden.end())
      continue;
    const Eigen::Vector3d& a =
        truth.joint_base_m[static_cast<std::size_t>(kJointParent[static_cast<std::size_t>(child)])];
    const Eigen::Vector3d& b = truth.joint_base_m[static_cast<std::size_t>(child)];
    cylinders.push_back({a, b, bone_radius(child, (b - a).norm())});
  }
  return cylinders;
}

// The truth in the Kinect frame plus offset_m: a tracker's prediction that is off by that much.
SkeletonPrior prior_of(const sim::HumanTruth& truth, const Eigen::Isometry3d& base_from_kinect,
                       const std::array<Eigen::Vector3d, kJointCount>& offset_m) {
  SkeletonPrior prior;
  prior.valid = true;
  for (int j = 0; j < kJointCount; ++j)
    prior.joint_kinect_m[j] = base_from_kinect.inverse() * truth.joint_base_m[j] + offset_m[j];
  return prior;
}

JointErrors errors_of(const PerceptionResult& r, const sim::HumanTruth& truth,
                      const Eigen::Isometry3d& base_from_kinect) {
  JointErrors e;
  e.detected = r.skeleton.person_detected;
  e.source = r.skeleton_source;
  for (int j = 0; j < kJointCount; ++j) {
    e.error_m[j] =
        (r.skeleton.joint_kinect_m[j] - base_from_kinect.inverse() * truth.joint_base_m[j]).norm();
    e.confidence[j] = r.skeleton.confidence[j];
    e.visible[j] = r.skeleton.visible[j];
    e.joint_kinect_m[j] = r.skeleton.joint_kinect_m[j];
  }
  return e;
}

// Standing at d; with prior_offset_m the skeleton is fitted from the truth plus that offset.
JointErrors errors_at(PerceptionSim& t, double d, const Eigen::Isometry3d& base_from_kinect,
                      const std::array<Eigen::Vector3d, kJointCount>* prior_offset_m = nullptr) {
  const sim::HumanTruth truth = standing_truth(d, base_from_kinect);
  SkeletonPrior prior;
  if (prior_offset_m != nullptr) prior = prior_of(truth, base_from_kinect, *prior_offset_m);
  const PerceptionResult& r =
      t.process_frame(body_of(truth), prior_offset_m != nullptr ? &prior : nullptr);
  return errors_of(r, truth, base_from_kinect);
}

TEST_F(PerceptionSim, SkeletonOfAStandingPersonAt1To3Metres) {
  learn_empty();
  const double distances[] = {1.0, 2.0, 3.0};
  std::array<JointErrors, 3> e;
  for (int i = 0; i < 3; ++i) e[i] = errors_at(*this, distances[i], base_from_kinect_);
  std::printf("  joint            error (m) / confidence at 1 m, 2 m, 3 m\n");
  for (int j = 0; j < kJointCount; ++j) {
    std::printf("  %-16s", kJointName[j]);
    for (int i = 0; i < 3; ++i) std::printf("  %.3f / %.1f", e[i].error_m[j], e[i].confidence[j]);
    std::printf("\n");
  }
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(e[i].detected) << distances[i] << " m";
  // At 2 and 3 m the whole person is in view: the torso joints within 15 cm.
  for (int i = 1; i < 3; ++i) {
    for (Joint j : {Joint::kHead, Joint::kShoulderCenter, Joint::kHipCenter, Joint::kRightShoulder,
                    Joint::kLeftShoulder, Joint::kRightHip, Joint::kLeftHip}) {
      EXPECT_LT(e[i].error_m[index(j)], 0.15) << kJointName[index(j)] << " at " << distances[i];
    }
  }
}

TEST_F(PerceptionSim, NearestPointOfAPersonNextToTheArm) {
  learn_empty();
  const PerceptionResult& r = process(scene_.arm, scene_.human);
  ASSERT_EQ(r.candidates, 1);
  ASSERT_TRUE(r.skeleton.person_detected);
  // The surfaces' true distance bounds it from below (the camera sees only the front of the
  // body, so the measured point can only be farther, up to a body's depth).
  double true_min = 1e9;
  for (const sim::Cylinder& cyl : scene_.human) {
    for (const Capsule& cap : arm_) {
      for (int k = 0; k <= 50; ++k) {  // the bone axis, densely sampled
        const Eigen::Vector3d p = cyl.a_base_m + (cyl.b_base_m - cyl.a_base_m) * (k / 50.0);
        const Eigen::Vector3d ab = cap.b_base_m - cap.a_base_m;
        const double t = std::clamp((p - cap.a_base_m).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        true_min =
            std::min(true_min, (p - cap.a_base_m - t * ab).norm() - cap.radius_m - cyl.radius_m);
      }
    }
  }
  ASSERT_TRUE(r.has_nearest);
  std::printf("  nearest %.3f m, true surface distance %.3f m\n", r.nearest_m, true_min);
  EXPECT_GT(r.nearest_m, true_min - 0.03);
  EXPECT_LT(r.nearest_m, true_min + 0.30);
}

TEST_F(PerceptionSim, TwoPeopleAreTwoCandidatesAndTheNearestCounts) {
  learn_empty();
  const std::vector<sim::Cylinder> two(scene_.two_humans.begin(), scene_.two_humans.end());
  const PerceptionResult& both = process(scene_.arm, two);
  EXPECT_EQ(both.candidates, 2);
  ASSERT_TRUE(both.has_nearest);
  const double nearest_both = both.nearest_m;
  // Two tracks (issue 16 part 2): each has a skeleton and a nearest point of his own; the
  // minimum of both is the overall nearest, and nobody is left untracked.
  ASSERT_TRUE(both.tracked_nearest.valid);
  ASSERT_TRUE(both.second_nearest.valid);
  EXPECT_TRUE(both.skeleton.person_detected);
  EXPECT_TRUE(both.second_skeleton.person_detected);
  EXPECT_NE(both.tracked, both.tracked_second);
  EXPECT_TRUE(both.untracked_nearest.empty());
  EXPECT_DOUBLE_EQ(std::min(both.tracked_nearest.distance_m, both.second_nearest.distance_m),
                   nearest_both);
  EXPECT_NE(both.tracked_nearest.p_kinect_m, both.second_nearest.p_kinect_m);
  const NearestPoint first_before = both.tracked_nearest;  // process() reuses the result
  const NearestPoint second_before = both.second_nearest;
  const PerceptionResult& one = process(scene_.arm, scene_.human);
  ASSERT_TRUE(one.has_nearest);
  EXPECT_LE(nearest_both, one.nearest_m + 1e-6);
  // The one left keeps his own track, whichever slot it is.
  EXPECT_NE(one.tracked_nearest.valid, one.second_nearest.valid);
  EXPECT_DOUBLE_EQ(
      one.tracked_nearest.valid ? one.tracked_nearest.distance_m : one.second_nearest.distance_m,
      one.nearest_m);
  // No reading of the other; vanished beside the arm from one frame to the next, he is held
  // where he was (hidden_people.hpp), and nothing else is untracked.
  const NearestPoint& gone = one.tracked_nearest.valid ? second_before : first_before;
  for (const NearestPoint& p : one.untracked_nearest) {
    EXPECT_GT(p.hidden_reach_m, 0.0);
    EXPECT_EQ(p.p_kinect_m, gone.p_kinect_m.cast<float>().cast<double>());
  }
}

// Three people: two tracks and a nearest point for the third, an untracked point (the worst-case
// speed), each in its own person's place.
TEST_F(PerceptionSim, ThreePeopleAreTwoTracksAndOneUntrackedPoint) {
  learn_empty();
  std::vector<sim::Cylinder> three(scene_.human.begin(), scene_.human.end());
  // The second as in the two-person test, the third farther along at the view's other edge.
  const std::array<Eigen::Vector3d, 2> shifts = {Eigen::Vector3d(-1.0, 1.2, 0.0),
                                                 Eigen::Vector3d(-1.8, 1.3, 0.0)};
  for (const Eigen::Vector3d& shift : shifts) {
    for (const sim::Cylinder& c : scene_.human)
      three.push_back({c.a_base_m + shift, c.b_base_m + shift, c.radius_m});
  }
  const PerceptionResult& r = process(scene_.arm, three);
  EXPECT_EQ(r.candidates, 3);
  ASSERT_TRUE(r.skeleton.person_detected);
  ASSERT_TRUE(r.second_skeleton.person_detected);
  ASSERT_TRUE(r.tracked_nearest.valid);
  ASSERT_TRUE(r.second_nearest.valid);
  ASSERT_EQ(r.untracked_nearest.size(), 1);
  const auto near_person = [&](const Eigen::Vector3d& p_kinect, const Eigen::Vector3d& shift) {
    const Eigen::Vector3d p = base_from_kinect_ * p_kinect;
    double d = 1e9;
    for (const sim::Cylinder& c : scene_.human) {
      const Eigen::Vector3d a = c.a_base_m + shift, ab = c.b_base_m - c.a_base_m;
      const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      d = std::min(d, (p - a - t * ab).norm() - c.radius_m);
    }
    return d < 0.1;
  };
  // The two tracked points and the untracked one each lie on a person of their own (which two
  // are tracked depends on the tracks the earlier frames left).
  const std::array<Eigen::Vector3d, 3> people = {Eigen::Vector3d::Zero(), shifts[0], shifts[1]};
  const auto owner = [&](const Eigen::Vector3d& p_kinect) {
    for (int k = 0; k < 3; ++k) {
      if (near_person(p_kinect, people[static_cast<std::size_t>(k)])) return k;
    }
    return -1;
  };
  const int t0 = owner(r.tracked_nearest.p_kinect_m);
  const int t1 = owner(r.second_nearest.p_kinect_m);
  const int u = owner(r.untracked_nearest[0].p_kinect_m);
  EXPECT_GE(t0, 0);
  EXPECT_GE(t1, 0);
  EXPECT_GE(u, 0);
  EXPECT_NE(t0, t1);
  EXPECT_NE(t0, u);
  EXPECT_NE(t1, u);
  EXPECT_DOUBLE_EQ(std::min({r.tracked_nearest.distance_m, r.second_nearest.distance_m,
                             r.untracked_nearest.distance_m(0)}),
                   r.nearest_m);
}

// --- Two tracks (issue 16 part 2) ------------------------------------------------------------

// Two standing people (the same build), one 2.0 m from the camera and one 2.8 m, each shifted
// sideways (across the view) by his own offset; which candidate of a result is whom.
class TwoTracks : public PerceptionSim {
 protected:
  void SetUp() override {
    PerceptionSim::SetUp();
    near_ = standing_truth(2.0, base_from_kinect_);
    far_ = standing_truth(2.8, base_from_kinect_);
    const Eigen::Vector3d axis = base_from_kinect_.linear() * Eigen::Vector3d::UnitZ();
    const Eigen::Vector2d dir = axis.head<2>().normalized();
    lateral_ = Eigen::Vector3d(-dir.y(), dir.x(), 0.0);
  }
  static void add_shifted(const sim::HumanTruth& truth, const Eigen::Vector3d& shift,
                          std::vector<sim::Cylinder>& out) {
    for (const sim::Cylinder& c : body_of(truth))
      out.push_back({c.a_base_m + shift, c.b_base_m + shift, c.radius_m});
  }
  // The people at sideways offsets (m); absent: not in the scene.
  std::vector<sim::Cylinder> scene(std::optional<double> near_at, std::optional<double> far_at) {
    std::vector<sim::Cylinder> people;
    if (near_at) add_shifted(near_, *near_at * lateral_, people);
    if (far_at) add_shifted(far_, *far_at * lateral_, people);
    near_shift_ = near_at.value_or(0.0) * lateral_;
    far_shift_ = far_at.value_or(0.0) * lateral_;
    return people;
  }
  // 0: the near person, 1: the far one, by the hip centre nearest the candidate's centroid
  // (within 0.5 m), -1: neither.
  int owner(int candidate) const {
    if (candidate < 0) return -1;
    const Eigen::Vector3d c =
        base_from_kinect_ *
        g_perception.segmentation().candidate(candidate).centroid_kinect_m.cast<double>();
    const auto hips = static_cast<std::size_t>(index(Joint::kHipCenter));
    const double d0 = (c - (near_.joint_base_m[hips] + near_shift_)).head<2>().norm();
    const double d1 = (c - (far_.joint_base_m[hips] + far_shift_)).head<2>().norm();
    if (std::min(d0, d1) > 0.5) return -1;
    return d0 < d1 ? 0 : 1;
  }
  static std::array<int, 2> slots(const PerceptionResult& r) {
    return {r.tracked, r.tracked_second};
  }

  sim::HumanTruth near_, far_;
  Eigen::Vector3d lateral_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d near_shift_ = Eigen::Vector3d::Zero(), far_shift_ = Eigen::Vector3d::Zero();
};

// They walk across each other (0.8 m/s each, opposite ways): in the middle the near one hides
// the far one (one candidate, or pieces). Whenever a slot sees someone it is its own person, and
// after the crossing both are seen again under their track ids. With a single track, or gates
// around the last centroid alone (no moving on), the far person's slot takes the near one when
// they part.
TEST_F(TwoTracks, TwoPeopleCrossingKeepTheirTracks) {
  learn_empty();
  constexpr int kFrames = 60;
  std::array<int, 2> person_of_slot = {-1, -1};
  std::array<std::uint32_t, 2> id_of_person = {0, 0};
  int frames_one_hidden = 0, both_seen_after = 0;
  for (int f = 0; f < kFrames; ++f) {
    const double x = -0.8 + 1.6 * f / (kFrames - 1);
    const PerceptionResult& r = process_frame(scene(x, -x));
    ASSERT_EQ(r.verdict, FrameVerdict::kProcessed) << f;
    const std::array<int, 2> cand = slots(r);
    int seen = 0;
    for (std::size_t k = 0; k < 2; ++k) {
      const int who = owner(cand[k]);
      if (who < 0) continue;
      ++seen;
      if (person_of_slot[k] < 0) {
        person_of_slot[k] = who;
        id_of_person[static_cast<std::size_t>(who)] = r.track_id[k];
      }
      EXPECT_EQ(who, person_of_slot[k]) << "frame " << f << " slot " << k;
      EXPECT_EQ(r.track_id[k], id_of_person[static_cast<std::size_t>(who)]) << "frame " << f;
    }
    if (seen < 2) ++frames_one_hidden;
    if (f > kFrames / 2 + 8 && seen == 2) ++both_seen_after;
  }
  EXPECT_NE(person_of_slot[0], person_of_slot[1]);
  EXPECT_GT(frames_one_hidden, 0) << "the test's people never overlapped";
  EXPECT_GE(both_seen_after, 15);
}

// The arm (a capsule in front of the far person, self-filtered) hides him for 0.67 s; he
// reappears where he stood and gets his own track id back; the other keeps his throughout.
// Without the hold his slot is freed and he would come back under a new id.
TEST_F(TwoTracks, OccludedByTheArmKeepsHisTrackId) {
  learn_empty();
  const auto hips = static_cast<std::size_t>(index(Joint::kHipCenter));
  const Eigen::Vector3d camera = base_from_kinect_.translation();
  const Eigen::Vector3d far_hip = far_.joint_base_m[hips] + 0.5 * lateral_;
  Eigen::Vector3d mid = camera + 0.5 * (far_hip - camera);
  const sim::Capsule blocker{Eigen::Vector3d(mid.x(), mid.y(), 0.1),
                             Eigen::Vector3d(mid.x(), mid.y(), 2.4), 0.22};
  std::vector<Capsule> arm_and_blocker = arm_;
  arm_and_blocker.push_back(Capsule{blocker.a_base_m, blocker.b_base_m, blocker.radius_m});
  const std::vector<sim::Cylinder> people = scene(-0.5, 0.5);
  std::array<std::uint32_t, 2> ids{};
  std::array<int, 2> person_of_slot = {-1, -1};
  const auto run = [&](bool blocked, int frames, int& far_seen) {
    far_seen = 0;
    for (int f = 0; f < frames; ++f) {
      const std::array<sim::Capsule, 1> shown = {blocker};
      const PerceptionResult& r = g_perception.process(
          render(blocked ? std::span<const sim::Capsule>(shown) : std::span<const sim::Capsule>(),
                 people),
          blocked ? std::span<const Capsule>(arm_and_blocker) : std::span<const Capsule>(arm_),
          base_from_kinect_);
      ASSERT_EQ(r.verdict, FrameVerdict::kProcessed);
      const std::array<int, 2> cand = slots(r);
      for (std::size_t k = 0; k < 2; ++k) {
        const int who = owner(cand[k]);
        if (who < 0) continue;
        if (person_of_slot[k] < 0) person_of_slot[k] = who, ids[k] = r.track_id[k];
        EXPECT_EQ(who, person_of_slot[k]) << "slot " << k;
        EXPECT_EQ(r.track_id[k], ids[k]) << "slot " << k;
        if (who == 1) ++far_seen;
      }
    }
  };
  int far_seen = 0;
  run(false, 10, far_seen);
  ASSERT_EQ(far_seen, 10);
  ASSERT_NE(person_of_slot[0], person_of_slot[1]);
  run(true, 20, far_seen);
  EXPECT_EQ(far_seen, 0) << "the blocker does not hide him";
  run(false, 10, far_seen);
  EXPECT_EQ(far_seen, 10);
}

// The far person leaves the view for 2 s (longer than track_hold_s) and comes back: his slot was
// freed, and he gets a track again (a new id, a skeleton), while the near one kept his.
TEST_F(TwoTracks, OneWhoLeavesAndComesBackGetsATrackAgain) {
  learn_empty();
  const PerceptionResult& first = process_frame(scene(-0.5, 0.5));
  ASSERT_EQ(first.track_id[0] != 0, true);
  ASSERT_EQ(first.track_id[1] != 0, true);
  const std::array<int, 2> cand = slots(first);
  const std::size_t near_slot = owner(cand[0]) == 0 ? 0 : 1;
  const std::size_t far_slot = 1 - near_slot;
  ASSERT_EQ(owner(cand[far_slot]), 1);
  const std::uint32_t near_id = first.track_id[near_slot];
  const std::uint32_t far_id = first.track_id[far_slot];
  for (int f = 0; f < 60; ++f) {
    const PerceptionResult& r = process_frame(scene(-0.5, std::nullopt));
    EXPECT_EQ(r.track_id[near_slot], near_id) << f;
    if (f > 35) {
      EXPECT_EQ(r.track_id[far_slot], 0u) << f;  // freed after track_hold_s
    }
  }
  const PerceptionResult& back = process_frame(scene(-0.5, 0.5));
  EXPECT_EQ(back.track_id[near_slot], near_id);
  EXPECT_NE(back.track_id[far_slot], 0u);
  EXPECT_NE(back.track_id[far_slot], far_id);
  EXPECT_EQ(owner(slots(back)[far_slot]), 1);
  const SkeletonMeasurement& m = far_slot == 0 ? back.skeleton : back.second_skeleton;
  EXPECT_TRUE(m.person_detected);
}

// A stuck stream delivers the last frame again under new numbers: perception says so instead of
// seeing the person where he was, and the next real frame is processed normally.
TEST_F(PerceptionSim, AByteCopyOfTheLastFrameIsARepeat) {
  learn_empty();
  render(scene_.arm, scene_.human);
  EXPECT_EQ(g_perception.process(g_frame, arm_, base_from_kinect_).verdict,
            FrameVerdict::kProcessed);
  ++g_frame.sequence;
  g_frame.capture_time += 33'333'333;
  const PerceptionResult& again = g_perception.process(g_frame, arm_, base_from_kinect_);
  EXPECT_EQ(again.verdict, FrameVerdict::kRepeated);
  EXPECT_FALSE(again.skeleton.person_detected);
  EXPECT_FALSE(again.has_nearest);
  EXPECT_EQ(process(scene_.arm, scene_.human).verdict, FrameVerdict::kProcessed);
}

// What the arm leaves visible of a person may be no person candidate at all (here one limb
// alone): it still counts for safety, as an untracked obstacle, but not as a person.
TEST_F(PerceptionSim, APieceOfAPersonIsAnObstacleButNoPerson) {
  learn_empty();
  const sim::Cylinder* limb = &scene_.human[0];
  double limb_d = 1e9;
  for (const sim::Cylinder& cyl : scene_.human) {
    for (const Capsule& cap : arm_) {
      const double d =
          (0.5 * (cyl.a_base_m + cyl.b_base_m) - 0.5 * (cap.a_base_m + cap.b_base_m)).norm();
      if (d < limb_d && (cyl.b_base_m - cyl.a_base_m).norm() > 0.2) limb_d = d, limb = &cyl;
    }
  }
  const std::vector<sim::Cylinder> piece{*limb};
  const PerceptionResult& r = process(scene_.arm, piece);
  EXPECT_EQ(r.candidates, 0);
  EXPECT_FALSE(r.skeleton.person_detected);
  EXPECT_FALSE(r.has_nearest);
  ASSERT_EQ(r.untracked_nearest.size(), 1);
  EXPECT_FALSE(r.tracked_nearest.valid);
  EXPECT_LT(r.untracked_nearest[0].distance_m, 1.0);
}

TEST_F(PerceptionSim, FrameWithEveryReadingMissingSaysSo) {
  learn_empty();
  g_frame.depth_mm.fill(hal::kNoDepth);
  const PerceptionResult& r = g_perception.process(g_frame, arm_, base_from_kinect_);
  EXPECT_EQ(r.verdict, FrameVerdict::kNoReadings);
  EXPECT_FALSE(r.skeleton.person_detected);
  EXPECT_FALSE(r.has_nearest);
  // The model survives: the next real frame is processed normally.
  EXPECT_EQ(process(scene_.arm, scene_.human).candidates, 1);
}

TEST_F(PerceptionSim, ProcessingAFrameDoesNotAllocate) {
  learn_empty();
  render(scene_.arm, scene_.human);
  memory::arm_allocation_counter();
  const std::uint64_t before = memory::counted_allocations();
  for (int i = 0; i < 3; ++i) {
    touch_frame();
    g_perception.process(g_frame, arm_, base_from_kinect_);
  }
  const std::uint64_t after = memory::counted_allocations();
  memory::disarm_allocation_counter();
  EXPECT_EQ(after, before);
  EXPECT_TRUE(g_perception.result().skeleton.person_detected);
}

// --- The body model fit from a tracker's prediction (body_model_fit.hpp) ---------------------

// A prediction's error: the whole body shifted by `by`, or each joint off by norm_m in a
// direction of its own.
std::array<Eigen::Vector3d, kJointCount> shifted(const Eigen::Vector3d& by) {
  std::array<Eigen::Vector3d, kJointCount> offset;
  offset.fill(by);
  return offset;
}
// The truth's pose bent: every bone turned by angle_rad about an axis of its own (the bone
// lengths stay, as in a tracker's prediction; the errors add up along the limbs), then the
// whole body shifted by `by`; returned as offsets from the truth (Kinect frame).
std::array<Eigen::Vector3d, kJointCount> bent(const sim::HumanTruth& truth,
                                              const Eigen::Isometry3d& base_from_kinect,
                                              double angle_rad, const Eigen::Vector3d& by,
                                              unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::array<Eigen::Vector3d, kJointCount> p, q;
  for (int j = 0; j < kJointCount; ++j) p[j] = base_from_kinect.inverse() * truth.joint_base_m[j];
  q[0] = p[0];
  for (int j = 1; j < kJointCount; ++j) {
    const int parent = kJointParent[j];
    const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    q[j] = q[parent] + Eigen::AngleAxisd(angle_rad, axis) * (p[j] - p[parent]);
  }
  std::array<Eigen::Vector3d, kJointCount> offset;
  for (int j = 0; j < kJointCount; ++j) offset[j] = q[j] - p[j] + by;
  return offset;
}

constexpr std::array<Joint, 7> kTorso = {
    Joint::kHead,      Joint::kShoulderCenter, Joint::kRightShoulder, Joint::kLeftShoulder,
    Joint::kHipCenter, Joint::kRightHip,       Joint::kLeftHip};
constexpr std::array<Joint, 4> kArms = {Joint::kRightElbow, Joint::kRightWrist, Joint::kLeftElbow,
                                        Joint::kLeftWrist};
constexpr std::array<Joint, 4> kLegs = {Joint::kRightKnee, Joint::kRightFoot, Joint::kLeftKnee,
                                        Joint::kLeftFoot};

// Mean error over the group's joints (visible ones only when only_visible).
double group_error(const JointErrors& e, std::span<const Joint> group, bool only_visible) {
  double sum = 0.0;
  int n = 0;
  for (Joint j : group) {
    if (only_visible && !e.visible[index(j)]) continue;
    sum += e.error_m[index(j)];
    ++n;
  }
  return n > 0 ? sum / n : 0.0;
}

TEST_F(PerceptionSim, ModelFitConvergesFromAPerturbedPrediction) {
  learn_empty();
  const double distances[] = {1.0, 2.0, 3.0};
  const auto shift = shifted(Eigen::Vector3d(0.08, 0.03, 0.085));  // 12 cm
  std::printf(
      "  mean error (mm) torso / arms / legs: initialisation | fit from 12 cm shift |"
      " fit from bones bent by 8.6 deg + 7 cm shift (visible joints)\n");
  for (int i = 0; i < 3; ++i) {
    const double d = distances[i];
    const JointErrors init = errors_at(*this, d, base_from_kinect_);
    const JointErrors fit = errors_at(*this, d, base_from_kinect_, &shift);
    const auto scatter = bent(standing_truth(d, base_from_kinect_), base_from_kinect_, 0.15,
                              Eigen::Vector3d(-0.05, 0.0, 0.05), 11u + i);
    const JointErrors fit2 = errors_at(*this, d, base_from_kinect_, &scatter);
    std::printf("  %.0f m  %3.0f / %3.0f / %3.0f | %3.0f / %3.0f / %3.0f | %3.0f / %3.0f / %3.0f\n",
                d, 1e3 * group_error(init, kTorso, false), 1e3 * group_error(init, kArms, false),
                1e3 * group_error(init, kLegs, false), 1e3 * group_error(fit, kTorso, true),
                1e3 * group_error(fit, kArms, true), 1e3 * group_error(fit, kLegs, true),
                1e3 * group_error(fit2, kTorso, true), 1e3 * group_error(fit2, kArms, true),
                1e3 * group_error(fit2, kLegs, true));
    for (int j = 0; j < kJointCount; ++j) {
      std::printf("    %-16s %.3f | %.3f %s %.1f | %.3f %s %.1f\n", kJointName[j], init.error_m[j],
                  fit.error_m[j], fit.visible[j] ? "v" : "-", fit.confidence[j], fit2.error_m[j],
                  fit2.visible[j] ? "v" : "-", fit2.confidence[j]);
    }
    // From the shifted prediction: back onto the body wherever it is seen.
    ASSERT_EQ(fit.source, SkeletonSource::kModelFit) << d << " m";
    if (d > 1.5) {
      for (int j = 0; j < kJointCount; ++j) {
        if (fit.visible[j]) {
          EXPECT_LT(fit.error_m[j], 0.08) << kJointName[j] << " at " << d << " m";
        }
      }
      EXPECT_LT(group_error(fit, kTorso, true), 0.04) << d << " m";
      EXPECT_LT(group_error(fit, kArms, true), 0.04) << d << " m";
    } else {  // the head is above the image: the torso's height is less certain
      EXPECT_LT(group_error(fit, kTorso, true), 0.07) << d << " m";
      EXPECT_LT(group_error(fit, kArms, true), 0.04) << d << " m";
    }
    // From the bent one too, the torso and the arms end up nearer than the initialisation's.
    ASSERT_EQ(fit2.source, SkeletonSource::kModelFit) << d << " m";
    EXPECT_LT(group_error(fit2, kTorso, true), group_error(init, kTorso, false)) << d << " m";
    EXPECT_LT(group_error(fit2, kArms, true), group_error(init, kArms, false)) << d << " m";
  }
}

// The left arm hidden from the camera (not rendered): its elbow and wrist have no points, so
// they keep the prediction exactly and are invisible; the rest is still fitted.
TEST_F(PerceptionSim, ModelFitLeavesJointsWithoutPointsAtThePrediction) {
  learn_empty();
  const sim::HumanTruth truth = standing_truth(2.0, base_from_kinect_);
  const SkeletonPrior prior =
      prior_of(truth, base_from_kinect_, shifted(Eigen::Vector3d(0.06, 0.0, 0.08)));
  const PerceptionResult& r =
      process_frame(body_of(truth, {Joint::kLeftElbow, Joint::kLeftWrist}), &prior);
  ASSERT_EQ(r.skeleton_source, SkeletonSource::kModelFit);
  ASSERT_TRUE(g_perception.model_fit().report().from_prediction);
  for (Joint j : {Joint::kLeftElbow, Joint::kLeftWrist}) {
    EXPECT_FALSE(r.skeleton.visible[index(j)]) << kJointName[index(j)];
    EXPECT_EQ(r.skeleton.confidence[index(j)], 0.0f);
    EXPECT_LT((r.skeleton.joint_kinect_m[index(j)] - prior.joint_kinect_m[index(j)]).norm(), 1e-6)
        << kJointName[index(j)];
  }
  const JointErrors e = errors_of(r, truth, base_from_kinect_);
  for (Joint j : {Joint::kRightElbow, Joint::kRightWrist, Joint::kShoulderCenter}) {
    EXPECT_TRUE(e.visible[index(j)]) << kJointName[index(j)];
    EXPECT_LT(e.error_m[index(j)], 0.05) << kJointName[index(j)];
  }
}

// A prediction that is not this person (1 m away: outside the centroid gate) is not used; one
// that is 0.4 m to the side fits worse than the fit from the frame's initialisation, which wins;
// a candidate the body model cannot explain (a pillar 0.9 m wide) keeps the initialisation.
TEST_F(PerceptionSim, ModelFitFallsBackWhenThePriorIsFarOff) {
  learn_empty();
  const sim::HumanTruth truth = standing_truth(2.0, base_from_kinect_);
  const std::vector<sim::Cylinder> body = body_of(truth);
  const SkeletonPrior far = prior_of(truth, base_from_kinect_, shifted({1.0, 0.0, 0.0}));
  EXPECT_EQ(process_frame(body, &far).skeleton_source, SkeletonSource::kInitialisation);
  const SkeletonPrior aside = prior_of(truth, base_from_kinect_, shifted({0.4, 0.0, 0.0}));
  const PerceptionResult& r = process_frame(body, &aside);
  EXPECT_EQ(r.skeleton_source, SkeletonSource::kModelFit);
  EXPECT_FALSE(g_perception.model_fit().report().from_prediction);
  EXPECT_LT((r.skeleton.joint_kinect_m[index(Joint::kHipCenter)] -
             base_from_kinect_.inverse() * truth.joint_base_m[index(Joint::kHipCenter)])
                .norm(),
            0.15);
  SkeletonPrior invalid = prior_of(truth, base_from_kinect_, shifted(Eigen::Vector3d::Zero()));
  invalid.valid = false;
  EXPECT_EQ(process_frame(body, &invalid).skeleton_source, SkeletonSource::kInitialisation);
  EXPECT_EQ(process_frame(body, nullptr).skeleton_source, SkeletonSource::kInitialisation);
  const Eigen::Vector3d foot = truth.joint_base_m[index(Joint::kHipCenter)];
  const std::vector<sim::Cylinder> pillar = {
      {Eigen::Vector3d(foot.x(), foot.y(), 0.05), Eigen::Vector3d(foot.x(), foot.y(), 1.75), 0.45}};
  const SkeletonPrior on_pillar =
      prior_of(truth, base_from_kinect_, shifted(Eigen::Vector3d::Zero()));
  const PerceptionResult& p = process_frame(pillar, &on_pillar);
  ASSERT_TRUE(p.skeleton.person_detected);
  const FitReport& report = g_perception.model_fit().report();
  std::printf("  pillar: %d points, %d inliers, %d on the trunk, mean residual %.3f m\n",
              report.points, report.inliers, report.torso_points, report.mean_residual_m);
  EXPECT_EQ(p.skeleton_source, SkeletonSource::kInitialisation);
  EXPECT_NE(g_perception.model_fit().report().verdict, FitVerdict::kConverged);
}

TEST_F(PerceptionSim, ModelFitSwitchedOffUsesTheInitialisation) {
  PerceptionConfig config = g_perception.config();
  config.model_fit = false;
  g_perception.configure(config);
  learn_empty();
  const sim::HumanTruth truth = standing_truth(2.0, base_from_kinect_);
  const SkeletonPrior prior = prior_of(truth, base_from_kinect_, shifted(Eigen::Vector3d::Zero()));
  EXPECT_EQ(process_frame(body_of(truth), &prior).skeleton_source, SkeletonSource::kInitialisation);
}

TEST_F(PerceptionSim, ProcessingAFrameWithTheModelFitDoesNotAllocate) {
  learn_empty();
  const sim::HumanTruth truth = standing_truth(2.0, base_from_kinect_);
  const SkeletonPrior prior =
      prior_of(truth, base_from_kinect_, shifted(Eigen::Vector3d(0.05, 0.0, 0.05)));
  render(scene_.arm, body_of(truth));
  memory::arm_allocation_counter();
  const std::uint64_t before = memory::counted_allocations();
  for (int i = 0; i < 3; ++i) {
    touch_frame();
    g_perception.process(g_frame, arm_, base_from_kinect_, &prior);
  }
  const std::uint64_t after = memory::counted_allocations();
  memory::disarm_allocation_counter();
  EXPECT_EQ(after, before);
  EXPECT_EQ(g_perception.result().skeleton_source, SkeletonSource::kModelFit);
}

// --- The person's own skeleton (person_track.hpp) ---------------------------------------------

// A person of `height_m` standing at d, facing the camera; reach_left: his left arm stretched
// out sideways at shoulder height (truth at 2 s: the reach's hold).
sim::HumanTruth person_at(double d, const Eigen::Isometry3d& base_from_kinect, double height_m,
                          bool reach_left = false) {
  const Eigen::Vector3d axis = base_from_kinect.linear() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector2d dir = axis.head<2>().normalized();
  const Eigen::Vector2d cam = base_from_kinect.translation().head<2>();
  sim::ScriptedHumanSpec spec;
  spec.height_m = height_m;
  spec.start_base_m = cam + (d + 0.3) * dir;
  spec.waypoints.push_back({cam + d * dir, 1.0, 10.0});
  if (reach_left) {
    const sim::HumanTruth standing = sim::ScriptedHuman(spec).at(2.0);
    const Eigen::Vector3d& l = standing.joint_base_m[index(Joint::kLeftShoulder)];
    const Eigen::Vector3d& r = standing.joint_base_m[index(Joint::kRightShoulder)];
    spec.reaches.push_back({0.5, 3.0, l + 0.7 * (l - r).normalized(), false});
  }
  return sim::ScriptedHuman(spec).at(2.0);
}

double bone_length(const std::array<Eigen::Vector3d, kJointCount>& joint, Joint child) {
  const int c = index(child);
  return (joint[static_cast<std::size_t>(c)] -
          joint[static_cast<std::size_t>(kJointParent[static_cast<std::size_t>(c)])])
      .norm();
}

// The cell's own body (truth_body.hpp: head to crown, hands, feet, the person's build) of truth.
std::vector<sim::Capsule> with_truth_body(std::span<const sim::Capsule> arm, sim::HumanTruth truth,
                                          double height_m) {
  truth.build.stature_m = height_m;
  sim::TruthBody body;
  sim::truth_body(truth, body);
  std::vector<sim::Capsule> shown(arm.begin(), arm.end());
  shown.insert(shown.end(), body.begin(), body.end());
  return shown;
}

// People of 1.50 and 1.60 m (the short end of the suites' 1.50-2.00 m) standing at 3 m, seen as
// the cell's body, each frame fitted from the last one's skeleton (as the tracker's prediction
// would be): the stature is estimated within 3 % and the limbs' bones (upper arm, forearm,
// thigh, shank, shoulder) of the visible joints come out within 8 % of the person's own, where
// the body model's nominal ones are 10-18 % too long. A 1.95 m person's head is above the
// paper camera's image at every distance in the cell: his stature stays unknown and his bones
// nominal (never shorter than the model's). The head to shoulder centre and trunk bones keep the
// model's proportions (0.25 and 0.50 of 1.75 m; the simulated body's are 0.20 and 0.47).
TEST_F(PerceptionSim, BoneLengthsConvergeToThePersonsOwn) {
  constexpr std::array<Joint, 5> kLimbs = {Joint::kRightElbow, Joint::kRightWrist,
                                           Joint::kRightKnee, Joint::kRightFoot,
                                           Joint::kRightShoulder};
  for (const double height : {1.50, 1.60, 1.95}) {
    g_perception.reset();
    learn_empty();
    const sim::HumanTruth truth = person_at(3.0, base_from_kinect_, height);
    const std::vector<sim::Capsule> shown = with_truth_body(scene_.arm, truth, height);
    SkeletonPrior prior;
    SkeletonMeasurement last;
    for (int f = 0; f < 40; ++f) {
      const PerceptionResult& r = g_perception.process(render(shown, {}), arm_, base_from_kinect_,
                                                       f > 0 ? &prior : nullptr);
      ASSERT_EQ(r.verdict, FrameVerdict::kProcessed);
      ASSERT_TRUE(r.skeleton.person_detected);
      prior.valid = true;
      prior.joint_kinect_m = r.skeleton.joint_kinect_m;
      last = r.skeleton;
    }
    const PersonTrack& person = g_perception.person_track(0);
    std::printf("  %.2f m: stature estimated %.3f m, bone scale %.3f\n", height, person.stature_m(),
                person.bone_scale());
    if (height > 1.9) {
      EXPECT_EQ(person.stature_m(), 0.0f);
      EXPECT_EQ(person.bone_scale(), 1.0f);
      continue;
    }
    EXPECT_NEAR(person.stature_m(), height, 0.03 * height);
    std::array<Eigen::Vector3d, kJointCount> truth_kinect;
    for (int j = 0; j < kJointCount; ++j)
      truth_kinect[j] = base_from_kinect_.inverse() * truth.joint_base_m[j];
    for (const Joint j : kLimbs) {
      const auto c = static_cast<std::size_t>(index(j));
      if (!last.visible[c] || !last.visible[static_cast<std::size_t>(kJointParent[c])]) continue;
      const double fitted = bone_length(last.joint_kinect_m, j);
      const double own = bone_length(truth_kinect, j);
      const double nominal = kBoneStatistics[c].nominal_length_m;
      std::printf("    bone to %-12s fitted %.3f, his own %.3f, nominal %.3f\n",
                  kJointName[index(j)], fitted, own, nominal);
      EXPECT_NEAR(fitted, own, 0.08 * own) << kJointName[index(j)] << " at " << height;
    }
  }
}

// His left arm, stretched out sideways, is hidden from the camera: first by a post of the arm's
// (self-filtered), then by a second person standing in front of it. Its elbow and wrist have no
// points: reported invisible with confidence 0 (never guessed as seen), while his trunk and
// right arm are fitted and seen.
TEST_F(PerceptionSim, AHiddenLimbIsReportedUnseen) {
  learn_empty();
  const sim::HumanTruth truth = person_at(2.8, base_from_kinect_, 1.75, true);
  const Eigen::Vector3d camera = base_from_kinect_.translation();
  const Eigen::Vector3d& elbow = truth.joint_base_m[index(Joint::kLeftElbow)];
  const Eigen::Vector3d mid = camera + 0.45 * (elbow - camera);
  const SkeletonPrior prior =
      prior_of(truth, base_from_kinect_, shifted(Eigen::Vector3d(0.04, 0.0, 0.04)));
  const std::vector<sim::Cylinder> alone = body_of(truth);
  for (int f = 0; f < 3; ++f) {
    ASSERT_TRUE(g_perception.process(render(scene_.arm, alone), arm_, base_from_kinect_, &prior)
                    .skeleton.person_detected);
  }
  const auto check = [&](const PerceptionResult& r, const char* by) {
    ASSERT_TRUE(r.skeleton.person_detected) << by;
    ASSERT_EQ(r.skeleton_source, SkeletonSource::kModelFit) << by;
    const JointErrors e = errors_of(r, truth, base_from_kinect_);
    for (Joint j : {Joint::kLeftElbow, Joint::kLeftWrist}) {
      EXPECT_FALSE(e.visible[index(j)]) << kJointName[index(j)] << " hidden by " << by;
      EXPECT_EQ(e.confidence[index(j)], 0.0f) << kJointName[index(j)] << " hidden by " << by;
    }
    for (Joint j :
         {Joint::kShoulderCenter, Joint::kHipCenter, Joint::kRightElbow, Joint::kRightWrist}) {
      EXPECT_TRUE(e.visible[index(j)]) << kJointName[index(j)] << " with " << by;
      EXPECT_LT(e.error_m[index(j)], 0.08) << kJointName[index(j)] << " with " << by;
    }
  };
  // A post of the arm's between the camera and his left forearm.
  const sim::Capsule post{Eigen::Vector3d(mid.x(), mid.y(), 0.1),
                          Eigen::Vector3d(mid.x(), mid.y(), 2.2), 0.15};
  std::vector<sim::Capsule> arm_shown(scene_.arm.begin(), scene_.arm.end());
  arm_shown.push_back(post);
  std::vector<Capsule> arm_and_post = arm_;
  arm_and_post.push_back(Capsule{post.a_base_m, post.b_base_m, post.radius_m});
  check(g_perception.process(render(arm_shown, alone), arm_and_post, base_from_kinect_, &prior),
        "the arm");
  // A second person 0.56 m in front of him, in line with his elbow.
  const Eigen::Vector3d front = camera + 0.8 * (elbow - camera);
  sim::ScriptedHumanSpec other;
  other.start_base_m = front.head<2>() + 0.01 * (camera - front).head<2>().normalized();
  other.waypoints.push_back({front.head<2>(), 0.5, 10.0});
  std::vector<sim::Cylinder> two = alone;
  for (const sim::Cylinder& c : body_of(sim::ScriptedHuman(other).at(2.0))) two.push_back(c);
  for (int f = 0; f < 2; ++f) {
    const PerceptionResult& r =
        g_perception.process(render(scene_.arm, two), arm_, base_from_kinect_, &prior);
    if (f == 1) check(r, "another person");
  }
}

}  // namespace
}  // namespace aca::perception
