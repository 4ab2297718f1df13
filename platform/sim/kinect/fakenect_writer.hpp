#pragma once
// Writes depth frames as a fakenect recording that Debian's libfreenect fakenect library replays
// (LD_LIBRARY_PATH=<libdir>/fakenect FAKENECT_PATH=DIR, libdir from pkg-config libfreenect), in
// the layout of ../shared/data/kinect/openiss-walkin:
//   DIR/INDEX.txt               one file name per line, in replay order;
//   DIR/d-<time>-<timestamp>.pgm  "P5 640 480 65535\n" then 640x480 little-endian uint16 raw
//                               11-bit disparities (kinect_disparity.hpp), 2047 = no reading.
// <time> is seconds with 6 decimals ("%f"): fakenect sleeps by its differences, so a recording
// replays at the simulated pace; it is start_time_s + the frame's capture time. <timestamp> is
// the Kinect's 32-bit frame counter clock, about 60 MHz (2 002 155 ticks a frame in the OpenISS
// recording): capture time in ns * 0.06, modulo 2^32.
// Not real-time code (it writes files); it does not allocate per frame.
#include <array>
#include <cstdint>
#include <cstdio>
#include <string>

#include "hal/depth_camera.hpp"

namespace aca::sim {

class FakenectWriter {
 public:
  static constexpr double kDefaultStartTimeS = 1.5e9;  // any plausible Unix time (non-zero)
  // Creates DIR (and its parents) and DIR/INDEX.txt; check ok() afterwards.
  explicit FakenectWriter(const std::string& dir, double start_time_s = kDefaultStartTimeS);
  ~FakenectWriter();
  FakenectWriter(const FakenectWriter&) = delete;
  FakenectWriter& operator=(const FakenectWriter&) = delete;

  bool ok() const { return index_ != nullptr && !failed_; }
  const std::string& error() const { return error_; }
  // Appends one frame (depth in mm, converted with mm_to_raw). Returns ok().
  bool write(const hal::DepthFrame& frame);
  int frames_written() const { return frames_; }

  // The file name a frame gets, e.g. "d-1500000000.033333-2000000.pgm".
  static std::string file_name(TimeNs capture_time, double start_time_s);

 private:
  static constexpr int kHeaderBytes = 17;  // "P5 640 480 65535\n"
  std::string dir_;
  double start_time_s_;
  std::FILE* index_ = nullptr;
  bool failed_ = false;
  std::string error_;
  int frames_ = 0;
  std::array<unsigned char, kHeaderBytes + 2 * hal::kDepthPixels> buffer_{};
};

}  // namespace aca::sim
