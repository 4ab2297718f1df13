#include "platform/recordings/bvh.hpp"

#include <Eigen/Geometry>
#include <charconv>
#include <cmath>

#include "platform/config/text_file.hpp"

namespace aca::recordings {
namespace {

struct BvhJoint {
  std::string name;
  int parent = -1;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  // Per channel: the axis (0..2) and whether it is a translation (else a rotation in degrees).
  std::vector<std::pair<int, bool>> channels;
  int first_channel = 0;
};

constexpr std::array<const char*, kJointCount> kCmuName = {
    "Head",     "Neck",        "RightArm",  "RightForeArm", "RightHand",
    "LeftArm",  "LeftForeArm", "LeftHand",  "Hips",         "RightUpLeg",
    "RightLeg", "RightFoot",   "LeftUpLeg", "LeftLeg",      "LeftFoot"};

// Whitespace-separated tokens with the line each one is on (for FILE:LINE errors).
class Tokens {
 public:
  explicit Tokens(std::string_view text) : text_(text) {}
  bool next(std::string_view& token) {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ >= text_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    token = text_.substr(start, pos_ - start);
    return true;
  }
  int line() const { return line_; }

 private:
  static bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
  }
  std::string_view text_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

// A whole token as a finite number within +-limit.
bool parse_number(std::string_view token, double limit, double& out) {
  // from_chars takes no leading '+'; BVH writers do not emit one but accept it anyway.
  if (!token.empty() && token[0] == '+') token.remove_prefix(1);
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  return ec == std::errc() && end == token.data() + token.size() && std::isfinite(out) &&
         std::abs(out) <= limit;
}

bool parse_count(std::string_view token, long max, long& out) {
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  return ec == std::errc() && end == token.data() + token.size() && out >= 0 && out <= max;
}

// "Xposition" -> {0, true}, "Zrotation" -> {2, false}; false for anything else.
bool parse_channel(std::string_view name, std::pair<int, bool>& out) {
  if (name.size() != 9 || name[0] < 'X' || name[0] > 'Z') return false;
  const std::string_view kind = name.substr(1);
  if (kind != "position" && kind != "rotation") return false;
  out = {name[0] - 'X', kind == "position"};
  return true;
}

}  // namespace

BvhResult parse_bvh(std::string_view text, const std::string& path) {
  BvhResult result;
  Tokens s(text);
  // "FILE:LINE: KEY: what is wrong", KEY the keyword (or frame) at fault.
  const auto fail = [&](const std::string& key, const std::string& message) {
    result.error = path + ":" + std::to_string(s.line()) + ": " + key + ": " + message;
    return result;
  };
  std::vector<BvhJoint> joints;
  std::vector<int> stack;
  long channel_count = 0;
  std::string_view tok;
  bool end_site = false;
  bool motion = false;
  while (s.next(tok)) {
    if (tok == "ROOT" || tok == "JOINT") {
      if (!stack.empty() && stack.back() == -2) return fail(std::string(tok), "inside End Site");
      if (joints.size() >= kMaxBvhJoints)
        return fail(std::string(tok),
                    "more than " + std::to_string(kMaxBvhJoints) + " joints (the limit)");
      BvhJoint j;
      if (!s.next(tok)) return fail("JOINT", "name missing");
      j.name = std::string(tok);
      j.parent = stack.empty() ? -1 : stack.back();
      joints.push_back(j);
      end_site = false;
    } else if (tok == "End") {
      s.next(tok);  // "Site"
      end_site = true;
    } else if (tok == "{") {
      if (stack.size() >= kMaxBvhJoints) return fail("{", "braces nested too deep");
      stack.push_back(end_site ? -2 : static_cast<int>(joints.size()) - 1);
    } else if (tok == "}") {
      if (!stack.empty()) stack.pop_back();
      // The parent of the next joint is the innermost real joint.
      while (!stack.empty() && stack.back() == -2) stack.pop_back();
      end_site = false;
    } else if (tok == "OFFSET") {
      Eigen::Vector3d o;
      for (int k = 0; k < 3; ++k) {
        if (!s.next(tok) || !parse_number(tok, kMaxBvhValue, o[k]))
          return fail("OFFSET",
                      "expected 3 finite numbers within +-" + std::to_string(kMaxBvhValue));
      }
      if (!end_site && !joints.empty()) joints.back().offset = o;
    } else if (tok == "CHANNELS") {
      if (joints.empty() || end_site) return fail("CHANNELS", "outside a ROOT or JOINT");
      long n = 0;
      if (!s.next(tok) || !parse_count(tok, 6, n)) return fail("CHANNELS", "expected a count 0-6");
      BvhJoint& joint = joints.back();
      if (!joint.channels.empty()) return fail("CHANNELS", "given twice for " + joint.name);
      joint.first_channel = static_cast<int>(channel_count);
      for (long k = 0; k < n; ++k) {
        std::pair<int, bool> channel;
        if (!s.next(tok) || !parse_channel(tok, channel))
          return fail("CHANNELS",
                      "'" + std::string(tok) + "' is not [XYZ]position or [XYZ]rotation");
        joint.channels.push_back(channel);
      }
      channel_count += n;
    } else if (tok == "MOTION") {
      motion = true;
      break;
    }
  }
  if (joints.empty() || !motion) return fail("(file)", "not a BVH file with HIERARCHY and MOTION");
  if (channel_count == 0) return fail("CHANNELS", "none: the motion has nothing to move");
  long frames = 0;
  if (!s.next(tok) || tok != "Frames:" || !s.next(tok) ||
      !parse_count(tok, kMaxBvhFrames, frames) || frames == 0)
    return fail("Frames", "expected a count 1-" + std::to_string(kMaxBvhFrames));
  double frame_time = 0.0;
  if (!s.next(tok) || tok != "Frame" || !s.next(tok) || tok != "Time:" || !s.next(tok) ||
      !parse_number(tok, kMaxBvhFrameTimeS, frame_time) || frame_time < kMinBvhFrameTimeS) {
    return fail("Frame Time", "expected seconds within " + std::to_string(kMinBvhFrameTimeS) + "-" +
                                  std::to_string(kMaxBvhFrameTimeS));
  }
  result.motion.frame_time_s = frame_time;
  std::array<int, kJointCount> index{};
  for (int i = 0; i < kJointCount; ++i) {
    index[static_cast<std::size_t>(i)] = -1;
    for (std::size_t j = 0; j < joints.size(); ++j) {
      if (joints[j].name == kCmuName[static_cast<std::size_t>(i)])
        index[static_cast<std::size_t>(i)] = static_cast<int>(j);
    }
    if (index[static_cast<std::size_t>(i)] < 0)
      return fail("HIERARCHY",
                  std::string("joint ") + kCmuName[static_cast<std::size_t>(i)] + " missing");
  }
  std::vector<double> values(static_cast<std::size_t>(channel_count));
  std::vector<Eigen::Isometry3d> global(joints.size());
  for (long f = 0; f < frames; ++f) {
    for (double& v : values) {
      if (!s.next(tok)) return fail("frame " + std::to_string(f + 1), "is short");
      if (!parse_number(tok, kMaxBvhValue, v)) {
        return fail("frame " + std::to_string(f + 1), "'" + std::string(tok) +
                                                          "' is not a finite number within +-" +
                                                          std::to_string(kMaxBvhValue));
      }
    }
    for (std::size_t j = 0; j < joints.size(); ++j) {
      Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
      local.translation() = joints[j].offset;
      Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
      for (std::size_t c = 0; c < joints[j].channels.size(); ++c) {
        const auto [axis, translation] = joints[j].channels[c];
        const double v = values[static_cast<std::size_t>(joints[j].first_channel) + c];
        if (translation) {
          local.translation()[axis] += v;
        } else {
          rot = rot *
                Eigen::AngleAxisd(v * M_PI / 180.0, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
        }
      }
      local.linear() = rot;
      global[j] =
          joints[j].parent < 0 ? local : global[static_cast<std::size_t>(joints[j].parent)] * local;
    }
    std::array<Eigen::Vector3d, kJointCount> p;
    for (std::size_t i = 0; i < kJointCount; ++i)
      p[i] = global[static_cast<std::size_t>(index[i])].translation();
    result.motion.frames.push_back(p);
  }
  return result;
}

BvhResult load_bvh(const std::string& path) {
  BvhResult result;
  std::string text, problem;
  if (!config::read_text_file(path, kMaxBvhBytes, text, problem)) {
    result.error = path + ":0: (file): " + problem;
    return result;
  }
  return parse_bvh(text, path);
}

std::vector<std::array<Eigen::Vector3d, kJointCount>> place_in_kinect_view(const BvhMotion& motion,
                                                                           double mid_depth_m,
                                                                           double y_floor_m,
                                                                           double metres_per_unit) {
  std::vector<std::array<Eigen::Vector3d, kJointCount>> out;
  if (motion.frames.size() < 2) return out;
  Eigen::Matrix3d flip;  // Y up -> y down, a proper rotation (pi about x)
  flip << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  // Heading of the walk (hip displacement, first to last frame, in the horizontal plane).
  const Eigen::Vector3d travel = flip * (motion.frames.back()[8] - motion.frames[1][8]);
  const double heading = std::atan2(travel.x(), travel.z());
  // Turn about the vertical (kinect y) so that the walk goes across the view (+x): a 4 m clip
  // then stays at one depth.
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(M_PI / 2 - heading, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d r = metres_per_unit * turn * flip;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  double foot_max_y = -1e9;
  for (std::size_t f = 1; f < motion.frames.size(); ++f) {
    const Eigen::Vector3d hip = r * motion.frames[f][8];
    lo = lo.cwiseMin(hip);
    hi = hi.cwiseMax(hip);
    foot_max_y =
        std::max({foot_max_y, (r * motion.frames[f][11]).y(), (r * motion.frames[f][14]).y()});
  }
  const Eigen::Vector3d shift(-0.5 * (lo.x() + hi.x()), y_floor_m - foot_max_y,
                              mid_depth_m - 0.5 * (lo.z() + hi.z()));
  for (const auto& frame : motion.frames) {
    std::array<Eigen::Vector3d, kJointCount> p;
    for (std::size_t i = 0; i < kJointCount; ++i) p[i] = r * frame[i] + shift;
    out.push_back(p);
  }
  return out;
}

}  // namespace aca::recordings
