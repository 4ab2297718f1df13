#include "platform/config/drive_config_reader.hpp"

#include <cmath>
#include <cstring>
#include <string>

namespace aca::config {

namespace {

// Two drives on one node id answer each other's SDOs and PDOs: the bus cannot work. The master's
// id is a node of the bus as well.
void check_node_ids(Section& bus, const CanBusConfig& out) {
  for (std::size_t j = 0; j < out.node_ids.size(); ++j) {
    for (std::size_t k = 0; k < j; ++k) {
      if (out.node_ids[j] == out.node_ids[k]) {
        bus.error_at("node_ids", "node id " + std::to_string(out.node_ids[j]) +
                                     " is given to joints " + std::to_string(k + 1) + " and " +
                                     std::to_string(j + 1));
        return;
      }
    }
    if (out.node_ids[j] == out.master_node_id) {
      bus.error_at("master_node_id",
                   "is the node id of joint " + std::to_string(j + 1) + "'s drive");
      return;
    }
  }
}

void read_bus(Section& bus, CanBusConfig& out) {
  bus.doc("CAN backend: the simulated bus and drives, or a SocketCAN interface")
      .choice("backend", out.backend,
              {{"sim", CanBackend::kSim}, {"socketcan", CanBackend::kSocketCan}});
  std::string interface(out.interface.data());
  bus.doc("SocketCAN interface").text("interface", interface);
  if (interface.empty() || interface.size() >= out.interface.size()) {
    bus.error_at("interface", "must be 1 to 15 characters");
  } else {
    out.interface.fill('\0');
    std::memcpy(out.interface.data(), interface.data(), interface.size());
  }
  bus.doc("bus bit rate (for the load check)")
      .integer_as("bitrate_bps", out.bitrate_bps, 10'000, 1'000'000);
  double ids[kArmJoints];
  for (int j = 0; j < kArmJoints; ++j) ids[j] = out.node_ids[static_cast<std::size_t>(j)];
  bus.doc("CANopen node id of each joint's drive").reals("node_ids", ids, kArmJoints, 1, 127);
  for (int j = 0; j < kArmJoints; ++j) {
    if (ids[j] != static_cast<int>(ids[j])) bus.error_at("node_ids", "must be integers");
    out.node_ids[static_cast<std::size_t>(j)] = static_cast<std::uint8_t>(ids[j]);
  }
  bus.doc("the drives' heartbeat producer time")
      .real("heartbeat_period_s", out.heartbeat_period_s, 0.01, 10.0);
  bus.doc("the master's own node id: its heartbeat's (0x700 + id), which the drives consume")
      .integer_as("master_node_id", out.master_node_id, 1, 127);
  bus.doc("the master's heartbeat producer time")
      .real("master_heartbeat_period_s", out.master_heartbeat_period_s, 0.01, 10.0);
  bus.doc(
         "each drive's consumer time for the master's heartbeat (0x1016); past it the drive "
         "quick-stops (0x6007)")
      .real("master_heartbeat_timeout_s", out.master_heartbeat_timeout_s, 0.02, 60.0);
  check_node_ids(bus, out);
  if (out.master_heartbeat_timeout_s <= out.master_heartbeat_period_s * 1.5) {
    bus.error_at("master_heartbeat_timeout_s",
                 "must exceed 1.5 x master_heartbeat_period_s (one late heartbeat is no loss)");
  }
  bus.finish();
}

// Reads one per-joint array; get/set move between the array and the joints' configs.
template <typename Get, typename Set>
void read_joint_array(Section& s, std::string_view key, DriveConfig& out, double min, double max,
                      bool integers, Get get, Set set) {
  double values[kArmJoints];
  for (int j = 0; j < kArmJoints; ++j) values[j] = get(out.joints[static_cast<std::size_t>(j)]);
  s.reals(key, values, kArmJoints, min, max);
  for (int j = 0; j < kArmJoints; ++j) {
    if (integers && values[j] != std::floor(values[j])) s.error_at(key, "must be integers");
    set(out.joints[static_cast<std::size_t>(j)], values[j]);
  }
}

void read_joints(Section& s, DriveConfig& out) {
  read_joint_array(
      s.doc("motor revolutions per joint revolution, each joint"), "gear_ratio", out, 1.0, 1000.0,
      false, [](const JointDriveConfig& c) { return c.gear_ratio; },
      [](JointDriveConfig& c, double v) { c.gear_ratio = v; });
  read_joint_array(
      s.doc("motor encoder counts per motor revolution, each joint"), "encoder_counts_per_rev", out,
      16, 1 << 24, true,
      [](const JointDriveConfig& c) { return static_cast<double>(c.encoder_counts_per_rev); },
      [](JointDriveConfig& c, double v) {
        c.encoder_counts_per_rev = static_cast<std::int32_t>(v);
      });
  read_joint_array(
      s.doc("quick-stop deceleration of each joint (0x6085, joint side): the drives brake at it, "
            "the guard's stopping time T_s assumes it"),
      "quick_stop_decel_radps2", out, 0.1, 1000.0, false,
      [](const JointDriveConfig& c) { return c.quick_stop_decel_radps2; },
      [](JointDriveConfig& c, double v) { c.quick_stop_decel_radps2 = v; });
  read_joint_array(
      s.doc("motor sense against the D-H joint sense (1 or -1), each joint"), "direction", out, -1,
      1, true, [](const JointDriveConfig& c) { return static_cast<double>(c.direction); },
      [](JointDriveConfig& c, double v) { c.direction = static_cast<std::int8_t>(v); });
  read_joint_array(
      s.doc("joint angle at encoder count 0, each joint"), "offset_rad", out, -2 * M_PI, 2 * M_PI,
      false, [](const JointDriveConfig& c) { return c.offset_rad; },
      [](JointDriveConfig& c, double v) { c.offset_rad = v; });
  for (const JointDriveConfig& c : out.joints) {
    if (c.direction == 0) s.error_at("direction", "must be 1 or -1");
    // One joint revolution either side of the offset must fit the drive's int32 position.
    if (c.gear_ratio * c.encoder_counts_per_rev >= 2147483647.0)
      s.error_at("gear_ratio", "gear_ratio * encoder_counts_per_rev must stay below 2^31");
  }
  s.finish();
}

}  // namespace

void read_drive_config(Section& section, DriveConfig& out) {
  Section bus = section.sub("bus");
  read_bus(bus, out.bus);
  Section joints = section.sub("joints");
  read_joints(joints, out);
  section.doc("one SDO round trip").real("sdo_timeout_s", out.sdo_timeout_s, 0.001, 1.0);
  section.doc("retries after an SDO timeout").integer_as("sdo_retries", out.sdo_retries, 0, 10);
  section.doc("each CiA 402 transition")
      .real("transition_timeout_s", out.transition_timeout_s, 0.01, 5.0);
  section.doc("heartbeat consumer time")
      .real("heartbeat_timeout_s", out.heartbeat_timeout_s, 0.01, 30.0);
  section.doc("reset communication -> every drive started")
      .real("boot_timeout_s", out.boot_timeout_s, 0.1, 60.0);
  section.doc("joint side; written to 0x6065 in counts")
      .real("following_error_window_rad", out.following_error_window_rad, 1e-4, 1.0);
  section
      .doc(
          "0x605A, written at boot: 1 or 2 ramp then switch on disabled, 5 or 6 ramp then hold "
          "in quick stop active (slow-down ramp / quick-stop ramp)")
      .integer_as("quick_stop_option", out.quick_stop_option, 1, 6);
  if (!quick_stop_option_allowed(out.quick_stop_option))
    section.error_at("quick_stop_option", "must be 1, 2, 5 or 6 (a quick stop that ramps)");
  section
      .doc(
          "a test bench: real drives (bus.backend = socketcan) may run with a simulated camera; "
          "refused otherwise, since such a cell does not see the people in it")
      .boolean("bench", out.bench);
  Section identity = section.sub("identity");
  identity.doc("vendor id every drive must report in 0x1018 sub 1 (checked at boot)")
      .integer_as("vendor_id", out.identity.vendor_id, 0, 0xFFFFFFFFll);
  identity.doc("product code every drive must report in 0x1018 sub 2 (checked at boot)")
      .integer_as("product_code", out.identity.product_code, 0, 0xFFFFFFFFll);
  identity.finish();
  if (out.heartbeat_timeout_s <= out.bus.heartbeat_period_s * 1.5) {
    section.error_at("heartbeat_timeout_s",
                     "must exceed 1.5 x drives.bus.heartbeat_period_s (one late heartbeat is no "
                     "loss)");
  }
}

void set_feedback_plausibility(const JointLimits& limits, DriveConfig& out) {
  for (int j = 0; j < kArmJoints; ++j) {
    JointDriveConfig& joint = out.joints[static_cast<std::size_t>(j)];
    joint.feedback_q_min_rad = limits.q_min_rad[j] - kFeedbackRangeMarginRad;
    joint.feedback_q_max_rad = limits.q_max_rad[j] + kFeedbackRangeMarginRad;
    joint.feedback_speed_max_rad_s = kFeedbackSpeedFactor * limits.qd_max_radps[j];
    joint.feedback_accel_max_rad_s2 = kFeedbackAccelFactor * limits.qdd_max_radps2[j];
  }
}

}  // namespace aca::config
