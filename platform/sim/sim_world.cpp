#include "platform/sim/sim_world.hpp"

#include <algorithm>
#include <limits>

#include "firmware/robot/capsules.hpp"
#include "firmware/safety/human_robot_geometry.hpp"
#include "firmware/tracking/body_model.hpp"
#include "platform/sim/truth_arm.hpp"

namespace aca::sim {

bool uses_depth_camera(const Config& config, const Scenario& scenario) {
  if (scenario.sensor.camera != SimCamera::kFromConfig) {
    return scenario.sensor.camera == SimCamera::kDepth;
  }
  return config.camera.backend == CameraBackend::kSimDepth;
}

void SimWorld::boot(const Config& config, const Scenario& scenario, TimeNs epoch,
                    const JointVector& q0) {
  config_ = &config;
  scenario_ = &scenario;
  epoch_ = epoch;
  relay_.reset();
  skeleton_.reset(scenario.seed, epoch, scenario.sensor,
                  base_from_kinect(config.camera.mount).inverse());
  drives_.reset();
  // A quick stop brakes at each drive's configured quick-stop deceleration
  // (drives.quick_stop_decel_radps2).
  drives_.emplace(config.drives, cell_drive_dynamics(config.robot), q0);
  drives_->power_on_at(epoch);
  drives_->advance(epoch);
  fault_applied_.fill(false);
  human_count_ = static_cast<int>(std::min<std::size_t>(
      kMaxHumans, scenario.scripted_humans.size() + scenario.recorded_humans.size()));
  observed_ = second_ = -1;
  int person = 0;
  for (const ScriptedHuman& h : scenario.scripted_humans) {
    if (person >= human_count_) break;
    const double girth = h.spec().girth > 0.0 ? h.spec().girth : draw_girth(scenario.seed, person);
    builds_[static_cast<std::size_t>(person++)] = HumanBuild{h.spec().height_m, girth};
  }
  for (; person < human_count_; ++person) {  // recordings: a 50th-percentile build
    builds_[static_cast<std::size_t>(person)] = HumanBuild{};
  }
  robot_ = RobotModel(truth_arm_config(config.robot));  // the cell's arm, not the controller's
  depth_.reset();
  if (uses_depth_camera(config, scenario)) {
    // Its own noise stream, apart from the skeleton sensor's.
    depth_.emplace(default_cell_background(), base_from_kinect(config.camera.mount),
                   scenario.seed ^ 0x6b696e656374ull, scenario.sensor.resolution,
                   sensor_latency(scenario.sensor, /*depth_camera=*/true));
  }
  capture_truth_.fill(CaptureTruth{});
  next_capture_truth_ = 0;
}

void SimWorld::step_to(TimeNs t) {
  apply_faults(t - epoch_);
  apply_relay_faults(t);
  drives_->advance(t);
  update_humans(to_seconds(t - epoch_));
  const auto person = [this](int i) {
    return i >= 0 ? &humans_[static_cast<std::size_t>(i)] : nullptr;
  };
  // Everyone else present is a position-only player (the SDK's players beyond two skeletons).
  std::array<const HumanTruth*, kMaxHumans> others{};
  std::size_t count = 0;
  for (int i = 0; i < human_count_; ++i) {
    const HumanTruth& h = humans_[static_cast<std::size_t>(i)];
    if (i != observed_ && i != second_ && h.present) others[count++] = &h;
  }
  skeleton_.step_to(t, person(observed_), person(second_),
                    std::span<const HumanTruth* const>(others.data(), count));
  if (depth_) render_depth(t);
}

// The scene the Kinect sees now: the true arm and every human present (the renderer decides
// whether a frame is due).
void SimWorld::render_depth(TimeNs t) {
  ArmCapsules arm;
  const int n = arm_capsules(robot_, true_arm_q(), arm);
  std::copy_n(arm.begin(), n, scene_capsules_.begin());
  auto m = static_cast<std::size_t>(n);
  for (int i = 0; i < human_count_; ++i) {
    const HumanTruth& h = humans_[static_cast<std::size_t>(i)];
    if (!h.present) continue;
    const TruthBody& body = bodies_[static_cast<std::size_t>(i)];
    std::copy(body.begin(), body.end(), scene_capsules_.begin() + static_cast<std::ptrdiff_t>(m));
    m += body.size();
  }
  const bool captured = depth_->render_if_due(
      t, KinectScene{std::span<const Capsule>(scene_capsules_.data(), m), {}});
  if (!captured) return;
  CaptureTruth& record = capture_truth_[next_capture_truth_];
  next_capture_truth_ = (next_capture_truth_ + 1) % capture_truth_.size();
  record.capture_ns = t;
  record.observed = observed_ >= 0;
  if (record.observed) record.truth = humans_[static_cast<std::size_t>(observed_)];
}

const HumanTruth* SimWorld::observed_at_capture(TimeNs capture_ns) const {
  for (const CaptureTruth& record : capture_truth_) {
    if (record.capture_ns == capture_ns) return record.observed ? &record.truth : nullptr;
  }
  return nullptr;
}

// The skeleton sensor reports two skeletons, as a Kinect SDK tracks two (docs/scenarios.md), and
// everyone else as position-only players. Like the SDK's track ids, who has a skeleton sticks
// while that person stays in the cell; a free skeleton takes the person nearest the robot base
// (the one that matters most for safety).
void SimWorld::update_humans(double t_s) {
  int k = 0;
  for (const ScriptedHuman& h : scenario_->scripted_humans) {
    if (k < human_count_) humans_[static_cast<std::size_t>(k++)] = h.at(t_s);
  }
  for (const RecordedHuman& h : scenario_->recorded_humans) {
    if (k < human_count_) humans_[static_cast<std::size_t>(k++)] = h.at(t_s);
  }
  // Each body once a step: the camera and the true separation (twice a cycle) both use it.
  for (int i = 0; i < k; ++i) {
    HumanTruth& h = humans_[static_cast<std::size_t>(i)];
    h.build = builds_[static_cast<std::size_t>(i)];
    if (h.present) truth_body(h, bodies_[static_cast<std::size_t>(i)]);
  }
  const auto present = [this](int i) {
    return i >= 0 && humans_[static_cast<std::size_t>(i)].present;
  };
  const auto base_distance = [this](int i) {
    return humans_[static_cast<std::size_t>(i)]
        .joint_base_m[static_cast<std::size_t>(index(Joint::kHipCenter))]
        .head<2>()
        .norm();
  };
  const auto nearest_except = [&](int excluded) {
    int best = -1;
    for (int i = 0; i < human_count_; ++i) {
      if (i == excluded || !present(i)) continue;
      if (best < 0 || base_distance(i) < base_distance(best)) best = i;
    }
    return best;
  };
  // Both skeletons keep their person while he is present (the SDK's two track ids): a person
  // who leaves frees his skeleton for the nearest one not already in the other.
  if (!present(observed_)) observed_ = nearest_except(second_);
  if (!present(second_) || second_ == observed_) second_ = nearest_except(observed_);
}

double SimWorld::true_separation(const JointVector& q_rad) const {
  double nearest = std::numeric_limits<double>::infinity();
  ArmCapsules arm;
  const int count = arm_capsules(robot_, q_rad, arm);
  for (int i = 0; i < human_count_; ++i) {
    const HumanTruth& h = humans_[static_cast<std::size_t>(i)];
    if (!h.present) continue;
    for (int c = 0; c < count; ++c) {
      for (const Capsule& part : bodies_[static_cast<std::size_t>(i)]) {
        const BodyCylinder as_capsule{part.a_base_m, part.b_base_m, part.radius_m};
        nearest = std::min(
            nearest, capsule_distance(arm[static_cast<std::size_t>(c)], as_capsule).distance_m);
      }
    }
  }
  return nearest;
}

// The relay's faults, active as the others; the relay confirms its inputs at t.
void SimWorld::apply_relay_faults(TimeNs t) {
  bool estop = false, enabling = false, silent = false;
  for (const FaultSpec& f : scenario_->faults) {
    if (!f.active_at(t - epoch_)) continue;
    estop = estop || f.kind == FaultKind::kEstopPressed;
    enabling = enabling || f.kind == FaultKind::kEnablingReleased;
    silent = silent || f.kind == FaultKind::kRelaySilent;
  }
  relay_.step_to(t, estop, enabling, silent);
}

// Faults are active on [start, start + duration) of scenario time, duration 0 meaning until the
// end.
void SimWorld::apply_faults(TimeNs t) {
  bool dropout = false;
  bool frozen = false;
  bool blank = false;
  bool bus_off = false;
  int nan_joint = -1;
  std::array<bool, kArmJoints> heartbeat_lost{};
  std::array<bool, kArmJoints> refuses_enable{};
  for (std::size_t i = 0; i < scenario_->faults.size(); ++i) {
    const FaultSpec& f = scenario_->faults[i];
    if (!f.active_at(t)) continue;
    const auto drive = static_cast<std::size_t>(f.target % kArmJoints);
    switch (f.kind) {
      case FaultKind::kSensorDropout:
        dropout = true;
        break;
      case FaultKind::kFrozenFrames:
        frozen = true;
        break;
      case FaultKind::kNanJoint:
        nan_joint = f.target;
        break;
      case FaultKind::kHeartbeatLoss:
        heartbeat_lost[drive] = true;
        break;
      case FaultKind::kBusOff:
        bus_off = true;
        break;
      case FaultKind::kBlankFrames:
        blank = true;
        break;
      case FaultKind::kDriveRefusesEnable:
        refuses_enable[drive] = true;
        break;
      case FaultKind::kEstopPressed:
      case FaultKind::kEnablingReleased:
      case FaultKind::kRelaySilent:
        break;  // the relay's (apply_relay_faults)
      case FaultKind::kOverrunBurst:
      case FaultKind::kPerceptionHang:
      case FaultKind::kMasterKilled:
        break;                      // the controller's host, not the cell (sim_runner)
      case FaultKind::kDriveFault:  // one-shot: the drive latches it until a fault reset
        if (i < fault_applied_.size() && !fault_applied_[i]) {
          drives_->drive(static_cast<int>(drive)).inject_fault();
          fault_applied_[i] = true;
        }
        break;
    }
  }
  if (depth_) {
    // The depth camera knows dropout, frozen and blank frames; a NaN joint has no depth
    // counterpart, and the skeleton sensor ignores blank frames.
    CameraFault fault = CameraFault::kNone;
    if (blank) fault = CameraFault::kBlank;
    if (frozen) fault = CameraFault::kFrozen;
    if (dropout) fault = CameraFault::kDropout;
    depth_->set_fault(fault);
  }
  skeleton_.set_dropout(dropout);
  skeleton_.set_frozen(frozen);
  skeleton_.set_nan_joint(nan_joint);
  drives_->bus().set_bus_off(bus_off);
  for (int j = 0; j < kArmJoints; ++j) {
    drives_->drive(j).set_heartbeat_lost(heartbeat_lost[static_cast<std::size_t>(j)]);
    drives_->drive(j).set_refuse_switch_on(refuses_enable[static_cast<std::size_t>(j)]);
  }
}

}  // namespace aca::sim
