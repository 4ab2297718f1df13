// Perception on the real Kinect recording (shared/data/kinect/openiss-walkin), read straight
// from its PGM files (the fakenect path through libfreenect is tested in tests/hal/freenect and
// by `aca perceive`). About the first 50 frames show the empty office; then a person walks in
// close to the camera and stands with the arms out.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "core/rt_state.hpp"
#include "core/kinect_disparity.hpp"
#include "firmware/perception/perception.hpp"
#include "tests/support/paths.hpp"

namespace aca::perception {
namespace {

ACA_RT_STATE Perception g_perception;
ACA_RT_STATE hal::DepthFrame g_frame;

std::string recording_dir() {
  return test::shared_dir() + "/data/kinect/openiss-walkin";
}

std::vector<std::string> frame_files() {
  std::ifstream index(recording_dir() + "/INDEX.txt");
  std::vector<std::string> files;
  for (std::string line; std::getline(index, line);) {
    if (line.rfind("d-", 0) == 0) files.push_back(recording_dir() + "/" + line);
  }
  return files;
}

bool load(const std::string& path, hal::DepthFrame& frame) {
  std::ifstream file(path, std::ios::binary);
  std::string header;
  std::getline(file, header);
  std::vector<std::uint16_t> raw(hal::kDepthPixels);
  file.read(reinterpret_cast<char*>(raw.data()), hal::kDepthPixels * 2);
  if (!file) return false;
  for (int i = 0; i < hal::kDepthPixels; ++i) {
    const double mm = raw_to_mm(raw[i]);
    frame.depth_mm[i] = mm > 0.0 ? static_cast<std::uint16_t>(mm + 0.5) : hal::kNoDepth;
  }
  return true;
}

TEST(WalkinRecording, PersonDetectedWhenInViewAndNeverInTheEmptyOffice) {
  const std::vector<std::string> files = frame_files();
  ASSERT_EQ(files.size(), 180u) << recording_dir();
  g_perception.configure(PerceptionConfig{});
  std::vector<int> detected;
  for (std::size_t i = 0; i < files.size(); ++i) {
    ASSERT_TRUE(load(files[i], g_frame)) << files[i];
    g_frame.sequence = static_cast<std::uint32_t>(i + 1);
    const PerceptionResult& r = g_perception.process(g_frame, {}, Eigen::Isometry3d::Identity());
    detected.push_back(r.skeleton.person_detected ? 1 : 0);
    if (std::getenv("ACA_VERBOSE") != nullptr) {
      std::printf("%3zu fg %6d cand %d det %d\n", i, r.foreground_cells, r.candidates,
                  detected.back());
    }
  }
  // Frames 0-29 learn the background; 30-44 are the empty office; from about 46 the person
  // walks in at the right edge, 0.75-0.95 m from the camera (only a 0.3-0.5 m tall slice of
  // them fits the image at that range); from 75 on head-to-thigh is in view (see the PNGs of
  // `aca perceive --png`, docs/perception.md).
  int empty_false = 0, in_view_missed = 0, first = -1;
  for (int i = 30; i < 45; ++i) empty_false += detected[i];
  for (int i = 75; i < 180; ++i) in_view_missed += 1 - detected[i];
  for (int i = 179; i >= 30 && detected[i] == 1; --i) first = i;
  std::printf(
      "  false detections in empty frames 30-44: %d; missed in frames 75-179: %d; "
      "detected without a gap from frame %d\n",
      empty_false, in_view_missed, first);
  EXPECT_EQ(empty_false, 0);
  EXPECT_EQ(in_view_missed, 0);
}

}  // namespace
}  // namespace aca::perception
