#include "platform/sim/kinect/fakenect_writer.hpp"

#include <cstring>
#include <filesystem>
#include <system_error>

#include "core/kinect_disparity.hpp"

namespace aca::sim {

FakenectWriter::FakenectWriter(const std::string& dir, double start_time_s)
    : dir_(dir), start_time_s_(start_time_s) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  const std::string index_path = dir_ + "/INDEX.txt";
  index_ = std::fopen(index_path.c_str(), "wb");
  if (index_ == nullptr) {
    error_ = index_path + ": cannot create: " + std::strerror(errno);
    return;
  }
  std::memcpy(buffer_.data(), "P5 640 480 65535\n", kHeaderBytes);
  static_assert(hal::kDepthWidth == 640 && hal::kDepthHeight == 480);
}

FakenectWriter::~FakenectWriter() {
  if (index_ != nullptr) std::fclose(index_);
}

std::string FakenectWriter::file_name(TimeNs capture_time, double start_time_s) {
  const double time_s = start_time_s + static_cast<double>(capture_time) * 1e-9;
  // The Kinect's frame clock: 60 MHz, wrapping at 32 bits like the real counter.
  const auto timestamp =
      static_cast<std::uint32_t>(static_cast<std::uint64_t>(capture_time) * 3 / 50);
  char name[64];
  std::snprintf(name, sizeof name, "d-%f-%u.pgm", time_s, timestamp);
  return name;
}

bool FakenectWriter::write(const hal::DepthFrame& frame) {
  if (!ok()) return false;
  unsigned char* out = buffer_.data() + kHeaderBytes;
  for (int i = 0; i < hal::kDepthPixels; ++i) {
    const std::uint16_t mm = frame.depth_mm[i];
    const std::uint16_t raw =
        mm == hal::kNoDepth ? kRawNoReading : mm_to_raw(mm);
    out[2 * i] = static_cast<unsigned char>(raw & 0xFF);  // little-endian, as fakenect expects
    out[2 * i + 1] = static_cast<unsigned char>(raw >> 8);
  }
  const std::string name = file_name(frame.capture_time, start_time_s_);
  const std::string path = dir_ + "/" + name;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  const bool written = f != nullptr && std::fwrite(buffer_.data(), buffer_.size(), 1, f) == 1;
  if (f != nullptr && std::fclose(f) != 0) failed_ = true;
  if (!written || failed_ || std::fprintf(index_, "%s\n", name.c_str()) < 0 ||
      std::fflush(index_) != 0) {
    failed_ = true;
    error_ = path + ": cannot write";
    return false;
  }
  ++frames_;
  return true;
}

}  // namespace aca::sim
