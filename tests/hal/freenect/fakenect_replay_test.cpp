// The backend through the real libfreenect API, replaying recordings with Debian's fakenect.
// fakenect's state is process-global (it never rewinds), so every scenario runs in a fresh copy
// of this test binary started with LD_LIBRARY_PATH pointing at fakenect; the parent checks its
// exit status (a gtest failure in the child, or a hang caught by timeout(1)) and its output.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "core/kinect_disparity.hpp"
#include "hal/freenect/freenect_camera.hpp"
#include "hal/posix/monotonic_clock.hpp"
#include "tests/support/command_output.hpp"
#include "tests/support/paths.hpp"

namespace aca::hal {
namespace {

namespace fs = std::filesystem;
using RawFrame = std::vector<std::uint16_t>;

constexpr const char* kFakenectLib = ACA_FAKENECT_DIR;  // pkg-config libfreenect libdir
constexpr const char* kChildTest =
    "--gtest_filter=FakenectChild.DISABLED_Scenario --gtest_also_run_disabled_tests";

std::string walkin_dir() {
  return test::shared_dir() + "/data/kinect/openiss-walkin";
}

using ChildResult = test::CommandOutput;

ChildResult run_child(const std::string& scenario, const std::string& recording) {
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  return test::run_with_output(std::string("env LD_LIBRARY_PATH=") + kFakenectLib +
                               " FAKENECT_PATH='" + recording + "' ACA_FAKENECT_CHILD=" + scenario +
                               " timeout 30 " + self + " " + kChildTest);
}

// A fakenect recording: frames with their recorded times (s), optionally damaging one file.
class TempRecording {
 public:
  explicit TempRecording(const std::string& name)
      : dir_(fs::temp_directory_path() /
             ("aca_fakenect_" + name + "_" + std::to_string(getpid()))) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~TempRecording() { fs::remove_all(dir_); }
  void add(const RawFrame& raw, double time_s, std::size_t keep_bytes = SIZE_MAX,
           const char* header = "P5 640 480 65535\n") {
    char name[64];
    std::snprintf(name, sizeof(name), "d-%.6f-%u.pgm", 1000.0 + time_s, ++count_);
    std::string bytes = header;
    bytes.append(reinterpret_cast<const char*>(raw.data()), raw.size() * 2);
    std::ofstream(dir_ / name, std::ios::binary)
        .write(bytes.data(), std::min(keep_bytes, bytes.size()));
    std::ofstream(dir_ / "INDEX.txt", std::ios::app) << name << "\n";
  }
  std::string path() const { return dir_.string(); }

 private:
  fs::path dir_;
  unsigned count_ = 0;
};

RawFrame constant_frame(std::uint16_t raw) {
  return RawFrame(kDepthPixels, raw);
}

RawFrame read_first_walkin_frame() {
  std::ifstream index(walkin_dir() + "/INDEX.txt");
  std::string name;
  std::getline(index, name);
  std::ifstream file(walkin_dir() + "/" + name, std::ios::binary);
  std::string header;
  std::getline(file, header);
  RawFrame raw(kDepthPixels);
  file.read(reinterpret_cast<char*>(raw.data()), kDepthPixels * 2);
  return raw;
}

void expect_child_ok(const ChildResult& child) {
  EXPECT_EQ(child.exit_code, 0) << child.output;
  EXPECT_NE(child.output.find("[  PASSED  ] 1 test"), std::string::npos) << child.output;
}

// --- parent side -------------------------------------------------------------------------------

TEST(FakenectReplay, StreamsTheWalkinRecordingInMillimetres) {
  ASSERT_TRUE(fs::exists(walkin_dir() + "/INDEX.txt")) << walkin_dir();
  expect_child_ok(run_child("walkin", walkin_dir()));
}

TEST(FakenectReplay, RecordingThatEndsReportsNoDevice) {
  TempRecording recording("ends");
  for (int i = 0; i < 3; ++i) recording.add(constant_frame(600), i / 30.0);
  expect_child_ok(run_child("ends", recording.path()));
}

TEST(FakenectReplay, CameraThatStopsIsStalledThenStreamsAgain) {
  TempRecording recording("stall");
  recording.add(constant_frame(600), 0.0);
  recording.add(constant_frame(600), 1.0 / 30.0);
  recording.add(constant_frame(700), 1.0);  // a 0.97 s gap: no frame for > stall timeout
  expect_child_ok(run_child("stall", recording.path()));
}

TEST(FakenectReplay, EveryReadingMissingGivesAllNoDepth) {
  TempRecording recording("missing");
  recording.add(constant_frame(kRawNoReading), 0.0);
  recording.add(constant_frame(1500), 1.0 / 30.0);  // out of the model's range: no reading either
  expect_child_ok(run_child("all_missing", recording.path()));
}

void expect_refused(const std::string& recording, const std::string& reason) {
  const ChildResult child = run_child("refused", recording);
  expect_child_ok(child);
  EXPECT_NE(child.output.find(reason), std::string::npos) << child.output;
}

TEST(FakenectReplay, RecordingDirThatDoesNotExistIsNoDevice) {
  expect_refused("/nonexistent/aca/recording", "INDEX.txt:0: (file): cannot open");
}

TEST(FakenectReplay, TruncatedFrameIsNoDevice) {
  TempRecording recording("truncated");
  recording.add(constant_frame(600), 0.0);
  recording.add(constant_frame(600), 1.0 / 30.0, 17 + 1000);
  expect_refused(recording.path(), "truncated (1000 of 614400 bytes)");
}

TEST(FakenectReplay, MalformedHeaderIsNoDevice) {
  TempRecording recording("malformed");
  recording.add(constant_frame(600), 0.0, SIZE_MAX, "P5 640 480 65535");  // no newline
  expect_refused(recording.path(), "not a 640x480 P5 PGM");
}

TEST(FakenectReplay, ListedFileThatIsMissingIsNoDevice) {
  TempRecording recording("missing_file");
  recording.add(constant_frame(600), 0.0);
  std::ofstream(recording.path() + "/INDEX.txt", std::ios::app) << "d-1001.0-9.pgm\n";
  expect_refused(recording.path(), "d-1001.0-9.pgm: cannot open");
}

TEST(FreenectCamera, WithoutAKinectOpenFailsAtOnce) {
  if (std::getenv("ACA_FAKENECT_CHILD") != nullptr) GTEST_SKIP();
  MonotonicClock clock;
  FreenectCamera camera(clock);
  const auto start = std::chrono::steady_clock::now();
  // This machine has no Kinect; with the real library open must fail, not hang.
  const bool opened = camera.open({});
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  if (opened) GTEST_SKIP() << "a Kinect is attached";
  EXPECT_EQ(camera.status(), CameraStatus::kNoDevice);
  EXPECT_EQ(camera.latest(), nullptr);
  EXPECT_STRNE(camera.error(), "");
}

// --- child side: runs only inside run_child ----------------------------------------------------

using Clock = std::chrono::steady_clock;

// Polls latest() every millisecond until pred() or the deadline; returns pred().
template <typename Pred>
bool poll_until(Pred pred, double seconds) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
  while (!pred()) {
    if (Clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

void child_walkin(FreenectCamera& camera) {
  const RawFrame raw = read_first_walkin_frame();
  std::uint32_t last_seq = 0;
  TimeNs first_time = 0, last_time = 0;
  bool compared_first = false;
  ASSERT_TRUE(poll_until(
      [&] {
        const DepthFrame* frame = camera.latest();
        EXPECT_EQ(camera.status(), CameraStatus::kStreaming);
        if (frame == nullptr || frame->sequence == last_seq) return false;
        EXPECT_GT(frame->sequence, last_seq);
        if (frame->sequence == 1) {
          first_time = frame->capture_time;
          int mismatches = 0, valid = 0;
          for (int i = 0; i < kDepthPixels; ++i) {
            const double mm = raw_to_mm(raw[i]);
            const std::uint16_t expect = static_cast<std::uint16_t>(mm + 0.5);
            mismatches += frame->depth_mm[i] != expect ? 1 : 0;
            valid += frame->depth_mm[i] != kNoDepth ? 1 : 0;
          }
          EXPECT_EQ(mismatches, 0);
          EXPECT_GT(valid, kDepthPixels / 2);
          compared_first = true;
        }
        last_seq = frame->sequence;
        last_time = frame->capture_time;
        return last_seq >= 16;
      },
      5.0));
  EXPECT_TRUE(compared_first);
  const double period_ms = (last_time - first_time) / 1e6 / (last_seq - 1);
  std::printf("walkin: %u frames, mean period %.1f ms\n", last_seq, period_ms);
  EXPECT_GT(period_ms, 20.0);  // replayed at the recorded pace (about 30 fps)
  EXPECT_LT(period_ms, 60.0);
}

void child_ends(FreenectCamera& camera) {
  ASSERT_TRUE(poll_until([&] { return camera.status() != CameraStatus::kStreaming; }, 3.0));
  EXPECT_EQ(camera.status(), CameraStatus::kNoDevice);
  EXPECT_EQ(camera.frames_received(), 3u);
  const DepthFrame* frame = camera.latest();
  ASSERT_NE(frame, nullptr);
  EXPECT_EQ(frame->sequence, 3u);
  EXPECT_EQ(frame->depth_mm[0], static_cast<std::uint16_t>(raw_to_mm(600) + 0.5));
}

void child_stall(FreenectCamera& camera) {
  ASSERT_TRUE(poll_until([&] { return camera.frames_received() >= 2; }, 2.0));
  ASSERT_TRUE(poll_until([&] { return camera.status() == CameraStatus::kStalled; }, 0.8));
  EXPECT_EQ(camera.frames_received(), 2u);  // stalled before the third frame came
  ASSERT_TRUE(poll_until([&] { return camera.frames_received() == 3; }, 2.0));
  const DepthFrame* frame = camera.latest();
  ASSERT_NE(frame, nullptr);
  EXPECT_EQ(frame->sequence, 3u);
  EXPECT_EQ(frame->depth_mm[123], static_cast<std::uint16_t>(raw_to_mm(700) + 0.5));
  ASSERT_TRUE(poll_until([&] { return camera.status() == CameraStatus::kNoDevice; }, 2.0));
}

void child_all_missing(FreenectCamera& camera) {
  ASSERT_TRUE(poll_until([&] { return camera.frames_received() >= 2; }, 2.0));
  const DepthFrame* frame = camera.latest();
  ASSERT_NE(frame, nullptr);
  int readings = 0;
  for (std::uint16_t mm : frame->depth_mm) readings += mm != kNoDepth ? 1 : 0;
  EXPECT_EQ(readings, 0);
}

TEST(FakenectChild, DISABLED_Scenario) {
  const char* scenario_env = std::getenv("ACA_FAKENECT_CHILD");
  ASSERT_NE(scenario_env, nullptr);
  const std::string scenario = scenario_env;
  MonotonicClock clock;
  FreenectCamera camera(clock);
  const bool opened = camera.open({});
  std::printf("open: %s %s\n", opened ? "ok" : "failed", camera.error());
  if (scenario == "refused") {
    EXPECT_FALSE(opened);
    EXPECT_EQ(camera.status(), CameraStatus::kNoDevice);
    EXPECT_EQ(camera.latest(), nullptr);
    return;
  }
  ASSERT_TRUE(opened);
  if (scenario == "walkin") child_walkin(camera);
  if (scenario == "ends") child_ends(camera);
  if (scenario == "stall") child_stall(camera);
  if (scenario == "all_missing") child_all_missing(camera);
}

}  // namespace
}  // namespace aca::hal
