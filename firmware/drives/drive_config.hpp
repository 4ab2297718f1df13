#pragma once
// Configuration of the CAN bus and the six CiA 402 drives.
// Owned by the drives module; filled in by platform/config/drive_config_reader.cpp.
// The GRB3016's drive data are not public: the defaults below are assumptions (docs/drives.md).
#include <array>
#include <cstdint>
#include <limits>

#include "core/arm.hpp"

namespace aca {

enum class CanBackend : std::uint8_t { kSim, kSocketCan };

struct CanBusConfig {
  CanBackend backend = CanBackend::kSim;
  std::array<char, 16> interface { 'c', 'a', 'n', '0' };  // SocketCAN interface name
  std::uint32_t bitrate_bps = 1'000'000;
  std::array<std::uint8_t, kArmJoints> node_ids{1, 2, 3, 4, 5, 6};
  double heartbeat_period_s = 0.1;  // drives' heartbeat producer time (written to 0x1017)
  // The master's own heartbeat (its 0x1017): produced with this node id and period; every
  // drive's consumer (0x1016) watches it with master_heartbeat_timeout_s, and a drive that
  // misses it quick-stops (0x6007), so a dead master never leaves the arm holding torque
  // unsupervised.
  std::uint8_t master_node_id = 127;
  double master_heartbeat_period_s = 0.05;
  double master_heartbeat_timeout_s = 0.25;
};

// CiA 402 0x6007, abort connection option code: what a drive does when it loses the master.
inline constexpr std::uint16_t kAbortConnectionQuickStop = 3;
// CiA 402 0x605A, quick stop option codes the master may write (ramp, then switch on disabled:
// 1, 2; ramp, then stay in quick stop active holding the position: 5, 6). 0 (power off at once,
// the arm falls) and the current/voltage-limit codes are refused by the config reader.
inline constexpr bool quick_stop_option_allowed(std::int32_t code) {
  return code == 1 || code == 2 || code == 5 || code == 6;
}

// The identity every drive must report (0x1018 sub 1 vendor id, sub 2 product code); a drive
// that reports another is refused at boot (kIdentityMismatch) and never enabled. ASSUMPTION:
// the values of the simulated drive; the real GRB3016 drives' must be read on the cell.
struct DriveIdentity {
  std::uint32_t vendor_id = 0x00000ACA;
  std::uint32_t product_code = 0x00003016;
};

// Position units of one joint: q_rad = offset_rad + direction * 2 pi * counts /
// (encoder_counts_per_rev * gear_ratio). The encoder sits on the motor, before the gear.
struct JointDriveConfig {
  double gear_ratio = 100.0;                     // motor revolutions per joint revolution
  std::int32_t encoder_counts_per_rev = 131072;  // 17-bit absolute encoder
  std::int8_t direction = 1;                     // +1 or -1: motor sense vs the D-H joint sense
  double offset_rad = 0.0;                       // joint angle at encoder count 0
  // Quick-stop deceleration (CiA 402 0x6085, joint side): what the drive brakes at on a quick
  // stop or fault reaction. The separation guard's stopping time T_s uses the same value
  // (safety_config()); it must not exceed the robot's qdd_max, at which the controller's own
  // protective stop brakes (docs/drives.md). ASSUMPTION: the robot's deceleration limits.
  double quick_stop_decel_radps2 = 10.0;
  // Plausibility of the feedback: a TPDO beyond these latches kImplausibleFeedback. Unlimited
  // here; the config loader derives them from the robot's joint limits (drive_plausibility.hpp).
  double feedback_q_min_rad = -std::numeric_limits<double>::infinity();
  double feedback_q_max_rad = std::numeric_limits<double>::infinity();
  double feedback_speed_max_rad_s = std::numeric_limits<double>::infinity();
  double feedback_accel_max_rad_s2 = std::numeric_limits<double>::infinity();
};

// The wrist drives brake faster, as the robot's limits allow (robot_config.hpp qdd_max).
inline std::array<JointDriveConfig, kArmJoints> default_joint_drives() {
  std::array<JointDriveConfig, kArmJoints> joints{};
  constexpr std::array<double, kArmJoints> kQuickStop{10.0, 10.0, 10.0, 20.0, 20.0, 30.0};
  for (std::size_t j = 0; j < joints.size(); ++j) joints[j].quick_stop_decel_radps2 = kQuickStop[j];
  return joints;
}

struct DriveConfig {
  CanBusConfig bus;
  std::array<JointDriveConfig, kArmJoints> joints = default_joint_drives();
  double sdo_timeout_s = 0.05;               // one expedited SDO round trip
  std::int32_t sdo_retries = 2;              // retries after an SDO timeout (lost frames)
  double transition_timeout_s = 0.2;         // each CiA 402 state transition
  double heartbeat_timeout_s = 0.25;         // heartbeat consumer time (> producer period)
  double boot_timeout_s = 2.0;               // reset communication -> every drive operational (NMT)
  double following_error_window_rad = 0.05;  // joint side, written to 0x6065 in counts
  std::int32_t quick_stop_option = 6;        // 0x605A: quick stop ramp, then hold (CiA 402)
  DriveIdentity identity;
  // A test bench: real drives with a simulated camera are accepted (config check).
  bool bench = false;
};

}  // namespace aca
