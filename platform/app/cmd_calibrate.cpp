// aca calibrate --views FILE --config FILE: the Kinect's pose in the robot base frame from
// depth frames of the arm at known joint angles (platform/calibration/kinect_extrinsics.hpp).
// FILE (TOML) lists the views:
//   [[view]]
//   depth = "d-1500000000.033333-2000000.pgm"   # a fakenect depth frame, relative to FILE
//   q_deg = [0, 10, -10, 0, 0, 0]               # the arm's measured joint angles then
// The config's [camera.mount] is the starting guess (within a few cm / degrees); the result is
// printed as a [camera.mount] block to paste into the config.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "core/kinect_disparity.hpp"
#include "firmware/common/camera_pose.hpp"
#include "hal/freenect/fakenect_recording.hpp"
#include "platform/app/camera_steps.hpp"
#include "platform/app/commands.hpp"
#include "platform/calibration/kinect_extrinsics.hpp"
#include "platform/commission/commissioner.hpp"
#include "platform/config/config_loader.hpp"
#include "platform/config/toml_section.hpp"

namespace aca::app {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

std::string folder_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

// Reads FILE's views; false with "FILE:LINE: KEY: message" (or the frame's problem) in error.
bool load_views(const std::string& path, std::vector<calibration::CalibrationView>& views,
                std::string& error) {
  config::ErrorSink errors(path);
  const toml::table table = config::parse_file(path, errors);
  if (!errors.ok()) {
    error = errors.message();
    return false;
  }
  config::Section root(errors, table, "");
  std::vector<std::uint16_t> raw(640 * 480);
  root.each("view", [&](config::Section& v) {
    std::string depth;
    double q_deg[6] = {};
    v.text("depth", depth, true);
    v.reals("q_deg", q_deg, 6, -360.0, 360.0, true);
    if (!errors.ok()) return;
    const std::string file = depth[0] == '/' ? depth : folder_of(path) + "/" + depth;
    char reason[512];
    if (!hal::read_fakenect_depth(file.c_str(), raw.data(), reason, sizeof(reason))) {
      v.error_at("depth", reason);
      return;
    }
    calibration::CalibrationView view;
    view.depth_mm.resize(raw.size());
    for (std::size_t i = 0; i < raw.size(); ++i)
      view.depth_mm[i] = static_cast<std::uint16_t>(std::lround(raw_to_mm(raw[i])));
    for (int j = 0; j < 6; ++j) view.q_rad[j] = q_deg[j] / kDegPerRad;
    views.push_back(std::move(view));
  });
  root.finish();
  error = errors.message();
  return errors.ok();
}

// The config's [camera.mount] is the starting guess.
calibration::CalibrationResult calibrate(const std::vector<calibration::CalibrationView>& views,
                                         const Config& config) {
  const RobotModel robot(config.robot);
  return calibration::calibrate_kinect_extrinsics(robot, views,
                                                  base_from_kinect(config.camera.mount));
}

}  // namespace

bool kinect_pose_from_views(const std::string& views_path, const Config& config,
                            Eigen::Isometry3d& base_from_kinect, std::string& error) {
  std::vector<calibration::CalibrationView> views;
  if (!load_views(views_path, views, error)) return false;
  const calibration::CalibrationResult r = calibrate(views, config);
  if (!r.ok) {
    error = r.error;
    return false;
  }
  base_from_kinect = r.base_from_kinect;
  return true;
}

const char* const kCalibrateUsage =
    "usage: aca calibrate --views FILE --config FILE\n"
    "       aca calibrate --background --recording DIR --out FILE [--config FILE]\n"
    "  --background: the empty cell's background from a fakenect recording of it (its first\n"
    "  30 frames learned, the rest must show nobody), stored in FILE for camera.background_file\n";

namespace {

// aca calibrate --background: exit 2 on bad input, 1 when the recording is no empty cell.
int store_background(const std::string& recording, const std::string& out,
                     const std::string& config_path) {
  Config config;
  if (!config_path.empty() && !load_config_or_report(config_path, config)) return 2;
  commission::BackgroundSummary s;
  std::string error;
  if (!background_from_recording(recording, config, s, error, out)) {
    std::fprintf(stderr, "aca calibrate: %s\n", error.c_str());
    return s.frames == 0 ? 2 : 1;  // an unreadable recording, or one that is no empty cell
  }
  std::printf("aca calibrate: background of %d frames stored in %s; nobody in the %d after\n",
              s.learning_frames, out.c_str(), s.frames - s.learning_frames);
  return 0;
}

}  // namespace

int cmd_calibrate(int argc, char** argv) {
  std::string views_path, config_path, recording, out;
  bool background = false, bad = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--views") == 0 && i + 1 < argc) {
      views_path = argv[++i];
    } else if (std::strcmp(argv[i], "--config") == 0 && i + 1 < argc) {
      config_path = argv[++i];
    } else if (std::strcmp(argv[i], "--recording") == 0 && i + 1 < argc) {
      recording = argv[++i];
    } else if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
      out = argv[++i];
    } else if (std::strcmp(argv[i], "--background") == 0) {
      background = true;
    } else {
      bad = true;
    }
  }
  if (!bad && background && views_path.empty() && !recording.empty() && !out.empty()) {
    return store_background(recording, out, config_path);
  }
  if (bad || background || views_path.empty() || config_path.empty()) {
    std::fputs(kCalibrateUsage, stderr);
    return 2;
  }
  const config::LoadResult loaded = config::load_config(config_path);
  if (!loaded.config) {
    std::fprintf(stderr, "%s\n", loaded.error.c_str());
    return 2;
  }
  std::vector<calibration::CalibrationView> views;
  std::string error;
  if (!load_views(views_path, views, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 2;
  }
  const calibration::CalibrationResult r = calibrate(views, *loaded.config);
  if (!r.ok) {
    std::fprintf(stderr, "aca calibrate: %s\n", r.error.c_str());
    return 1;
  }
  const CameraMount m = camera_mount(r.base_from_kinect);
  std::printf("aca calibrate: %zu views, %d arm points, %d inliers, rms %.1f mm, %d iterations\n",
              views.size(), r.points, r.inliers, r.rms_m * 1e3, r.iterations);
  std::printf(
      "[camera.mount]\nposition_base_m = [%.4f, %.4f, %.4f]\nrpy_deg = [%.3f, %.3f, %.3f]\n",
      m.position_base_m.x(), m.position_base_m.y(), m.position_base_m.z(), m.roll_rad * kDegPerRad,
      m.pitch_rad * kDegPerRad, m.yaw_rad * kDegPerRad);
  return 0;
}

}  // namespace aca::app
