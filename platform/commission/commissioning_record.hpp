#pragma once
// The commissioning record (docs/commissioning.md): a TOML file that `aca commission` writes, one
// table per step, and that `aca run` reads before it allows full speed. It names the config it
// was measured with by the hash of the file's bytes, so an edited config invalidates it. A
// record that does not parse is no record: the run stays in reduced speed. Tool code: heap.
#include <array>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "firmware/control/config.hpp"

namespace aca::commission {

inline constexpr int kRecordFormat = 1;
// The steps, in the order `aca commission` runs them.
inline constexpr std::array<std::string_view, 6> kStepNames = {
    "drives", "jog", "limits", "path", "kinect_pose", "background"};

struct StepResult {
  std::string name;
  bool passed = false;
  std::string time_utc;
  std::string message;  // what was found; on a failure, why, in one line
  // Measured values, each already TOML text (a number, a string, an array), in write order.
  std::vector<std::pair<std::string, std::string>> measured;
};

struct Record {
  std::string aca_version;
  std::string config_file;
  std::string config_hash;
  std::string written_utc;
  std::vector<StepResult> steps;  // at most one per name

  const StepResult* step(std::string_view name) const;
  void put(StepResult result);  // replaces the step of that name
};

// "fnv1a64:<16 hex digits>" of the file's bytes; "" with error when it cannot be read.
std::string config_file_hash(const std::string& path, std::string& error);
std::string utc_now();

// Writes the record (via a temporary file and rename, so a reader never sees half of one).
bool write_record(const std::string& path, const Record& record, std::string& error);
// Reads it; false with "FILE:LINE: KEY: what is wrong" in error.
bool read_record(const std::string& path, Record& record, std::string& error);

// Does the config's cell need a valid record before full speed: [commissioning] required, or
// real drives (drives.bus.backend = "socketcan").
bool commissioning_required(const Config& config);

struct RecordCheck {
  bool valid = false;
  std::string reason;  // why not, in one line
};
// The record at config.commissioning.record against the config file at config_path.
RecordCheck check_record(const Config& config, const std::string& config_path);

}  // namespace aca::commission
