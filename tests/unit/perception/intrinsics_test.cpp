#include <gtest/gtest.h>

#include "firmware/perception/depth_intrinsics.hpp"
#include "platform/sim/kinect/intrinsics.hpp"

namespace aca::perception {
namespace {

TEST(DepthIntrinsics, FirmwareCopyMatchesTheSimulatedRenderer) {
  const DepthIntrinsics k = kinect_depth_intrinsics();
  const sim::KinectIntrinsics s = sim::kinect_intrinsics(sim::KinectResolution::k640x480);
  EXPECT_EQ(k.width, s.width);
  EXPECT_EQ(k.height, s.height);
  EXPECT_DOUBLE_EQ(k.fx, s.fx);
  EXPECT_DOUBLE_EQ(k.fy, s.fy);
  EXPECT_DOUBLE_EQ(k.cx, s.cx);
  EXPECT_DOUBLE_EQ(k.cy, s.cy);
  EXPECT_NEAR(k.fx, 589.4, 0.1);
  EXPECT_NEAR(k.fy, 609.3, 0.1);
}

}  // namespace
}  // namespace aca::perception
