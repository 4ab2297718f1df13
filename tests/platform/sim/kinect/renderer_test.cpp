// Geometry, frustum, range limits, edge dropout and determinism of the Kinect renderer.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "tests/platform/sim/kinect/kinect_test_scenes.hpp"

namespace aca::sim {
namespace {

using test::make_renderer;
using test::sphere_at_kinect;
using test::wall_at;

std::vector<std::uint16_t> render(KinectRenderer& r, const KinectScene& scene) {
  std::vector<std::uint16_t> out(r.pixel_count(), 0xFFFF);
  r.render(scene, out);
  return out;
}

int count_readings_near(const std::vector<std::uint16_t>& img, double mm, double tol_mm) {
  int n = 0;
  for (std::uint16_t v : img) n += (v != 0 && std::fabs(v - mm) < tol_mm) ? 1 : 0;
  return n;
}

TEST(KinectIntrinsics, FocalLengthsGiveTheFieldOfView) {
  for (auto res : {KinectResolution::k640x480, KinectResolution::k320x240}) {
    const KinectIntrinsics k = kinect_intrinsics(res);
    EXPECT_NEAR(2.0 * std::atan(0.5 * k.width / k.fx) * 180.0 / M_PI, 57.0, 1e-9);
    EXPECT_NEAR(2.0 * std::atan(0.5 * k.height / k.fy) * 180.0 / M_PI, 43.0, 1e-9);
  }
  EXPECT_NEAR(kinect_intrinsics(KinectResolution::k640x480).fx, 589.37, 0.01);
}

// A 2 cm ball at 2 m just inside each edge of the 57 x 43 degree frustum is seen; just outside
// (its nearest point 0.3 degrees beyond the edge) it is not.
TEST(KinectRenderer, ObjectJustInsideTheFrustumIsSeenJustOutsideIsNot) {
  auto r = make_renderer(wall_at(0.0));
  const double z = 2.0;
  const double radius = 0.02;
  const double ball_half_angle = std::asin(radius / z);
  struct Case {
    double half_fov_rad;
    bool horizontal;
  };
  for (const Case& c : {Case{0.5 * kKinectHfovRad, true}, Case{0.5 * kKinectVfovRad, false}}) {
    for (double sign : {-1.0, 1.0}) {
      for (bool inside : {true, false}) {
        const double margin = ball_half_angle + 0.3 * M_PI / 180.0;
        const double angle = c.half_fov_rad + (inside ? -margin : margin);
        const double lateral = sign * z * std::tan(angle);
        const Capsule ball = c.horizontal ? sphere_at_kinect(lateral, 0.0, z, radius)
                                          : sphere_at_kinect(0.0, lateral, z, radius);
        const auto img = render(*r, KinectScene{{&ball, 1}, {}});
        const int seen = count_readings_near(img, z * 1000.0, 100.0);
        if (inside) {
          EXPECT_GT(seen, 20) << "horizontal=" << c.horizontal << " sign=" << sign;
        } else {
          EXPECT_EQ(seen, 0) << "horizontal=" << c.horizontal << " sign=" << sign;
        }
      }
    }
  }
}

TEST(KinectRenderer, ReadingsOnlyBetween0p8And4m) {
  struct Case {
    double wall_m;
    bool readings;
  };
  for (const Case& c : {Case{0.79, false}, Case{0.81, true}, Case{3.99, true}, Case{4.01, false}}) {
    auto r = make_renderer(wall_at(c.wall_m));
    const auto img = render(*r, KinectScene{});
    const int valid = count_readings_near(img, c.wall_m * 1000.0, 200.0);
    EXPECT_EQ(valid, c.readings ? r->pixel_count() : 0) << "wall at " << c.wall_m;
    if (!c.readings) {
      for (std::uint16_t v : img) ASSERT_EQ(v, hal::kNoDepth);
    }
  }
}

// A primitive nearer than 0.8 m still hides what is behind it: no reading there.
TEST(KinectRenderer, TooNearObjectOccludesWithoutReading) {
  auto r = make_renderer(wall_at(2.0));
  const Capsule ball = sphere_at_kinect(0.0, 0.0, 0.6, 0.1);
  const auto img = render(*r, KinectScene{{&ball, 1}, {}});
  const int centre = 240 * 640 + 320;
  EXPECT_NEAR(r->true_depth_m(320, 240), 0.5, 1e-4);
  EXPECT_EQ(img[centre], hal::kNoDepth);
  EXPECT_NE(img[10], hal::kNoDepth);  // the wall in the corner
}

TEST(KinectRenderer, CapsuleAndFlatCylinderGeometry) {
  auto r = make_renderer(wall_at(0.0));
  // Broadside capsule along Kinect x at 2 m: the centre pixel sees its front at 2 m - radius.
  const Capsule capsule{test::base_point(-0.3, 0.0, 2.0), test::base_point(0.3, 0.0, 2.0), 0.1};
  (void)render(*r, KinectScene{{&capsule, 1}, {}});
  EXPECT_NEAR(r->true_depth_m(320, 240), 1.9, 1e-4);
  EXPECT_NEAR(r->true_depth_m(320, 239), 1.9, 2e-3);
  // Its round end: the pixel straight at the end's centre (x = 0.3 + 0.05) is on the sphere.
  const double u_end = r->intrinsics().fx * 0.35 / 2.0 + r->intrinsics().cx;
  const int col = static_cast<int>(std::lround(u_end));
  const double x = (col - r->intrinsics().cx) / r->intrinsics().fx;
  const Eigen::Vector3d dir =
      Eigen::Vector3d(x, (240 - r->intrinsics().cy) / r->intrinsics().fy, 1);
  const Eigen::Vector3d c(0.3, 0.0, 2.0);  // ray-sphere by hand
  const double b = dir.dot(c);
  const double t =
      (b - std::sqrt(b * b - dir.squaredNorm() * (c.squaredNorm() - 0.01))) / dir.squaredNorm();
  EXPECT_NEAR(r->true_depth_m(col, 240), t, 1e-4);

  // A cylinder pointing at the camera shows its flat cap: the centre is at the cap's depth, and a
  // pixel at half the radius is at the same depth (a capsule would curve away).
  const Cylinder cylinder{test::base_point(0.0, 0.0, 1.5), test::base_point(0.0, 0.0, 2.5), 0.2};
  (void)render(*r, KinectScene{{}, {&cylinder, 1}});
  EXPECT_NEAR(r->true_depth_m(320, 240), 1.5, 1e-4);
  const int half_r_col = 320 + static_cast<int>(r->intrinsics().fx * 0.1 / 1.5);
  EXPECT_NEAR(r->true_depth_m(half_r_col, 240), 1.5, 1e-4);
  // Seen broadside it is as a capsule's body: 2 m - radius at the centre.
  const Cylinder side{test::base_point(-0.3, 0.0, 2.0), test::base_point(0.3, 0.0, 2.0), 0.1};
  (void)render(*r, KinectScene{{}, {&side, 1}});
  EXPECT_NEAR(r->true_depth_m(320, 240), 1.9, 1e-4);
  // ...and no round end: just past the end the wall-less background shows.
  const int past_end = 320 + static_cast<int>(r->intrinsics().fx * 0.33 / 1.9) + 1;
  EXPECT_GT(r->true_depth_m(past_end, 240), 100.0f);
}

// A ball at 1.5 m before a wall at 3 m: the pixels on both sides of its silhouette lose their
// readings, those a few pixels away keep them; a bare wall has no dropout at all.
TEST(KinectRenderer, SilhouetteEdgesLoseTheirReadings) {
  auto r = make_renderer(wall_at(3.0));
  const auto bare = render(*r, KinectScene{});
  for (std::uint16_t v : bare) ASSERT_NE(v, hal::kNoDepth);

  const Capsule ball = sphere_at_kinect(0.0, 0.0, 1.5, 0.3);
  const auto img = render(*r, KinectScene{{&ball, 1}, {}});
  const int row = 240;
  int edge_col = -1;  // first column (from the centre going right) that sees the wall
  for (int col = 320; col < 640; ++col) {
    if (r->true_depth_m(col, row) > 2.5f) {
      edge_col = col;
      break;
    }
  }
  ASSERT_GT(edge_col, 330);
  EXPECT_EQ(img[row * 640 + edge_col - 1], hal::kNoDepth);
  EXPECT_EQ(img[row * 640 + edge_col], hal::kNoDepth);
  EXPECT_NEAR(img[row * 640 + edge_col - 4], 1500.0 + 300.0 * 0.0, 400.0);
  EXPECT_NEAR(img[row * 640 + edge_col + 3], 3000.0, 100.0);
  int dropped = 0;
  for (std::uint16_t v : img) dropped += v == hal::kNoDepth ? 1 : 0;
  // The outline of a ~240 px wide disc: a couple of pixels thick, not a filled region.
  EXPECT_GT(dropped, 2 * 600);
  EXPECT_LT(dropped, 4 * 800);
}

TEST(KinectRenderer, SameSeedSameBytesDifferentSeedDifferentBytes) {
  const KinectBackground bg = default_cell_background();
  const Eigen::Isometry3d pose = base_from_kinect(CameraMount{});
  auto a = std::make_unique<KinectRenderer>(KinectResolution::k640x480, bg, pose, 42);
  auto b = std::make_unique<KinectRenderer>(KinectResolution::k640x480, bg, pose, 42);
  auto c = std::make_unique<KinectRenderer>(KinectResolution::k640x480, bg, pose, 43);
  const Capsule link{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 0.8), 0.1};
  const Cylinder leg{Eigen::Vector3d(1, -0.5, 0), Eigen::Vector3d(1, -0.5, 0.9), 0.08};
  const KinectScene scene{{&link, 1}, {&leg, 1}};
  for (int frame = 0; frame < 3; ++frame) {
    const auto fa = render(*a, scene);
    const auto fb = render(*b, scene);
    const auto fc = render(*c, scene);
    EXPECT_EQ(0, std::memcmp(fa.data(), fb.data(), fa.size() * 2)) << "frame " << frame;
    EXPECT_NE(0, std::memcmp(fa.data(), fc.data(), fa.size() * 2)) << "frame " << frame;
  }
  // Successive frames of one renderer get fresh noise.
  EXPECT_NE(render(*a, scene), render(*a, scene));
}

// The default cell from the paper's mounting point shows the floor, the walls, the table and
// the primitives, so perception has something to separate.
TEST(KinectRenderer, DefaultCellShowsBackgroundAndPrimitives) {
  auto r = std::make_unique<KinectRenderer>(KinectResolution::k640x480, default_cell_background(),
                                            base_from_kinect(CameraMount{}), 7);
  const auto empty = render(*r, KinectScene{});
  int valid = 0;
  for (std::uint16_t v : empty) valid += v != 0 ? 1 : 0;
  EXPECT_GT(valid, r->pixel_count() / 2);
  // The robot base column at the origin (about 2.7 m away) lands near the image centre.
  const Capsule link{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 1.2), 0.15};
  const auto img = render(*r, KinectScene{{&link, 1}, {}});
  const double distance_mm =
      (Eigen::Vector3d(0, 0, 0.8) - CameraMount{}.position_base_m).norm() * 1000;
  EXPECT_GT(count_readings_near(img, distance_mm, 300.0), 1000);
}

TEST(KinectRenderer, QvgaMatchesVgaGeometry) {
  auto vga = make_renderer(wall_at(0.0), 1, KinectResolution::k640x480);
  auto qvga = make_renderer(wall_at(0.0), 1, KinectResolution::k320x240);
  const Capsule ball = sphere_at_kinect(0.4, -0.2, 2.0, 0.15);
  const auto a = render(*vga, KinectScene{{&ball, 1}, {}});
  const auto b = render(*qvga, KinectScene{{&ball, 1}, {}});
  int seen_vga = 0;
  int seen_qvga = 0;
  for (std::uint16_t v : a) seen_vga += v != 0 ? 1 : 0;
  for (std::uint16_t v : b) seen_qvga += v != 0 ? 1 : 0;
  ASSERT_EQ(b.size(), 320u * 240u);
  EXPECT_NEAR(static_cast<double>(seen_qvga) * 4.0, seen_vga, 0.1 * seen_vga);
}

}  // namespace
}  // namespace aca::sim
