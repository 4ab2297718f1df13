#pragma once
// One simulated CiA 402 servo drive on a SimCanBus: NMT slave, SDO server for the objects the
// master configures, the CiA 402 state machine driven by the controlword of RPDO1 at SYNC,
// TPDO1 on SYNC, cyclic synchronous position tracking (second order with velocity feedforward,
// velocity and acceleration limits), following-error detection -> fault + EMCY, heartbeat
// producer, and a heartbeat consumer of the master (0x1016): a missed master heartbeat is acted
// on as 0x6007 says (quick stop), the quick stop as 0x605A says. It holds the true joint angle
// (ground truth for the sim cell).
#include <cstdint>

#include "firmware/drives/cia402.hpp"
#include "firmware/drives/drive_config.hpp"
#include "firmware/drives/joint_units.hpp"
#include "platform/sim/sim_can_bus.hpp"

namespace aca::sim {

struct SimDriveDynamics {
  double natural_frequency_rad_s = 100.0;  // position loop bandwidth
  double damping = 1.0;
  double velocity_limit_rad_s = 3.0;  // joint side
  double acceleration_limit_rad_s2 = 30.0;
  double step_s = 0.0005;                // integration step
  double following_error_time_s = 0.01;  // 0x6066: error above the window this long -> fault
};

class SimDrive final : public SimCanNode {
 public:
  SimDrive(SimCanBus& bus, std::uint8_t node, const JointDriveConfig& joint,
           const SimDriveDynamics& dynamics, double q0_rad);
  // The bus holds a pointer to this drive: never copied or moved.
  SimDrive(const SimDrive&) = delete;
  SimDrive& operator=(const SimDrive&) = delete;

  void on_frame(const hal::CanFrame& frame, TimeNs now) override;
  void advance(TimeNs now) override;
  // The drive is powered at time t: its motion starts there, not at 0 (a paced cell boots at the
  // monotonic clock's uptime, hours of 0.5 ms steps of a drive standing still).
  void power_on_at(TimeNs t) { motion_time_ = t; }

  double q_rad() const { return q_rad_; }
  double velocity_rad_s() const { return v_rad_s_; }
  cia402::State state() const { return state_; }
  std::uint8_t node() const { return node_; }
  bool operational() const { return nmt_ == Nmt::kOperational; }
  bool pre_operational() const { return nmt_ == Nmt::kPreOperational; }
  // The master's heartbeat was missed (0x1016 consumer timeout) since the last reset.
  bool master_heartbeat_missed() const { return master_missed_; }
  // When the consumer's time ran out (the last master heartbeat plus the 0x1016 time: the
  // evidence) and when the drive saw it (-1: not since the last reset).
  TimeNs master_lost_deadline() const { return master_lost_deadline_; }
  TimeNs master_lost_seen_at() const { return master_lost_seen_at_; }

  // --- fault injection ---
  // A drive fault with this EMCY error code (default: continuous over-current).
  void inject_fault(std::uint16_t emcy_code = 0x2310);
  // The heartbeat producer stops (true) or resumes (false).
  void set_heartbeat_lost(bool lost) { heartbeat_lost_ = lost; }
  // The drive ignores shutdown and stays in "switch on disabled" (e.g. STO input open). A drive
  // that is switched on when it starts refusing loses its power stage at once, as with STO.
  void set_refuse_switch_on(bool refuse);
  // The joint is mechanically blocked: it cannot move, so a moving target ends in a following
  // error.
  void set_jammed(bool jammed) { jammed_ = jammed; }
  // Another drive's identity (0x1018), as a wrong part on the bus would report.
  void set_identity(std::uint32_t vendor_id, std::uint32_t product_code) {
    vendor_id_ = vendor_id;
    product_code_ = product_code;
  }
  // --- commissioning faults: a drive parameterised otherwise than the config assumes ---
  // Position polarity (0x607E bit 7) set: the motor turns against the target's sense, while the
  // position actual value (0x6064) is reported in the target's sense, so only the internal
  // value (0x6063, the encoder's increments) shows it; the joint moves the wrong way.
  void set_polarity_inverted(bool inverted) { polarity_ = inverted ? -1 : 1; }
  // A home offset (0x607C) in counts: 0x6064 = polarity * 0x6063 + offset, so the joint's zero is
  // off by offset counts.
  void set_home_offset_counts(std::int32_t counts) { home_offset_counts_ = counts; }

 private:
  enum class Nmt : std::uint8_t { kPreOperational, kOperational, kStopped };
  struct Entry {
    std::uint32_t* value;
    std::uint8_t size;
    bool writable;
  };

  void on_nmt(const hal::CanFrame& frame);
  void on_sdo(const hal::CanFrame& frame);
  void start_name_upload();
  void on_upload_segment(std::uint8_t cmd);
  void on_sync(TimeNs now);
  void reset_communication();
  bool lookup(std::uint16_t index, std::uint8_t sub, Entry& out, std::uint32_t& abort);
  std::uint32_t check_write(std::uint16_t index, std::uint8_t sub, std::uint32_t value) const;
  void apply_controlword(std::uint16_t cw);
  void enter_fault(std::uint16_t emcy_code);
  void step_motion(double dt);
  void watch_master(TimeNs now);
  bool is_master_heartbeat(const hal::CanFrame& frame) const;
  void on_master_lost();
  // Quick stop option 0x605A: after the ramp, switch on disabled (1, 2) or hold (5, 6).
  bool quick_stop_disables() const { return quick_stop_option_ == 1 || quick_stop_option_ == 2; }
  std::uint16_t statusword() const;
  // 0x6064/0x607A (the master's counts) <-> 0x6063 (the encoder's increments).
  std::int32_t internal_from_user(std::int32_t user) const {
    return polarity_ * (user - home_offset_counts_);
  }
  std::int32_t user_from_internal(std::int32_t internal) const {
    return polarity_ * internal + home_offset_counts_;
  }

  SimCanBus& bus_;
  std::uint8_t node_;
  JointUnits units_;
  double quick_stop_decel_rad_s2_;  // the drive's configured quick-stop deceleration (0x6085)
  SimDriveDynamics dyn_;
  TimeNs now_ = 0;
  TimeNs motion_time_ = 0;

  // Object dictionary (values as u32, sized by lookup()).
  std::uint32_t device_type_ = 0x00020192;  // CiA 402, servo drive
  std::uint32_t heartbeat_ms_ = 0;
  std::uint32_t rpdo_cob_ = 0;
  std::uint32_t rpdo_type_ = 0;
  std::uint32_t rpdo_count_ = 0;
  std::uint32_t rpdo_map_[2]{};
  std::uint32_t tpdo_cob_ = 0;
  std::uint32_t tpdo_type_ = 0;
  std::uint32_t tpdo_count_ = 0;
  std::uint32_t tpdo_map_[2]{};
  std::uint32_t mode_ = 0;
  std::uint32_t following_window_counts_ = 0;
  std::uint32_t controlword_ = 0;
  std::uint32_t target_counts_ = 0;
  std::uint32_t status_value_ = 0;
  std::uint32_t position_value_ = 0;
  std::uint32_t internal_value_ = 0;  // 0x6063
  std::int32_t polarity_ = 1;
  std::int32_t home_offset_counts_ = 0;
  std::uint32_t vendor_id_ = 0x00000ACA;  // 0x1018: the default DriveIdentity's
  std::uint32_t product_code_ = 0x00003016;
  std::uint32_t heartbeat_consumer_ = 0;  // 0x1016 sub 1: node << 16 | time in ms
  std::uint32_t abort_connection_ = 1;    // 0x6007 (CiA 402 default: fault)
  std::uint32_t quick_stop_option_ = 2;   // 0x605A (CiA 402 default)
  TimeNs master_heartbeat_at_ = -1;       // last master heartbeat (-1: none since reset)
  bool master_missed_ = false;
  TimeNs master_lost_deadline_ = -1;
  TimeNs master_lost_seen_at_ = -1;
  // The segmented upload of the device name (0x1008) in progress, if any.
  bool name_upload_active_ = false;
  bool name_upload_toggle_ = false;
  int name_upload_offset_ = 0;

  Nmt nmt_ = Nmt::kPreOperational;
  cia402::State state_ = cia402::State::kSwitchOnDisabled;
  bool rpdo_pending_ = false;
  std::uint16_t pending_cw_ = 0;
  std::int32_t pending_target_ = 0;
  std::uint16_t last_cw_ = 0;
  bool following_error_ = false;
  TimeNs next_heartbeat_ = 0;

  // Motion: joint-side truth, and the interpolated CSP reference between the last two targets.
  double q_rad_;
  double v_rad_s_ = 0.0;
  double ref_from_rad_;
  double ref_to_rad_;
  double ref_v_rad_s_ = 0.0;
  TimeNs ref_start_ = 0;
  TimeNs last_sync_ = -1;
  TimeNs sync_period_ = 4 * kNsPerMs;
  double over_window_s_ = 0.0;

  bool heartbeat_lost_ = false;
  bool refuse_switch_on_ = false;
  bool jammed_ = false;
};

}  // namespace aca::sim
