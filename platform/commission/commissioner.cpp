#include "platform/commission/commissioner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "firmware/control/reduced_speed.hpp"
#include "firmware/control/safety_inputs.hpp"
#include "firmware/robot/path.hpp"
#include "firmware/robot/path_check.hpp"
#include "platform/config/toml_section.hpp"

namespace aca::commission {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;
constexpr double kSettleTimeoutS = 2.0;
constexpr double kStandstillRadPerS = 1e-3;
constexpr double kEnableTimeoutS = 2.0;
constexpr double kShutdownTimeoutS = 2.0;

std::string fmt(const char* format, double a, double b = 0.0, double c = 0.0) {
  char out[256];
  std::snprintf(out, sizeof out, format, a, b, c);
  return out;
}

// One TOML array of per-joint values.
template <typename Fn>
std::string joint_array(Fn&& value_text) {
  std::string out = "[";
  for (int j = 0; j < kArmJoints; ++j) out += (j == 0 ? "" : ", ") + value_text(j);
  return out + "]";
}

std::string real_text(double v) {
  return fmt("%.6g", v);
}

StepResult result(std::string_view name) {
  StepResult r;
  r.name = std::string(name);
  r.time_utc = utc_now();
  return r;
}

// The arm's mechanical range: the GRB3016's data-sheet limits, the robot model's defaults.
const JointLimits& hard_limits() {
  static const JointLimits kHard;
  return kHard;
}

}  // namespace

Commissioner::Commissioner(const Config& config, CommissionCell& cell, CommissionOptions options)
    : config_(config),
      cell_(cell),
      options_(std::move(options)),
      robot_(config.robot),
      period_ns_(config.loop.period_ns) {
  t_ = cell_.now();
  inputs_since_ = t_;
}

Commissioner::~Commissioner() {
  if (!master_) return;
  master_->shut_down();
  const TimeNs end = t_ + from_seconds(kShutdownTimeoutS);
  while (!master_->feedback().shut_down && t_ < end) cycle(master_->feedback().q_actual_rad, false);
}

StepResult Commissioner::run(std::string_view step) {
  if (step == "drives") return drives();
  if (step == "jog") return jog();
  if (step == "limits") return limits();
  if (step == "path") return path();
  if (step == "kinect_pose") return kinect_pose();
  if (step == "background") return background();
  StepResult r = result(step);
  r.message = "unknown step";
  return r;
}

void Commissioner::cycle(const JointVector& q_target_rad, bool enable) {
  t_ += period_ns_;
  cell_.wait_until(t_);
  master_->cycle(t_, q_target_rad, enable);
}

std::string Commissioner::fault_text() const {
  const DriveFault& f = master_->feedback().fault;
  if (f.kind == DriveFaultKind::kNone) return "";
  std::ostringstream out;
  out << drive_fault_name(f.kind) << (f.joint >= 0 ? " at J" + std::to_string(f.joint + 1) : "")
      << " (code 0x" << std::hex << f.code << ")";
  return out.str();
}

// The master's boot: NMT reset, the SDO boot plan (identity 0x1018 checked against the config,
// CSP, PDO mapping, heartbeats, quick stop option), NMT start. Nothing is enabled.
bool Commissioner::boot(std::string& why) {
  if (booted_) return true;
  if (!master_) master_ = std::make_unique<DriveMaster>(config_.drives, cell_.port());
  const TimeNs end = t_ + from_seconds(config_.drives.boot_timeout_s + 1.0);
  while (t_ < end) {
    cycle(JointVector::Zero(), false);
    const DriveFeedback& f = master_->feedback();
    if (f.fault.kind != DriveFaultKind::kNone) {
      why = "boot failed: " + fault_text();
      return false;
    }
    // Booted and every drive's first TPDO in: the measured joints are real.
    bool positions = f.booted;
    for (const JointFeedback& j : f.joints) positions = positions && j.sample_time >= 0;
    if (positions) {
      booted_ = true;
      return true;
    }
  }
  why = "boot timed out: not every drive operational";
  return false;
}

StepResult Commissioner::drives() {
  StepResult r = result("drives");
  std::string why;
  const bool ok = boot(why);
  if (master_) {
    const DriveFeedback& f = master_->feedback();
    r.measured.emplace_back(
        "node_id", joint_array([&](int j) {
          return std::to_string(config_.drives.bus.node_ids[static_cast<std::size_t>(j)]);
        }));
    r.measured.emplace_back(
        "device_name", joint_array([&](int j) {
          std::ostringstream s;
          s << toml::value<std::string>(f.joints[static_cast<std::size_t>(j)].device_name.data());
          return s.str();
        }));
    r.measured.emplace_back(
        "state", joint_array([&](int j) {
          return std::string("\"") +
                 cia402::state_name(f.joints[static_cast<std::size_t>(j)].state) + "\"";
        }));
  }
  r.measured.emplace_back("vendor_id", std::to_string(config_.drives.identity.vendor_id));
  r.measured.emplace_back("product_code", std::to_string(config_.drives.identity.product_code));
  r.passed = ok;
  r.message = ok ? "6 drives booted: identity (0x1018) as configured, CSP configured, heartbeats "
                   "armed"
                 : why;
  return r;
}

bool Commissioner::motion_allowed(std::string& why) {
  hal::DigitalInput* enabling = cell_.enabling();
  hal::DigitalInput* estop = cell_.estop();
  if (enabling == nullptr && estop == nullptr) return true;
  const hal::DigitalReading e = enabling != nullptr ? enabling->read() : hal::DigitalReading{};
  const hal::DigitalReading s = estop != nullptr ? estop->read() : hal::DigitalReading{};
  const SafetyInputVerdict v =
      judge_safety_inputs(enabling != nullptr ? &e : nullptr, estop != nullptr ? &s : nullptr,
                          inputs_since_, t_, from_seconds(config_.inputs.timeout_s));
  if (v.motion_allowed) return true;
  why = v.stop ? std::string("stopped: ") + to_string(v.event)
               : std::string("the safety relay's inputs are not confirmed yet");
  return false;
}

bool Commissioner::enable(std::string& why) {
  // The operator holds the enabling device (and releases the e-stop) before anything moves.
  const TimeNs hold_end = t_ + from_seconds(kHoldEnablingTimeoutS);
  std::string inputs;
  while (!motion_allowed(inputs)) {
    if (t_ >= hold_end) {
      why = "hold the enabling device to jog (" + inputs + ")";
      return false;
    }
    cycle(master_->feedback().q_actual_rad, false);
  }
  const TimeNs end = t_ + from_seconds(kEnableTimeoutS);
  while (t_ < end) {
    const DriveFeedback& f = master_->feedback();
    if (f.fault.kind != DriveFaultKind::kNone) {
      why = "enable failed: " + fault_text();
      return false;
    }
    if (f.all_enabled) {
      q_cmd_rad_ = f.q_actual_rad;  // motion starts from the measured joints, never a stale one
      return true;
    }
    cycle(f.q_actual_rad, true);
  }
  why = "the drives did not all reach operation enabled";
  return false;
}

// Holds q_target until every joint stands still on it (the drives' lag run out).
bool Commissioner::settle(const JointVector& q_target_rad, std::string& why) {
  const TimeNs end = t_ + from_seconds(kSettleTimeoutS);
  int still_cycles = 0;
  while (t_ < end) {
    cycle(q_target_rad, true);
    const DriveFeedback& f = master_->feedback();
    if (f.fault.kind != DriveFaultKind::kNone) {
      why = fault_text();
      return false;
    }
    const bool still = f.velocity_rad_s.cwiseAbs().maxCoeff() < kStandstillRadPerS;
    still_cycles = still ? still_cycles + 1 : 0;
    if (still_cycles >= 10) return true;
  }
  why = "the arm did not come to standstill";
  return false;
}

// 0x6063 by SDO while the drive is operational.
bool Commissioner::read_internal(int joint, std::int32_t& counts, std::string& why) {
  if (!master_->request_upload(joint, cia402::kPositionActualInternal, 0, t_)) {
    why = "J" + std::to_string(joint + 1) + ": cannot read 0x6063 (drive not operational)";
    return false;
  }
  const TimeNs end = t_ + from_seconds(1.0);
  while (t_ < end) {
    cycle(q_cmd_rad_, true);
    switch (master_->upload_status(joint)) {
      case canopen::SdoClient::Status::kDone:
        counts = static_cast<std::int32_t>(master_->upload_value(joint));
        return true;
      case canopen::SdoClient::Status::kAborted:
      case canopen::SdoClient::Status::kTimedOut:
        why = "J" + std::to_string(joint + 1) + ": 0x6063 not readable (" +
              canopen::sdo_abort_text(master_->upload_value(joint)) + ")";
        return false;
      default:
        break;
    }
  }
  why = "J" + std::to_string(joint + 1) + ": no answer to the 0x6063 read";
  return false;
}

// A trapezoid at a fraction of the joint's limits, each step then capped by the loop's reduced
// speed at the TCP (limit_flange_step, the cycle's own cap).
bool Commissioner::move_joint(int j, double delta_rad, double& peak_tcp_mps, std::string& why) {
  const double dt = to_seconds(period_ns_);
  const double v_max = kJogJointSpeedFraction * config_.robot.limits.qd_max_radps[j];
  const double a_max = kJogAccelFraction * config_.robot.limits.qdd_max_radps2[j];
  const double max_step_m = reduced_speed_hold_mps(config_.operator_ui) * dt;
  const double target = q_cmd_rad_[j] + delta_rad;
  double v = 0.0;
  Eigen::Vector3d flange_before =
      flange_pose(robot_, master_->feedback().q_actual_rad).translation();
  const TimeNs end = t_ + from_seconds(10.0);
  while (std::abs(target - q_cmd_rad_[j]) > 1e-12 && t_ < end) {
    const double remaining = target - q_cmd_rad_[j];
    const double v_want =
        std::copysign(std::min(v_max, std::sqrt(2.0 * a_max * std::abs(remaining))), remaining);
    v = std::clamp(v_want, v - a_max * dt, v + a_max * dt);
    JointVector next = q_cmd_rad_;
    next[j] = std::abs(v * dt) >= std::abs(remaining) ? target : q_cmd_rad_[j] + v * dt;
    next = limit_flange_step(robot_, q_cmd_rad_, next, max_step_m);
    v = (next[j] - q_cmd_rad_[j]) / dt;
    q_cmd_rad_ = next;
    cycle(q_cmd_rad_, true);
    const DriveFeedback& f = master_->feedback();
    if (f.fault.kind != DriveFaultKind::kNone) {
      why = fault_text();
      return false;
    }
    if (!motion_allowed(why)) {
      master_->quick_stop_all();  // as the loop's FAULT: the drives brake and hold
      why = "J" + std::to_string(j + 1) + ": jog " + why;
      return false;
    }
    const Eigen::Vector3d flange = flange_pose(robot_, f.q_actual_rad).translation();
    peak_tcp_mps = std::max(peak_tcp_mps, (flange - flange_before).norm() / dt);
    flange_before = flange;
  }
  return settle(q_cmd_rad_, why);
}

// Each joint jogged kJogDeg (away from its nearer limit) and back. The position actual (0x6064,
// the master's feedback) must follow the command; the encoder's own increments (0x6063, before
// the drive's polarity and home offset) must move the same way and as far, and agree with 0x6064
// at standstill: otherwise the joint turns against drives.joints.direction or its zero is not
// drives.joints.offset_rad's.
StepResult Commissioner::jog() {
  StepResult r = result("jog");
  std::string why;
  if (!boot(why) || !enable(why)) {
    r.message = why;
    return r;
  }
  JointVector commanded = JointVector::Zero(), encoder = JointVector::Zero(),
              internal = JointVector::Zero(), zero = JointVector::Zero();
  std::array<bool, kArmJoints> direction_ok{};
  double peak_tcp_mps = 0.0;
  std::string failures;
  const auto fail = [&](const std::string& text) {
    failures += (failures.empty() ? "" : "; ") + text;
  };
  for (int j = 0; j < kArmJoints && why.empty(); ++j) {
    const JointUnits units(config_.drives.joints[static_cast<std::size_t>(j)]);
    const double jog_rad = kJogDeg / kDegPerRad;
    const double room_up = config_.robot.limits.q_max_rad[j] - q_cmd_rad_[j];
    const double delta = room_up > 2.0 * jog_rad ? jog_rad : -jog_rad;
    std::int32_t before = 0, after = 0;
    const double q_before = master_->feedback().q_actual_rad[j];
    const std::int32_t user_before = units.counts_from_rad(q_before);
    if (!read_internal(j, before, why) || !move_joint(j, delta, peak_tcp_mps, why)) break;
    const double q_after = master_->feedback().q_actual_rad[j];
    if (!read_internal(j, after, why)) break;
    commanded[j] = delta;
    encoder[j] = q_after - q_before;
    internal[j] = (static_cast<double>(after) - before) * units.rad_per_count();
    const double tolerance = kJogDeltaTolerance * std::abs(delta);
    direction_ok[static_cast<std::size_t>(j)] =
        internal[j] * delta > 0.0 && std::abs(std::abs(internal[j]) - std::abs(delta)) <= tolerance;
    const double sense = internal[j] * delta < 0.0 ? -1.0 : 1.0;
    zero[j] = (user_before - sense * before) * units.rad_per_count();
    const std::string J = "J" + std::to_string(j + 1);
    if (std::abs(encoder[j] - delta) > tolerance) {
      fail(J + fmt(": read back %+.3f deg for %+.3f deg commanded", encoder[j] * kDegPerRad,
                   delta * kDegPerRad));
    }
    if (!direction_ok[static_cast<std::size_t>(j)]) {
      fail(J + fmt(": the encoder (0x6063) moved %+.3f deg for %+.3f deg commanded: the joint "
                   "turns against drives.joints.direction (drive polarity 0x607E?)",
                   internal[j] * kDegPerRad, delta * kDegPerRad));
    }
    if (std::abs(zero[j]) > kZeroToleranceRad) {
      fail(J + fmt(": position actual (0x6064) is %+.3f deg off the encoder (0x6063): the zero is "
                   "not drives.joints.offset_rad's (drive home offset 0x607C?)",
                   zero[j] * kDegPerRad));
    }
    if (!move_joint(j, -delta, peak_tcp_mps, why)) break;
  }
  if (!why.empty()) fail(why);
  if (peak_tcp_mps > config_.operator_ui.reduced_speed_mps) {
    fail(fmt("the TCP reached %.3f m/s, above reduced speed %.3f m/s", peak_tcp_mps,
             config_.operator_ui.reduced_speed_mps));
  }
  const auto reals = [&](const JointVector& v) {
    return joint_array([&](int j) { return real_text(v[j]); });
  };
  r.measured.emplace_back("commanded_delta_rad", reals(commanded));
  r.measured.emplace_back("encoder_delta_rad", reals(encoder));
  r.measured.emplace_back("internal_delta_rad", reals(internal));
  r.measured.emplace_back(
      "direction_ok", joint_array([&](int j) {
        return std::string(direction_ok[static_cast<std::size_t>(j)] ? "true" : "false");
      }));
  r.measured.emplace_back("zero_offset_rad", reals(zero));
  r.measured.emplace_back("peak_tcp_speed_mps", real_text(peak_tcp_mps));
  r.passed = failures.empty();
  r.message = r.passed ? fmt("6 joints jogged %.1f deg and back at reduced speed (TCP at most "
                             "%.3f m/s): direction and zero as configured",
                             kJogDeg, peak_tcp_mps)
                       : failures;
  return r;
}

// The config's joint limits inside the arm's mechanical range, and home inside them.
StepResult Commissioner::limits() {
  StepResult r = result("limits");
  const JointLimits& soft = config_.robot.limits;
  const JointLimits& hard = hard_limits();
  std::string failures;
  for (int j = 0; j < kArmJoints; ++j) {
    const std::string J = "J" + std::to_string(j + 1);
    if (soft.q_min_rad[j] < hard.q_min_rad[j] - 1e-9 ||
        soft.q_max_rad[j] > hard.q_max_rad[j] + 1e-9) {
      failures +=
          (failures.empty() ? "" : "; ") + J +
          fmt(": soft limits [%.2f, %.2f] deg beyond the mechanical range",
              soft.q_min_rad[j] * kDegPerRad, soft.q_max_rad[j] * kDegPerRad) +
          fmt(" [%.2f, %.2f] deg", hard.q_min_rad[j] * kDegPerRad, hard.q_max_rad[j] * kDegPerRad);
    }
    const double home = config_.robot.home_q_rad[j];
    if (home < soft.q_min_rad[j] || home > soft.q_max_rad[j])
      failures += (failures.empty() ? "" : "; ") + J +
                  fmt(": home %.2f deg outside the soft limits", home * kDegPerRad);
  }
  const auto degs = [&](const JointVector& v) {
    return joint_array([&](int j) { return real_text(v[j] * kDegPerRad); });
  };
  r.measured.emplace_back("q_min_deg", degs(soft.q_min_rad));
  r.measured.emplace_back("q_max_deg", degs(soft.q_max_rad));
  r.measured.emplace_back("mechanical_min_deg", degs(hard.q_min_rad));
  r.measured.emplace_back("mechanical_max_deg", degs(hard.q_max_rad));
  r.passed = failures.empty();
  r.message = r.passed ? "soft limits inside the mechanical range, home inside them" : failures;
  return r;
}

// The boot's own path check (fit_path_to_limits from home), and every waypoint inside the
// fence: the segments are straight, so a box that holds the waypoints holds the path.
StepResult Commissioner::path() {
  StepResult r = result("path");
  WorkingPath working(config_.robot.path);
  const PathCheck c =
      fit_path_to_limits(robot_, working, config_.robot.home_q_rad, to_seconds(period_ns_));
  std::string failures;
  const auto fail = [&](const std::string& text) {
    failures += (failures.empty() ? "" : "; ") + text;
  };
  if (!c.start_reached) fail("the IK from home does not reach waypoint 1");
  if (c.clamped_joints != 0) fail("the path drives a joint into its soft limit");
  if (c.max_position_error_m > kPathErrorToleranceM)
    fail(fmt("the arm leaves the path by %.3f m (beyond %.3f m)", c.max_position_error_m,
             kPathErrorToleranceM));
  if (c.max_velocity_ratio > 1.0 + 1e-9 || c.max_acceleration_ratio > 1.0 + 1e-9)
    fail("the path exceeds the joints' speed or acceleration limits");
  const CommissioningConfig& cell = config_.commissioning;
  int outside = 0;
  for (int i = 0; i < config_.robot.path.count; ++i) {
    const Eigen::Vector3d& p = config_.robot.path.p_base_m[static_cast<std::size_t>(i)];
    if ((p.array() >= cell.cell_min_base_m.array()).all() &&
        (p.array() <= cell.cell_max_base_m.array()).all())
      continue;
    ++outside;
    fail("waypoint " + std::to_string(i + 1) +
         fmt(" [%.3f, %.3f, %.3f] m is outside the cell", p.x(), p.y(), p.z()));
  }
  r.measured.emplace_back("waypoints", std::to_string(config_.robot.path.count));
  r.measured.emplace_back("waypoints_outside_cell", std::to_string(outside));
  r.measured.emplace_back("min_limit_distance_deg",
                          real_text(c.min_limit_distance_rad * kDegPerRad));
  r.measured.emplace_back("max_position_error_m", real_text(c.max_position_error_m));
  r.measured.emplace_back("max_velocity_ratio", real_text(c.max_velocity_ratio));
  r.passed = failures.empty();
  r.message =
      r.passed ? fmt("the working path stays %.2f deg inside the soft limits and inside the cell",
                     c.min_limit_distance_rad * kDegPerRad)
               : failures;
  return r;
}

// A simulated camera's pose is the config's by construction: nothing to measure.
StepResult Commissioner::kinect_pose() {
  StepResult r = result("kinect_pose");
  if (config_.camera.backend != CameraBackend::kFreenect) {
    r.passed = true;
    r.message = "simulated camera: its pose is the config's";
    return r;
  }
  Eigen::Isometry3d measured = Eigen::Isometry3d::Identity();
  std::string why;
  if (!options_.calibrate) {
    r.message = "needs --views FILE: depth frames of the arm at known joints (aca calibrate)";
    return r;
  }
  if (!options_.calibrate(measured, why)) {
    r.message = "calibration failed: " + why;
    return r;
  }
  const Eigen::Isometry3d configured = base_from_kinect(config_.camera.mount);
  const double position_m = (measured.translation() - configured.translation()).norm();
  const double angle_rad =
      Eigen::AngleAxisd(configured.linear().transpose() * measured.linear()).angle();
  r.measured.emplace_back("position_error_m", real_text(position_m));
  r.measured.emplace_back("angle_error_deg", real_text(angle_rad * kDegPerRad));
  r.passed = position_m <= kMountToleranceM && angle_rad <= kMountToleranceRad;
  r.message = r.passed ? fmt("[camera.mount] agrees with the calibration (%.3f m, %.2f deg)",
                             position_m, angle_rad * kDegPerRad)
                       : fmt("[camera.mount] is %.3f m and %.2f deg off the calibration: paste "
                             "aca calibrate's [camera.mount] into the config",
                             position_m, angle_rad * kDegPerRad);
  return r;
}

StepResult Commissioner::background() {
  StepResult r = result("background");
  if (config_.camera.backend != CameraBackend::kFreenect) {
    r.passed = true;
    r.message = "simulated camera: no background to learn";
    return r;
  }
  if (!options_.learn_background) {
    r.message = "needs --background DIR: a fakenect recording of the empty cell";
    return r;
  }
  BackgroundSummary s;
  std::string why;
  if (!options_.learn_background(s, why)) {
    r.message = "background: " + why;
    return r;
  }
  r.measured.emplace_back("frames", std::to_string(s.frames));
  r.measured.emplace_back("learning_frames", std::to_string(s.learning_frames));
  r.measured.emplace_back("person_frames", std::to_string(s.person_frames));
  r.measured.emplace_back("no_reading_frames", std::to_string(s.no_reading_frames));
  const int after = s.frames - s.learning_frames;
  r.passed = empty_cell_confirmed(s);
  r.message = after <= 0 ? "the recording ends before the background is learned"
              : r.passed ? "the empty cell's background learned; nobody seen in " +
                               std::to_string(after) + " frames after it"
                         : "the empty cell is not empty to perception: a person in " +
                               std::to_string(s.person_frames) + " frames, no readings in " +
                               std::to_string(s.no_reading_frames);
  return r;
}

}  // namespace aca::commission
