// People who drop out of the depth view near the arm are held (issue 14, suite run 9).
#include "firmware/perception/hidden_people.hpp"

#include <gtest/gtest.h>

#include <array>

#include "firmware/perception/segmentation.hpp"

namespace aca::perception {
namespace {

constexpr TimeNs kFrameNs = 33'333'333;

// The Kinect frame is the base frame here; one upright capsule 2 m in front of the camera.
class HiddenPeopleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const Capsule link{{0.0, 0.0, 2.0}, {0.0, -1.0, 2.0}, 0.1};
    arm_.set(std::span<const Capsule>(&link, 1), Eigen::Isometry3d::Identity());
    show_everywhere(kFar_mm, kCellBackground, 0);
  }

  // Every cell shows the same thing (the back wall unless a test says otherwise).
  void show_everywhere(std::uint16_t z_mm, std::uint8_t mask, std::uint16_t label) {
    depth_.fill(z_mm);
    mask_.fill(mask);
    labels_.fill(label);
  }
  void show_at(const Eigen::Vector3f& p, std::uint16_t z_mm, std::uint8_t mask,
               std::uint16_t label) {
    const KinectIntrinsics& k = intrinsics_;
    const long col = std::lround((k.fx * p.x() / p.z() + k.cx) / kGridStep);
    const long row = std::lround((k.fy * p.y() / p.z() + k.cy) / kGridStep);
    const auto cell = static_cast<std::size_t>(row * kGridWidth + col);
    depth_[cell] = z_mm;
    mask_[cell] = mask;
    labels_[cell] = label;
  }
  void frame(std::initializer_list<Eigen::Vector3f> seen) {
    const std::array<Eigen::Vector3f, 4> points = [&] {
      std::array<Eigen::Vector3f, 4> a{};
      std::copy(seen.begin(), seen.end(), a.begin());
      return a;
    }();
    now_ += kFrameNs;
    hidden_.update({points.data(), seen.size()}, now_, arm_, view_, config_);
  }

  static constexpr std::uint16_t kFar_mm = 4000;
  // A person's nearest point 0.1 m beside the capsule's surface, and one far from the arm.
  const Eigen::Vector3f near_{0.3f, -0.5f, 2.0f};
  const Eigen::Vector3f far_{1.5f, -0.5f, 2.0f};
  const Eigen::Vector3f occluder_ = near_ * 0.6f;  // on the camera's ray to near_, nearer

  static std::array<std::uint16_t, kGridCells> depth_;
  static std::array<std::uint8_t, kGridCells> mask_;
  static std::array<std::uint16_t, kGridCells> labels_;
  KinectIntrinsics intrinsics_ = kinect_intrinsics();
  GridView view_{depth_, mask_, labels_, intrinsics_};
  HiddenPeopleConfig config_;
  ArmDistance arm_;
  HiddenPeople hidden_;
  TimeNs now_ = 0;
};

std::array<std::uint16_t, kGridCells> HiddenPeopleTest::depth_;
std::array<std::uint8_t, kGridCells> HiddenPeopleTest::mask_;
std::array<std::uint16_t, kGridCells> HiddenPeopleTest::labels_;

TEST_F(HiddenPeopleTest, APersonHiddenBehindAnotherIsHeldWhereHeWasLastSeen) {
  frame({occluder_, near_});
  EXPECT_EQ(hidden_.count(), 0);
  show_at(near_, 1200, kCellForeground, 1);  // the occluder's surface covers his place
  for (int i = 0; i < 30; ++i) frame({occluder_});
  ASSERT_EQ(hidden_.count(), 1);
  EXPECT_TRUE(hidden_.held(0).p_kinect_m.isApprox(near_));
  EXPECT_EQ(hidden_.held(0).last_seen_ns, kFrameNs);  // his hidden time grows from his last frame
}

TEST_F(HiddenPeopleTest, ASurfaceAtTheArmKeepsHimHeld) {
  frame({near_});
  show_at(near_, 2000, kCellRobot, 0);  // he touches the arm: the self-filter's cells
  frame({});
  frame({});
  EXPECT_EQ(hidden_.count(), 1);
  show_everywhere(hal::kNoDepth, kCellBackground, 0);  // no readings around him: unknown
  frame({});
  EXPECT_EQ(hidden_.count(), 1);
}

TEST_F(HiddenPeopleTest, HeIsReleasedWhenANewReadingAppearsWithinHisReach) {
  frame({occluder_, near_});
  show_at(near_, 1200, kCellForeground, 1);
  frame({occluder_});
  frame({occluder_});
  ASSERT_EQ(hidden_.count(), 1);
  frame({occluder_, near_ + Eigen::Vector3f(0.0f, 0.0f, 0.3f)});  // steps out from behind him
  EXPECT_EQ(hidden_.count(), 0);
}

TEST_F(HiddenPeopleTest, AReadingBeyondHisReachDoesNotReleaseHim) {
  frame({occluder_, near_});
  show_at(near_, 1200, kCellForeground, 1);
  frame({occluder_});
  frame({occluder_, far_});  // 1.2 m away two frames later: someone else
  EXPECT_EQ(hidden_.count(), 1);
}

TEST_F(HiddenPeopleTest, HeIsReleasedWhenTheCameraSeesPastHisPlace) {
  frame({occluder_, near_});
  show_at(near_, 1200, kCellForeground, 1);
  frame({occluder_});
  ASSERT_EQ(hidden_.count(), 1);
  show_at(near_, kFar_mm, kCellBackground, 0);  // the occluder stepped aside: only the wall
  frame({occluder_ + Eigen::Vector3f(0.2f, 0.0f, 0.0f)});
  EXPECT_EQ(hidden_.count(), 0);
}

TEST_F(HiddenPeopleTest, AMissingReadingAtHisPixelIsLookedPast) {
  frame({occluder_, near_});
  show_at(near_, hal::kNoDepth, kCellBackground, 0);  // a depth edge's gap; the wall around it
  frame({occluder_});
  EXPECT_EQ(hidden_.count(), 0);
}

TEST_F(HiddenPeopleTest, HeIsReleasedWhenTheBackgroundShowsAtHisDepth) {
  frame({near_});
  show_at(near_, 2000, kCellBackground, 0);  // what stood there was absorbed as scenery
  frame({});
  EXPECT_EQ(hidden_.count(), 0);
}

TEST_F(HiddenPeopleTest, HeIsReleasedWhenAPersonCandidateShowsAtHisPlace) {
  frame({near_, near_ + Eigen::Vector3f(0.0f, 0.5f, 0.0f)});  // his hand and his body
  show_at(near_, 2000, kCellForeground, 1);  // the hand joined the body's component
  frame({near_ + Eigen::Vector3f(0.0f, 0.5f, 0.0f)});
  EXPECT_EQ(hidden_.count(), 0);
}

TEST_F(HiddenPeopleTest, AReadingThatMovesWithinAFramesReachIsNotHeld) {
  frame({near_});
  frame({near_ + Eigen::Vector3f(0.0f, 0.2f, 0.1f)});
  EXPECT_EQ(hidden_.count(), 0);
}

TEST_F(HiddenPeopleTest, APersonWhoVanishesFarFromTheArmIsNotHeld) {
  frame({far_});
  show_at(far_, 1200, kCellForeground, 1);
  frame({});
  EXPECT_EQ(hidden_.count(), 0);
}

TEST_F(HiddenPeopleTest, MoreHiddenThanSlotsKeepsTheNearestToTheArm) {
  show_everywhere(500, kCellForeground, 1);  // something right at the lens hides everyone
  std::array<Eigen::Vector3f, HiddenPeople::kMaxHeld + 1> people{};
  for (std::size_t i = 0; i < people.size(); ++i) {
    people[i] = Eigen::Vector3f(0.15f + 0.1f * static_cast<float>(i), -0.5f, 2.0f);
  }
  hidden_.update({people.data(), people.size()}, now_ += kFrameNs, arm_, view_, config_);
  frame({});
  ASSERT_EQ(hidden_.count(), HiddenPeople::kMaxHeld);
  for (int i = 0; i < hidden_.count(); ++i) {
    EXPECT_LT(hidden_.held(i).p_kinect_m.x(), people.back().x()) << "the farthest gave way";
  }
}

TEST_F(HiddenPeopleTest, ResetForgetsEveryone) {
  frame({near_});
  show_at(near_, 1200, kCellForeground, 1);
  frame({});
  ASSERT_EQ(hidden_.count(), 1);
  hidden_.reset();
  EXPECT_EQ(hidden_.count(), 0);
  frame({});
  EXPECT_EQ(hidden_.count(), 0);
}

}  // namespace
}  // namespace aca::perception
