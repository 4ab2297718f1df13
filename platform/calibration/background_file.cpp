#include "platform/calibration/background_file.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

#include "core/kinect_intrinsics.hpp"
#include "hal/depth_camera.hpp"

namespace aca::calibration {
namespace {

constexpr char kMagic[8] = {'A', 'C', 'A', 'B', 'G', 'N', 'D', '\0'};
constexpr std::size_t kHeaderBytes = 8 + 4 * 4 + 8 * 4 + 4;
constexpr std::size_t kCells = perception::kGridCells;

std::uint32_t fnv1a(const unsigned char* data, std::size_t n) {
  std::uint32_t h = 2166136261u;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ data[i]) * 16777619u;
  return h;
}

template <typename T>
void put(std::vector<unsigned char>& out, const T& value) {
  const auto* p = reinterpret_cast<const unsigned char*>(&value);
  out.insert(out.end(), p, p + sizeof(T));
}

template <typename T>
T get(const unsigned char*& p) {
  T value;
  std::memcpy(&value, p, sizeof(T));
  p += sizeof(T);
  return value;
}

struct Geometry {
  std::uint32_t width, height, step;
  double fx, fy, cx, cy;
};

Geometry this_build() {
  const KinectIntrinsics k = kinect_intrinsics();
  return {static_cast<std::uint32_t>(hal::kDepthWidth),
          static_cast<std::uint32_t>(hal::kDepthHeight),
          static_cast<std::uint32_t>(perception::kGridStep),
          k.fx,
          k.fy,
          k.cx,
          k.cy};
}

bool same_intrinsics(const Geometry& a, const Geometry& b) {
  const auto close = [](double x, double y) { return std::fabs(x - y) <= 1e-6 * std::fabs(y); };
  return close(a.fx, b.fx) && close(a.fy, b.fy) && close(a.cx, b.cx) && close(a.cy, b.cy);
}

}  // namespace

std::size_t background_file_bytes() {
  return kHeaderBytes + kCells * (4 + 4 + 2) + 4;
}

bool write_background_file(const std::string& path, const perception::StoredBackground& b,
                           std::string& error) {
  std::vector<unsigned char> bytes;
  bytes.reserve(background_file_bytes());
  bytes.insert(bytes.end(), kMagic, kMagic + sizeof kMagic);
  const Geometry g = this_build();
  put(bytes, static_cast<std::uint32_t>(kBackgroundFileVersion));
  put(bytes, g.width);
  put(bytes, g.height);
  put(bytes, g.step);
  put(bytes, g.fx);
  put(bytes, g.fy);
  put(bytes, g.cx);
  put(bytes, g.cy);
  put(bytes, static_cast<std::uint32_t>(b.frames));
  for (float v : b.mean_mm) put(bytes, v);
  for (float v : b.var_mm2) put(bytes, v);
  for (std::uint16_t v : b.valid) put(bytes, v);
  put(bytes, fnv1a(bytes.data(), bytes.size()));
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) {
    error = path + ": cannot be written";
    return false;
  }
  return true;
}

bool read_background_file(const std::string& path, perception::StoredBackground& b,
                          std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot be read";
    return false;
  }
  const std::vector<unsigned char> bytes{std::istreambuf_iterator<char>(in),
                                         std::istreambuf_iterator<char>()};
  const auto fail = [&](const std::string& why) {
    error = path + ": " + why;
    return false;
  };
  if (bytes.size() < kHeaderBytes || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    return fail("not an ACA background file (aca calibrate --background writes one)");
  }
  const unsigned char* p = bytes.data() + sizeof kMagic;
  const auto version = get<std::uint32_t>(p);
  if (version != kBackgroundFileVersion) {
    return fail("version " + std::to_string(version) + ", this build reads version " +
                std::to_string(kBackgroundFileVersion));
  }
  Geometry g{};
  g.width = get<std::uint32_t>(p);
  g.height = get<std::uint32_t>(p);
  g.step = get<std::uint32_t>(p);
  g.fx = get<double>(p);
  g.fy = get<double>(p);
  g.cx = get<double>(p);
  g.cy = get<double>(p);
  const Geometry want = this_build();
  if (g.width != want.width || g.height != want.height || g.step != want.step) {
    return fail("taken at " + std::to_string(g.width) + "x" + std::to_string(g.height) + " step " +
                std::to_string(g.step) + ", this camera gives " + std::to_string(want.width) + "x" +
                std::to_string(want.height) + " step " + std::to_string(want.step));
  }
  if (!same_intrinsics(g, want)) return fail("taken with other camera intrinsics");
  if (bytes.size() != background_file_bytes()) {
    return fail(std::to_string(bytes.size()) + " bytes, a background file of this camera has " +
                std::to_string(background_file_bytes()) + " (truncated or padded)");
  }
  const std::size_t body = bytes.size() - 4;
  const unsigned char* sum = bytes.data() + body;
  if (get<std::uint32_t>(sum) != fnv1a(bytes.data(), body)) {
    return fail("checksum mismatch (the file is damaged)");
  }
  b.frames = static_cast<int>(std::min<std::uint32_t>(get<std::uint32_t>(p), 1u << 30));
  for (float& v : b.mean_mm) v = get<float>(p);
  for (float& v : b.var_mm2) v = get<float>(p);
  for (std::uint16_t& v : b.valid) v = get<std::uint16_t>(p);
  int cell = -1;
  if (const char* why = perception::check_stored_background(b, &cell)) {
    return fail(cell >= 0 ? std::string(why) + " (cell " + std::to_string(cell) + ")" : why);
  }
  return true;
}

}  // namespace aca::calibration
