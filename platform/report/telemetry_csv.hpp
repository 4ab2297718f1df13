#pragma once
// Writes telemetry records as CSV lines without allocating per record: the file and its buffer
// are set up at boot, each line is formatted into a fixed buffer. Used by the sim (inline) and
// the box's logger thread.
#include <cstdio>
#include <string>

#include "firmware/control/telemetry.hpp"

namespace aca::report {

class TelemetryCsvWriter {
 public:
  ~TelemetryCsvWriter() { close(); }
  bool open(const std::string& path);  // writes the header
  void write(const TelemetryRecord& r);
  void close();
  bool is_open() const { return file_ != nullptr; }

 private:
  std::FILE* file_ = nullptr;
  char line_[1024];
  char file_buffer_[1 << 16];
};

}  // namespace aca::report
