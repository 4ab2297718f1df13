#pragma once
// The controller's configuration: parsed and validated once at boot (platform/config), then
// immutable. Every field has a documented default, so a config file states only what differs.
#include <array>
#include <cstdint>

#include "core/time.hpp"
#include "firmware/common/camera_pose.hpp"
#include "firmware/common/safety_params.hpp"
#include "firmware/control/operator_config.hpp"
#include "firmware/drives/drive_config.hpp"
#include "firmware/planning/planning_config.hpp"
#include "firmware/robot/robot_config.hpp"
#include "firmware/safety/safety_config.hpp"
#include "firmware/tracking/tracking_config.hpp"

namespace aca {

struct LoopConfig {
  TimeNs period_ns = 4 * kNsPerMs;  // 250 Hz: what six CSP drives fit on 1 Mbit/s CAN
  // Consecutive overruns that stop the arm (SAFE_STOP); 0 = count only. The simulation sets 0:
  // its timing is the host's, not the box's, and must not change what a replay decides.
  int overrun_stop_cycles = 3;
};

// Real-time settings of the control thread on the box (platform/box).
struct RtConfig {
  bool enabled = true;                   // try SCHED_FIFO + mlockall; best-effort when refused
  int priority = 80;                     // SCHED_FIFO priority 1..99
  int cpu = -1;                          // pin to this CPU, -1 = no pinning
  std::uint32_t stack_bytes = 1u << 20;  // preallocated, prefaulted control-thread stack
};

enum class CameraBackend : std::uint8_t {
  kSimDepth,     // simulated Kinect depth renderer -> perception
  kSimSkeleton,  // simulated skeleton sensor (true joints + Kinect-like noise)
  kFreenect,     // libfreenect (a real Kinect, or a fakenect recording)
};

struct CameraConfig {
  CameraBackend backend = CameraBackend::kSimSkeleton;
  int device_index = 0;
  CameraMount mount;
  double stall_timeout_s = 0.5;  // no new frame for this long -> camera stalled
  // Depth cameras: the operator declares that nobody is in view while perception learns the
  // background (its first frames). Then the arm may run during learning with no person assumed;
  // otherwise it does not start until the background is learned (docs/perception.md).
  bool empty_at_start = false;
  // Lockstep simulation (platform/sim): a depth frame's perception result reaches the control
  // loop at the first cycle starting at least this long after the frame's capture, and never in
  // the capture's own cycle. 3 ms models the box: the perception thread picks a frame up within
  // 1 ms and spends 1-2 ms on it. The box itself is measured, not modelled.
  double perception_latency_s = 0.003;
  // Depth cameras: the skeleton is the body model fitted from the tracker's prediction (false:
  // the first-detection initialisation in every frame; docs/perception.md).
  bool model_fit = true;
  // Depth cameras: the empty cell's stored background (aca calibrate --background; "": none,
  // perception learns one) and how long a static change must last to become background.
  std::array<char, 256> background_file{};
  double absorb_after_s = 30.0;
};

// [commissioning] (docs/commissioning.md): the record `aca commission` writes and `aca run` reads,
// and the cell's fence, which the working path must stay inside. Read by platform/app only.
struct CommissioningConfig {
  bool required = false;           // aca run needs a valid record before full speed
  std::array<char, 256> record{};  // the record's path ("": none, so never commissioned)
  // The cell's fence as a box in the base frame: every waypoint of the working path inside it.
  Eigen::Vector3d cell_min_base_m{-1.5, -1.5, 0.0};
  Eigen::Vector3d cell_max_base_m{1.5, 1.5, 2.0};
};

struct Config {
  LoopConfig loop;
  RtConfig rt;
  CameraConfig camera;
  SafetyParams safety;
  RobotConfig robot;
  DriveConfig drives;
  TrackingConfig tracking;
  Strategy strategy = Strategy::kExpert;  // [planning] strategy: expert (the paper) | flacco
  // The avoidance module's tuning (docs/avoidance.md): [safety.rules], [safety.separation],
  // [safety.speed_filter] and [planning.apf], [planning.flacco]. The paper's three numbers stay
  // in `safety`.
  RuleTableConfig rules;
  SeparationConfig separation;
  SpeedFilterConfig speed_filter;
  PlanningConfig planning;
  OperatorConfig operator_ui;         // [operator]: aca ctl, the status page, the speed mode
  SafetyInputsConfig inputs;          // [inputs]: the enabling and e-stop inputs
  CommissioningConfig commissioning;  // [commissioning]: the record aca run needs
};

// The safety module's configuration assembled from the controller's.
inline SafetyConfig safety_config(const Config& config) {
  SafetyConfig s;
  s.params = config.safety;
  s.rules = config.rules;
  s.separation = config.separation;
  // Derived, never keys of their own (one value each, shared with what they model): the cycle
  // from the loop's period, T_s's deceleration from the drives' quick stop, the dropout gap from
  // the tracker's.
  s.separation.cycle_s = to_seconds(config.loop.period_ns);
  for (int j = 0; j < kArmJoints; ++j) {
    s.separation.stop_decel_radps2(j) =
        config.drives.joints[static_cast<std::size_t>(j)].quick_stop_decel_radps2;
  }
  s.separation.dropout_gap_s = config.tracking.dropout_gap_s;
  s.speed_filter = config.speed_filter;
  return s;
}

}  // namespace aca
