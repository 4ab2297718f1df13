#include "platform/sim/sim_drive.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/drives/canopen.hpp"
#include "firmware/drives/cia402.hpp"
#include "firmware/drives/object_dictionary.hpp"
#include "firmware/drives/sdo.hpp"

namespace aca::sim {

namespace {

using cia402::State;
using namespace canopen;

constexpr std::uint8_t kErrorRegisterGeneric = 0x01;
// 0x1008, longer than 4 bytes: uploaded in segments (CiA 301 7.2.4.3.5).
constexpr char kDeviceNameText[] = "ACA simulated CiA 402 servo";
constexpr int kDeviceNameBytes = sizeof kDeviceNameText - 1;

bool mappable_rx(std::uint32_t entry) {
  return entry == pdo_map_entry(cia402::kControlword, 0, 16) ||
         entry == pdo_map_entry(cia402::kTargetPosition, 0, 32);
}
bool mappable_tx(std::uint32_t entry) {
  return entry == pdo_map_entry(cia402::kStatusword, 0, 16) ||
         entry == pdo_map_entry(cia402::kPositionActual, 0, 32) ||
         entry == pdo_map_entry(cia402::kVelocityActual, 0, 32);
}

int mapped_bytes(const std::uint32_t* map, std::uint32_t count) {
  int bits = 0;
  for (std::uint32_t i = 0; i < count; ++i) bits += static_cast<int>(map[i] & 0xFF);
  return bits / 8;
}

}  // namespace

SimDrive::SimDrive(SimCanBus& bus, std::uint8_t node, const JointDriveConfig& joint,
                   const SimDriveDynamics& dynamics, double q0_rad)
    : bus_(bus),
      node_(node),
      units_(joint),
      quick_stop_decel_rad_s2_(joint.quick_stop_decel_radps2),
      dyn_(dynamics),
      q_rad_(q0_rad),
      ref_from_rad_(q0_rad),
      ref_to_rad_(q0_rad) {
  reset_communication();
  bus.attach(*this);
}

void SimDrive::reset_communication() {
  // CiA 402 default mapping (statusword only / controlword only), no heartbeat: the master must
  // configure both before CSP can work.
  heartbeat_ms_ = 0;
  rpdo_cob_ = kRpdo1Base + node_;
  rpdo_type_ = kTransmissionEventDriven;
  rpdo_count_ = 1;
  rpdo_map_[0] = pdo_map_entry(cia402::kControlword, 0, 16);
  rpdo_map_[1] = 0;
  tpdo_cob_ = kTpdo1Base + node_;
  tpdo_type_ = kTransmissionEventDriven;
  tpdo_count_ = 1;
  tpdo_map_[0] = pdo_map_entry(cia402::kStatusword, 0, 16);
  tpdo_map_[1] = 0;
  heartbeat_consumer_ = 0;  // communication objects (0x1000-0x1FFF) take their defaults
  master_heartbeat_at_ = -1;
  master_lost_deadline_ = master_lost_seen_at_ = -1;
  nmt_ = Nmt::kPreOperational;
  rpdo_pending_ = false;
  last_sync_ = -1;
  // Losing the master's communication takes the power stage off (simplification: real drives
  // follow 0x6007, abort connection option code).
  if (state_ != State::kFault && state_ != State::kFaultReactionActive)
    state_ = State::kSwitchOnDisabled;
}

// --- bus events --------------------------------------------------------------------------------

void SimDrive::on_frame(const hal::CanFrame& frame, TimeNs now) {
  now_ = now;
  if (frame.extended || frame.rtr) return;
  if (!is_master_heartbeat(frame)) watch_master(now);
  if (frame.id == kNmtId) {
    on_nmt(frame);
  } else if (frame.id == kSyncId) {
    on_sync(now);
  } else if (frame.id == kSdoRxBase + node_) {
    on_sdo(frame);
  } else if (is_master_heartbeat(frame)) {
    master_heartbeat_at_ = now;  // CiA 301: the consumer runs from the first heartbeat on
  } else if (frame.id == (rpdo_cob_ & 0x7FF) && (rpdo_cob_ & kPdoCobIdInvalid) == 0 &&
             nmt_ == Nmt::kOperational) {
    if (frame.dlc != mapped_bytes(rpdo_map_, rpdo_count_)) return;  // PDO length error
    int offset = 0;
    for (std::uint32_t i = 0; i < rpdo_count_; ++i) {
      const int bytes = static_cast<int>(rpdo_map_[i] & 0xFF) / 8;
      const std::uint32_t v = get_le(frame, offset, bytes);
      if ((rpdo_map_[i] >> 16) == cia402::kControlword) pending_cw_ = static_cast<std::uint16_t>(v);
      if ((rpdo_map_[i] >> 16) == cia402::kTargetPosition)
        pending_target_ = static_cast<std::int32_t>(v);
      offset += bytes;
    }
    rpdo_pending_ = true;
  }
}

void SimDrive::on_nmt(const hal::CanFrame& frame) {
  if (frame.dlc != 2 || (frame.data[1] != 0 && frame.data[1] != node_)) return;
  switch (static_cast<NmtCommand>(frame.data[0])) {
    case NmtCommand::kStart:
      nmt_ = Nmt::kOperational;
      break;
    case NmtCommand::kStop:
      nmt_ = Nmt::kStopped;
      break;
    case NmtCommand::kEnterPreOperational:
      nmt_ = Nmt::kPreOperational;
      break;
    case NmtCommand::kResetNode:
      mode_ = 0;
      following_window_counts_ = 0;
      abort_connection_ = 1;
      quick_stop_option_ = 2;
      [[fallthrough]];
    case NmtCommand::kResetCommunication:
      reset_communication();
      bus_.node_send(heartbeat_frame(node_, NmtState::kBootUp));
      break;
  }
}

void SimDrive::on_sync(TimeNs now) {
  if (nmt_ != Nmt::kOperational) return;
  if (last_sync_ >= 0) sync_period_ = std::max<TimeNs>(now - last_sync_, kNsPerMs);
  last_sync_ = now;
  if (rpdo_pending_) {
    rpdo_pending_ = false;
    controlword_ = pending_cw_;
    target_counts_ = static_cast<std::uint32_t>(pending_target_);
    apply_controlword(pending_cw_);
    if (state_ == State::kOperationEnabled) {
      // CSP: interpolate from the previous target to this one over one SYNC period.
      ref_from_rad_ = ref_to_rad_;
      ref_to_rad_ = units_.rad_from_counts(internal_from_user(pending_target_));
      ref_v_rad_s_ = (ref_to_rad_ - ref_from_rad_) / to_seconds(sync_period_);
      ref_start_ = now;
    }
  }
  if ((tpdo_cob_ & kPdoCobIdInvalid) != 0) return;
  status_value_ = statusword();
  const std::int32_t internal = units_.counts_from_rad(q_rad_);
  internal_value_ = static_cast<std::uint32_t>(internal);
  position_value_ = static_cast<std::uint32_t>(user_from_internal(internal));
  hal::CanFrame f;
  f.id = tpdo_cob_ & 0x7FF;
  int offset = 0;
  for (std::uint32_t i = 0; i < tpdo_count_; ++i) {
    const int bytes = static_cast<int>(tpdo_map_[i] & 0xFF) / 8;
    Entry e{};
    std::uint32_t abort = 0;
    const auto index = static_cast<std::uint16_t>(tpdo_map_[i] >> 16);
    if (index == cia402::kVelocityActual) {
      put_le(
          f, offset, bytes,
          static_cast<std::uint32_t>(std::lround(polarity_ * v_rad_s_ / units_.rad_per_count())));
    } else if (lookup(index, static_cast<std::uint8_t>(tpdo_map_[i] >> 8), e, abort)) {
      put_le(f, offset, bytes, *e.value);
    }
    offset += bytes;
  }
  f.dlc = static_cast<std::uint8_t>(offset);
  bus_.node_send(f);
}

// --- SDO server --------------------------------------------------------------------------------

bool SimDrive::lookup(std::uint16_t index, std::uint8_t sub, Entry& out, std::uint32_t& abort) {
  static std::uint32_t two = 2;   // highest sub-index of the PDO communication records
  static std::uint32_t one = 1;   // of the heartbeat consumer list (one master)
  static std::uint32_t four = 4;  // of the identity record
  struct Row {
    std::uint16_t index;
    std::uint8_t sub;
    Entry entry;
  };
  const Row rows[] = {
      {kDeviceType, 0, {&device_type_, 4, false}},
      {kHeartbeatProducer, 0, {&heartbeat_ms_, 2, true}},
      {kHeartbeatConsumer, 0, {&one, 1, false}},
      {kHeartbeatConsumer, 1, {&heartbeat_consumer_, 4, true}},
      {kIdentity, 0, {&four, 1, false}},
      {kIdentity, 1, {&vendor_id_, 4, false}},
      {kIdentity, 2, {&product_code_, 4, false}},
      {kAbortConnectionOption, 0, {&abort_connection_, 2, true}},
      {kQuickStopOption, 0, {&quick_stop_option_, 2, true}},
      {kRpdo1Comm, 0, {&two, 1, false}},
      {kRpdo1Comm, 1, {&rpdo_cob_, 4, true}},
      {kRpdo1Comm, 2, {&rpdo_type_, 1, true}},
      {kRpdo1Map, 0, {&rpdo_count_, 1, true}},
      {kRpdo1Map, 1, {&rpdo_map_[0], 4, true}},
      {kRpdo1Map, 2, {&rpdo_map_[1], 4, true}},
      {kTpdo1Comm, 0, {&two, 1, false}},
      {kTpdo1Comm, 1, {&tpdo_cob_, 4, true}},
      {kTpdo1Comm, 2, {&tpdo_type_, 1, true}},
      {kTpdo1Map, 0, {&tpdo_count_, 1, true}},
      {kTpdo1Map, 1, {&tpdo_map_[0], 4, true}},
      {kTpdo1Map, 2, {&tpdo_map_[1], 4, true}},
      {cia402::kControlword, 0, {&controlword_, 2, true}},
      {cia402::kStatusword, 0, {&status_value_, 2, false}},
      {cia402::kModesOfOperation, 0, {&mode_, 1, true}},
      {cia402::kModesOfOperationDisplay, 0, {&mode_, 1, false}},
      {cia402::kPositionActual, 0, {&position_value_, 4, false}},
      {cia402::kPositionActualInternal, 0, {&internal_value_, 4, false}},
      {cia402::kFollowingErrorWindow, 0, {&following_window_counts_, 4, true}},
      {cia402::kTargetPosition, 0, {&target_counts_, 4, true}},
  };
  bool index_found = false;
  for (const Row& r : rows) {
    if (r.index != index) continue;
    index_found = true;
    if (r.sub == sub) {
      out = r.entry;
      return true;
    }
  }
  abort = index_found ? kSdoAbortNoSub : kSdoAbortNoObject;
  return false;
}

std::uint32_t SimDrive::check_write(std::uint16_t index, std::uint8_t sub,
                                    std::uint32_t value) const {
  const bool rx = index == kRpdo1Map;
  if (rx || index == kTpdo1Map) {
    const std::uint32_t cob = rx ? rpdo_cob_ : tpdo_cob_;
    if ((cob & kPdoCobIdInvalid) == 0) return kSdoAbortDeviceState;  // mapping only while invalid
    if (sub == 0) {
      const std::uint32_t* map = rx ? rpdo_map_ : tpdo_map_;
      if (value > 2 || mapped_bytes(map, value) > 8) return kSdoAbortPdoTooLong;
      return 0;
    }
    return (rx ? mappable_rx(value) : mappable_tx(value)) ? 0 : kSdoAbortCannotMap;
  }
  // This drive implements no action on a lost master but fault, disable voltage, quick stop;
  // and quick stops with the ramp (1, 2, 5, 6) or without (0, power off).
  if (index == kAbortConnectionOption && (value < 1 || value > 3)) return kSdoAbortInvalidValue;
  if (index == kQuickStopOption && value > 6) return kSdoAbortInvalidValue;
  if (index == kQuickStopOption && (value == 3 || value == 4)) return kSdoAbortInvalidValue;
  if (index == cia402::kModesOfOperation && value != 0 &&
      value != static_cast<std::uint8_t>(cia402::kModeCsp))
    return kSdoAbortInvalidValue;
  return 0;
}

void SimDrive::on_sdo(const hal::CanFrame& frame) {
  if (frame.dlc != 8 || nmt_ == Nmt::kStopped) return;
  const auto index = static_cast<std::uint16_t>(get_le(frame, 1, 2));
  const std::uint8_t sub = frame.data[3];
  const std::uint8_t cmd = frame.data[0];
  const std::uint32_t reply_id = kSdoTxBase + node_;
  const auto abort = [&](std::uint32_t code) {
    bus_.node_send(sdo_abort_frame(reply_id, index, sub, code));
  };
  const int ccs = cmd >> 5;
  if (ccs == 4) {  // the client aborted: nothing to answer
    name_upload_active_ = false;
    return;
  }
  if (ccs == 3) return on_upload_segment(cmd);
  if (ccs != 1 && ccs != 2) return abort(kSdoAbortBadCommand);
  name_upload_active_ = false;  // a new transfer ends an unfinished one
  if (index == kDeviceName && sub == 0) {
    if (ccs == 1) return abort(kSdoAbortReadOnly);
    return start_name_upload();
  }
  Entry e{};
  std::uint32_t code = 0;
  if (!lookup(index, sub, e, code)) return abort(code);
  hal::CanFrame reply;
  reply.id = reply_id;
  reply.dlc = 8;
  put_le(reply, 1, 2, index);
  reply.data[3] = sub;
  if (ccs == 2) {  // upload
    reply.data[0] = static_cast<std::uint8_t>(0x43 | ((4 - e.size) << 2));
    put_le(reply, 4, e.size, *e.value);
    bus_.node_send(reply);
    return;
  }
  if ((cmd & 0x02) == 0) return abort(kSdoAbortBadCommand);  // segmented download: not supported
  const int size = (cmd & 0x01) != 0 ? 4 - ((cmd >> 2) & 0x3) : e.size;
  if (!e.writable) return abort(kSdoAbortReadOnly);
  if (size != e.size) return abort(kSdoAbortLength);
  const std::uint32_t value = get_le(frame, 4, size);
  code = check_write(index, sub, value);
  if (code != 0) return abort(code);
  *e.value = value;
  if (index == kHeartbeatProducer) next_heartbeat_ = now_ + static_cast<TimeNs>(value) * kNsPerMs;
  if (index == cia402::kControlword) apply_controlword(static_cast<std::uint16_t>(value));
  reply.data[0] = 0x60;
  bus_.node_send(reply);
}

void SimDrive::start_name_upload() {
  hal::CanFrame reply;
  reply.id = kSdoTxBase + node_;
  reply.dlc = 8;
  reply.data[0] = 0x41;  // scs 2, not expedited, size indicated
  put_le(reply, 1, 2, kDeviceName);
  reply.data[3] = 0;
  put_le(reply, 4, 4, kDeviceNameBytes);
  name_upload_active_ = true;
  name_upload_toggle_ = false;
  name_upload_offset_ = 0;
  bus_.node_send(reply);
}

// One upload segment request: the next 7 bytes (fewer in the last, c set), if the toggle bit
// alternated; else the transfer is aborted.
void SimDrive::on_upload_segment(std::uint8_t cmd) {
  const std::uint32_t reply_id = kSdoTxBase + node_;
  if (!name_upload_active_) {
    return bus_.node_send(sdo_abort_frame(reply_id, kDeviceName, 0, kSdoAbortBadCommand));
  }
  if (((cmd & 0x10) != 0) != name_upload_toggle_) {
    name_upload_active_ = false;
    return bus_.node_send(sdo_abort_frame(reply_id, kDeviceName, 0, kSdoAbortToggle));
  }
  const int left = kDeviceNameBytes - name_upload_offset_;
  const int bytes = left < 7 ? left : 7;
  const bool last = bytes == left;
  hal::CanFrame reply;
  reply.id = reply_id;
  reply.dlc = 8;
  reply.data[0] = static_cast<std::uint8_t>((name_upload_toggle_ ? 0x10 : 0) | (7 - bytes) << 1 |
                                            (last ? 1 : 0));
  for (int i = 0; i < bytes; ++i) {
    reply.data[static_cast<std::size_t>(1 + i)] =
        static_cast<std::uint8_t>(kDeviceNameText[name_upload_offset_ + i]);
  }
  name_upload_offset_ += bytes;
  name_upload_toggle_ = !name_upload_toggle_;
  name_upload_active_ = !last;
  bus_.node_send(reply);
}

// --- CiA 402 -----------------------------------------------------------------------------------

void SimDrive::apply_controlword(std::uint16_t cw) {
  const bool reset_edge = (cw & 0x80) != 0 && (last_cw_ & 0x80) == 0;
  last_cw_ = cw;
  if (reset_edge && state_ == State::kFault) {
    state_ = State::kSwitchOnDisabled;
    following_error_ = false;
    bus_.node_send(emcy_frame(node_, kEmcyNoError, 0));
    return;
  }
  const bool shutdown = (cw & 0x87) == 0x06;
  const bool switch_on = (cw & 0x8F) == 0x07;
  const bool enable = (cw & 0x8F) == 0x0F;
  const bool disable_voltage = (cw & 0x82) == 0x00;
  const bool quick_stop = (cw & 0x86) == 0x02;
  const State before = state_;
  switch (state_) {
    case State::kSwitchOnDisabled:
      if (shutdown && !refuse_switch_on_) state_ = State::kReadyToSwitchOn;
      break;
    case State::kReadyToSwitchOn:
      if (switch_on || enable) state_ = State::kSwitchedOn;
      if (disable_voltage || quick_stop) state_ = State::kSwitchOnDisabled;
      break;
    case State::kSwitchedOn:
      if (enable) state_ = State::kOperationEnabled;
      if (shutdown) state_ = State::kReadyToSwitchOn;
      if (disable_voltage || quick_stop) state_ = State::kSwitchOnDisabled;
      break;
    case State::kOperationEnabled:
      if (switch_on) state_ = State::kSwitchedOn;
      if (shutdown) state_ = State::kReadyToSwitchOn;
      if (disable_voltage) state_ = State::kSwitchOnDisabled;
      if (quick_stop)
        state_ = quick_stop_option_ == 0 ? State::kSwitchOnDisabled : State::kQuickStopActive;
      break;
    case State::kQuickStopActive:
      if (disable_voltage) state_ = State::kSwitchOnDisabled;
      if (enable) state_ = State::kOperationEnabled;
      break;
    default:
      break;
  }
  if (state_ == State::kOperationEnabled && before != State::kOperationEnabled) {
    // Enabling holds the present position: no jump whatever the target was.
    ref_from_rad_ = ref_to_rad_ = q_rad_;
    ref_v_rad_s_ = 0.0;
    over_window_s_ = 0.0;
  }
}

void SimDrive::enter_fault(std::uint16_t emcy_code) {
  if (state_ == State::kFault || state_ == State::kFaultReactionActive) return;
  state_ = State::kFaultReactionActive;
  if (nmt_ != Nmt::kStopped) bus_.node_send(emcy_frame(node_, emcy_code, kErrorRegisterGeneric));
}

void SimDrive::inject_fault(std::uint16_t emcy_code) {
  now_ = bus_.now();
  enter_fault(emcy_code);
}

std::uint16_t SimDrive::statusword() const {
  std::uint16_t sw = cia402::statusword_bits(state_) | cia402::kSwRemote;
  if (state_ == State::kOperationEnabled) sw |= cia402::kSwCspFollowing;
  if (following_error_) sw |= cia402::kSwCspFollowingError;
  return sw;
}

// --- time --------------------------------------------------------------------------------------

void SimDrive::set_refuse_switch_on(bool refuse) {
  const bool switched_on = state_ == State::kReadyToSwitchOn || state_ == State::kSwitchedOn ||
                           state_ == State::kOperationEnabled;
  if (refuse && !refuse_switch_on_ && switched_on) {
    state_ = State::kSwitchOnDisabled;
    v_rad_s_ = 0.0;  // power stage off, holding brake engaged
  }
  refuse_switch_on_ = refuse;
}

void SimDrive::advance(TimeNs now) {
  const auto step = static_cast<TimeNs>(dyn_.step_s * 1e9);
  while (motion_time_ + step <= now) {
    motion_time_ += step;
    step_motion(dyn_.step_s);
  }
  // The rest, in real time (a paced cell steps at any instant): the drive samples its position
  // at the SYNC's time, not up to a step earlier (at 1.8 rad/s, 0.5 ms early in a 4 ms window is
  // a 50 rad/s^2 step between two speeds). The lockstep sim steps on whole steps: none.
  if (motion_time_ < now) {
    const TimeNs rest = now - motion_time_;
    motion_time_ = now;
    step_motion(to_seconds(rest));
  }
  now_ = now;
  // In a paced cell a host stall moves the whole cell's time past the consumer time before the
  // master had its turn to send (its heartbeat is the first frame of its next cycle): there the
  // master's silence is judged when its other frames arrive. The lockstep bus has no stalls.
  if (!bus_.follows_clock()) watch_master(now);
  if (heartbeat_ms_ == 0 || heartbeat_lost_ || nmt_ == Nmt::kStopped) return;
  if (now >= next_heartbeat_) {
    const NmtState s =
        nmt_ == Nmt::kOperational ? NmtState::kOperational : NmtState::kPreOperational;
    bus_.node_send(heartbeat_frame(node_, s));
    const TimeNs period = static_cast<TimeNs>(heartbeat_ms_) * kNsPerMs;
    next_heartbeat_ = std::max(next_heartbeat_ + period, now - period + 1);
    if (next_heartbeat_ <= now) next_heartbeat_ = now + period;
  }
}

bool SimDrive::is_master_heartbeat(const hal::CanFrame& frame) const {
  return heartbeat_consumer_ != 0 &&
         frame.id == kHeartbeatBase + ((heartbeat_consumer_ >> 16) & 0x7F);
}

// The heartbeat consumer: a master heartbeat older than the consumer time is a heartbeat event
// (once per loss; a heartbeat that comes back re-arms it).
void SimDrive::watch_master(TimeNs now) {
  const auto timeout = static_cast<TimeNs>(heartbeat_consumer_ & 0xFFFF) * kNsPerMs;
  if (timeout == 0 || master_heartbeat_at_ < 0 || now - master_heartbeat_at_ <= timeout) return;
  master_lost_deadline_ = master_heartbeat_at_ + timeout;
  master_lost_seen_at_ = now;
  master_heartbeat_at_ = -1;
  on_master_lost();
}

// CiA 402 0x6007: 1 fault, 2 disable voltage, 3 quick stop; and an EMCY (heartbeat error).
void SimDrive::on_master_lost() {
  constexpr std::uint16_t kEmcyHeartbeat = 0x8130;
  master_missed_ = true;
  if (abort_connection_ == 1) return enter_fault(kEmcyHeartbeat);
  if (nmt_ != Nmt::kStopped)
    bus_.node_send(emcy_frame(node_, kEmcyHeartbeat, kErrorRegisterGeneric));
  if (state_ == State::kFault || state_ == State::kFaultReactionActive) return;
  if (abort_connection_ == 2) {
    state_ = State::kSwitchOnDisabled;
  } else if (state_ == State::kOperationEnabled) {
    state_ = quick_stop_option_ == 0 ? State::kSwitchOnDisabled : State::kQuickStopActive;
  }
}

void SimDrive::step_motion(double dt) {
  const double a_max = dyn_.acceleration_limit_rad_s2;
  if (state_ == State::kOperationEnabled) {
    const double since = to_seconds(motion_time_ - ref_start_);
    const double period = to_seconds(sync_period_);
    const double ref = since < period ? ref_from_rad_ + ref_v_rad_s_ * since : ref_to_rad_;
    const double ref_v = since < period ? ref_v_rad_s_ : 0.0;
    const double wn = dyn_.natural_frequency_rad_s;
    double a = wn * wn * (ref - q_rad_) + 2.0 * dyn_.damping * wn * (ref_v - v_rad_s_);
    a = std::clamp(a, -a_max, a_max);
    v_rad_s_ = std::clamp(v_rad_s_ + a * dt, -dyn_.velocity_limit_rad_s, dyn_.velocity_limit_rad_s);
    if (jammed_) v_rad_s_ = 0.0;
    q_rad_ += v_rad_s_ * dt;
    const double window_rad = following_window_counts_ * std::abs(units_.rad_per_count());
    const bool over = following_window_counts_ != 0 && std::abs(ref - q_rad_) > window_rad;
    over_window_s_ = over ? over_window_s_ + dt : 0.0;
    if (over_window_s_ >= dyn_.following_error_time_s) {
      following_error_ = true;
      enter_fault(kEmcyFollowingError);
    }
    return;
  }
  if (state_ == State::kQuickStopActive || state_ == State::kFaultReactionActive) {
    // Decelerate to standstill at the configured quick-stop deceleration (0x6085), not at what
    // the power stage could do: the controller's stopping time T_s assumes the same value.
    const double dv = std::min(std::abs(v_rad_s_), quick_stop_decel_rad_s2_ * dt);
    v_rad_s_ -= std::copysign(dv, v_rad_s_);
    if (jammed_) v_rad_s_ = 0.0;
    q_rad_ += v_rad_s_ * dt;
    if (state_ == State::kFaultReactionActive && v_rad_s_ == 0.0) state_ = State::kFault;
    if (state_ == State::kQuickStopActive && v_rad_s_ == 0.0 && quick_stop_disables())
      state_ = State::kSwitchOnDisabled;
    return;
  }
  v_rad_s_ = 0.0;  // power stage off, holding brake engaged
}

}  // namespace aca::sim
