// aca perceive: the real depth path on a fakenect recording. Plays DIR through libfreenect's
// fakenect replay (re-executing itself with LD_LIBRARY_PATH and FAKENECT_PATH set when it is not
// already running on fakenect), runs perception on every frame and writes per frame: index,
// person_detected, the 15 joints (Kinect frame, m) with confidences, nearest_point_m (null: no
// arm given, or no person), people (person candidates found: every person-sized piece, tracked
// or not) and time_us (perception's compute time).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "core/kinect_disparity.hpp"
#include "firmware/control/perception_setup.hpp"
#include "firmware/perception/perception.hpp"
#include "hal/freenect/fakenect_recording.hpp"
#include "hal/freenect/freenect_camera.hpp"
#include "hal/posix/monotonic_clock.hpp"
#include "platform/app/args.hpp"
#include "platform/app/camera_steps.hpp"
#include "platform/app/commands.hpp"
#include "platform/app/tool_scripts.hpp"
#include "platform/calibration/background_file.hpp"
#include "platform/storage/control_storage.hpp"

namespace aca::app {
namespace {

constexpr const char* kUsage =
    "usage: aca perceive --recording DIR [--config FILE] [--json OUT] [--png DIR]\n"
    "                    [--png-every N] [--learn-frames N]\n"
    "  --config: perception set up as the cell's boot sets it (its camera mount and fence);\n"
    "  without, the camera's frame is the base and perception's defaults apply\n";
// Debian's fakenect replay library, in the target architecture's libdir (pkg-config libfreenect).
constexpr const char* kFakenectLibDir = ACA_FAKENECT_DIR;
constexpr double kGiveUpStalledS = 3.0;  // a recording that stops without ending

struct FrameRecord {
  std::uint32_t index = 0;
  perception::PerceptionResult result;
  double time_us = 0.0;
};

// Runs this command again on fakenect: the dynamic loader picks the library at start-up.
int reexec_on_fakenect(int argc, char** argv, const std::string& recording) {
  setenv("LD_LIBRARY_PATH", kFakenectLibDir, 1);
  setenv("FAKENECT_PATH", recording.c_str(), 1);
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  std::vector<char*> args;
  args.push_back(const_cast<char*>(self.c_str()));
  for (int i = 0; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  execv(self.c_str(), args.data());
  std::perror("aca perceive: exec");
  return 1;
}

void write_joints(std::FILE* out, const SkeletonMeasurement& s) {
  std::fprintf(out, "{");
  for (int j = 0; j < kJointCount; ++j) {
    const Eigen::Vector3d& p = s.joint_kinect_m[j];
    std::fprintf(out, "%s\"%s\": {\"p_kinect_m\": [%.4f, %.4f, %.4f], \"confidence\": %.2f}",
                 j == 0 ? "" : ", ", kJointName[j], p.x(), p.y(), p.z(), s.confidence[j]);
  }
  std::fprintf(out, "}");
}

bool write_json(const std::string& path, const std::vector<FrameRecord>& frames) {
  std::FILE* out = std::fopen(path.c_str(), "w");
  if (out == nullptr) return false;
  std::fprintf(out, "{\"frames\": [\n");
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const FrameRecord& f = frames[i];
    const perception::PerceptionResult& r = f.result;
    std::fprintf(out, "  {\"index\": %u, \"learning\": %s, \"person_detected\": %s, ", f.index,
                 r.verdict == perception::FrameVerdict::kLearning ? "true" : "false",
                 r.skeleton.person_detected ? "true" : "false");
    std::fprintf(out, "\"people\": %d, \"verdict\": \"%s\", \"joints\": ", r.candidates,
                 perception::to_string(r.verdict));
    if (r.skeleton.person_detected) {
      write_joints(out, r.skeleton);
    } else {
      std::fprintf(out, "null");
    }
    if (r.has_nearest) {
      std::fprintf(out, ", \"nearest_point_m\": %.4f", r.nearest_m);
    } else {
      std::fprintf(out, ", \"nearest_point_m\": null");
    }
    std::fprintf(out, ", \"time_us\": %.1f}%s\n", f.time_us, i + 1 < frames.size() ? "," : "");
  }
  std::fprintf(out, "]}\n");
  return std::fclose(out) == 0;
}

// 16-bit PGM (big-endian, as the format says) of the depth in mm, for the PNG tool.
bool write_depth_pgm(const std::string& path, const hal::DepthFrame& frame) {
  std::FILE* out = std::fopen(path.c_str(), "wb");
  if (out == nullptr) return false;
  std::fprintf(out, "P5 %d %d 65535\n", hal::kDepthWidth, hal::kDepthHeight);
  std::vector<unsigned char> bytes(2 * hal::kDepthPixels);
  for (int i = 0; i < hal::kDepthPixels; ++i) {
    bytes[2 * i] = static_cast<unsigned char>(frame.depth_mm[i] >> 8);
    bytes[2 * i + 1] = static_cast<unsigned char>(frame.depth_mm[i] & 0xff);
  }
  std::fwrite(bytes.data(), 1, bytes.size(), out);
  return std::fclose(out) == 0;
}

void print_summary(const std::vector<FrameRecord>& frames) {
  int learning = 0, detected = 0;
  std::vector<double> times;
  for (const FrameRecord& f : frames) {
    if (f.result.verdict == perception::FrameVerdict::kLearning) ++learning;
    if (f.result.skeleton.person_detected) ++detected;
    if (f.result.verdict == perception::FrameVerdict::kProcessed) times.push_back(f.time_us);
  }
  std::sort(times.begin(), times.end());
  std::printf("aca perceive: %zu frames (%d learning the background), person in %d\n",
              frames.size(), learning, detected);
  if (!times.empty()) {
    std::printf("  perception time per frame: median %.0f us, max %.0f us\n",
                times[times.size() / 2], times.back());
  }
}

// The depth entries of a recording's INDEX.txt ("d-TIME-....pgm"), in order.
std::vector<std::string> depth_files(const std::string& recording) {
  std::vector<std::string> files;
  std::ifstream index(recording + "/INDEX.txt");
  for (std::string line; std::getline(index, line);) {
    if (!line.empty() && line[0] == 'd') files.push_back(recording + "/" + line);
  }
  return files;
}

}  // namespace

// The frames are read from the files, not through libfreenect's replay: the same perception on
// the same frames, without fakenect's real-time pacing.
bool background_from_recording(const std::string& recording, const Config& config,
                               commission::BackgroundSummary& summary, std::string& error,
                               const std::string& out_file) {
  char reason[512] = {};
  if (!hal::validate_fakenect_recording(recording.c_str(), reason, sizeof(reason))) {
    error = reason;
    return false;
  }
  perception::Perception& perceiver = platform::control_storage().perception;
  // The cell's own configuration (its fence decides what may be learned), as the loop's boot.
  perceiver.configure(perception_config(config, base_from_kinect(config.camera.mount)));
  static hal::DepthFrame frame;  // 600 kB: not on the stack
  std::vector<std::uint16_t> raw(hal::kDepthPixels);
  summary = {};
  for (const std::string& file : depth_files(recording)) {
    if (!hal::read_fakenect_depth(file.c_str(), raw.data(), reason, sizeof(reason))) {
      error = reason;
      return false;
    }
    for (int i = 0; i < hal::kDepthPixels; ++i)
      frame.depth_mm[static_cast<std::size_t>(i)] =
          static_cast<std::uint16_t>(std::lround(raw_to_mm(raw[static_cast<std::size_t>(i)])));
    ++frame.sequence;
    const perception::PerceptionResult& r =
        perceiver.process(frame, {}, base_from_kinect(config.camera.mount));
    ++summary.frames;
    if (r.verdict == perception::FrameVerdict::kLearning) ++summary.learning_frames;
    if (r.verdict == perception::FrameVerdict::kNoReadings) ++summary.no_reading_frames;
    if (r.skeleton.person_detected) ++summary.person_frames;
  }
  if (out_file.empty()) return true;
  if (!commission::empty_cell_confirmed(summary)) {
    error = "not stored: the recording does not show the empty cell (" +
            std::to_string(summary.frames) + " frames, " + std::to_string(summary.learning_frames) +
            " learning, a person in " + std::to_string(summary.person_frames) +
            ", no readings in " + std::to_string(summary.no_reading_frames) + ")";
    return false;
  }
  static perception::StoredBackground stored;  // 0.75 MB: not on the stack
  perceiver.background().save(stored);
  return calibration::write_background_file(out_file, stored, error);
}

const char* const kPerceiveUsage = kUsage;

int cmd_perceive(int argc, char** argv) {
  Args args(argc, argv, {"recording", "config", "json", "png", "png-every", "learn-frames"});
  std::uint64_t png_every = 30, learn_frames = 30;
  if (args.has("png-every")) args.get_u64("png-every", png_every, 1, 1'000'000);
  if (args.has("learn-frames"))
    args.get_u64("learn-frames", learn_frames, 1, perception::kMaxLearnFrames);
  if (args.ok() && !args.has("recording")) {
    std::fprintf(stderr, "aca perceive: --recording is required\n%s", kUsage);
    return 2;
  }
  if (!args.ok() || png_every == 0) {
    std::fprintf(stderr, "aca perceive: %s\n%s", args.error().c_str(), kUsage);
    return 2;
  }
  const std::string recording = args.get("recording");
  char error[256] = {};
  if (!hal::validate_fakenect_recording(recording.c_str(), error, sizeof(error))) {
    std::fprintf(stderr, "aca perceive: %s\n", error);
    return 2;
  }
  if (!hal::running_fakenect()) return reexec_on_fakenect(argc, argv, recording);

  const std::string png_dir = args.get("png");
  if (!png_dir.empty()) std::filesystem::create_directories(png_dir);
  std::string json_path = args.get("json");
  if (json_path.empty() && !png_dir.empty()) json_path = png_dir + "/perceive.json";

  Config cell;
  if (args.has("config") && !load_config_or_report(args.get("config"), cell)) return 2;
  const Eigen::Isometry3d camera_to_base =
      args.has("config") ? base_from_kinect(cell.camera.mount) : Eigen::Isometry3d::Identity();
  perception::PerceptionConfig config =
      args.has("config") ? perception_config(cell, camera_to_base) : perception::PerceptionConfig{};
  config.learn_frames = static_cast<int>(learn_frames);
  perception::Perception& perceiver = platform::control_storage().perception;
  perceiver.configure(config);
  hal::MonotonicClock clock;
  hal::FreenectCamera camera(clock);
  if (!camera.open({})) {
    std::fprintf(stderr, "aca perceive: %s\n", camera.error());
    return 1;
  }
  std::vector<FrameRecord> frames;
  frames.reserve(1024);
  std::uint32_t last_sequence = 0, missed = 0;
  auto last_new = std::chrono::steady_clock::now();
  while (true) {
    const hal::DepthFrame* frame = camera.latest();
    if (frame != nullptr && frame->sequence != last_sequence) {
      missed += frame->sequence - last_sequence - 1;
      last_sequence = frame->sequence;
      last_new = std::chrono::steady_clock::now();
      const auto t0 = std::chrono::steady_clock::now();
      const perception::PerceptionResult& r = perceiver.process(*frame, {}, camera_to_base);
      const auto t1 = std::chrono::steady_clock::now();
      FrameRecord record{frame->sequence - 1, r,
                         std::chrono::duration<double, std::micro>(t1 - t0).count()};
      frames.push_back(record);
      if (!png_dir.empty() && record.index % png_every == 0) {
        char name[64];
        std::snprintf(name, sizeof(name), "/frame_%03u_depth.pgm", record.index);
        write_depth_pgm(png_dir + name, *frame);
      }
      continue;
    }
    const hal::CameraStatus status = camera.status();
    if (status == hal::CameraStatus::kNoDevice) break;  // the recording ended
    const double silent =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - last_new).count();
    if (status == hal::CameraStatus::kStalled && silent > kGiveUpStalledS) {
      std::fprintf(stderr, "aca perceive: the stream stalled for %.0f s\n", silent);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  camera.close();
  print_summary(frames);
  if (missed > 0) std::printf("  %u frames missed (perception slower than the stream)\n", missed);
  if (!json_path.empty() && !write_json(json_path, frames)) {
    std::fprintf(stderr, "aca perceive: cannot write %s\n", json_path.c_str());
    return 1;
  }
  if (!png_dir.empty()) {
    if (!run_tool_script("perceive", "perception_png.py",
                         "--json " + json_path + " --dir " + png_dir)) {
      return 1;
    }
  }
  return frames.empty() ? 1 : 0;
}

}  // namespace aca::app
