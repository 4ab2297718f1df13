#pragma once
// Writes telemetry records as CSV lines without allocating per record: the file and its buffer
// are set up at boot, each line is formatted into a fixed buffer. Used by the sim (inline) and
// the box's logger thread. On the box the file is size-capped: at 250 Hz a run writes about
// 265 MB an hour, so a service that runs for weeks rotates FILE -> FILE.1 -> ... -> FILE.keep.
#include <cstdint>
#include <cstdio>
#include <string>

#include "firmware/control/telemetry.hpp"

namespace aca::report {

class TelemetryCsvWriter {
 public:
  ~TelemetryCsvWriter() { close(); }
  // No cap (the sim's files, which the plots read whole).
  static constexpr std::uint64_t kUnlimited = 0;
  // Writes the header. max_bytes: when the file reaches it, it becomes path.1 (path.1 becomes
  // path.2, ..., the oldest beyond `keep` rotated files is deleted) and a new file starts with
  // its own header.
  bool open(const std::string& path, std::uint64_t max_bytes = kUnlimited, int keep = 4);
  void write(const TelemetryRecord& r);
  void close();
  bool is_open() const { return file_ != nullptr; }
  int rotations() const { return rotations_; }

 private:
  bool open_file();
  void rotate();

  std::string path_;
  std::uint64_t max_bytes_ = kUnlimited;
  int keep_ = 0;
  std::uint64_t bytes_ = 0;  // in the current file
  int rotations_ = 0;
  std::FILE* file_ = nullptr;
  char line_[1024];
  char file_buffer_[1 << 16];
};

}  // namespace aca::report
