#pragma once
// The control cycle: CAN decode -> sensors -> perception -> UKF -> rules -> APF (+ IK) -> CAN
// encode -> telemetry (firmware/control/stage.hpp), once per period, on whatever platform calls
// run_cycle(). The loop owns no OS resource: time, CAN and the camera come through hal interfaces,
// and its big state lives in a ControlStorage the platform allocates statically (ACA_RT_STATE).
//
// With a depth camera the perception task (firmware/control/perception_task.hpp, on its own
// thread on the box) turns each new frame into a skeleton measurement (the UKF's input, as a
// skeleton sensor's) and a nearest depth point (the safety assessment's skeleton-free distance);
// the cycle only takes its newest result from the mailbox and pushes the measured joints into the
// task's history. With a skeleton sensor the perception stage has nothing to do.
#include <cstdint>
#include <optional>

#include "core/arm.hpp"
#include "core/skeleton.hpp"
#include "firmware/control/avoidance_count.hpp"
#include "firmware/control/config.hpp"
#include "firmware/control/cycle_timing.hpp"
#include "firmware/control/operator_channel.hpp"
#include "firmware/control/perception_task.hpp"
#include "firmware/control/stop_ramp.hpp"
#include "firmware/control/supervisor.hpp"
#include "firmware/control/telemetry.hpp"
#include "firmware/control/two_track_schedule.hpp"
#include "firmware/drives/drive_master.hpp"
#include "firmware/perception/perception.hpp"
#include "firmware/planning/avoidance_controller.hpp"
#include "firmware/robot/kinematics.hpp"
#include "firmware/robot/path.hpp"
#include "firmware/tracking/human_tracker.hpp"
#include "hal/can_port.hpp"
#include "hal/clock.hpp"
#include "hal/depth_camera.hpp"
#include "hal/digital_input.hpp"
#include "hal/skeleton_sensor.hpp"

namespace aca {

// The devices the loop talks to. Exactly one of camera / skeleton is used, per the config. The
// loop reads only the camera's status(); its frames are the perception task's (its only
// consumer).
struct ControlIo {
  hal::Clock* clock = nullptr;
  hal::StopwatchSource* stopwatch = nullptr;
  hal::CanPort* can = nullptr;
  hal::DepthCamera* camera = nullptr;
  hal::SkeletonSensor* skeleton = nullptr;
  // The enabling device and the e-stop (config [inputs]); nullptr: not wired.
  hal::DigitalInput* enabling = nullptr;
  hal::DigitalInput* estop = nullptr;
  // The empty cell's stored background (camera.background_file, loaded by the platform);
  // nullptr: perception learns one (docs/perception.md).
  const perception::StoredBackground* background = nullptr;
};

// Big, long-lived state of the loop; the platform declares one static instance.
struct ControlStorage {
  CycleTiming timing;
  TelemetryRing telemetry;
  HumanTracker tracker;               // the 90-state UKF and its workspaces (~0.5 MB)
  HumanTracker second_tracker;        // the second tracked person's (track slot 1)
  AvoidanceController avoidance;      // rule table, APF / Flacco planner, separation guard
  perception::Perception perception;  // depth frame -> skeleton + nearest point (~3.4 MB)
  PerceptionTask perception_task;     // runs `perception` off the cycle, its mailbox and history
};

// What depth perception told the loop about the newest frame (depth cameras only).
struct DepthView {
  bool learning = false;   // the background is still being learned
  bool has_point = false;  // the tracked person's nearest depth point to the arm, last frame
  Eigen::Vector3d point_base_m = Eigen::Vector3d::Zero();
  double point_distance_m = 0.0;  // that point to the arm's surface (perception's figure)
  // The second tracked person's (track slot 1): his nearest depth point, or on the skeleton
  // sensor the nearest point of the second skeleton as measured (both grow at his own v_h).
  bool has_second_point = false;
  Eigen::Vector3d second_point_base_m = Eigen::Vector3d::Zero();
};

// The nearest point of each person the sensor sees but nobody tracks (other depth candidates,
// the skeleton sensor's second skeleton and position-only players), held until the next frame.
struct UntrackedView {
  UntrackedPoints points;
};

// What the estimator tells the rest of the cycle about the human.
struct HumanSummary {
  bool tracked = false;
  Eigen::Vector3d nearest_base_m = Eigen::Vector3d::Zero();
  double min_separation_m = -1.0;
  double approach_speed_mps = 0.0;     // along the closest human-robot line, + = approaching
  double robot_avoid_speed_mps = 0.0;  // the arm's closest point, away from the human (signed)
  double protective_distance_m = 0.0;  // ISO/TS 15066 S_p (firmware/safety/separation_guard.hpp)
};

// Everything one cycle computes, stage by stage.
struct CycleState {
  TimeNs now = 0;
  hal::CameraStatus camera_status = hal::CameraStatus::kNoDevice;
  bool new_measurement = false;
  SkeletonMeasurement measurement;
  SkeletonMeasurement second_measurement;  // the second track's, same frame (new_measurement)
  JointVector q_meas_rad = JointVector::Zero();
  DepthView depth;
  UntrackedView untracked;
  HumanSummary human;
  std::uint8_t action = 0;
  std::uint16_t rule = 0;
  JointVector q_cmd_rad = JointVector::Zero();
  Eigen::Vector3d ee_base_m = Eigen::Vector3d::Zero();  // flange at q_cmd
  double path_error_m = 0.0;  // flange at q_cmd vs the working path's point for it
  bool on_path = true;        // following the working path (no avoidance active)
  std::uint32_t replans = 0;  // the planner's cumulative avoidance actions / re-plannings
};

// A drive-side fault and how fast the loop reacted to it.
struct FaultRecord {
  DriveFault fault;
  std::uint64_t detected_cycle = 0;
  std::uint64_t quick_stop_cycle = 0;  // the cycle whose transmit() carried the quick stop
};

// Figures the loop keeps over the whole run, for the report.
struct RunStatistics {
  static constexpr int kMaxFaults = 16;
  std::array<FaultRecord, kMaxFaults> faults{};
  int fault_count = 0;
  TimeNs drives_enabled_at = -1;     // all six in operation enabled (-1: never)
  double ee_path_error_max_m = 0.0;  // while on the path
  std::uint64_t measurements = 0;
  // Second-track measurements with a person in them that the next frame replaced before their
  // step began (frame jitter; TwoTrackSchedule, docs/tracking.md "Two tracks").
  std::uint64_t second_frames_superseded = 0;
  // Cycles in which a second-track part ran beside the first's to keep his lag bound.
  std::uint64_t second_forced_parts = 0;
  double path_cycles = 0.0;      // working-path cycles completed
  double path_progress_m = 0.0;  // working-path progress (arc length) over the run
  // Changes of the rule table's action (CycleState::action) from one cycle to the next.
  std::uint32_t action_changes = 0;
  // Table 2 (Du et al. 2018): from leaving the old path until back on it.
  double avoidance_time_s = 0.0;
  std::uint32_t avoidance_number = 0;  // avoidance_count.count(): episodes + re-plans
  AvoidanceCounter avoidance_count;
  double avoidance_route_m = 0.0;  // flange travel while avoiding
  double avoidance_path_m = 0.0;   // the old path's progress over the same time
  double min_separation_m = 1e9;   // estimated (the controller's own view)
};

class ControlLoop {
 public:
  // The joint vector at the working path's first waypoint, where the arm is parked between
  // runs (the simulated drives start there). Boot-time: it runs the path check.
  static JointVector path_start(const Config& config);

  // BOOT -> READY once the configuration is taken and the devices answer.
  void boot(const Config& config, const ControlIo& io, ControlStorage& storage);
  // Operator commands (start, stop, resume, fault reset); applied at the start of the next cycle.
  void command(SupervisorEvent event) { pending_command_ = event, has_pending_command_ = true; }
  // The orderly end, applied at the start of the next cycle: the arm is stopped (RUN ->
  // SAFE_STOP, the command ramped to standstill at each drive's quick-stop deceleration, then
  // held until the drives report standstill), then the drives are disabled and put to NMT
  // pre-operational (DriveMaster::shut_down()). shutdown_complete() once that went out.
  void request_shutdown() { shutdown_requested_ = true; }
  bool shutdown_complete() const { return shutdown_ == ShutdownPhase::kDone; }
  // The operator interface's channel (platform/operator): its commands are drained at the start
  // of every cycle, and every cycle publishes a status snapshot into it. nullptr: none. Set
  // before boot(); the channel must outlive the loop's cycles.
  void attach_operator(OperatorChannel* channel) { operator_ = channel; }
  // Reduced speed (ISO 10218-1): the TCP moves at most operator.reduced_speed_mps.
  bool reduced_speed() const { return reduced_speed_; }
  // The drive master (for tools and tests); empty before boot().
  const DriveMaster* drives() const { return drives_ ? &*drives_ : nullptr; }
  // One cycle; intended_wakeup is when the platform meant to start it (for wake-up latency).
  void run_cycle(TimeNs intended_wakeup);

  const Supervisor& supervisor() const { return supervisor_; }
  const CycleTiming& timing() const { return storage_->timing; }
  TelemetryRing& telemetry() { return storage_->telemetry; }
  const TelemetryRing& telemetry() const { return storage_->telemetry; }
  std::uint64_t cycles() const { return cycle_; }
  const CycleState& last_cycle() const { return state_; }
  // This cycle's estimate of track k (0: the first tracker, 1: the second), nullptr when that
  // tracker tracks nobody.
  const HumanEstimate* tracked_human(int k) const { return k == 0 ? human_ : second_; }
  const RunStatistics& statistics() const { return stats_; }
  const RobotModel& robot() const { return robot_; }
  // Where the arm starts: the working path's first waypoint (the platform puts the drives there).
  const JointVector& start_q() const { return start_q_; }
  // The perception task the platform runs for a depth camera (configured by boot()).
  PerceptionTask& perception_task() { return storage_->perception_task; }
  const PerceptionTask& perception_task() const { return storage_->perception_task; }

 private:
  void receive_drives();
  void read_sensors();
  void apply_command();
  void handle_command(SupervisorEvent event);
  void take_operator_commands();
  double tcp_speed_limit_mps() const;
  void limit_tcp_speed(const JointVector& q_from_rad);
  void publish_status(TimeNs compute_ns);
  void supervise_camera();
  void supervise_inputs();
  void supervise_drives();
  void perceive_depth();
  void take_perception(const perception::PerceptionResult& r);
  bool take_skeleton(const SkeletonMeasurement& m);
  void take_untracked_skeletons(const SkeletonMeasurement& m);
  bool may_start() const;
  void begin_shutdown();
  void advance_shutdown();
  void estimate_track_human();
  void decide_rule_table();
  void plan_avoidance_step();
  void account_avoidance(const Eigen::Vector3d& ee_before_base_m, double s_before_m);
  double path_progress_since(double s_before_m) const;
  static void record_body(const HumanEstimate& h, TelemetryRecord& r);
  void write_outputs();
  void record_telemetry(TimeNs compute_ns, const std::array<TimeNs, kStageCount>& stage_ns);

  const Config* config_ = nullptr;
  ControlIo io_;
  RobotModel robot_{RobotConfig{}};
  WorkingPath path_{RobotConfig{}.path};
  PathState path_state_;
  JointVector start_q_ = JointVector::Zero();
  RunStatistics stats_;
  std::optional<DriveMaster> drives_;  // in place: no heap
  bool start_requested_ = false;       // RUN as soon as every drive is enabled
  // The drives are enabled only once a start was commanded (never in a dry run), and from then
  // on in READY, RUN and SAFE_STOP (holding the arm), until the shutdown.
  bool energized_ = false;
  enum class ShutdownPhase : std::uint8_t { kNone, kRamp, kHold, kDisable, kDone };
  ShutdownPhase shutdown_ = ShutdownPhase::kNone;
  bool shutdown_requested_ = false;
  TimeNs hold_since_ = 0;
  StopRamp stop_ramp_;
  JointVector q_cmd_sent_rad_ = JointVector::Zero();        // the last command sent
  JointVector q_cmd_velocity_rad_s_ = JointVector::Zero();  // its change over the last period
  const HumanEstimate* human_ = nullptr;   // this cycle's estimate, when a person is tracked
  const HumanEstimate* second_ = nullptr;  // ... of the second tracked person
  // The two filter steps of a frame are interleaved, one part a cycle: the first tracker's
  // first, then the second's (his measurement waits for its turn; a newer one replaces it).
  TwoTrackSchedule<HumanTracker, SkeletonMeasurement> track_schedule_;
  ControlStorage* storage_ = nullptr;
  Supervisor supervisor_;
  CycleState state_;
  std::uint64_t cycle_ = 0;
  std::uint32_t last_skeleton_seq_ = 0;
  TimeNs last_skeleton_time_ = -1;                 // capture time of the newest measurement taken
  const PerceptionMessage* new_result_ = nullptr;  // this cycle's new perception result, if any
  Eigen::Isometry3d base_from_kinect_ = Eigen::Isometry3d::Identity();
  TimeNs last_input_time_ = 0;  // newest camera frame or skeleton measurement
  int consecutive_overruns_ = 0;
  bool has_pending_command_ = false;
  SupervisorEvent pending_command_ = SupervisorEvent::kStart;
  OperatorChannel* operator_ = nullptr;
  bool reduced_speed_ = false;
  Eigen::Vector3d last_tcp_base_m_ = Eigen::Vector3d::Zero();  // flange at q_meas
  TimeNs last_tcp_time_ = -1;   // the drives' sample of last_tcp_base_m_
  double tcp_speed_mps_ = 0.0;  // measured, between the last two samples
  TimeNs compute_max_ns_ = 0;
  TimeNs booted_at_ = 0;
  bool inputs_allow_motion_ = true;  // this cycle's enabling and e-stop verdict
  bool view_usable_ = true;          // the newest depth result had readings (start held if not)
};

}  // namespace aca
