#include "platform/report/telemetry_csv.hpp"

#include <filesystem>
#include <system_error>

#include "firmware/control/supervisor.hpp"

namespace aca::report {

bool TelemetryCsvWriter::open(const std::string& path, std::uint64_t max_bytes, int keep) {
  close();
  path_ = path;
  max_bytes_ = max_bytes;
  keep_ = keep < 1 ? 1 : keep;
  rotations_ = 0;
  return open_file();
}

// The oldest goes, each other moves up by one, the current one becomes .1; a failed rename
// (the folder went read-only) keeps logging into a fresh file rather than stopping.
void TelemetryCsvWriter::rotate() {
  close();
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto rotated = [this](int k) { return path_ + "." + std::to_string(k); };
  fs::remove(rotated(keep_), ec);
  for (int k = keep_ - 1; k >= 1; --k) fs::rename(rotated(k), rotated(k + 1), ec);
  fs::rename(path_, rotated(1), ec);
  ++rotations_;
  open_file();
}

bool TelemetryCsvWriter::open_file() {
  bytes_ = 0;
  file_ = std::fopen(path_.c_str(), "w");
  if (file_ == nullptr) return false;
  std::setvbuf(file_, file_buffer_, _IOFBF, sizeof file_buffer_);
  std::fputs("cycle,t_s,state,action,rule,skeleton_seq,human_tracked", file_);
  for (int j = 1; j <= kArmJoints; ++j) std::fprintf(file_, ",q%d_cmd_rad", j);
  for (int j = 1; j <= kArmJoints; ++j) std::fprintf(file_, ",q%d_meas_rad", j);
  std::fputs(
      ",ee_x_m,ee_y_m,ee_z_m,human_x_m,human_y_m,human_z_m,min_separation_m,"
      "approach_speed_mps,robot_avoid_speed_mps,protective_distance_m,replans,on_path,"
      "true_separation_m",
      file_);
  for (const char* point : kTelemetryBodyPointName) {
    std::fprintf(file_, ",%s_x_m,%s_y_m,%s_z_m", point, point, point);
  }
  for (const char* stage : kStageName) std::fprintf(file_, ",%s_us", stage);
  std::fputs(",compute_us\n", file_);
  const long header = std::ftell(file_);
  bytes_ = header > 0 ? static_cast<std::uint64_t>(header) : 0;
  return true;
}

void TelemetryCsvWriter::write(const TelemetryRecord& r) {
  if (file_ == nullptr) return;
  int n = std::snprintf(line_, sizeof line_, "%llu,%.6f,%s,%u,%u,%u,%u",
                        static_cast<unsigned long long>(r.cycle), to_seconds(r.time_ns),
                        to_string(static_cast<SupervisorState>(r.state)), r.action, r.rule,
                        r.skeleton_seq, r.human_tracked);
  auto append = [&](const char* format, double v) {
    if (n > 0 && n < static_cast<int>(sizeof line_)) {
      n += std::snprintf(line_ + n, sizeof line_ - static_cast<std::size_t>(n), format, v);
    }
  };
  for (double q : r.q_cmd_rad) append(",%.6f", q);
  for (double q : r.q_meas_rad) append(",%.6f", q);
  for (double p : r.ee_base_m) append(",%.5f", p);
  for (double p : r.human_nearest_base_m) append(",%.5f", p);
  append(",%.5f", r.min_separation_m);
  append(",%.4f", r.approach_speed_mps);
  append(",%.4f", r.robot_avoid_speed_mps);
  append(",%.4f", r.protective_distance_m);
  append(",%.0f", r.replans);
  append(",%.0f", r.on_path);
  append(",%.5f", r.true_separation_m);
  for (const std::array<float, 3>& p : r.body_base_m) {
    for (float x : p) append(",%.4f", x);
  }
  for (std::uint32_t ns : r.stage_ns) append(",%.3f", ns * 1e-3);
  append(",%.3f", r.compute_ns * 1e-3);
  if (n > 0 && n < static_cast<int>(sizeof line_) - 1) {
    line_[n++] = '\n';
    std::fwrite(line_, 1, static_cast<std::size_t>(n), file_);
    bytes_ += static_cast<std::uint64_t>(n);
    if (max_bytes_ != kUnlimited && bytes_ >= max_bytes_) rotate();
  }
}

void TelemetryCsvWriter::close() {
  if (file_ != nullptr) std::fclose(file_);
  file_ = nullptr;
}

}  // namespace aca::report
