// The extrinsic calibration on simulated depth with a known answer: the renderer draws the arm
// at known poses from the true camera pose; the calibration starts from a pose that is off by
// centimetres and degrees and must find the true one.
#include "platform/calibration/kinect_extrinsics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>

#include "firmware/common/camera_pose.hpp"
#include "firmware/robot/capsules.hpp"
#include "platform/sim/kinect/fakenect_writer.hpp"
#include "platform/sim/kinect/kinect_renderer.hpp"
#include "tests/support/bad_input_cases.hpp"
#include "tests/support/paths.hpp"

namespace aca::calibration {
namespace {

JointVector pose_deg(double a, double b, double c, double d, double e, double f) {
  constexpr double k = M_PI / 180.0;
  return joint_vector(a * k, b * k, c * k, d * k, e * k, f * k);
}

const std::array<JointVector, 5> kPoses = {
    pose_deg(0, 10, -10, 0, 0, 0), pose_deg(-40, 30, -20, 30, 40, 0),
    pose_deg(35, -20, 40, -30, -30, 0), pose_deg(-70, 45, 10, 0, 60, 0),
    pose_deg(60, 25, -45, 45, 20, 0)};

struct Rendered {
  std::vector<CalibrationView> views;
  Eigen::Isometry3d truth;
};

Rendered render_views(const RobotModel& robot) {
  Rendered out;
  out.truth = base_from_kinect(CameraMount{});
  auto renderer = std::make_unique<sim::KinectRenderer>(
      KinectResolution::k640x480, sim::default_cell_background(), out.truth, 7);
  for (const JointVector& q : kPoses) {
    ArmCapsules capsules;
    const int n = arm_capsules(robot, q, capsules);
    CalibrationView v;
    v.q_rad = q;
    v.depth_mm.resize(640 * 480);
    renderer->render(sim::KinectScene{std::span<const Capsule>(capsules.data(), n), {}},
                     v.depth_mm);
    out.views.push_back(std::move(v));
  }
  return out;
}

double rotation_error_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180.0 / M_PI;
}

TEST(KinectExtrinsics, FindsTheTruePoseFromAnOffStart) {
  const RobotModel robot{RobotConfig{}};
  const Rendered r = render_views(robot);
  Eigen::Isometry3d start = r.truth;
  start.translation() += Eigen::Vector3d(0.06, -0.04, 0.05);
  start.linear() =
      Eigen::AngleAxisd(3.0 * M_PI / 180, Eigen::Vector3d(1, 2, -1).normalized()) * start.linear();
  const CalibrationResult c = calibrate_kinect_extrinsics(robot, r.views, start);
  ASSERT_TRUE(c.ok) << c.error;
  const double t_err = (c.base_from_kinect.translation() - r.truth.translation()).norm();
  const double r_err = rotation_error_deg(c.base_from_kinect, r.truth);
  std::printf(
      "calibration: %d points, %d inliers, rms %.1f mm, %d iterations; error %.1f mm, "
      "%.3f deg (start: 88 mm, 3 deg)\n",
      c.points, c.inliers, c.rms_m * 1e3, c.iterations, t_err * 1e3, r_err);
  EXPECT_LT(t_err, 0.01);
  EXPECT_LT(r_err, 0.3);
  EXPECT_LT(c.rms_m, 0.015);  // the depth noise at 2.5-3 m is about 10-16 mm
}

TEST(KinectExtrinsics, RefusesTooFewViewsOrAnEmptyScene) {
  const RobotModel robot{RobotConfig{}};
  const Rendered r = render_views(robot);
  const std::span<const CalibrationView> one(r.views.data(), 1);
  EXPECT_FALSE(calibrate_kinect_extrinsics(robot, one, r.truth).ok);
  std::vector<CalibrationView> empty(3);
  for (auto& v : empty) v.depth_mm.assign(640 * 480, 0);
  const CalibrationResult c = calibrate_kinect_extrinsics(robot, empty, r.truth);
  EXPECT_FALSE(c.ok);
  EXPECT_NE(c.error.find("too few arm points"), std::string::npos) << c.error;
  std::vector<CalibrationView> wrong_size(2);
  EXPECT_FALSE(calibrate_kinect_extrinsics(robot, wrong_size, r.truth).ok);
}

TEST(KinectExtrinsics, SaysSoWhenTheStartIsFarOff) {
  const RobotModel robot{RobotConfig{}};
  const Rendered r = render_views(robot);
  Eigen::Isometry3d start = r.truth;
  start.translation() += Eigen::Vector3d(1.5, 0.0, 0.0);
  const CalibrationResult c = calibrate_kinect_extrinsics(robot, r.views, start);
  EXPECT_FALSE(c.ok);
  EXPECT_NE(c.error.find("initial pose"), std::string::npos) << c.error;
}

// The command end to end: the views as a fakenect recording plus a views file, the config's
// mount off by centimetres and degrees; the printed mount must be the renderer's.
TEST(CalibrateCommand, PrintsTheMountFromRecordedViews) {
  const RobotModel robot{RobotConfig{}};
  const Rendered r = render_views(robot);
  const std::string dir = test::binary_dir() + "/calibration_views";
  std::ofstream views(test::binary_dir() + "/calibration_views.toml");
  {
    sim::FakenectWriter writer(dir);
    ASSERT_TRUE(writer.ok()) << writer.error();
    auto frame = std::make_unique<hal::DepthFrame>();
    for (std::size_t v = 0; v < r.views.size(); ++v) {
      frame->capture_time = static_cast<TimeNs>(v + 1) * 33'333'333;
      std::copy(r.views[v].depth_mm.begin(), r.views[v].depth_mm.end(), frame->depth_mm.begin());
      ASSERT_TRUE(writer.write(*frame)) << writer.error();
      views << "[[view]]\ndepth = \"calibration_views/"
            << sim::FakenectWriter::file_name(frame->capture_time,
                                              sim::FakenectWriter::kDefaultStartTimeS)
            << "\"\nq_deg = [";
      for (int j = 0; j < 6; ++j) views << (j ? ", " : "") << kPoses[v][j] * 180.0 / M_PI;
      views << "]\n";
    }
  }
  views.close();
  const std::string config = test::binary_dir() + "/calibration_config.toml";
  std::ofstream(config) << "[camera.mount]\nposition_base_m = [2.15, 1.57, 1.64]\n"
                           "rpy_deg = [1.0, 22.0, -141.0]\n";
  const std::string printed = test::binary_dir() + "/calibration_out.txt";
  std::string err;
  ASSERT_EQ(
      test::run_command("(" + test::aca_binary() + " calibrate --views " + test::binary_dir() +
                            "/calibration_views.toml --config " + config + " > " + printed + ")",
                        &err),
      0)
      << err;
  std::ifstream in(printed);
  const std::string out((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  double x = 0, y = 0, z = 0, roll = 0, pitch = 0, yaw = 0;
  const auto pos = out.find("position_base_m = [");
  const auto rpy = out.find("rpy_deg = [");
  ASSERT_NE(pos, std::string::npos) << out;
  ASSERT_NE(rpy, std::string::npos) << out;
  ASSERT_EQ(std::sscanf(out.c_str() + pos, "position_base_m = [%lf, %lf, %lf]", &x, &y, &z), 3);
  ASSERT_EQ(std::sscanf(out.c_str() + rpy, "rpy_deg = [%lf, %lf, %lf]", &roll, &pitch, &yaw), 3);
  const CameraMount truth;
  EXPECT_LT((Eigen::Vector3d(x, y, z) - truth.position_base_m).norm(), 0.01) << out;
  EXPECT_NEAR(roll, truth.roll_rad * 180 / M_PI, 0.3) << out;
  EXPECT_NEAR(pitch, truth.pitch_rad * 180 / M_PI, 0.3) << out;
  EXPECT_NEAR(yaw, truth.yaw_rad * 180 / M_PI, 0.3) << out;
}

TEST(CalibrateCommand, BadViewsFileExitsTwoAtItsLine) {
  const std::string views = test::binary_dir() + "/calibration_bad_views.toml";
  std::ofstream(views) << "[[view]]\ndepth = \"no-such-frame.pgm\"\nq_deg = [0, 0, 0, 0, 0, 0]\n";
  std::string err;
  EXPECT_EQ(test::run_command(test::aca_binary() + " calibrate --views " + views + " --config " +
                                  test::source_dir() + "/config/sim.toml",
                              &err),
            2);
  EXPECT_NE(err.find(views + ":2: view[0].depth"), std::string::npos) << err;
  EXPECT_NE(err.find("cannot open"), std::string::npos) << err;
}

TEST(CameraMount, InverseOfBaseFromKinect) {
  CameraMount m;
  m.position_base_m = Eigen::Vector3d(1.0, -2.0, 1.5);
  m.roll_rad = 0.1;
  m.pitch_rad = 0.4;
  m.yaw_rad = -2.0;
  const CameraMount back = camera_mount(base_from_kinect(m));
  EXPECT_LT((back.position_base_m - m.position_base_m).norm(), 1e-12);
  EXPECT_NEAR(back.roll_rad, m.roll_rad, 1e-12);
  EXPECT_NEAR(back.pitch_rad, m.pitch_rad, 1e-12);
  EXPECT_NEAR(back.yaw_rad, m.yaw_rad, 1e-12);
}

}  // namespace
}  // namespace aca::calibration
