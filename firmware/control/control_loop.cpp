#include "firmware/control/control_loop.hpp"

#include <algorithm>
#include <limits>

#include "core/rt_state.hpp"
#include "firmware/common/section_timer.hpp"
#include "firmware/control/input_checks.hpp"
#include "firmware/control/perception_setup.hpp"
#include "firmware/control/reduced_speed.hpp"
#include "firmware/control/safety_inputs.hpp"
#include "firmware/robot/path_check.hpp"
#include "firmware/safety/untracked_person.hpp"

namespace aca {

JointVector ControlLoop::path_start(const Config& config) {
  const RobotModel robot(config.robot);
  WorkingPath path(config.robot.path);
  return fit_path_to_limits(robot, path, config.robot.home_q_rad, to_seconds(config.loop.period_ns))
      .q_start;
}

void ControlLoop::boot(const Config& config, const ControlIo& io, ControlStorage& storage) {
  prefault_rt_state();
  config_ = &config;
  io_ = io;
  storage_ = &storage;
  storage_->timing.reset();
  storage_->telemetry.clear();
  supervisor_ = Supervisor{};
  state_ = CycleState{};
  cycle_ = 0;
  last_skeleton_seq_ = 0;
  last_skeleton_time_ = -1;
  consecutive_overruns_ = 0;
  has_pending_command_ = false;
  stats_ = RunStatistics{};
  robot_ = RobotModel(config.robot);
  path_ = WorkingPath(config.robot.path);
  path_state_ = PathState{};
  // Slows the path's time law to the joint limits and finds where the arm starts.
  const PathCheck check =
      fit_path_to_limits(robot_, path_, config.robot.home_q_rad, to_seconds(config.loop.period_ns));
  start_q_ = check.q_start;
  state_.q_cmd_rad = start_q_;
  state_.q_meas_rad = start_q_;
  base_from_kinect_ = base_from_kinect(config.camera.mount);
  storage_->tracker.configure(config.tracking, base_from_kinect_);
  storage_->second_tracker.configure(config.tracking, base_from_kinect_);
  human_ = second_ = nullptr;
  track_schedule_.reset();
  storage_->perception.configure(perception_config(config, base_from_kinect_));
  if (io_.background != nullptr) storage_->perception.restore_background(*io_.background);
  storage_->perception_task.configure(robot_, base_from_kinect_, storage_->perception,
                                      io_.stopwatch);
  new_result_ = nullptr;
  state_.depth.learning = io_.camera != nullptr;
  view_usable_ = true;
  drives_.emplace(config.drives, *io_.can, io_.clock);
  storage_->avoidance.configure(safety_config(config), config.planning, config.strategy);
  start_requested_ = false;
  energized_ = false;
  q_cmd_sent_rad_ = start_q_;
  q_cmd_velocity_rad_s_ = JointVector::Zero();
  shutdown_ = ShutdownPhase::kNone;
  shutdown_requested_ = false;
  reduced_speed_ =
      config.operator_ui.reduced_speed_at_start || config.operator_ui.full_speed_locked;
  last_tcp_time_ = -1;
  tcp_speed_mps_ = 0.0;
  compute_max_ns_ = 0;
  last_input_time_ = io_.clock->now();
  booted_at_ = last_input_time_;
  inputs_allow_motion_ = io_.enabling == nullptr && io_.estop == nullptr;
  supervisor_.handle(SupervisorEvent::kBootComplete, last_input_time_, 0);
}

void ControlLoop::run_cycle(TimeNs intended_wakeup) {
  const TimeNs wake = io_.clock->now();
  storage_->timing.wake_latency.add(wake - intended_wakeup);
  state_.now = wake;
  apply_command();

  std::array<TimeNs, kStageCount> stage_ns{};
  auto record = [&](Stage stage, TimeNs ns) {
    stage_ns[static_cast<std::size_t>(index(stage))] = ns;
    storage_->timing.stage[static_cast<std::size_t>(index(stage))].add(ns);
  };
  const TimeNs start = io_.stopwatch->ticks_ns();
  TimeNs mark = start;
  auto timed = [&](Stage stage, auto&& body) {
    body();
    const TimeNs t = io_.stopwatch->ticks_ns();
    record(stage, t - mark);
    mark = t;
  };
  timed(Stage::kCanDecode, [&] { receive_drives(); });
  timed(Stage::kSensors, [&] { read_sensors(); });
  timed(Stage::kPerception, [&] { perceive_depth(); });
  timed(Stage::kUkf, [&] { estimate_track_human(); });
  timed(Stage::kRules, [&] { decide_rule_table(); });
  // The planner's IK solves are summed by their section timer; the rest of the step is the APF.
  // The stopwatch is installed for the plan stage only, so no solve outside it (tests, tools,
  // another loop) ever reads a stopwatch that may be gone.
  SectionTimer& ik_timer = ik_section_timer();
  ik_timer.install(io_.stopwatch);
  plan_avoidance_step();
  const TimeNs planned = io_.stopwatch->ticks_ns();
  const TimeNs ik_ns = ik_timer.take();
  ik_timer.install(nullptr);
  record(Stage::kApf, planned - mark - ik_ns);
  record(Stage::kIk, ik_ns);
  mark = planned;
  timed(Stage::kCanEncode, [&] { write_outputs(); });
  // Telemetry records the compute time up to here; its own time shows in the next histograms.
  const TimeNs compute = mark - start;
  timed(Stage::kTelemetry, [&] { record_telemetry(compute, stage_ns); });
  if (operator_ != nullptr) publish_status(compute);

  const TimeNs total = io_.stopwatch->ticks_ns() - start;
  storage_->timing.compute.add(total);
  if (total > config_->loop.period_ns) {
    ++storage_->timing.overruns;
    ++consecutive_overruns_;
    const int limit = config_->loop.overrun_stop_cycles;
    if (limit > 0 && consecutive_overruns_ >= limit) {
      supervisor_.handle(SupervisorEvent::kDeadlineMissed, wake, cycle_);
    }
  } else {
    consecutive_overruns_ = 0;
  }
  ++cycle_;
}

// Operator commands: the platform's (command()) and the operator interface's mailbox. Start
// waits until every drive is enabled.
void ControlLoop::apply_command() {
  if (has_pending_command_) {
    has_pending_command_ = false;
    handle_command(pending_command_);
  }
  take_operator_commands();
  if (shutdown_requested_ && shutdown_ == ShutdownPhase::kNone) begin_shutdown();
  if (start_requested_ && supervisor_.state() == SupervisorState::kReady &&
      drives_->feedback().all_enabled && may_start()) {
    // The path starts where the arm is, never where it was told to be.
    state_.q_cmd_rad = state_.q_meas_rad;
    supervisor_.handle(SupervisorEvent::kStart, state_.now, cycle_);
    start_requested_ = false;
  }
}

// Drives that are enabled (and may be moving) are ramped to standstill first; otherwise (a dry
// run, FAULT: the drives quick-stop on their own) the hold waits for their standstill.
void ControlLoop::begin_shutdown() {
  start_requested_ = false;
  supervisor_.handle(SupervisorEvent::kStop, state_.now, cycle_);
  const DriveFeedback& f = drives_->feedback();
  JointVector decel;
  for (int j = 0; j < kArmJoints; ++j) {
    decel[j] = config_->drives.joints[static_cast<std::size_t>(j)].quick_stop_decel_radps2;
  }
  const bool moving = energized_ && f.all_enabled && supervisor_.state() != SupervisorState::kFault;
  // From the command's own velocity, so that the command stays smooth where the ramp begins.
  stop_ramp_.start(state_.q_cmd_rad, moving ? q_cmd_velocity_rad_s_ : JointVector::Zero(), decel);
  shutdown_ = moving ? ShutdownPhase::kRamp : ShutdownPhase::kHold;
  hold_since_ = state_.now;
}

// Ramp -> hold until the drives report standstill (bounded: a drive that never settles does not
// keep the process alive) -> disable and NMT pre-operational -> done.
void ControlLoop::advance_shutdown() {
  constexpr double kStandstillRadS = 1e-3;
  constexpr TimeNs kMaxHoldNs = 1000 * kNsPerMs;
  const double dt = to_seconds(config_->loop.period_ns);
  if (shutdown_ == ShutdownPhase::kRamp) {
    state_.q_cmd_rad = stop_ramp_.step(dt);
    if (stop_ramp_.stopped()) {
      shutdown_ = ShutdownPhase::kHold;
      hold_since_ = state_.now;
    }
  } else if (shutdown_ == ShutdownPhase::kHold) {
    const bool still = drives_->feedback().velocity_rad_s.cwiseAbs().maxCoeff() < kStandstillRadS;
    if ((still && state_.now > hold_since_) || state_.now - hold_since_ > kMaxHoldNs) {
      drives_->shut_down();
      shutdown_ = ShutdownPhase::kDisable;
    }
  }
}

// A fault reset also resets the drives (the explicit recovery step, docs/ARCHITECTURE.md).
void ControlLoop::handle_command(SupervisorEvent event) {
  if (event == SupervisorEvent::kStart) {
    // Never once the orderly end began; the drives are energised only after a start.
    start_requested_ = shutdown_ == ShutdownPhase::kNone;
    energized_ = energized_ || start_requested_;
    return;
  }
  // No resume while the enabling device is released or the e-stop pressed.
  if (event == SupervisorEvent::kResume && !inputs_allow_motion_) return;
  // A reset the drives refuse (a bus-off the kernel has not restarted yet) leaves FAULT.
  if (event == SupervisorEvent::kFaultReset && !drives_->fault_reset()) return;
  if (event == SupervisorEvent::kStop) start_requested_ = false;
  supervisor_.handle(event, state_.now, cycle_);
}

// The mailbox holds at most kCommandCapacity commands, so the drain is bounded.
void ControlLoop::take_operator_commands() {
  if (operator_ == nullptr) return;
  OperatorCommand c;
  while (operator_->take_command(c)) {
    switch (c) {
      case OperatorCommand::kStart:
        handle_command(SupervisorEvent::kStart);
        break;
      case OperatorCommand::kStop:
        handle_command(SupervisorEvent::kStop);
        break;
      case OperatorCommand::kResume:
        handle_command(SupervisorEvent::kResume);
        break;
      case OperatorCommand::kFaultReset:
        handle_command(SupervisorEvent::kFaultReset);
        break;
      case OperatorCommand::kReducedSpeedOn:
        reduced_speed_ = true;
        break;
      case OperatorCommand::kReducedSpeedOff:
        // Without a valid commissioning record the arm never runs at full speed.
        if (!config_->operator_ui.full_speed_locked) reduced_speed_ = false;
        break;
    }
  }
}

// While perception learns the background it cannot see anybody: the arm starts then only when
// the operator declared the scene empty (camera.empty_at_start).
bool ControlLoop::may_start() const {
  return inputs_allow_motion_ && view_usable_ &&
         (!state_.depth.learning || config_->camera.empty_at_start);
}

void ControlLoop::receive_drives() {
  drives_->receive(state_.now);
  const DriveFeedback& feedback = drives_->feedback();
  if (feedback.booted) state_.q_meas_rad = feedback.q_actual_rad;
  if (feedback.all_enabled && stats_.drives_enabled_at < 0) {
    stats_.drives_enabled_at = feedback.all_enabled_at;
  }
  supervise_drives();
}

void ControlLoop::read_sensors() {
  state_.new_measurement = false;
  new_result_ = nullptr;
  if (io_.skeleton != nullptr) {
    state_.camera_status = hal::CameraStatus::kStreaming;
    if (io_.skeleton->latest(state_.measurement) && take_skeleton(state_.measurement)) {
      last_input_time_ = state_.measurement.time_ns;
      state_.new_measurement = true;
      // Stop in the cycle that reads a broken measurement (input_checks.hpp).
      if (!seen_joints_finite(state_.measurement)) {
        supervisor_.handle(SupervisorEvent::kInvalidInput, state_.now, cycle_);
      }
    }
  } else if (io_.camera != nullptr) {
    state_.camera_status = io_.camera->status();
    // The task interpolates the arm's pose at each frame's capture time from this history.
    storage_->perception_task.history().push(state_.now, state_.q_meas_rad);
    new_result_ = storage_->perception_task.take();
    // A result per frame (learning or not): a silent task stalls the camera like a silent stream,
    // and so does a stream stuck on one frame.
    if (new_result_ != nullptr &&
        new_result_->result.verdict != perception::FrameVerdict::kRepeated &&
        new_result_->result.verdict != perception::FrameVerdict::kTruncated) {
      last_input_time_ = new_result_->result.skeleton.time_ns;
    }
  } else {
    state_.camera_status = hal::CameraStatus::kNoDevice;
  }
  supervise_camera();
  supervise_inputs();
}

// The enabling device and the e-stop, read every cycle; a stop goes to the supervisor in the
// cycle that reads it (firmware/control/safety_inputs.hpp).
void ControlLoop::supervise_inputs() {
  if (io_.enabling == nullptr && io_.estop == nullptr) return;
  hal::DigitalReading enabling, estop;
  if (io_.enabling != nullptr) enabling = io_.enabling->read();
  if (io_.estop != nullptr) estop = io_.estop->read();
  const SafetyInputVerdict v = judge_safety_inputs(
      io_.enabling != nullptr ? &enabling : nullptr, io_.estop != nullptr ? &estop : nullptr,
      booted_at_, state_.now, from_seconds(config_->inputs.timeout_s));
  inputs_allow_motion_ = v.motion_allowed;
  if (v.stop) supervisor_.handle(v.event, state_.now, cycle_);
}

// A camera that is gone or silent for longer than the stall timeout stops the arm: without it
// the controller cannot see the person. The timer runs on the age of the newest input (now less
// its capture time), not on when it arrived: what matters is how old the view of the cell is.
void ControlLoop::supervise_camera() {
  if (state_.camera_status == hal::CameraStatus::kStreaming &&
      state_.now - last_input_time_ > from_seconds(config_->camera.stall_timeout_s)) {
    state_.camera_status = hal::CameraStatus::kStalled;
  }
  if (state_.camera_status == hal::CameraStatus::kNoDevice) {
    supervisor_.handle(SupervisorEvent::kCameraLost, state_.now, cycle_);
  } else if (state_.camera_status == hal::CameraStatus::kStalled) {
    supervisor_.handle(SupervisorEvent::kCameraStalled, state_.now, cycle_);
  }
}

namespace {

SupervisorEvent supervisor_event(DriveFaultKind kind) {
  switch (kind) {
    case DriveFaultKind::kFollowingError:
      return SupervisorEvent::kFollowingError;
    case DriveFaultKind::kHeartbeatLost:
    case DriveFaultKind::kPdoTimeout:
      return SupervisorEvent::kHeartbeatLost;
    case DriveFaultKind::kBusOff:
    case DriveFaultKind::kTxQueueFull:
      return SupervisorEvent::kBusOff;
    case DriveFaultKind::kBootTimeout:
    case DriveFaultKind::kBootFailed:
      return SupervisorEvent::kDriveBootTimeout;
    default:
      return SupervisorEvent::kDriveFault;
  }
}

}  // namespace

// A drive-side fault latched in this cycle's receive() goes to FAULT now, so this cycle's
// transmit() already carries the quick stop.
void ControlLoop::supervise_drives() {
  const DriveFault& fault = drives_->feedback().fault;
  if (fault.kind == DriveFaultKind::kNone) return;
  const bool new_fault =
      stats_.fault_count == 0 ||
      stats_.faults[static_cast<std::size_t>(stats_.fault_count - 1)].fault.detected_at !=
          fault.detected_at ||
      stats_.faults[static_cast<std::size_t>(stats_.fault_count - 1)].fault.kind != fault.kind;
  if (new_fault && stats_.fault_count < RunStatistics::kMaxFaults) {
    stats_.faults[static_cast<std::size_t>(stats_.fault_count++)] = {fault, cycle_, cycle_};
  }
  supervisor_.handle(supervisor_event(fault.kind), state_.now, cycle_);
}

// A new sequence number is not yet a new measurement: a stuck pipeline re-sends its last one.
// Only a newer capture time counts (the stall timer runs on otherwise). The second skeleton's
// nearest point to the arm, as measured now, is held for safety until the next measurement.
bool ControlLoop::take_skeleton(const SkeletonMeasurement& m) {
  if (m.sequence == last_skeleton_seq_) return false;
  last_skeleton_seq_ = m.sequence;
  if (m.time_ns <= last_skeleton_time_) return false;
  last_skeleton_time_ = m.time_ns;
  take_untracked_skeletons(m);
  return true;
}

// The second skeleton is the second tracker's measurement (the SDK's second track id), and the
// nearest point of its body to the arm as it is now the second person's point (held until the
// next measurement, as a depth point; at the ISO speed until his track is trusted). Each
// position-only player's body-sized cylinder: his nearest point, one untracked slot each.
void ControlLoop::take_untracked_skeletons(const SkeletonMeasurement& m) {
  UntrackedPoints& points = state_.untracked.points;
  points.clear();
  SkeletonMeasurement& second = state_.second_measurement;
  second.time_ns = m.time_ns;
  second.sequence = m.sequence;
  second.person_detected = m.other_detected;
  second.joint_kinect_m = m.other_joint_kinect_m;
  second.visible = m.other_visible;
  for (std::size_t j = 0; j < kJointCount; ++j)
    second.confidence[j] = m.other_visible[j] ? 1.0f : 0.0f;
  state_.depth.has_second_point = false;
  if (!m.other_detected && m.position_only_count <= 0) return;
  ArmCapsules caps;
  const int n = arm_capsules(robot_, state_.q_meas_rad, caps);
  UntrackedPoint u;
  if (m.other_detected &&
      untracked_nearest_point(m.other_joint_kinect_m, m.other_visible, base_from_kinect_, caps, n,
                              capsule_links(robot_.config().capsules), u.p_base_m)) {
    state_.depth.has_second_point = true;
    state_.depth.second_point_base_m = u.p_base_m;
  }
  const int players = std::min(m.position_only_count, kMaxPositionOnlyPlayers);
  for (int i = 0; i < players; ++i) {
    double d = 0.0;
    if (position_only_nearest_point(m.position_only_kinect_m[static_cast<std::size_t>(i)],
                                    base_from_kinect_, caps, n, u.p_base_m, d)) {
      points.add(u, d);
    }
  }
}

// The perception task's newest result (its frame processed off the cycle with the arm's pose
// at the frame's capture time, firmware/control/perception_task.hpp).
void ControlLoop::perceive_depth() {
  if (new_result_ != nullptr) take_perception(new_result_->result);
}

namespace {

// Verdicts that say the camera no longer sees the cell as it is: no reading at all (a covered
// lens, a dead emitter), a stored background the live scene refutes, a bumped camera, a view
// blocked in front of the lens. None of them may pass for "nobody here".
bool view_lost(perception::FrameVerdict v) {
  using V = perception::FrameVerdict;
  return v == V::kNoReadings || v == V::kBackgroundRefused || v == V::kSceneShifted ||
         v == V::kViewBlocked;
}

}  // namespace

// The verdict's reaction. Learning, or checking a stored background: nothing can be detected
// yet (may_start() holds the start unless the scene was declared empty). A lost view is a
// camera fault, the same SAFE_STOP as a stalled stream (and the start waits for a usable view).
// A repeated frame (a stuck stream) or a truncated one is nothing new: the last view holds and
// the stall timer runs on. A processed frame feeds the UKF exactly as a skeleton sensor's
// measurement (detected or not); the tracked person's nearest depth point is the safety
// assessment's skeleton-free distance, everyone else's nearest point the untracked one, both
// until the next frame.
void ControlLoop::take_perception(const perception::PerceptionResult& r) {
  using V = perception::FrameVerdict;
  if (r.verdict == V::kRepeated || r.verdict == V::kTruncated) return;
  DepthView& depth = state_.depth;
  depth.has_point = false;
  depth.has_second_point = false;
  state_.untracked.points.clear();
  depth.learning = r.verdict == V::kLearning || r.verdict == V::kChecking;
  view_usable_ = !view_lost(r.verdict);
  if (!view_usable_) {
    state_.camera_status = hal::CameraStatus::kStalled;
    supervisor_.handle(SupervisorEvent::kCameraStalled, state_.now, cycle_);
    return;
  }
  if (r.verdict != V::kProcessed) return;
  state_.measurement = r.skeleton;
  state_.second_measurement = r.second_skeleton;
  state_.new_measurement = true;
  last_skeleton_seq_ = r.skeleton.sequence;
  depth.has_point = r.tracked_nearest.valid;
  if (depth.has_point) {
    depth.point_base_m = base_from_kinect_ * r.tracked_nearest.p_kinect_m;
    depth.point_distance_m = r.tracked_nearest.distance_m;
  }
  depth.has_second_point = r.second_nearest.valid;
  if (depth.has_second_point)
    depth.second_point_base_m = base_from_kinect_ * r.second_nearest.p_kinect_m;
  for (int i = 0; i < r.untracked_nearest.size(); ++i) {
    const perception::NearestPoint& p = r.untracked_nearest[i];
    state_.untracked.points.add({base_from_kinect_ * p.p_kinect_m, p.hidden_reach_m}, p.distance_m);
  }
}

// The UKF fuses each new measurement at its capture time; every cycle reads the estimate
// extrapolated to the cycle's time. One filter step is spread over three cycles (the sigma
// points in the frame's cycle, the prior's moments in the next, the measurement in the third)
// so that no cycle pays for more than a third of a step: the fusion waits two periods (8 ms of
// the 33 ms between frames; the guard's reaction_cycles count them). Two tracks: each cycle does
// one part, the first tracker's before the second's (TwoTrackSchedule), so the first track's
// timing is that of a single track and the second's step follows (its fusion waits
// kSecondTrackLagCycles more at most, which the guard counts for him: second_track_config). A
// frame that comes before the second's previous step began replaces his waiting measurement;
// his part runs beside the first's only when his lag bound needs it.
void ControlLoop::estimate_track_human() {
  HumanTracker& tracker = storage_->tracker;
  HumanTracker& second = storage_->second_tracker;
  const TwoTrackCycle done = track_schedule_.run_cycle(state_.new_measurement, state_.measurement,
                                                       state_.second_measurement, tracker, second);
  if (done.superseded) ++stats_.second_frames_superseded;
  if (done.forced_part) ++stats_.second_forced_parts;
  if (state_.new_measurement) ++stats_.measurements;
  const HumanEstimate& h = tracker.predict_to(state_.now);
  human_ = h.tracked ? &h : nullptr;
  const HumanEstimate& h2 = second.predict_to(state_.now);
  second_ = h2.tracked ? &h2 : nullptr;
  // The perception task starts its next frame's body-model fits from these estimates.
  if (io_.camera != nullptr) storage_->perception_task.publish_tracks(h, &h2);
}

// The expert system: the scene assessed (closest human-robot pair, approach speed, protective
// distance, does the human impede the path), then the rule table's decision.
void ControlLoop::decide_rule_table() {
  AvoidanceController& avoidance = storage_->avoidance;
  avoidance.set_depth_point(state_.depth.has_point, state_.depth.point_base_m);
  avoidance.set_second_depth_point(state_.depth.has_second_point, state_.depth.second_point_base_m);
  avoidance.set_untracked_points(state_.untracked.points);
  const RuleDecision& d = avoidance.decide(robot_, path_, path_state_, state_.q_cmd_rad, human_,
                                           second_, to_seconds(state_.now));
  const auto action = static_cast<std::uint8_t>(avoidance.input().action);
  if (action != state_.action) ++stats_.action_changes;
  state_.action = action;
  state_.rule = static_cast<std::uint16_t>(d.rule);
  const Situation& s = avoidance.input().situation;
  state_.human = HumanSummary{};
  state_.human.tracked = human_ != nullptr || second_ != nullptr;
  if (s.present) {
    state_.human.nearest_base_m = s.pair.p_human_base_m;
    state_.human.min_separation_m = s.separation_m;
    state_.human.approach_speed_mps = s.decision_approach_speed_mps;
    state_.human.robot_avoid_speed_mps = s.robot_avoid_speed_mps;
    state_.human.protective_distance_m = s.protective.total_m;
    if (s.separation_m < stats_.min_separation_m) stats_.min_separation_m = s.separation_m;
  }
}

// The planner's step (APF around the obstacle the rule table chose, or the Flacco baseline),
// through the separation guard; outside RUN the arm holds still and the path waits (it resumes
// from standstill).
void ControlLoop::plan_avoidance_step() {
  const double dt = to_seconds(config_->loop.period_ns);
  if (!supervisor_.motion_allowed()) {
    path_state_.s_dot_mps = 0.0;
    return;
  }
  AvoidanceController& avoidance = storage_->avoidance;
  const Eigen::Vector3d ee_before = flange_pose(robot_, state_.q_cmd_rad).translation();
  const double s_before = path_state_.s_m;
  avoidance.set_path_speed_limit(tcp_speed_limit_mps());
  const JointVector q_before = state_.q_cmd_rad;
  const PlanStep& step =
      avoidance.plan(robot_, path_, path_state_, state_.q_cmd_rad, to_seconds(state_.now), dt);
  state_.q_cmd_rad = step.q_next_rad;
  limit_tcp_speed(q_before);
  state_.replans = step.replans;
  if (path_state_.s_m < s_before) stats_.path_cycles += 1.0;  // wrapped past waypoint 0
  stats_.path_progress_m += path_progress_since(s_before);
  account_avoidance(ee_before, s_before);
  // The arm as measured (one cycle behind the command) against the path's geometry.
  state_.ee_base_m = flange_pose(robot_, state_.q_meas_rad).translation();
  const double s_nearest = path_.closest_progress(state_.ee_base_m);
  state_.path_error_m = (state_.ee_base_m - path_.sample(s_nearest).p_base_m).norm();
  if (state_.on_path && state_.path_error_m > stats_.ee_path_error_max_m) {
    stats_.ee_path_error_max_m = state_.path_error_m;
  }
}

double ControlLoop::tcp_speed_limit_mps() const {
  return reduced_speed_ ? reduced_speed_hold_mps(config_->operator_ui)
                        : std::numeric_limits<double>::infinity();
}

// Reduced speed's hard cap on whatever the planner did (an avoidance detour does not follow the
// path's capped time law): the joint step is scaled down until the flange moves at most v dt
// this cycle. A scaled step is shorter along the same joint direction, so the separation guard's
// verdict on it still holds.
void ControlLoop::limit_tcp_speed(const JointVector& q_from_rad) {
  const double limit = tcp_speed_limit_mps();
  if (!(limit < std::numeric_limits<double>::infinity())) return;
  const double max_step_m = limit * to_seconds(config_->loop.period_ns);
  state_.q_cmd_rad = limit_flange_step(robot_, q_from_rad, state_.q_cmd_rad, max_step_m);
}

// Table 2's figures. The arm is avoiding from the cycle it leaves the old path (the rule table
// acts, the planner's repulsion or guard bends the step, or the flange is off the path) until
// it is back on it.
void ControlLoop::account_avoidance(const Eigen::Vector3d& ee_before_base_m, double s_before_m) {
  const AvoidanceCycle& c = storage_->avoidance.last();
  const bool avoiding = storage_->avoidance.input().action != AvoidAction::kContinue ||
                        c.step.repulsion_active || c.step.guard_limited || !c.on_path;
  state_.on_path = !avoiding;
  stats_.avoidance_count.update(avoiding, c.step.replans);
  stats_.avoidance_number = stats_.avoidance_count.count();
  if (!avoiding) return;
  stats_.avoidance_time_s += to_seconds(config_->loop.period_ns);
  stats_.avoidance_route_m +=
      (flange_pose(robot_, state_.q_cmd_rad).translation() - ee_before_base_m).norm();
  stats_.avoidance_path_m += path_progress_since(s_before_m);
}

// The path's progress this cycle: it only moves forward, and wraps past its last waypoint.
double ControlLoop::path_progress_since(double s_before_m) const {
  const double ds = path_state_.s_m - s_before_m;
  return ds >= 0.0 ? ds : ds + path_.length_m();
}

// The CANopen master: RPDOs and SYNC. Drives are enabled from READY on (so that RUN can
// start), hold their position outside RUN, and quick-stop in FAULT.
void ControlLoop::write_outputs() {
  const SupervisorState s = supervisor_.state();
  if (s == SupervisorState::kFault && !drives_->feedback().quick_stop) {
    drives_->quick_stop_all();
    if (stats_.fault_count > 0) {
      stats_.faults[static_cast<std::size_t>(stats_.fault_count - 1)].quick_stop_cycle = cycle_;
    }
  }
  if (shutdown_ != ShutdownPhase::kNone) {
    advance_shutdown();  // the ramp's command, held from its end on
  } else if (!supervisor_.motion_allowed()) {
    state_.q_cmd_rad = state_.q_meas_rad;
  }
  const bool enable = energized_ && (s == SupervisorState::kReady || s == SupervisorState::kRun ||
                                     s == SupervisorState::kSafeStop);
  // Stamped when it goes out: the drives sample on the SYNC, and the feedback's speed and
  // acceleration are differences over these stamps (the cycle's start is earlier by the
  // compute, which varies).
  drives_->transmit(io_.clock->now(), state_.q_cmd_rad, enable);
  q_cmd_velocity_rad_s_ =
      (state_.q_cmd_rad - q_cmd_sent_rad_) / to_seconds(config_->loop.period_ns);
  q_cmd_sent_rad_ = state_.q_cmd_rad;
  if (shutdown_ == ShutdownPhase::kDisable && drives_->feedback().shut_down) {
    shutdown_ = ShutdownPhase::kDone;
  }
}

// The operator's snapshot: only copies of this cycle's figures, so the operator thread never
// reads the loop's own state.
void ControlLoop::publish_status(TimeNs compute_ns) {
  StatusSnapshot& s = operator_->next_status();
  s.cycle = cycle_;
  s.time_ns = state_.now;
  s.state = supervisor_.state();
  s.has_stop_reason = supervisor_.has_stop_reason();
  s.stop_reason = supervisor_.stop_reason();
  s.separation_m = state_.human.min_separation_m;
  s.people =
      (human_ != nullptr ? 1 : 0) + (second_ != nullptr ? 1 : 0) + state_.untracked.points.size();
  for (int j = 0; j < kArmJoints; ++j) {
    s.drive_state[static_cast<std::size_t>(j)] =
        drives_->feedback().joints[static_cast<std::size_t>(j)].state;
  }
  if (compute_ns > compute_max_ns_) compute_max_ns_ = compute_ns;
  s.cycle_compute_us = static_cast<double>(compute_ns) * 1e-3;
  s.cycle_compute_max_us = static_cast<double>(compute_max_ns_) * 1e-3;
  s.overruns = storage_->timing.overruns;
  // Over the drives' own sampling instants (the SYNCs their feedback answered), not the cycles'
  // wake-ups: a late cycle followed by a punctual one would otherwise show a speed spike.
  const TimeNs sampled = drives_->feedback().joints[0].sample_time;
  if (sampled > last_tcp_time_) {
    const Eigen::Vector3d tcp = flange_pose(robot_, state_.q_meas_rad).translation();
    tcp_speed_mps_ = last_tcp_time_ >= 0
                         ? (tcp - last_tcp_base_m_).norm() / to_seconds(sampled - last_tcp_time_)
                         : 0.0;
    last_tcp_base_m_ = tcp;
    last_tcp_time_ = sampled;
  }
  s.tcp_speed_mps = tcp_speed_mps_;
  s.reduced_speed = reduced_speed_;
  s.full_speed_locked = config_->operator_ui.full_speed_locked;
  s.speed_limit_mps = reduced_speed_ ? config_->operator_ui.reduced_speed_mps : 0.0;
  s.start_requested = start_requested_;
  s.inputs_allow_motion = inputs_allow_motion_;
  operator_->publish_status();
}

namespace {

std::array<float, 3> to_float3(const Eigen::Vector3d& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
}

}  // namespace

// The tracked person as the paper's Fig. 6 draws him: head, hands (the wrists) and torso (half
// way between the shoulder and hip centres, where the skeleton has no joint).
void ControlLoop::record_body(const HumanEstimate& h, TelemetryRecord& r) {
  const auto joint = [&h](Joint j) -> const Eigen::Vector3d& {
    return h.joint_base_m[static_cast<std::size_t>(j)];
  };
  const auto put = [&r](TelemetryBodyPoint point, const Eigen::Vector3d& p_base_m) {
    r.body_base_m[static_cast<std::size_t>(point)] = to_float3(p_base_m);
  };
  put(TelemetryBodyPoint::kHead, joint(Joint::kHead));
  put(TelemetryBodyPoint::kLeftHand, joint(Joint::kLeftWrist));
  put(TelemetryBodyPoint::kRightHand, joint(Joint::kRightWrist));
  put(TelemetryBodyPoint::kTorso, 0.5 * (joint(Joint::kShoulderCenter) + joint(Joint::kHipCenter)));
}

void ControlLoop::record_telemetry(TimeNs compute_ns,
                                   const std::array<TimeNs, kStageCount>& stage_ns) {
  TelemetryRecord r;
  r.cycle = cycle_;
  r.time_ns = state_.now;
  r.state = static_cast<std::uint8_t>(supervisor_.state());
  r.action = state_.action;
  r.rule = state_.rule;
  r.skeleton_seq = last_skeleton_seq_;
  r.human_tracked = state_.human.tracked ? 1 : 0;
  for (int j = 0; j < kArmJoints; ++j) {
    r.q_cmd_rad[static_cast<std::size_t>(j)] = state_.q_cmd_rad[j];
    r.q_meas_rad[static_cast<std::size_t>(j)] = state_.q_meas_rad[j];
  }
  for (int k = 0; k < 3; ++k) {
    r.ee_base_m[static_cast<std::size_t>(k)] = state_.ee_base_m[k];
    r.human_nearest_base_m[static_cast<std::size_t>(k)] = state_.human.nearest_base_m[k];
  }
  r.robot_avoid_speed_mps = state_.human.robot_avoid_speed_mps;
  r.protective_distance_m = state_.human.protective_distance_m;
  r.replans = state_.replans;
  r.on_path = state_.on_path ? 1 : 0;
  if (human_ != nullptr) {
    record_body(*human_, r);
  } else if (second_ != nullptr) {
    record_body(*second_, r);
  }
  r.min_separation_m = state_.human.min_separation_m;
  r.approach_speed_mps = state_.human.approach_speed_mps;
  for (int s = 0; s < kStageCount; ++s) {
    r.stage_ns[static_cast<std::size_t>(s)] =
        static_cast<std::uint32_t>(stage_ns[static_cast<std::size_t>(s)]);
  }
  r.compute_ns = static_cast<std::uint32_t>(compute_ns);
  storage_->telemetry.push(r);
}

}  // namespace aca
