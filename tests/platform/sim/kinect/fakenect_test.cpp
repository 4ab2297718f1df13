// The fakenect writer: the layout of the OpenISS recording, and a replay through the REAL
// libfreenect API of Debian's fakenect library, frame for frame.
#include <gtest/gtest.h>
#include <libfreenect.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/common/camera_pose.hpp"
#include "core/kinect_disparity.hpp"
#include "platform/sim/kinect/example_scene.hpp"
#include "platform/sim/kinect/fakenect_writer.hpp"
#include "platform/sim/sim_depth_camera.hpp"
#include "tests/support/paths.hpp"

namespace aca::sim {
namespace {

namespace fs = std::filesystem;
constexpr int kFrames = 8;
constexpr std::uint64_t kSeed = 2024;

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> lines_of(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The frames of the test recording: the example scene from the paper's camera pose, the arm's
// first link moving a little each frame. Deterministic: the replay child regenerates them.
std::vector<std::unique_ptr<hal::DepthFrame>> make_frames(FakenectWriter* recorder) {
  auto camera = std::make_unique<SimDepthCamera>(default_cell_background(),
                                                 base_from_kinect(CameraMount{}), kSeed);
  camera->set_recorder(recorder);
  ExampleScene example = example_scene();
  std::vector<std::unique_ptr<hal::DepthFrame>> frames;
  for (TimeNs t = 0; static_cast<int>(frames.size()) < kFrames; t += kNsPerMs) {
    example.arm[1].b_base_m.x() = 0.25 + 0.01 * static_cast<double>(frames.size());
    if (camera->render_if_due(t, example.scene())) {
      frames.push_back(std::make_unique<hal::DepthFrame>(*camera->latest()));
    }
  }
  return frames;
}

fs::path recording_dir() {
  return fs::path(test::binary_dir()) / "kinect_sim_fakenect_rec";
}

TEST(FakenectWriter, LayoutMatchesTheOpenIssRecording) {
  const fs::path openiss = fs::path(test::shared_dir()) / "data/kinect/openiss-walkin";
  const std::vector<std::string> their_index = lines_of(openiss / "INDEX.txt");
  ASSERT_FALSE(their_index.empty());
  const std::string theirs = read_file(openiss / their_index.front());

  fs::remove_all(recording_dir());
  FakenectWriter writer(recording_dir().string());
  ASSERT_TRUE(writer.ok()) << writer.error();
  const auto frames = make_frames(&writer);
  EXPECT_EQ(writer.frames_written(), kFrames);

  const std::vector<std::string> index = lines_of(recording_dir() / "INDEX.txt");
  ASSERT_EQ(index.size(), static_cast<std::size_t>(kFrames));
  const std::regex name_pattern(R"(d-\d+\.\d{6}-\d+\.pgm)");
  EXPECT_TRUE(std::regex_match(their_index.front(), name_pattern)) << their_index.front();
  for (std::size_t i = 0; i < index.size(); ++i) {
    EXPECT_TRUE(std::regex_match(index[i], name_pattern)) << index[i];
    const std::string ours = read_file(recording_dir() / index[i]);
    ASSERT_EQ(ours.size(), theirs.size());
    EXPECT_EQ(ours.substr(0, 17), theirs.substr(0, 17));  // "P5 640 480 65535\n"
    // Little-endian raw disparities: pixel k is bytes 17 + 2k (low) and 18 + 2k (high).
    for (int k : {0, 1000, 153600, 307199}) {
      const auto lo = static_cast<unsigned char>(ours[17 + 2 * k]);
      const auto hi = static_cast<unsigned char>(ours[18 + 2 * k]);
      const std::uint16_t raw = static_cast<std::uint16_t>(lo | hi << 8);
      const std::uint16_t mm = frames[i]->depth_mm[k];
      EXPECT_EQ(raw, mm == 0 ? kRawNoReading : mm_to_raw(mm));
    }
  }
  // Names carry the capture time: 1/30 s apart, 2 000 000 ticks of the 60 MHz clock.
  double t0 = 0, t1 = 0;
  unsigned ts0 = 0, ts1 = 0;
  ASSERT_EQ(std::sscanf(index[0].c_str(), "d-%lf-%u", &t0, &ts0), 2);
  ASSERT_EQ(std::sscanf(index[1].c_str(), "d-%lf-%u", &t1, &ts1), 2);
  EXPECT_NEAR(t1 - t0, 1.0 / 30.0, 1e-3);
  EXPECT_NEAR(static_cast<double>(ts1 - ts0), 2.0e6, 0.06e6);
}

// --- replay: the child runs under the fakenect library ---------------------------------------

struct Replay {
  std::vector<std::vector<std::uint16_t>> raw_frames;
  std::vector<std::uint32_t> timestamps;
};

void on_depth(freenect_device* dev, void* depth, std::uint32_t timestamp) {
  auto* replay = static_cast<Replay*>(freenect_get_user(dev));
  const auto* raw = static_cast<const std::uint16_t*>(depth);
  replay->raw_frames.emplace_back(raw, raw + hal::kDepthPixels);
  replay->timestamps.push_back(timestamp);
}

// Runs only when the parent test re-executes this binary under fakenect.
TEST(FakenectReplayChild, ReceivesTheRecordedFrames) {
  if (std::getenv("ACA_FAKENECT_CHILD") == nullptr) GTEST_SKIP() << "run by the replay test";
  freenect_context* ctx = nullptr;
  ASSERT_EQ(freenect_init(&ctx, nullptr), 0);
  freenect_device* dev = nullptr;
  ASSERT_EQ(freenect_open_device(ctx, &dev, 0), 0) << "not the fakenect library?";
  Replay replay;
  freenect_set_user(dev, &replay);
  ASSERT_EQ(freenect_set_depth_mode(
                dev, freenect_find_depth_mode(FREENECT_RESOLUTION_MEDIUM, FREENECT_DEPTH_11BIT)),
            0);
  freenect_set_depth_callback(dev, on_depth);
  ASSERT_EQ(freenect_start_depth(dev), 0);
  while (static_cast<int>(replay.raw_frames.size()) < kFrames + 1 &&
         freenect_process_events(ctx) >= 0) {
  }
  freenect_stop_depth(dev);
  freenect_close_device(dev);
  freenect_shutdown(ctx);

  const auto expected = make_frames(nullptr);
  ASSERT_EQ(replay.raw_frames.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    int mismatches = 0;
    for (int k = 0; k < hal::kDepthPixels; ++k) {
      const std::uint16_t raw = replay.raw_frames[i][k];
      const std::uint16_t mm_back =
          raw == kRawNoReading
              ? hal::kNoDepth
              : static_cast<std::uint16_t>(std::lround(raw_to_mm(raw)));
      mismatches += mm_back != expected[i]->depth_mm[k] ? 1 : 0;
    }
    EXPECT_EQ(mismatches, 0) << "frame " << i;
    EXPECT_EQ(replay.timestamps[i], static_cast<std::uint32_t>(expected[i]->capture_time * 3 / 50));
  }
}

TEST(FakenectWriter, ReplaysThroughTheRealLibfreenectFakenect) {
  const fs::path lib = fs::path(ACA_FAKENECT_DIR) / "libfreenect.so.0.5";
  ASSERT_TRUE(fs::exists(lib)) << "Debian's fakenect library is missing";
  fs::remove_all(recording_dir());
  {
    FakenectWriter writer(recording_dir().string());
    ASSERT_TRUE(writer.ok()) << writer.error();
    make_frames(&writer);
  }
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  const std::string command = "LD_LIBRARY_PATH=" + lib.parent_path().string() +
                              " FAKENECT_PATH=" + recording_dir().string() +
                              " ACA_FAKENECT_CHILD=1 " + self +
                              " --gtest_filter=FakenectReplayChild.*";
  const int status = std::system(command.c_str());
  EXPECT_EQ(status, 0) << command;
}

}  // namespace
}  // namespace aca::sim
