#pragma once
// CANopen master of the six CiA 402 drives, run by the control loop once per cycle, never
// blocking: boot (NMT reset communication, SDO configuration of every drive, NMT start) is a
// state machine spread over cycles; then every cycle sends the RPDOs and a SYNC and reads the
// TPDOs, heartbeats and EMCYs that arrived since the last cycle.
//
// Per cycle the loop calls receive(now) (evidence in: frames, timeouts, bus state), reads
// feedback(), decides, then calls transmit(now, q_target, enable); cycle() is both in one call.
// A fault is latched in the receive() of the cycle whose frames (or elapsed timeout) carry the
// evidence, so a quick_stop_all() issued before that cycle's transmit() reaches the drives on
// the same cycle's SYNC. Faults are never cleared automatically: fault_reset() is the one,
// explicit recovery step. See docs/drives.md.
#include <array>
#include <cstdint>

#include "core/arm.hpp"
#include "core/time.hpp"
#include "firmware/drives/boot_plan.hpp"
#include "firmware/drives/cia402.hpp"
#include "firmware/drives/drive_config.hpp"
#include "firmware/drives/drive_fault.hpp"
#include "firmware/drives/joint_units.hpp"
#include "firmware/drives/pdo.hpp"
#include "firmware/drives/sdo.hpp"
#include "hal/can_port.hpp"
#include "hal/clock.hpp"

namespace aca {

// Where one drive is in the master's boot sequence.
enum class DrivePhase : std::uint8_t {
  kIdle,         // before the first cycle
  kWaitBootUp,   // NMT reset communication sent, waiting for the boot-up message
  kConfiguring,  // running the SDO boot plan
  kStarting,     // configured; NMT start goes out with the next transmit()
  kOperational,  // NMT operational: cyclic PDOs, CiA 402 state machine
  kFailed,       // boot failed; only fault_reset() restarts the boot
};

struct JointFeedback {
  double q_rad = 0.0;           // position actual of the last TPDO
  double velocity_rad_s = 0.0;  // position difference over the SYNC period
  TimeNs sample_time = -1;      // the SYNC the last TPDO answered (-1: none yet)
  bool fresh = false;           // a TPDO arrived in this cycle's receive()
  std::uint16_t statusword = 0;
  cia402::State state = cia402::State::kUnknown;
  DrivePhase phase = DrivePhase::kIdle;
  std::uint16_t last_emcy_code = 0;
  DriveFault fault;                    // first fault of this drive since the last fault_reset()
  std::array<char, 32> device_name{};  // 0x1008 as read at boot (truncated, NUL-terminated)
};

struct DriveCounters {
  std::uint32_t rx_frames = 0;
  std::uint32_t tx_frames = 0;
  std::uint32_t tx_refused = 0;    // send() returned 0 or -1
  std::uint32_t rx_unknown = 0;    // ids we do not use, extended or from unknown nodes
  std::uint32_t rx_malformed = 0;  // a known id with the wrong dlc, RTR, or an unexpected SDO
  std::uint32_t sdo_retries = 0;
  std::uint32_t tpdo_missed = 0;  // operational drive without a TPDO in a cycle
};

struct DriveFeedback {
  std::array<JointFeedback, kArmJoints> joints{};
  JointVector q_actual_rad = JointVector::Zero();
  JointVector velocity_rad_s = JointVector::Zero();
  bool booted = false;           // every drive NMT operational
  bool all_enabled = false;      // every drive in operation enabled
  TimeNs all_enabled_at = -1;    // first time all_enabled became true (-1: never)
  bool ever_enabled = false;     // some drive reported operation enabled since the master began
  bool quick_stop = false;       // quick_stop_all() latched, until fault_reset()
  bool shut_down = false;        // shut_down() done: drives disabled, NMT pre-operational
  bool bus_off_latched = false;  // a bus-off since the last accepted fault_reset()
  bool bus_restarted = false;    // ... and the controller has been restarted since
  DriveFault fault;              // first fault of any drive or of the bus since fault_reset()
  hal::BusState bus_state = hal::BusState::kErrorActive;
  DriveCounters counters;
};

class DriveMaster {
 public:
  // sync_clock (optional) is read again after each SYNC has gone out: the stamp transmit() was
  // given is then known to within that spread, and feedback whose stamps are not known to a
  // tenth of their spacing is no evidence for the speed and acceleration checks (a sender
  // preempted between its clock read and the SYNC). nullptr: the stamps are exact (lockstep).
  DriveMaster(const DriveConfig& config, hal::CanPort& port,
              const hal::Clock* sync_clock = nullptr);

  // Drains the port (bounded), updates feedback and latches faults. Call first in a cycle.
  void receive(TimeNs now);
  // Boot steps, or the RPDOs (controlword + target) and the SYNC, and the master's heartbeat
  // when it is due. q_target_rad is used only by drives in operation enabled with enable set:
  // every other drive is sent its own actual position, so a drive never jumps when it is
  // enabled. The caller must start the path from feedback().q_actual_rad. Without enable the
  // drives are kept in switch on disabled (no voltage on the motors).
  void transmit(TimeNs now, const JointVector& q_target_rad, bool enable);
  void cycle(TimeNs now, const JointVector& q_target_rad, bool enable) {
    receive(now);
    transmit(now, q_target_rad, enable);
  }
  const DriveFeedback& feedback() const { return feedback_; }

  // Every drive to quick stop active from the next transmit() on, until fault_reset(). A drive
  // with a latched fault of its own is sent quick stop as well, whatever the caller does.
  void quick_stop_all();
  // The explicit recovery: clears the latched faults and the quick stop, sends a fault reset
  // (rising edge of controlword bit 7) to drives in fault, re-arms the heartbeat consumers and
  // restarts the boot of failed drives. Drives re-enable only when transmit() is given enable.
  // After a bus-off it waits for the kernel's restart of the controller (the port's
  // restart_count past the one at the bus-off, the bus no longer off): before that the reset is
  // refused (false, everything stays latched); after it every drive is booted again, since
  // none can be trusted to have kept its state (the heartbeat consumers quick-stopped them).
  bool fault_reset();
  // The orderly end (the arm already at standstill): from the next transmit() on, every drive
  // gets CiA 402 shutdown (operation enabled -> ready to switch on), then disable voltage
  // (-> switch on disabled), each step waiting for the statuswords (at most the transition
  // timeout, latched when it runs out); then NMT enter pre-operational to every node, after
  // which transmit() sends only the master's heartbeat. feedback().shut_down tells when.
  void shut_down();

  // Service data while operational (commissioning reads 0x6063): an expedited SDO upload of one
  // object from joint's drive, sent at once. False when the drive is not operational or a
  // transfer is pending; the outcome (kDone with upload_value(), kAborted, kTimedOut after the
  // SDO timeout) is upload_status(joint) from a later receive() on.
  bool request_upload(int joint, std::uint16_t index, std::uint8_t sub, TimeNs now);
  canopen::SdoClient::Status upload_status(int joint) const {
    return channels_[static_cast<std::size_t>(joint)].sdo.status();
  }
  std::uint32_t upload_value(int joint) const {
    return channels_[static_cast<std::size_t>(joint)].sdo.value();
  }

 private:
  enum class ShutdownStep : std::uint8_t { kNone, kShutdown, kDisableVoltage, kPreOperational };

  struct Channel {
    std::uint8_t node = 0;
    JointUnits units;
    canopen::BootPlan plan{};
    int step = 0;
    int retries = 0;
    bool send_timeout_abort = false;
    canopen::SdoClient sdo;
    bool heartbeat_armed = false;
    TimeNs last_heartbeat = 0;
    TimeNs last_tpdo = 0;  // receive() time of the last TPDO (or of NMT start)
    std::int32_t actual_counts = 0;
    bool have_position = false;
    bool have_velocity = false;         // two TPDOs since the boot: an acceleration can be checked
    TimeNs last_dt = 0;                 // SYNC spacing of the last velocity (for the acceleration)
    TimeNs sample_spread = 0;           // stamp error bound of the last sample (send_sync())
    TimeNs previous_sample_spread = 0;  // ... and of the one before it
    bool enable_commanded = false;      // enable sent, and not since withdrawn and acknowledged
    cia402::Goal goal = cia402::Goal::kDisabled;  // of the last transmit()
    cia402::State waiting_state = cia402::State::kUnknown;
    TimeNs waiting_since = -1;  // -1: not waiting for a transition
    bool fault_reset_pending = false;
  };

  void start_boot(TimeNs now);
  void dispatch(const hal::CanRxFrame& rx, TimeNs now);
  void on_tpdo(int joint, const hal::CanFrame& frame, TimeNs now);
  void check_plausible(int joint, double previous_velocity, TimeNs dt, cia402::State previous,
                       TimeNs now);
  void on_heartbeat(int joint, const hal::CanFrame& frame, TimeNs now);
  void on_emcy(int joint, const hal::CanFrame& frame, TimeNs now);
  void advance_boot(int joint, TimeNs now);
  void check_timeouts(int joint, TimeNs now);
  void keep_device_name(int joint);
  void check_bus(TimeNs now);
  void update_summary(TimeNs now);
  void transmit_boot(int joint, TimeNs now);
  void transmit_cyclic(int joint, const JointVector& q_target_rad, bool enable);
  void transmit_shutdown(TimeNs now);
  bool shutdown_step_reached(const JointFeedback& f) const;
  void transmit_heartbeat(TimeNs now);
  void latch(int joint, DriveFaultKind kind, TimeNs now, std::uint32_t code);
  bool send(const hal::CanFrame& frame);
  void send_sync(TimeNs now);

  DriveConfig config_;
  hal::CanPort& port_;
  const hal::Clock* sync_clock_;
  std::array<Channel, kArmJoints> channels_{};
  std::array<std::int8_t, 128> joint_of_node_{};
  TimeNs boot_started_at_ = -1;
  TimeNs last_sync_ = -1;
  TimeNs last_sync_spread_ = 0;  // the clock's advance while the last SYNC went out
  TimeNs last_now_ = 0;
  TimeNs fault_reset_sync_ = -1;  // the last SYNC before fault_reset()
  TimeNs sdo_timeout_ = 0;
  TimeNs transition_timeout_ = 0;
  TimeNs heartbeat_timeout_ = 0;
  TimeNs boot_timeout_ = 0;
  TimeNs master_heartbeat_period_ = 0;
  TimeNs next_master_heartbeat_ = -1;  // -1: the first transmit() sends one
  ShutdownStep shutdown_ = ShutdownStep::kNone;
  std::uint32_t restarts_at_bus_off_ = 0;
  TimeNs shutdown_step_since_ = -1;
  std::uint32_t tx_full_seen_ = 0;
  bool send_failed_ = false;
  DriveFeedback feedback_;
};

}  // namespace aca
