// Perception on the real Kinect recordings (shared/data/kinect/openiss-walkin, openiss-twopeople),
// read straight from their PGM files (the fakenect path through libfreenect is tested in
// tests/hal/freenect and by `aca perceive`). In the walk-in, about the first 50 frames show the
// empty office; then a person walks in close to the camera and stands with the arms out.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "core/kinect_disparity.hpp"
#include "core/rt_state.hpp"
#include "firmware/perception/perception.hpp"
#include "tests/support/paths.hpp"

namespace aca::perception {
namespace {

ACA_RT_STATE Perception g_perception;
ACA_RT_STATE hal::DepthFrame g_frame;
StoredBackground g_stored;  // test data, not the loop's state

std::string recording_dir() {
  return test::shared_dir() + "/data/kinect/openiss-walkin";
}

std::vector<std::string> frame_files(const std::string& dir = recording_dir()) {
  std::ifstream index(dir + "/INDEX.txt");
  std::vector<std::string> files;
  for (std::string line; std::getline(index, line);) {
    if (line.rfind("d-", 0) == 0) files.push_back(dir + "/" + line);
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

// Every cell learned (the fence out of view): the empty start the operator vouches for.
PerceptionConfig learn_every_cell() {
  PerceptionConfig config;
  config.fence_min_base_m = Eigen::Vector3f::Constant(100.0f);
  config.fence_max_base_m = Eigen::Vector3f::Constant(101.0f);
  return config;
}

TEST(WalkinRecording, PersonDetectedWhenInViewAndNeverInTheEmptyOffice) {
  const std::vector<std::string> files = frame_files();
  ASSERT_EQ(files.size(), 180u) << recording_dir();
  // Every cell learned from the empty office (the fence out of view): what an empty start that
  // the operator vouches for learns. With the default fence (2 m of the camera here) a piece of
  // the office that looks like a standing person is not learned: 14 false detections in 30-44.
  g_perception.configure(learn_every_cell());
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

// The frame shifted by dx pixels to the right (the camera turned left by about dx / 10 degrees:
// fx = 589 px per radian); the pixels shifted in have no reading.
void shift_frame(hal::DepthFrame& frame, int dx) {
  for (int row = 0; row < hal::kDepthHeight; ++row) {
    std::uint16_t* line = &frame.depth_mm[static_cast<std::size_t>(row * hal::kDepthWidth)];
    for (int col = hal::kDepthWidth - 1; col >= 0; --col) {
      line[col] = col - dx >= 0 ? line[col - dx] : hal::kNoDepth;
    }
  }
}

const PerceptionResult& play(const std::string& file, std::uint32_t sequence, int dx = 0) {
  EXPECT_TRUE(load(file, g_frame)) << file;
  if (dx != 0) shift_frame(g_frame, dx);
  g_frame.sequence = sequence;
  return g_perception.process(g_frame, {}, Eigen::Isometry3d::Identity());
}

// The empty office's background from frames 0-29, stored; then restored into a fresh perception.
void store_and_restore(const std::vector<std::string>& files) {
  g_perception.configure(learn_every_cell());
  for (std::uint32_t i = 0; i < 30; ++i) play(files[i], i + 1);
  g_perception.background().save(g_stored);
  g_perception.configure(PerceptionConfig{});
  ASSERT_TRUE(g_perception.restore_background(g_stored));
}

// Issue 16: a recording that starts with the person in view (from frame 55 on). The stored
// background (frames 0-29 of the same recording: the only empty office there is) sees him from
// the first frame after the check; learning from his frames took him in before issue 16.
TEST(WalkinRecording, StoredBackgroundSeesThePersonInViewAtBoot) {
  const std::vector<std::string> files = frame_files();
  ASSERT_EQ(files.size(), 180u);
  store_and_restore(files);
  const int check = PerceptionConfig{}.check_frames;
  int detected = 0, processed = 0;
  float max_share = 0.0f;
  for (std::size_t i = 55; i < files.size(); ++i) {
    const PerceptionResult& r = play(files[i], static_cast<std::uint32_t>(i + 1));
    max_share = std::max(max_share, r.farther_share);
    if (r.verdict != FrameVerdict::kProcessed) continue;
    ++processed;
    detected += r.skeleton.person_detected ? 1 : 0;
  }
  std::printf(
      "  stored background, frames 55-179: %d checking, person in %d of %d processed; "
      "max farther share %.2f %%\n",
      check, detected, processed, 100.0 * max_share);
  EXPECT_EQ(processed, 125 - check);
  EXPECT_GE(detected, processed - 5);
  // The empty frames 30-44 against the stored background: nobody.
  store_and_restore(files);
  int false_detections = 0;
  for (std::size_t i = 30; i < 45; ++i) {  // 10 checking, 5 processed
    false_detections +=
        play(files[i], static_cast<std::uint32_t>(i + 1)).skeleton.person_detected ? 1 : 0;
  }
  EXPECT_EQ(false_detections, 0);
}

// Without a stored background, learning from frames 55-84 (the person in view): what stands
// within the fence (2 m of the camera here) is never learned, so he is seen after learning.
TEST(WalkinRecording, LearningFromFramesWithThePersonNeverTakesHimIn) {
  const std::vector<std::string> files = frame_files();
  ASSERT_EQ(files.size(), 180u);
  g_perception.configure(PerceptionConfig{});
  int detected = 0, processed = 0;
  for (std::size_t i = 55; i < files.size(); ++i) {
    const PerceptionResult& r = play(files[i], static_cast<std::uint32_t>(i + 1));
    if (r.verdict != FrameVerdict::kProcessed) continue;
    ++processed;
    detected += r.skeleton.person_detected ? 1 : 0;
  }
  std::printf("  learned from frames 55-84 (person in view): person in %d of %d frames 85-179\n",
              detected, processed);
  EXPECT_GE(detected, processed * 9 / 10);
}

// A bumped camera: the stored background against the live scene shifted by dx pixels.
TEST(WalkinRecording, BumpedCameraIsRefusedAtBootAndStopsLater) {
  const std::vector<std::string> files = frame_files();
  ASSERT_EQ(files.size(), 180u);
  for (int dx : {0, 3, 6, 10, 20, 30}) {
    store_and_restore(files);
    FrameVerdict v = FrameVerdict::kLearning;
    float share = 0.0f;
    for (int i = 30; i < 30 + PerceptionConfig{}.check_frames; ++i) {
      const PerceptionResult& r = play(files[static_cast<std::size_t>(i)], i + 1, dx);
      v = r.verdict;
      share += r.farther_share / PerceptionConfig{}.check_frames;
    }
    std::printf("  shifted %2d px (%.1f deg): farther share %.2f %% -> %s\n", dx, dx / 10.3,
                100.0 * share, to_string(v));
    if (dx == 0) {
      EXPECT_EQ(v, FrameVerdict::kChecking);
    }
    if (dx >= 10) {  // 1 degree
      EXPECT_EQ(v, FrameVerdict::kBackgroundRefused);
    }
  }
  // After the check: the bump in the middle of the run.
  store_and_restore(files);
  for (int i = 30; i < 45; ++i) play(files[static_cast<std::size_t>(i)], i + 1);
  EXPECT_EQ(play(files[45], 46, 10).verdict, FrameVerdict::kSceneShifted);
}

// Another cell altogether (the two-people recording against the office's background).
TEST(WalkinRecording, StoredBackgroundOfAnotherCellIsRefused) {
  const std::vector<std::string> files = frame_files();
  const std::vector<std::string> other =
      frame_files(test::shared_dir() + "/data/kinect/openiss-twopeople");
  ASSERT_EQ(other.size(), 300u);
  store_and_restore(files);
  FrameVerdict v = FrameVerdict::kLearning;
  for (int i = 0; i < PerceptionConfig{}.check_frames; ++i) v = play(other[i], i + 1).verdict;
  std::printf("  two-people cell against the office: farther share %.1f %% -> %s\n",
              100.0 * g_perception.result().farther_share, to_string(v));
  EXPECT_EQ(v, FrameVerdict::kBackgroundRefused);
}

// The two-people recording (openiss-twopeople, labels.txt: both people in all 300 frames, at
// 0.7-1.4 m, leaning over the table the camera stands on). It has no empty frame, so whatever a
// background learns from its start, they are in it.
struct TwoPeopleFigures {
  int processed = 0;      // frames after learning
  int nobody = 0;         // processed frames that report no person ("nobody here": wrong)
  int two = 0;            // ... that find both
  int more_than_two = 0;  // ... that find a phantom third
};

TwoPeopleFigures play_two_people(const PerceptionConfig& config) {
  const std::vector<std::string> files =
      frame_files(test::shared_dir() + "/data/kinect/openiss-twopeople");
  EXPECT_EQ(files.size(), 300u);
  g_perception.configure(config);
  TwoPeopleFigures f;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const PerceptionResult& r = play(files[i], static_cast<std::uint32_t>(i + 1));
    if (r.verdict != FrameVerdict::kProcessed) continue;
    ++f.processed;
    f.nobody += r.candidates == 0 ? 1 : 0;
    f.two += r.candidates == 2 ? 1 : 0;
    f.more_than_two += r.candidates > 2 ? 1 : 0;
  }
  std::printf("  %d processed frames: nobody in %d, both people in %d, more than two in %d\n",
              f.processed, f.nobody, f.two, f.more_than_two);
  return f;
}

// As `aca perceive` runs without --config (perception's defaults, the camera's frame as base):
// the people are cut by the image's edges, so learning leaves them out and someone is reported
// in every frame. Both are never told apart: at 0.7 m person A, the table and the edge of the
// image are one piece (docs/perception.md, the recordings' table).
TEST(TwoPeopleRecording, SomeoneIsSeenInEveryFrameThoughBothAreInViewWhileLearning) {
  const TwoPeopleFigures f = play_two_people(PerceptionConfig{});
  EXPECT_EQ(f.processed, 270);
  EXPECT_EQ(f.nobody, 0);
  EXPECT_EQ(f.more_than_two, 0);
}

// The negative control: every cell learned (the empty start an operator would vouch for, wrongly
// here) takes both people in, which is why learning keeps person candidates out.
TEST(TwoPeopleRecording, LearningEveryCellTakesBothPeopleIn) {
  const TwoPeopleFigures f = play_two_people(learn_every_cell());
  EXPECT_GT(f.nobody, f.processed * 9 / 10);
}

}  // namespace
}  // namespace aca::perception
