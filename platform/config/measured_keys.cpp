#include "platform/config/measured_keys.hpp"

#include <cmath>

namespace aca::config {
namespace {

const Config& shipped() {
  static const Config kDefaults;
  return kDefaults;
}

// Within 1e-9 of the default counts as the default: a value converted on reading (degrees to
// radians) is not bit-identical to the struct's; any measured change is far larger.
bool near(double a, double b, double tolerance = 1e-9) {
  return std::abs(a - b) <= tolerance;
}

template <typename Fn>
bool every_joint(Fn&& same) {
  for (std::size_t j = 0; j < kArmJoints; ++j) {
    if (!same(j)) return false;
  }
  return true;
}

bool vec3_default(const Eigen::Vector3d& v, const Eigen::Vector3d& d) {
  return near(v.x(), d.x()) && near(v.y(), d.y()) && near(v.z(), d.z());
}

// The mount's angles as the config writes them (degrees, 4 decimals in box.toml): 1e-3 deg.
bool mount_angles_default(const CameraMount& m, const CameraMount& d) {
  constexpr double kTolRad = 1e-3 * M_PI / 180.0;
  return near(m.roll_rad, d.roll_rad, kTolRad) && near(m.pitch_rad, d.pitch_rad, kTolRad) &&
         near(m.yaw_rad, d.yaw_rad, kTolRad);
}

constexpr MeasuredKey kMeasured[] = {
    {"drives.identity.vendor_id", "0x1018 sub 1 as a drive reports it (aca commission: drives)",
     [](const Config& c) {
       return c.drives.identity.vendor_id == shipped().drives.identity.vendor_id;
     }},
    {"drives.identity.product_code", "0x1018 sub 2 as a drive reports it",
     [](const Config& c) {
       return c.drives.identity.product_code == shipped().drives.identity.product_code;
     }},
    {"drives.joints.direction", "motor sense per joint (aca commission: jog)",
     [](const Config& c) {
       return every_joint([&](std::size_t j) {
         return c.drives.joints[j].direction == shipped().drives.joints[j].direction;
       });
     }},
    {"drives.joints.offset_rad", "joint angle at encoder count 0, at the zero marks (jog)",
     [](const Config& c) {
       return every_joint([&](std::size_t j) {
         return near(c.drives.joints[j].offset_rad, shipped().drives.joints[j].offset_rad);
       });
     }},
    {"drives.joints.quick_stop_decel_radps2", "each joint's braking on a quick stop",
     [](const Config& c) {
       return every_joint([&](std::size_t j) {
         return near(c.drives.joints[j].quick_stop_decel_radps2,
                     shipped().drives.joints[j].quick_stop_decel_radps2);
       });
     }},
    {"robot.limits.q_min_deg", "soft lower limit per joint, inside the mechanical stops",
     [](const Config& c) {
       return every_joint([&](std::size_t j) {
         const int i = static_cast<int>(j);
         return near(c.robot.limits.q_min_rad[i], shipped().robot.limits.q_min_rad[i]);
       });
     }},
    {"robot.limits.q_max_deg", "soft upper limit per joint, inside the mechanical stops",
     [](const Config& c) {
       return every_joint([&](std::size_t j) {
         const int i = static_cast<int>(j);
         return near(c.robot.limits.q_max_rad[i], shipped().robot.limits.q_max_rad[i]);
       });
     }},
    {"camera.mount.position_base_m", "the Kinect's position (aca calibrate)",
     [](const Config& c) {
       return vec3_default(c.camera.mount.position_base_m, shipped().camera.mount.position_base_m);
     }},
    {"camera.mount.rpy_deg", "the Kinect's orientation (aca calibrate)",
     [](const Config& c) { return mount_angles_default(c.camera.mount, shipped().camera.mount); }},
    {"inputs.can_id", "the safety relay's configured CAN id",
     [](const Config& c) { return c.inputs.can_id == shipped().inputs.can_id; }},
    {"commissioning.cell_min_base_m", "the fence's lower corner in the base frame",
     [](const Config& c) {
       return vec3_default(c.commissioning.cell_min_base_m,
                           shipped().commissioning.cell_min_base_m);
     }},
    {"commissioning.cell_max_base_m", "the fence's upper corner in the base frame",
     [](const Config& c) {
       return vec3_default(c.commissioning.cell_max_base_m,
                           shipped().commissioning.cell_max_base_m);
     }},
};

}  // namespace

std::span<const MeasuredKey> measured_keys() {
  return kMeasured;
}

std::vector<const MeasuredKey*> measured_keys_at_default(const Config& config) {
  std::vector<const MeasuredKey*> out;
  for (const MeasuredKey& k : kMeasured) {
    if (k.at_default(config)) out.push_back(&k);
  }
  return out;
}

}  // namespace aca::config
