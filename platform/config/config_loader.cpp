#include "platform/config/config_loader.hpp"

#include <cmath>
#include <cstdio>

#include "firmware/drives/bus_load.hpp"
#include "platform/config/avoidance_config_reader.hpp"
#include "platform/config/drive_config_reader.hpp"
#include "platform/config/robot_config_reader.hpp"
#include "platform/config/toml_section.hpp"
#include "platform/config/tracking_config_reader.hpp"

namespace aca::config {
namespace {

void read_loop(Section& s, LoopConfig& out) {
  double period_ms = to_seconds(out.period_ns) * 1e3;
  s.real("period_ms", period_ms, 0.25, 100.0);
  out.period_ns = from_seconds(period_ms * 1e-3);
  s.integer_as("overrun_stop_cycles", out.overrun_stop_cycles, 0, 1000);
  s.finish();
}

void read_rt(Section& s, RtConfig& out) {
  s.boolean("enabled", out.enabled);
  s.integer_as("priority", out.priority, 1, 99);
  s.integer_as("cpu", out.cpu, -1, 1023);
  s.integer_as("stack_bytes", out.stack_bytes, 1 << 20, 64 << 20);
  s.finish();
}

void read_camera(Section& s, CameraConfig& out) {
  s.choice("backend", out.backend,
           {{"sim_depth", CameraBackend::kSimDepth},
            {"sim_skeleton", CameraBackend::kSimSkeleton},
            {"freenect", CameraBackend::kFreenect}});
  s.integer_as("device_index", out.device_index, 0, 16);
  s.real("stall_timeout_s", out.stall_timeout_s, 0.05, 5.0);
  s.boolean("empty_at_start", out.empty_at_start);
  s.boolean("model_fit", out.model_fit);
  double latency_ms = out.perception_latency_s * 1e3;
  s.real("perception_latency_ms", latency_ms, 0.0, 30.0);
  out.perception_latency_s = latency_ms * 1e-3;
  Section mount = s.sub("mount");
  mount.vec3("position_base_m", out.mount.position_base_m, -10.0, 10.0);
  double rpy_deg[3] = {out.mount.roll_rad * 180.0 / M_PI, out.mount.pitch_rad * 180.0 / M_PI,
                       out.mount.yaw_rad * 180.0 / M_PI};
  mount.reals("rpy_deg", rpy_deg, 3, -360.0, 360.0);
  out.mount.roll_rad = rpy_deg[0] * M_PI / 180.0;
  out.mount.pitch_rad = rpy_deg[1] * M_PI / 180.0;
  out.mount.yaw_rad = rpy_deg[2] * M_PI / 180.0;
  mount.finish();
  s.finish();
}

void read_safety(Section& s, SafetyParams& out) {
  s.real("v_h_danger_mps", out.v_h_danger_mps, 0.01, 2.0);
  s.real("v_r_max_mps", out.v_r_max_mps, 0.01, 5.0);
  s.real("d_hr_min_m", out.d_hr_min_m, 0.05, 2.0);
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
}

}  // namespace

namespace {

LoadResult read_config(const toml::table& table, ErrorSink& errors) {
  if (!errors.ok()) return {std::nullopt, errors.message()};

  Config config;
  Section root(errors, table, "");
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
  planning.choice("strategy", config.strategy,
                  {{"expert", Strategy::kExpert}, {"flacco", Strategy::kFlacco}});
  read_planning_config(planning, config.safety, config.planning);
  planning.finish();
  Section tracking = root.sub("tracking");
  read_tracking_config(tracking, config.tracking);
  tracking.finish();
  root.finish();
  if (errors.ok()) validate(root, config);
  if (!errors.ok()) return {std::nullopt, errors.message()};
  return {config, ""};
}

}  // namespace

LoadResult load_config(const std::string& path) {
  ErrorSink errors(path);
  const toml::table table = parse_file(path, errors);
  return read_config(table, errors);
}

LoadResult load_config_text(std::string_view text, const std::string& path) {
  ErrorSink errors(path);
  const toml::table table = parse_text(text, path, errors);
  return read_config(table, errors);
}

}  // namespace aca::config
