#pragma once
// One simulated CiA 402 servo drive on a SimCanBus: NMT slave, SDO server for the objects the
// master configures, the CiA 402 state machine driven by the controlword of RPDO1 at SYNC,
// TPDO1 on SYNC, cyclic synchronous position tracking (second order with velocity feedforward,
// velocity and acceleration limits), following-error detection -> fault + EMCY, heartbeat
// producer. It holds the true joint angle (ground truth for the sim cell).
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

  double q_rad() const { return q_rad_; }
  double velocity_rad_s() const { return v_rad_s_; }
  cia402::State state() const { return state_; }
  std::uint8_t node() const { return node_; }
  bool operational() const { return nmt_ == Nmt::kOperational; }

  // --- fault injection ---
  // A drive fault with this EMCY error code (default: continuous over-current).
  void inject_fault(std::uint16_t emcy_code = 0x2310);
  // The heartbeat producer stops (true) or resumes (false).
  void set_heartbeat_lost(bool lost) { heartbeat_lost_ = lost; }
  // The drive ignores shutdown and stays in "switch on disabled" (e.g. STO input open).
  void set_refuse_switch_on(bool refuse) { refuse_switch_on_ = refuse; }
  // The joint is mechanically blocked: it cannot move, so a moving target ends in a following
  // error.
  void set_jammed(bool jammed) { jammed_ = jammed; }

 private:
  enum class Nmt : std::uint8_t { kPreOperational, kOperational, kStopped };
  struct Entry {
    std::uint32_t* value;
    std::uint8_t size;
    bool writable;
  };

  void on_nmt(const hal::CanFrame& frame);
  void on_sdo(const hal::CanFrame& frame);
  void on_sync(TimeNs now);
  void reset_communication();
  bool lookup(std::uint16_t index, std::uint8_t sub, Entry& out, std::uint32_t& abort);
  std::uint32_t check_write(std::uint16_t index, std::uint8_t sub, std::uint32_t value) const;
  void apply_controlword(std::uint16_t cw);
  void enter_fault(std::uint16_t emcy_code);
  void step_motion(double dt);
  std::uint16_t statusword() const;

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
