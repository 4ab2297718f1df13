// Perception on frames of the simulated Kinect (platform/sim/kinect): the example scene's arm and
// person, seen from the paper's camera pose, with the renderer's sensor noise.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <vector>

#include "firmware/common/camera_pose.hpp"
#include "firmware/common/rt_state.hpp"
#include "firmware/perception/perception.hpp"
#include "firmware/tracking/body_model.hpp"
#include "platform/memory/alloc_counter.hpp"
#include "platform/sim/human/scripted_human.hpp"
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
        sim::KinectResolution::k640x480, sim::default_cell_background(), base_from_kinect_, 7);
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
                                  std::span<const sim::Cylinder> human) {
    return g_perception.process(render(arm, human), arm_, base_from_kinect_);
  }
  void learn_empty() {
    for (int i = 0; i < g_perception.config().learn_frames; ++i) {
      EXPECT_EQ(process({}, {}).verdict, FrameVerdict::kLearning);
    }
  }

 public:
  const PerceptionResult& process_frame(const std::vector<sim::Cylinder>& human) {
    return process(scene_.arm, human);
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
    EXPECT_FALSE(r.untracked_nearest.valid) << "frame " << i;
  }
}

TEST_F(PerceptionSim, TheArmAloneIsRemovedBySelfFilter) {
  learn_empty();
  const PerceptionResult& r = process(scene_.arm, {});
  EXPECT_GT(r.robot_cells, 500);
  EXPECT_EQ(r.candidates, 0);
  EXPECT_FALSE(r.has_nearest);
  EXPECT_FALSE(r.untracked_nearest.valid);  // nothing for safety to keep away from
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
  std::array<double, kJointCount> error_m{};
  std::array<float, kJointCount> confidence{};
};

JointErrors errors_at(PerceptionSim& t, double d, const Eigen::Isometry3d& base_from_kinect,
                      const std::vector<Capsule>& arm) {
  const Eigen::Vector3d axis = base_from_kinect.linear() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector2d dir = axis.head<2>().normalized();
  const Eigen::Vector2d cam = base_from_kinect.translation().head<2>();
  sim::ScriptedHumanSpec spec;
  spec.start_base_m = cam + (d + 0.3) * dir;
  spec.waypoints.push_back({cam + d * dir, 1.0, 10.0});  // walks towards the camera, then stands
  const sim::HumanTruth truth = sim::ScriptedHuman(spec).at(2.0);
  std::array<BodyCylinder, kBoneCount> bones;
  body_cylinders(truth.joint_base_m, bones);
  std::vector<sim::Cylinder> cylinders;
  for (const BodyCylinder& b : bones) cylinders.push_back({b.a_base_m, b.b_base_m, b.radius_m});
  const PerceptionResult& r = t.process_frame(cylinders);
  JointErrors e;
  e.detected = r.skeleton.person_detected;
  for (int j = 0; j < kJointCount; ++j) {
    e.error_m[j] =
        (r.skeleton.joint_kinect_m[j] - base_from_kinect.inverse() * truth.joint_base_m[j]).norm();
    e.confidence[j] = r.skeleton.confidence[j];
  }
  (void)arm;
  return e;
}

TEST_F(PerceptionSim, SkeletonOfAStandingPersonAt1To3Metres) {
  learn_empty();
  const double distances[] = {1.0, 2.0, 3.0};
  std::array<JointErrors, 3> e;
  for (int i = 0; i < 3; ++i) e[i] = errors_at(*this, distances[i], base_from_kinect_, arm_);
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
  std::vector<sim::Cylinder> two(scene_.human.begin(), scene_.human.end());
  const Eigen::Vector3d shift(-1.0, 1.2, 0.0);  // a second person farther along the cell
  for (const sim::Cylinder& c : scene_.human)
    two.push_back({c.a_base_m + shift, c.b_base_m + shift, c.radius_m});
  const PerceptionResult& both = process(scene_.arm, two);
  EXPECT_EQ(both.candidates, 2);
  ASSERT_TRUE(both.has_nearest);
  const double nearest_both = both.nearest_m;
  // Split by whom it belongs to: the tracked candidate's, and the other's; the minimum of both
  // is the overall nearest.
  ASSERT_TRUE(both.tracked_nearest.valid);
  ASSERT_TRUE(both.untracked_nearest.valid);
  EXPECT_DOUBLE_EQ(std::min(both.tracked_nearest.distance_m, both.untracked_nearest.distance_m),
                   nearest_both);
  EXPECT_NE(both.tracked_nearest.p_kinect_m, both.untracked_nearest.p_kinect_m);
  const PerceptionResult& one = process(scene_.arm, scene_.human);
  ASSERT_TRUE(one.has_nearest);
  EXPECT_LE(nearest_both, one.nearest_m + 1e-6);
  EXPECT_TRUE(one.tracked_nearest.valid);
  EXPECT_FALSE(one.untracked_nearest.valid);
  EXPECT_DOUBLE_EQ(one.tracked_nearest.distance_m, one.nearest_m);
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
  ASSERT_TRUE(r.untracked_nearest.valid);
  EXPECT_FALSE(r.tracked_nearest.valid);
  EXPECT_LT(r.untracked_nearest.distance_m, 1.0);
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
  int cell = 0;  // a cell with a reading
  while (g_frame.depth_mm[static_cast<std::size_t>(pixel_of_cell(cell))] == hal::kNoDepth) ++cell;
  const int px = pixel_of_cell(cell);
  memory::arm_allocation_counter();
  const std::uint64_t before = memory::counted_allocations();
  for (int i = 0; i < 3; ++i) {
    g_frame.depth_mm[static_cast<std::size_t>(px)] ^=
        1;  // a new frame, not a repeat (one pixel, 1 mm)
    g_perception.process(g_frame, arm_, base_from_kinect_);
  }
  const std::uint64_t after = memory::counted_allocations();
  memory::disarm_allocation_counter();
  EXPECT_EQ(after, before);
  EXPECT_TRUE(g_perception.result().skeleton.person_detected);
}

}  // namespace
}  // namespace aca::perception
