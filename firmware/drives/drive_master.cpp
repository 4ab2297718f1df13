#include "firmware/drives/drive_master.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/drives/canopen.hpp"

namespace aca {

namespace {

using cia402::Goal;
using cia402::State;

// Bound on frames handled per receive(): a babbling node must not stall the cycle.
constexpr int kMaxFramesPerCycle = 256;

bool is_fault_state(State s) {
  return s == State::kFault || s == State::kFaultReactionActive;
}

// EMCY codes that are communication warnings, not drive faults (CiA 301 table 21).
bool is_warning(std::uint16_t code) {
  return code == 0x8110 || code == 0x8120 || code == 0x8140;
}

}  // namespace

DriveMaster::DriveMaster(const DriveConfig& config, hal::CanPort& port,
                         const hal::Clock* sync_clock)
    : config_(config),
      port_(port),
      sync_clock_(sync_clock),
      sdo_timeout_(from_seconds(config.sdo_timeout_s)),
      transition_timeout_(from_seconds(config.transition_timeout_s)),
      heartbeat_timeout_(from_seconds(config.heartbeat_timeout_s)),
      boot_timeout_(from_seconds(config.boot_timeout_s)),
      master_heartbeat_period_(from_seconds(config.bus.master_heartbeat_period_s)) {
  joint_of_node_.fill(-1);
  const auto ms = [](double s) { return static_cast<std::uint16_t>(s * 1e3 + 0.5); };
  canopen::BootParameters p;
  p.heartbeat_ms = ms(config.bus.heartbeat_period_s);
  p.master_node = config.bus.master_node_id;
  p.master_timeout_ms = ms(config.bus.master_heartbeat_timeout_s);
  p.quick_stop_option = static_cast<std::uint16_t>(config.quick_stop_option);
  p.vendor_id = config.identity.vendor_id;
  p.product_code = config.identity.product_code;
  for (int j = 0; j < kArmJoints; ++j) {
    Channel& c = channels_[static_cast<std::size_t>(j)];
    c.node = config.bus.node_ids[static_cast<std::size_t>(j)];
    c.units = JointUnits(config.joints[static_cast<std::size_t>(j)]);
    const double window_counts =
        config.following_error_window_rad * std::abs(c.units.counts_per_rad());
    p.following_error_counts = static_cast<std::uint32_t>(window_counts + 0.5);
    c.plan = canopen::make_boot_plan(c.node, p);
    joint_of_node_[c.node & 0x7F] = static_cast<std::int8_t>(j);
  }
  tx_full_seen_ = port.status().tx_queue_full_count;
}

// --- receive -----------------------------------------------------------------------------------

void DriveMaster::receive(TimeNs now) {
  last_now_ = now;
  for (JointFeedback& f : feedback_.joints) f.fresh = false;
  hal::CanRxFrame rx;
  for (int n = 0; n < kMaxFramesPerCycle && port_.receive(rx) == 1; ++n) dispatch(rx, now);
  check_bus(now);
  for (int j = 0; j < kArmJoints; ++j) {
    advance_boot(j, now);
    if (feedback_.joints[static_cast<std::size_t>(j)].phase == DrivePhase::kOperational)
      channels_[static_cast<std::size_t>(j)].sdo.poll(now, sdo_timeout_);
    check_timeouts(j, now);
  }
  update_summary(now);
}

void DriveMaster::dispatch(const hal::CanRxFrame& rx, TimeNs now) {
  ++feedback_.counters.rx_frames;
  const canopen::CobId id = canopen::classify(rx.frame);
  const int joint = id.node < joint_of_node_.size() ? joint_of_node_[id.node] : -1;
  if (joint < 0 && id.function != canopen::Function::kUnknown) {
    ++feedback_.counters.rx_unknown;
    return;
  }
  switch (id.function) {
    case canopen::Function::kTpdo1:
      on_tpdo(joint, rx.frame, now);
      return;
    case canopen::Function::kHeartbeat:
      on_heartbeat(joint, rx.frame, now);
      return;
    case canopen::Function::kEmcy:
      on_emcy(joint, rx.frame, now);
      return;
    case canopen::Function::kSdoTx: {
      canopen::SdoClient& sdo = channels_[static_cast<std::size_t>(joint)].sdo;
      const std::uint32_t before = sdo.mismatched();
      if (rx.frame.dlc != 8) {
        ++feedback_.counters.rx_malformed;
      } else {
        sdo.on_response(rx.frame);
        if (sdo.mismatched() != before) ++feedback_.counters.rx_malformed;
      }
      return;
    }
    default:
      ++feedback_.counters.rx_unknown;
      return;
  }
}

void DriveMaster::on_tpdo(int joint, const hal::CanFrame& frame, TimeNs now) {
  Channel& c = channels_[static_cast<std::size_t>(joint)];
  JointFeedback& f = feedback_.joints[static_cast<std::size_t>(joint)];
  canopen::Tpdo1 pdo;
  if (!canopen::decode_tpdo1(frame, pdo) || f.phase != DrivePhase::kOperational) {
    ++feedback_.counters.rx_malformed;
    return;
  }
  // The TPDO answers the last SYNC we sent: that is its sampling instant.
  const TimeNs t = last_sync_;
  const double previous_velocity = f.velocity_rad_s;
  const TimeNs dt = c.have_position && t > f.sample_time ? t - f.sample_time : 0;
  if (dt > 0) {
    // Modulo 2^32: a 32-bit count that wraps moves by the small difference, and no pair of
    // counts can overflow the subtraction.
    const auto delta = static_cast<std::int32_t>(static_cast<std::uint32_t>(pdo.position_counts) -
                                                 static_cast<std::uint32_t>(c.actual_counts));
    f.velocity_rad_s = static_cast<double>(delta) * c.units.rad_per_count() / to_seconds(dt);
  }
  const State previous_state = f.state;
  // A second TPDO answering the same SYNC (synchronous TPDOs come once a SYNC) at another
  // position is forged: its speed cannot be checked (no time between them), so it is refused.
  const bool second_answer_moved =
      c.have_position && t == f.sample_time && pdo.position_counts != c.actual_counts;
  c.actual_counts = pdo.position_counts;
  c.have_position = true;
  c.last_tpdo = now;
  f.sample_time = t;
  f.fresh = true;
  f.q_rad = c.units.rad_from_counts(pdo.position_counts);
  f.statusword = pdo.statusword;
  f.state = cia402::decode_statusword(pdo.statusword);
  if (f.state == State::kOperationEnabled) feedback_.ever_enabled = true;
  // A statusword sampled before a fault reset took effect is no new evidence.
  if (t <= fault_reset_sync_) return;
  check_plausible(joint, previous_velocity, dt, previous_state, now);
  c.previous_sample_spread = c.sample_spread;
  c.sample_spread = last_sync_spread_;
  if (second_answer_moved) latch(joint, DriveFaultKind::kImplausibleFeedback, now, f.statusword);
  if (dt > 0) c.have_velocity = true;
  const bool following_error = (pdo.statusword & cia402::kSwCspFollowingError) != 0;
  if (following_error && (f.state == State::kOperationEnabled || is_fault_state(f.state)))
    latch(joint, DriveFaultKind::kFollowingError, now, pdo.statusword);
  if (is_fault_state(f.state)) latch(joint, DriveFaultKind::kDriveFault, now, f.last_emcy_code);
  // Out of operation enabled while the master keeps commanding it, and not into quick stop or
  // fault: the power stage went off by itself (STO opened, a drive's own reaction). That TPDO is
  // the evidence; waiting for the transition timeout would let the other joints run on.
  const bool dropped = previous_state == State::kOperationEnabled &&
                       f.state != State::kOperationEnabled && f.state != State::kQuickStopActive &&
                       !is_fault_state(f.state);
  if (dropped && c.goal == cia402::Goal::kEnabled && shutdown_ == ShutdownStep::kNone)
    latch(joint, DriveFaultKind::kEnableLost, now, f.statusword);
}

void DriveMaster::check_plausible(int joint, double previous_velocity, TimeNs dt, State previous,
                                  TimeNs now) {
  Channel& c = channels_[static_cast<std::size_t>(joint)];
  const JointFeedback& f = feedback_.joints[static_cast<std::size_t>(joint)];
  const JointDriveConfig& limits = config_.joints[static_cast<std::size_t>(joint)];
  // A drive reaches operation enabled only on the master's enable command (CiA 402 transitions
  // 4 and 16). Withdrawn and acknowledged (the drive reported another state since): no longer.
  if (f.state != State::kOperationEnabled && c.goal != Goal::kEnabled) c.enable_commanded = false;
  const bool forged_enable = f.state == State::kOperationEnabled &&
                             previous != State::kOperationEnabled && !c.enable_commanded;
  const bool outside =
      !(f.q_rad >= limits.feedback_q_min_rad && f.q_rad <= limits.feedback_q_max_rad);
  // A difference over stamps whose error is not small against their spacing measures the
  // sender's preemption, not the drive (send_sync()).
  const auto exact = [dt](TimeNs spread) { return 10 * spread <= dt; };
  const bool speed_known = dt > 0 && exact(last_sync_spread_) && exact(c.sample_spread);
  const bool too_fast =
      speed_known && !(std::abs(f.velocity_rad_s) <= limits.feedback_speed_max_rad_s);
  // The acceleration is a second difference of positions over the master's SYNC times, so it is
  // only evidence while the SYNCs are evenly spaced: after a late cycle the drives' sampling
  // instants and the master's SYNC stamps differ by the lateness, and the difference of two
  // velocities then measures the lateness, not the drive (a loaded host; the box's jitter is
  // microseconds). The range check holds at every sample.
  const bool even_syncs = c.last_dt > 0 && 10 * std::abs(dt - c.last_dt) <= c.last_dt;
  const bool jerked = speed_known && exact(c.previous_sample_spread) && c.have_velocity &&
                      even_syncs &&
                      !(std::abs(f.velocity_rad_s - previous_velocity) <=
                        limits.feedback_accel_max_rad_s2 * to_seconds(dt));
  if (dt > 0) c.last_dt = dt;
  if (forged_enable || outside || too_fast || jerked)
    latch(joint, DriveFaultKind::kImplausibleFeedback, now, f.statusword);
}

void DriveMaster::on_heartbeat(int joint, const hal::CanFrame& frame, TimeNs now) {
  Channel& c = channels_[static_cast<std::size_t>(joint)];
  JointFeedback& f = feedback_.joints[static_cast<std::size_t>(joint)];
  if (frame.dlc != 1 || frame.rtr) {
    ++feedback_.counters.rx_malformed;
    return;
  }
  c.last_heartbeat = now;
  const auto state = static_cast<canopen::NmtState>(frame.data[0] & 0x7F);
  if (state != canopen::NmtState::kBootUp) return;
  if (f.phase == DrivePhase::kWaitBootUp) {
    f.phase = DrivePhase::kConfiguring;
    c.step = 0;
    c.retries = 0;
    c.sdo.reset();
  } else if (f.phase == DrivePhase::kConfiguring || f.phase == DrivePhase::kOperational ||
             f.phase == DrivePhase::kStarting) {
    latch(joint, DriveFaultKind::kNodeRestarted, now, 0);
  }
}

void DriveMaster::on_emcy(int joint, const hal::CanFrame& frame, TimeNs now) {
  canopen::Emcy emcy;
  if (!canopen::decode_emcy(frame, emcy)) {
    ++feedback_.counters.rx_malformed;
    return;
  }
  if (emcy.error_code == canopen::kEmcyNoError) return;
  feedback_.joints[static_cast<std::size_t>(joint)].last_emcy_code = emcy.error_code;
  if (is_warning(emcy.error_code)) return;
  latch(joint,
        emcy.error_code == canopen::kEmcyFollowingError ? DriveFaultKind::kFollowingError
                                                        : DriveFaultKind::kDriveFault,
        now, emcy.error_code);
}

void DriveMaster::advance_boot(int joint, TimeNs now) {
  Channel& c = channels_[static_cast<std::size_t>(joint)];
  JointFeedback& f = feedback_.joints[static_cast<std::size_t>(joint)];
  if (f.phase != DrivePhase::kConfiguring) return;
  c.sdo.poll(now, sdo_timeout_);
  const canopen::BootStep& step = c.plan[static_cast<std::size_t>(c.step)];
  switch (c.sdo.status()) {
    case canopen::SdoClient::Status::kDone:
      if (step.request.upload && (c.sdo.value() & step.expect_mask) != step.expect) {
        latch(joint,
              step.identity ? DriveFaultKind::kIdentityMismatch : DriveFaultKind::kBootFailed, now,
              c.sdo.value());
        f.phase = DrivePhase::kFailed;
        return;
      }
      if (step.request.upload && step.request.index == canopen::kDeviceName)
        keep_device_name(joint);
      // The heartbeat producer is the last step: the consumer starts watching from here.
      if (step.request.index == 0x1017) {
        c.heartbeat_armed = true;
        c.last_heartbeat = now;
      }
      c.sdo.reset();
      c.retries = 0;
      if (++c.step == canopen::kBootSteps) f.phase = DrivePhase::kStarting;
      return;
    case canopen::SdoClient::Status::kAborted:
      latch(joint, DriveFaultKind::kBootFailed, now, c.sdo.value());
      f.phase = DrivePhase::kFailed;
      return;
    case canopen::SdoClient::Status::kTimedOut:
      c.send_timeout_abort = true;
      if (c.retries >= config_.sdo_retries) {
        latch(joint, DriveFaultKind::kBootTimeout, now, canopen::kSdoAbortTimeout);
        f.phase = DrivePhase::kFailed;
        return;
      }
      ++c.retries;
      ++feedback_.counters.sdo_retries;
      c.sdo.reset();
      return;
    case canopen::SdoClient::Status::kIdle:
    case canopen::SdoClient::Status::kPending:
      return;
  }
}

void DriveMaster::keep_device_name(int joint) {
  const canopen::SdoClient& sdo = channels_[static_cast<std::size_t>(joint)].sdo;
  std::array<char, 32>& name = feedback_.joints[static_cast<std::size_t>(joint)].device_name;
  name.fill('\0');
  for (int i = 0; i < sdo.length() && i + 1 < static_cast<int>(name.size()); ++i) {
    name[static_cast<std::size_t>(i)] = static_cast<char>(sdo.data()[i]);
  }
}

void DriveMaster::check_timeouts(int joint, TimeNs now) {
  Channel& c = channels_[static_cast<std::size_t>(joint)];
  JointFeedback& f = feedback_.joints[static_cast<std::size_t>(joint)];
  if (c.heartbeat_armed && now - c.last_heartbeat > heartbeat_timeout_)
    latch(joint, DriveFaultKind::kHeartbeatLost, now, 0);
  const bool booting = f.phase == DrivePhase::kWaitBootUp || f.phase == DrivePhase::kConfiguring;
  if (booting && now - boot_started_at_ > boot_timeout_) {
    latch(joint, DriveFaultKind::kBootTimeout, now, 0);
    f.phase = DrivePhase::kFailed;
  }
  // The shutdown watches its own steps (and NMT pre-operational ends the TPDOs).
  if (f.phase != DrivePhase::kOperational || shutdown_ != ShutdownStep::kNone) return;
  if (!f.fresh && last_sync_ >= 0 && c.have_position) ++feedback_.counters.tpdo_missed;
  // Single lost TPDOs are tolerated (counted); a drive that stops answering SYNC is not.
  if (now - c.last_tpdo > heartbeat_timeout_) latch(joint, DriveFaultKind::kPdoTimeout, now, 0);
  // A transition is due while the goal is not reached; the clock restarts on every state change.
  const cia402::Step step = cia402::step_towards(f.state, c.goal);
  if (step.reached || is_fault_state(f.state)) {
    c.waiting_since = -1;
  } else if (c.waiting_since < 0 || f.state != c.waiting_state) {
    c.waiting_since = now;
    c.waiting_state = f.state;
  } else if (now - c.waiting_since > transition_timeout_) {
    latch(joint, DriveFaultKind::kTransitionTimeout, now, f.statusword);
  }
}

void DriveMaster::check_bus(TimeNs now) {
  const hal::CanBusStatus status = port_.status();
  feedback_.bus_state = status.state;
  if (status.state == hal::BusState::kBusOff || send_failed_) {
    latch(-1, DriveFaultKind::kBusOff, now, static_cast<std::uint32_t>(status.state));
    if (!feedback_.bus_off_latched) restarts_at_bus_off_ = status.restart_count;
    feedback_.bus_off_latched = true;
  }
  feedback_.bus_restarted = feedback_.bus_off_latched && status.state != hal::BusState::kBusOff &&
                            status.restart_count != restarts_at_bus_off_;
  if (status.tx_queue_full_count != tx_full_seen_) {
    latch(-1, DriveFaultKind::kTxQueueFull, now, status.tx_queue_full_count);
    tx_full_seen_ = status.tx_queue_full_count;
  }
  send_failed_ = false;
}

void DriveMaster::update_summary(TimeNs now) {
  bool booted = true;
  bool enabled = true;
  for (int j = 0; j < kArmJoints; ++j) {
    const JointFeedback& f = feedback_.joints[static_cast<std::size_t>(j)];
    feedback_.q_actual_rad[j] = f.q_rad;
    feedback_.velocity_rad_s[j] = f.velocity_rad_s;
    booted = booted && f.phase == DrivePhase::kOperational;
    enabled = enabled && f.phase == DrivePhase::kOperational &&
              f.state == State::kOperationEnabled && f.fault.kind == DriveFaultKind::kNone;
  }
  feedback_.booted = booted;
  feedback_.all_enabled = enabled;
  if (enabled && feedback_.all_enabled_at < 0) feedback_.all_enabled_at = now;
}

void DriveMaster::latch(int joint, DriveFaultKind kind, TimeNs now, std::uint32_t code) {
  const DriveFault fault{kind, joint, now, code};
  if (joint >= 0) {
    DriveFault& own = feedback_.joints[static_cast<std::size_t>(joint)].fault;
    if (own.kind == DriveFaultKind::kNone) own = fault;
  }
  if (feedback_.fault.kind == DriveFaultKind::kNone) feedback_.fault = fault;
}

bool DriveMaster::request_upload(int joint, std::uint16_t index, std::uint8_t sub, TimeNs now) {
  Channel& c = channels_[static_cast<std::size_t>(joint)];
  if (feedback_.joints[static_cast<std::size_t>(joint)].phase != DrivePhase::kOperational ||
      c.sdo.status() == canopen::SdoClient::Status::kPending)
    return false;
  canopen::SdoRequest request;
  request.upload = true;
  request.index = index;
  request.sub = sub;
  c.sdo.reset();
  c.sdo.start(c.node, request, now);
  send(canopen::sdo_request_frame(c.node, request));  // a refused send ends as a timeout
  return true;
}

// --- transmit ----------------------------------------------------------------------------------

void DriveMaster::start_boot(TimeNs now) {
  boot_started_at_ = now;
  for (int j = 0; j < kArmJoints; ++j) {
    Channel& c = channels_[static_cast<std::size_t>(j)];
    c.heartbeat_armed = false;
    c.have_position = false;
    c.have_velocity = false;
    c.last_dt = 0;
    c.sample_spread = 0;
    c.previous_sample_spread = 0;
    c.enable_commanded = false;
    c.sdo.reset();
    JointFeedback& f = feedback_.joints[static_cast<std::size_t>(j)];
    f.phase = DrivePhase::kWaitBootUp;
    f.state = State::kUnknown;
    f.sample_time = -1;
  }
  send(canopen::nmt_frame(canopen::NmtCommand::kResetCommunication, 0));
}

void DriveMaster::transmit(TimeNs now, const JointVector& q_target_rad, bool enable) {
  transmit_heartbeat(now);
  if (shutdown_ != ShutdownStep::kNone) return transmit_shutdown(now);
  if (boot_started_at_ < 0) start_boot(now);
  for (int j = 0; j < kArmJoints; ++j) {
    // A segmented transfer's next frame, or the abort of one that broke (even of a failed boot).
    hal::CanFrame sdo_frame;
    if (channels_[static_cast<std::size_t>(j)].sdo.next_frame(now, sdo_frame)) send(sdo_frame);
    const DrivePhase phase = feedback_.joints[static_cast<std::size_t>(j)].phase;
    if (phase == DrivePhase::kConfiguring) transmit_boot(j, now);
    if (phase == DrivePhase::kStarting) {
      if (send(canopen::nmt_frame(canopen::NmtCommand::kStart,
                                  channels_[static_cast<std::size_t>(j)].node))) {
        feedback_.joints[static_cast<std::size_t>(j)].phase = DrivePhase::kOperational;
        channels_[static_cast<std::size_t>(j)].last_tpdo = now;
      }
    } else if (phase == DrivePhase::kOperational) {
      transmit_cyclic(j, q_target_rad, enable);
    }
  }
  // RPDOs first: a synchronous RPDO takes effect at the next SYNC, i.e. this one.
  send_sync(now);
}

void DriveMaster::transmit_boot(int joint, TimeNs now) {
  Channel& c = channels_[static_cast<std::size_t>(joint)];
  const canopen::SdoRequest& request = c.plan[static_cast<std::size_t>(c.step)].request;
  if (c.send_timeout_abort) {
    // CiA 301: the client aborts a transfer it gave up on before it retries.
    send(canopen::sdo_abort_frame(canopen::kSdoRxBase + c.node, request.index, request.sub,
                                  canopen::kSdoAbortTimeout));
    c.send_timeout_abort = false;
  }
  if (c.sdo.status() != canopen::SdoClient::Status::kIdle) return;
  // Start before sending: a refused send then ends as an SDO timeout and is retried.
  c.sdo.start(c.node, request, now);
  send(canopen::sdo_request_frame(c.node, request));
}

void DriveMaster::transmit_cyclic(int joint, const JointVector& q_target_rad, bool enable) {
  Channel& c = channels_[static_cast<std::size_t>(joint)];
  JointFeedback& f = feedback_.joints[static_cast<std::size_t>(joint)];
  const bool faulted = f.fault.kind != DriveFaultKind::kNone;
  c.goal = feedback_.quick_stop ? Goal::kQuickStop
           : faulted            ? Goal::kQuickStop
           : enable             ? Goal::kEnabled
                                : Goal::kDisabled;
  if (c.goal == Goal::kEnabled) c.enable_commanded = true;
  canopen::Rpdo1 pdo;
  pdo.controlword = cia402::step_towards(f.state, c.goal).controlword;
  if (c.fault_reset_pending && is_fault_state(f.state)) pdo.controlword = cia402::kCwFaultReset;
  c.fault_reset_pending = false;
  pdo.target_counts = c.actual_counts;
  const double q = q_target_rad[joint];
  if (c.goal == Goal::kEnabled && f.state == State::kOperationEnabled && std::isfinite(q))
    pdo.target_counts = c.units.counts_from_rad(q);
  send(canopen::encode_rpdo1(c.node, pdo));
}

// The master's heartbeat (producer, its own node id): the drives' consumers watch it.
void DriveMaster::transmit_heartbeat(TimeNs now) {
  if (master_heartbeat_period_ <= 0 ||
      (next_master_heartbeat_ >= 0 && now < next_master_heartbeat_))
    return;
  if (send(canopen::heartbeat_frame(config_.bus.master_node_id, canopen::NmtState::kOperational)))
    next_master_heartbeat_ = now + master_heartbeat_period_;
}

// A step is reached by a drive when its statusword shows it: after shutdown no drive may be in
// switched on or operation enabled, after disable voltage none may have voltage on (a drive in
// fault is left alone: leaving it needs a fault reset). A drive that is not operational
// (failed boot) sends no statusword and has no say.
bool DriveMaster::shutdown_step_reached(const JointFeedback& f) const {
  if (f.phase != DrivePhase::kOperational) return true;
  const bool switched_on = f.state == State::kOperationEnabled || f.state == State::kSwitchedOn;
  if (shutdown_ == ShutdownStep::kShutdown) return !switched_on;
  return !switched_on && f.state != State::kReadyToSwitchOn && f.state != State::kQuickStopActive;
}

void DriveMaster::transmit_shutdown(TimeNs now) {
  if (shutdown_ == ShutdownStep::kPreOperational) {
    if (!feedback_.shut_down) {
      feedback_.shut_down = send(canopen::nmt_frame(canopen::NmtCommand::kEnterPreOperational, 0));
    }
    return;
  }
  if (shutdown_step_since_ < 0) shutdown_step_since_ = now;
  bool reached = true;
  for (const JointFeedback& f : feedback_.joints) reached = reached && shutdown_step_reached(f);
  const bool late = now - shutdown_step_since_ > transition_timeout_;
  if (reached || late) {
    for (int j = 0; j < kArmJoints && !reached; ++j) {
      const JointFeedback& f = feedback_.joints[static_cast<std::size_t>(j)];
      if (!shutdown_step_reached(f))
        latch(j, DriveFaultKind::kTransitionTimeout, now, f.statusword);
    }
    shutdown_ = shutdown_ == ShutdownStep::kShutdown ? ShutdownStep::kDisableVoltage
                                                     : ShutdownStep::kPreOperational;
    shutdown_step_since_ = now;
    if (shutdown_ == ShutdownStep::kPreOperational) return transmit_shutdown(now);
  }
  for (int j = 0; j < kArmJoints; ++j) {
    const Channel& c = channels_[static_cast<std::size_t>(j)];
    const JointFeedback& f = feedback_.joints[static_cast<std::size_t>(j)];
    if (f.phase != DrivePhase::kOperational) continue;
    const bool switched_on = f.state == State::kOperationEnabled || f.state == State::kSwitchedOn;
    canopen::Rpdo1 pdo;
    pdo.controlword = shutdown_ == ShutdownStep::kShutdown && switched_on
                          ? cia402::kCwShutdown
                          : cia402::kCwDisableVoltage;
    pdo.target_counts = c.actual_counts;  // hold where it stands until the power is off
    send(canopen::encode_rpdo1(c.node, pdo));
  }
  send_sync(now);
}

// The drives sample on the SYNC's arrival; its stamp is the `now` read before this cycle's
// frames went out. Reading the clock again bounds how much later it really left.
void DriveMaster::send_sync(TimeNs now) {
  if (!send(canopen::sync_frame())) return;
  last_sync_ = now;
  last_sync_spread_ = sync_clock_ != nullptr ? std::max<TimeNs>(0, sync_clock_->now() - now) : 0;
}

bool DriveMaster::send(const hal::CanFrame& frame) {
  const int r = port_.send(frame);
  if (r == 1) {
    ++feedback_.counters.tx_frames;
    return true;
  }
  ++feedback_.counters.tx_refused;
  if (r < 0) send_failed_ = true;
  return false;
}

// --- commands ----------------------------------------------------------------------------------

void DriveMaster::quick_stop_all() {
  feedback_.quick_stop = true;
}

void DriveMaster::shut_down() {
  if (shutdown_ == ShutdownStep::kNone) shutdown_ = ShutdownStep::kShutdown;
}

bool DriveMaster::fault_reset() {
  const bool after_bus_off = feedback_.bus_off_latched;
  if (after_bus_off && !feedback_.bus_restarted) return false;
  feedback_.bus_off_latched = false;
  feedback_.bus_restarted = false;
  feedback_.quick_stop = false;
  feedback_.fault = DriveFault{};
  fault_reset_sync_ = last_sync_;
  bool restart = false;
  for (int j = 0; j < kArmJoints; ++j) {
    Channel& c = channels_[static_cast<std::size_t>(j)];
    JointFeedback& f = feedback_.joints[static_cast<std::size_t>(j)];
    f.fault = DriveFault{};
    c.fault_reset_pending = true;
    c.waiting_since = -1;
    if (c.heartbeat_armed) c.last_heartbeat = last_now_;
    restart = restart || f.phase == DrivePhase::kFailed;
  }
  tx_full_seen_ = port_.status().tx_queue_full_count;
  // The next transmit() resets and reconfigures every drive.
  if (restart || after_bus_off) boot_started_at_ = -1;
  return true;
}

}  // namespace aca
