#include "platform/recordings/bvh.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace aca::recordings {
namespace {

struct BvhJoint {
  std::string name;
  int parent = -1;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<std::string> channels;
  int first_channel = 0;
};

constexpr std::array<const char*, kJointCount> kCmuName = {
    "Head",     "Neck",        "RightArm",  "RightForeArm", "RightHand",
    "LeftArm",  "LeftForeArm", "LeftHand",  "Hips",         "RightUpLeg",
    "RightLeg", "RightFoot",   "LeftUpLeg", "LeftLeg",      "LeftFoot"};

Eigen::Matrix3d axis_rotation(const std::string& channel, double degrees) {
  const double a = degrees * M_PI / 180.0;
  const Eigen::Vector3d axis = channel[0] == 'X'   ? Eigen::Vector3d::UnitX()
                               : channel[0] == 'Y' ? Eigen::Vector3d::UnitY()
                                                   : Eigen::Vector3d::UnitZ();
  return Eigen::AngleAxisd(a, axis).toRotationMatrix();
}

}  // namespace

BvhResult load_bvh(const std::string& path) {
  BvhResult result;
  std::ifstream in(path);
  if (!in) {
    result.error = path + ": cannot open";
    return result;
  }
  std::stringstream text;
  text << in.rdbuf();
  std::string all = text.str();
  for (char& c : all) {
    if (c == '\r') c = ' ';  // CRLF and LF lines both
  }
  std::istringstream s(all);
  std::vector<BvhJoint> joints;
  std::vector<int> stack;
  int channel_count = 0;
  std::string tok;
  bool end_site = false;
  while (s >> tok) {
    if (tok == "ROOT" || tok == "JOINT") {
      BvhJoint j;
      s >> j.name;
      j.parent = stack.empty() ? -1 : stack.back();
      joints.push_back(j);
      end_site = false;
    } else if (tok == "End") {
      s >> tok;  // "Site"
      end_site = true;
    } else if (tok == "{") {
      stack.push_back(end_site ? -2 : static_cast<int>(joints.size()) - 1);
    } else if (tok == "}") {
      if (!stack.empty()) stack.pop_back();
      // The parent of the next joint is the innermost real joint.
      while (!stack.empty() && stack.back() == -2) stack.pop_back();
      end_site = false;
    } else if (tok == "OFFSET") {
      Eigen::Vector3d o;
      s >> o.x() >> o.y() >> o.z();
      if (!end_site && !joints.empty()) joints.back().offset = o;
    } else if (tok == "CHANNELS") {
      int n = 0;
      s >> n;
      joints.back().first_channel = channel_count;
      for (int k = 0; k < n; ++k) {
        s >> tok;
        joints.back().channels.push_back(tok);
      }
      channel_count += n;
    } else if (tok == "MOTION") {
      break;
    }
  }
  int frames = 0;
  s >> tok >> frames;                             // Frames: N
  s >> tok >> tok >> result.motion.frame_time_s;  // Frame Time: t
  if (joints.empty() || frames <= 0 || !(result.motion.frame_time_s > 0)) {
    result.error = path + ": not a BVH file with HIERARCHY and MOTION";
    return result;
  }
  std::array<int, kJointCount> index{};
  for (int i = 0; i < kJointCount; ++i) {
    index[static_cast<std::size_t>(i)] = -1;
    for (std::size_t j = 0; j < joints.size(); ++j) {
      if (joints[j].name == kCmuName[static_cast<std::size_t>(i)])
        index[static_cast<std::size_t>(i)] = static_cast<int>(j);
    }
    if (index[static_cast<std::size_t>(i)] < 0) {
      result.error = path + ": joint " + kCmuName[static_cast<std::size_t>(i)] + " missing";
      return result;
    }
  }
  std::vector<double> values(static_cast<std::size_t>(channel_count));
  std::vector<Eigen::Isometry3d> global(joints.size());
  for (int f = 0; f < frames; ++f) {
    for (double& v : values) {
      if (!(s >> v)) {
        result.error = path + ": frame " + std::to_string(f + 1) + " is short";
        return result;
      }
    }
    for (std::size_t j = 0; j < joints.size(); ++j) {
      Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
      local.translation() = joints[j].offset;
      Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
      for (std::size_t c = 0; c < joints[j].channels.size(); ++c) {
        const std::string& ch = joints[j].channels[c];
        const double v = values[static_cast<std::size_t>(joints[j].first_channel) + c];
        if (ch.find("position") != std::string::npos) {
          local.translation()[ch[0] - 'X'] += v;
        } else {
          rot = rot * axis_rotation(ch, v);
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
