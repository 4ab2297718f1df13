#include "platform/config/config_loader.hpp"

#include <cmath>
#include <cstdio>

#include "firmware/drives/bus_load.hpp"
#include "platform/config/avoidance_config_reader.hpp"
#include "platform/config/drive_config_reader.hpp"
#include "platform/config/fixed_text.hpp"
#include "platform/config/operator_config_reader.hpp"
#include "platform/config/robot_config_reader.hpp"
#include "platform/config/toml_section.hpp"
#include "platform/config/tracking_config_reader.hpp"

namespace aca::config {
namespace {

void read_loop(Section& s, LoopConfig& out) {
  double period_ms = to_seconds(out.period_ns) * 1e3;
  s.doc("control period; refused when the CAN bus load exceeds 70 %")
      .real("period_ms", period_ms, 0.25, 100.0);
  out.period_ns = from_seconds(period_ms * 1e-3);
  s.doc(
       "consecutive overruns that stop the arm (SAFE_STOP, `deadline_missed`); 0 counts only (the "
       "sim)")
      .integer_as("overrun_stop_cycles", out.overrun_stop_cycles, 0, 1000);
  s.finish();
}

void read_rt(Section& s, RtConfig& out) {
  s.doc("try SCHED_FIFO, affinity and mlockall (refusals are reported; the loop runs best-effort)")
      .boolean("enabled", out.enabled);
  s.doc("SCHED_FIFO priority of the control thread").integer_as("priority", out.priority, 1, 99);
  s.doc("CPU the control thread is pinned to (-1: none)").integer_as("cpu", out.cpu, -1, 1023);
  s.doc("the control thread's preallocated, prefaulted, painted stack")
      .integer_as("stack_bytes", out.stack_bytes, 1 << 20, 64 << 20);
  s.finish();
}

void read_camera(Section& s, CameraConfig& out) {
  s.doc(
       "which device serves the camera (aca sim: a scenario's [sensor] camera overrides it; aca "
       "run: freenect is a Kinect, or a fakenect recording, see config/fakenect_walkin.toml)")
      .choice("backend", out.backend,
              {{"sim_depth", CameraBackend::kSimDepth},
               {"sim_skeleton", CameraBackend::kSimSkeleton},
               {"freenect", CameraBackend::kFreenect}});
  s.doc("libfreenect device index").integer_as("device_index", out.device_index, 0, 16);
  s.doc(
       "the newest frame's capture is this old (now less its capture time, so the sensor's latency "
       "counts): the camera is stalled (SAFE_STOP)")
      .real("stall_timeout_s", out.stall_timeout_s, 0.05, 5.0);
  s.doc(
       "depth cameras: nobody is in view while the background is learned, so the arm may run then; "
       "false: it waits for the background")
      .boolean("empty_at_start", out.empty_at_start);
  s.doc(
       "depth cameras: the skeleton is the body model fitted from the tracker's prediction; false: "
       "a fresh detection every frame")
      .boolean("model_fit", out.model_fit);
  s.doc(
      "depth cameras: the empty cell's stored background (`aca calibrate --background`), "
      "checked against the live scene at boot; \"\": none, the background is learned");
  read_fixed_text(s, "background_file", out.background_file);
  s.doc(
       "depth cameras: a static change that is no person (a box put down) becomes background "
       "after this long; an obstacle until then")
      .real("absorb_after_s", out.absorb_after_s, 1.0, 3600.0);
  double latency_ms = out.perception_latency_s * 1e3;
  s.doc(
       "lockstep sim only: a depth frame's perception result reaches the loop this long after the "
       "frame is processed")
      .real("perception_latency_ms", latency_ms, 0.0, 30.0);
  out.perception_latency_s = latency_ms * 1e-3;
  Section mount = s.sub("mount");
  mount.doc("Kinect position in the robot base frame")
      .vec3("position_base_m", out.mount.position_base_m, -10.0, 10.0);
  double rpy_deg[3] = {out.mount.roll_rad * 180.0 / M_PI, out.mount.pitch_rad * 180.0 / M_PI,
                       out.mount.yaw_rad * 180.0 / M_PI};
  mount
      .doc(
          "roll, pitch (positive = tilted down), yaw of the Kinect; see "
          "`firmware/common/camera_pose.hpp`")
      .reals("rpy_deg", rpy_deg, 3, -360.0, 360.0);
  out.mount.roll_rad = rpy_deg[0] * M_PI / 180.0;
  out.mount.pitch_rad = rpy_deg[1] * M_PI / 180.0;
  out.mount.yaw_rad = rpy_deg[2] * M_PI / 180.0;
  mount.finish();
  s.finish();
}

void read_safety(Section& s, SafetyParams& out) {
  s.doc("the paper's dangerous human speed").real("v_h_danger_mps", out.v_h_danger_mps, 0.01, 2.0);
  s.doc("end-effector speed limit").real("v_r_max_mps", out.v_r_max_mps, 0.01, 5.0);
  s.doc("minimum human-robot distance").real("d_hr_min_m", out.d_hr_min_m, 0.05, 2.0);
}

// Checks that span sections.
void validate(Section& root, const Config& config) {
  const double load = cyclic_bus_load(config.drives.bus, config.loop.period_ns);
  if (load > kMaxBusLoad) {
    char message[160];
    std::snprintf(message, sizeof message,
                  "CAN bus load %.0f %% exceeds %.0f %% (%.3f ms period at %u bit/s)", load * 100,
                  kMaxBusLoad * 100, to_seconds(config.loop.period_ns) * 1e3,
                  config.drives.bus.bitrate_bps);
    root.error_at("loop", message);
  }
  // Real drives beside people need a real camera: a simulated one sees nobody in the cell.
  if (config.drives.bus.backend == CanBackend::kSocketCan &&
      config.camera.backend != CameraBackend::kFreenect && !config.drives.bench) {
    root.error_at("camera",
                  "a simulated camera with real drives (drives.bus.backend = \"socketcan\") is "
                  "refused unless drives.bench = true");
  }
  // The guard's T_s assumes the drives' quick-stop deceleration; the controller's own protective
  // stop brakes at the robot's qdd_max, which must be at least as hard.
  for (int j = 0; j < kArmJoints; ++j) {
    if (config.drives.joints[static_cast<std::size_t>(j)].quick_stop_decel_radps2 >
        config.robot.limits.qdd_max_radps2(j) + 1e-9) {
      root.error_at("drives",
                    "quick_stop_decel_radps2 must not exceed robot.limits.qdd_max_radps2 "
                    "(the guard's stopping time would be shorter than the arm's)");
      break;
    }
  }
}

// Every section of the file into config, in the order docs/config.md lists them.
void read_config(Section& root, Config& config) {
  Section loop = root.sub("loop");
  read_loop(loop, config.loop);
  Section rt = root.sub("rt");
  read_rt(rt, config.rt);
  Section camera = root.sub("camera");
  read_camera(camera, config.camera);
  Section safety = root.sub("safety");
  read_safety(safety, config.safety);
  read_safety_tuning(safety, config.safety, config.rules, config.separation, config.speed_filter);
  safety.finish();
  Section robot = root.sub("robot");
  read_robot_config(robot, config.robot);
  robot.finish();
  Section drives = root.sub("drives");
  read_drive_config(drives, config.drives);
  drives.finish();
  set_feedback_plausibility(config.robot.limits, config.drives);
  Section planning = root.sub("planning");
  planning
      .doc(
          "the paper's rule table + APF, or the Flacco 2012 baseline (aca sim --strategy "
          "overrides)")
      .choice("strategy", config.strategy,
              {{"expert", Strategy::kExpert}, {"flacco", Strategy::kFlacco}});
  read_planning_config(planning, config.safety, config.rules, config.planning);
  planning.finish();
  Section tracking = root.sub("tracking");
  read_tracking_config(tracking, config.tracking);
  tracking.finish();
  Section operator_ui = root.sub("operator");
  read_operator_config(operator_ui, config.operator_ui);
  Section inputs = root.sub("inputs");
  read_inputs_config(inputs, config.inputs);
  Section commissioning = root.sub("commissioning");
  read_commissioning_config(commissioning, config.commissioning);
  root.finish();
}

// A parsed file (or text) into a validated config.
LoadResult load_table(const toml::table& table, ErrorSink& errors) {
  if (!errors.ok()) return {std::nullopt, errors.message()};
  Config config;
  Section root(errors, table, "");
  read_config(root, config);
  if (errors.ok()) validate(root, config);
  if (!errors.ok()) return {std::nullopt, errors.message()};
  return {config, ""};
}

}  // namespace

LoadResult load_config(const std::string& path) {
  ErrorSink errors(path);
  const toml::table table = parse_file(path, errors);
  return load_table(table, errors);
}

LoadResult load_config_text(std::string_view text, const std::string& path) {
  ErrorSink errors(path);
  const toml::table table = parse_text(text, path, errors);
  return load_table(table, errors);
}

ParameterCatalog describe_config() {
  ParameterCatalog catalog;
  ErrorSink errors("(defaults)");
  errors.describe_into(&catalog);
  const toml::table empty;
  Config config;
  Section root(errors, empty, "");
  read_config(root, config);
  return catalog;
}

}  // namespace aca::config
