// Loaders of real Kinect skeleton recordings (CAD-60, UTKinect-Action3D).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "platform/config/text_file.hpp"
#include "platform/recordings/skeleton_sequence.hpp"

namespace aca::recordings {
namespace {

std::string where(const std::string& path, int line) {
  return path + ":" + std::to_string(line) + ": ";
}

// The frame number of a row: a whole number within 1-kMaxSkeletonFrameNumber (the float-to-long
// conversion of anything else would be undefined; frame 1 is time 0, so 0 would be negative).
bool frame_number(double v, long& out) {
  if (!(v >= 1.0 && v <= static_cast<double>(kMaxSkeletonFrameNumber)) || v != std::floor(v))
    return false;
  out = static_cast<long>(v);
  return true;
}

// Every number of a row after its frame number finite and within +-limit (the file's units).
bool all_within(const std::vector<double>& v, double limit) {
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (!(std::abs(v[i]) <= limit)) return false;
  }
  return true;
}

// Calls row(line_no, line) for every line of text; stops at the first row that returns false.
template <typename Row>
void each_line(std::string_view text, Row&& row) {
  int line_no = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    if (!row(++line_no, std::string(text.substr(pos, end - pos)))) return;
    pos = end + 1;
  }
}

using Parser = LoadResult (*)(std::string_view, const std::string&);

LoadResult load_with(const std::string& path, Parser parse) {
  std::string text, problem;
  if (!config::read_text_file(path, kMaxSkeletonFileBytes, text, problem)) {
    LoadResult r;
    r.error = path + ":0: (file): " + problem;
    return r;
  }
  return parse(text, path);
}

void set_frame(SkeletonMeasurement& m, long frame_number, double rate_hz, std::uint32_t seq) {
  m.time_ns =
      static_cast<TimeNs>(std::llround(static_cast<double>(frame_number - 1) / rate_hz * 1e9));
  m.sequence = seq;
  m.person_detected = true;
}

// One row of numbers: its count, its frame number (v[0]) and the range of its values, checked
// alike in both formats; false with the FILE:LINE: message in error.
bool check_row(const std::vector<double>& v, std::size_t count, double limit, const char* unit,
               const std::string& where_text, long& frame, std::string& error) {
  if (v.size() != count) {
    error = where_text + "(row): expected " + std::to_string(count) + " numbers, found " +
            std::to_string(v.size());
    return false;
  }
  if (!frame_number(v[0], frame)) {
    error = where_text + "frame: not a whole number within 1-" +
            std::to_string(kMaxSkeletonFrameNumber);
    return false;
  }
  if (!all_within(v, limit)) {
    error = where_text + "(values): a value is not finite or beyond +-" +
            std::to_string(static_cast<long>(limit)) + " (" + unit + ")";
    return false;
  }
  return true;
}

}  // namespace

// CAD-60 row: frame, 11 x (ORI 3x3, CONF, x, y, z, CONF), 4 x (x, y, z, CONF); 171 numbers.
// NITE joints 1..15: head, neck, torso, L shoulder, L elbow, R shoulder, R elbow, L hip, L knee,
// R hip, R knee, L hand, R hand, L foot, R foot. Mapping to the paper's 15: head, shoulder centre
// = neck, hands -> wrists, hip centre = midpoint of the two hips (NITE has a torso joint instead,
// unused). Labels are the file's (NITE's left/right). Axes: OpenNI x right, y up, z forward (the
// README's projection puts image column along +x and image row along -y), so
// kinect = (x, -y, z) / 1000.
LoadResult parse_cad60(std::string_view text, const std::string& path) {
  LoadResult r;
  // Our joint -> NITE joint (1-based); hip centre (index 8) is derived.
  constexpr int kNite[kJointCount] = {1, 2, 6, 7, 13, 4, 5, 12, 0, 10, 11, 15, 8, 9, 14};
  each_line(text, [&](int line_no, std::string line) {
    if (line.empty() || line == "END" || line == "END\r") return true;
    for (char& c : line) c = (c == ',') ? ' ' : c;
    std::istringstream s(line);
    std::vector<double> v;
    double d;
    while (s >> d) v.push_back(d);
    long frame = 0;
    if (!check_row(v, 171, kMaxCad60Value, "mm", where(path, line_no), frame, r.error))
      return false;
    std::array<Eigen::Vector3d, 16> pos;
    std::array<bool, 16> conf{};
    for (int j = 1; j <= 15; ++j) {
      const std::size_t at = j <= 11 ? 1 + static_cast<std::size_t>(j - 1) * 14 + 10
                                     : 1 + 11 * 14 + static_cast<std::size_t>(j - 12) * 4;
      pos[static_cast<std::size_t>(j)] = Eigen::Vector3d(v[at], -v[at + 1], v[at + 2]) / 1000.0;
      conf[static_cast<std::size_t>(j)] =
          v[at + 3] > 0.5 && pos[static_cast<std::size_t>(j)].z() > 0.1;
    }
    SkeletonMeasurement m;
    set_frame(m, frame, r.sequence.frame_rate_hz,
              static_cast<std::uint32_t>(r.sequence.frames.size()));
    for (std::size_t i = 0; i < kJointCount; ++i) {
      if (i == 8) {
        m.joint_kinect_m[i] = 0.5 * (pos[8] + pos[10]);
        m.visible[i] = conf[8] && conf[10];
      } else {
        m.joint_kinect_m[i] = pos[static_cast<std::size_t>(kNite[i])];
        m.visible[i] = conf[static_cast<std::size_t>(kNite[i])];
      }
      m.confidence[i] = m.visible[i] ? 1.0f : 0.0f;
    }
    r.sequence.frames.push_back(m);
    return true;
  });
  if (r.error.empty() && r.sequence.frames.empty()) r.error = path + ":0: (file): no frames";
  return r;
}

LoadResult load_cad60(const std::string& path) {
  return load_with(path, &parse_cad60);
}

// UTKinect row: frame number, then 20 x (x, y, z) in m, Kinect SDK order: hip centre, spine,
// shoulder centre, head, L shoulder, L elbow, L wrist, L hand, R shoulder, R elbow, R wrist,
// R hand, L hip, L knee, L ankle, L foot, R hip, R knee, R ankle, R foot. Mapping: feet = SDK
// feet. Axes: SDK skeleton space is right-handed, y up, z forward, so x points to the sensor's
// left: kinect = (-x, -y, z) (a rotation of pi about z).
LoadResult parse_utkinect(std::string_view text, const std::string& path) {
  LoadResult r;
  constexpr int kSdk[kJointCount] = {3, 2, 8, 9, 10, 4, 5, 6, 0, 16, 17, 19, 12, 13, 15};
  long last_frame = -1;
  each_line(text, [&](int line_no, const std::string& line) {
    std::istringstream s(line);
    std::vector<double> v;
    double d;
    while (s >> d) v.push_back(d);
    if (v.empty()) return true;
    long frame = 0;
    if (!check_row(v, 61, kMaxUtkinectValue, "m", where(path, line_no), frame, r.error))
      return false;
    if (frame <= last_frame) return true;  // the files repeat frame numbers
    last_frame = frame;
    SkeletonMeasurement m;
    set_frame(m, frame, r.sequence.frame_rate_hz,
              static_cast<std::uint32_t>(r.sequence.frames.size()));
    for (std::size_t i = 0; i < kJointCount; ++i) {
      const std::size_t at = 1 + 3 * static_cast<std::size_t>(kSdk[i]);
      m.joint_kinect_m[i] = Eigen::Vector3d(-v[at], -v[at + 1], v[at + 2]);
      m.visible[i] = v[at + 2] > 0.1;
      m.confidence[i] = m.visible[i] ? 1.0f : 0.0f;
    }
    r.sequence.frames.push_back(m);
    return true;
  });
  if (r.error.empty() && r.sequence.frames.empty()) r.error = path + ":0: (file): no frames";
  return r;
}

LoadResult load_utkinect(const std::string& path) {
  return load_with(path, &parse_utkinect);
}

}  // namespace aca::recordings
