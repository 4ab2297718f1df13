#include "platform/sim/scenario.hpp"

#include <sys/stat.h>

#include <cstdio>
#include <sstream>

#include "core/arm.hpp"
#include "core/skeleton.hpp"
#include "platform/config/toml_section.hpp"

namespace aca::sim {
namespace {

std::string folder_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

void read_fault(config::Section& s, Scenario& scenario) {
  FaultSpec f;
  s.choice("kind", f.kind,
           {{"sensor_dropout", FaultKind::kSensorDropout},
            {"frozen_frames", FaultKind::kFrozenFrames},
            {"nan_joint", FaultKind::kNanJoint},
            {"drive_fault", FaultKind::kDriveFault},
            {"heartbeat_loss", FaultKind::kHeartbeatLoss},
            {"bus_off", FaultKind::kBusOff},
            {"drive_refuses_enable", FaultKind::kDriveRefusesEnable},
            {"blank_frames", FaultKind::kBlankFrames},
            {"estop_pressed", FaultKind::kEstopPressed},
            {"enabling_released", FaultKind::kEnablingReleased},
            {"relay_silent", FaultKind::kRelaySilent},
            {"overrun_burst", FaultKind::kOverrunBurst},
            {"perception_hang", FaultKind::kPerceptionHang},
            {"master_killed", FaultKind::kMasterKilled}});
  if (!s.has("kind")) s.error_here("kind is required");
  s.real("start_s", f.start_s, 0.0, 1e6, true);
  s.real("duration_s", f.duration_s, 0.0, 1e6);
  // A joint for nan_joint, a drive for the drive faults; the rest have no target.
  const bool joint_target = f.kind == FaultKind::kNanJoint;
  s.integer_as("target", f.target, 0, joint_target ? kJointCount - 1 : kArmJoints - 1);
  if (f.start_s > scenario.duration_s) s.error_at("start_s", "is after the end of the scenario");
  if (scenario.faults.size() >= static_cast<std::size_t>(kMaxScenarioFaults)) {
    s.error_here("more than " + std::to_string(kMaxScenarioFaults) +
                 " faults (the documented limit)");
    return;
  }
  scenario.faults.push_back(f);
}

std::string resolve(const std::string& scenario_path, const std::string& file) {
  return file.empty() || file[0] == '/' ? file : folder_of(scenario_path) + "/" + file;
}

Eigen::Vector2d read_vec2(config::Section& s, const char* key, Eigen::Vector2d value,
                          bool required = false) {
  double v[2] = {value.x(), value.y()};
  s.reals(key, v, 2, -20.0, 20.0, required);
  return {v[0], v[1]};
}

void read_scripted_human(config::Section& s, Scenario& scenario) {
  ScriptedHumanSpec spec;
  spec.start_base_m = read_vec2(s, "start_base_m", spec.start_base_m, true);
  s.real("enter_s", spec.enter_s, 0.0, 1e6);
  s.real("leave_s", spec.leave_s, -1.0, 1e6);
  s.real("repeat_s", spec.repeat_s, 0.0, 1e6);
  if (spec.repeat_s > 0.0 && spec.leave_s >= 0.0 && spec.leave_s > spec.enter_s + spec.repeat_s)
    s.error_at("leave_s", "must be within one repeat_s of enter_s");
  s.real("height_m", spec.height_m, 1.0, 2.2);
  s.real("girth", spec.girth, 0.7, 1.5);
  s.each("waypoint", [&](config::Section& w) {
    if (spec.waypoints.size() >= static_cast<std::size_t>(kMaxWaypoints)) {
      w.error_here("more than " + std::to_string(kMaxWaypoints) +
                   " waypoints (the documented limit)");
      return;
    }
    HumanWaypoint wp;
    wp.to_base_m = read_vec2(w, "to_base_m", wp.to_base_m, true);
    w.real("speed_mps", wp.speed_mps, 0.01, 3.0, true);
    w.real("pause_s", wp.pause_s, 0.0, 1e6);
    spec.waypoints.push_back(wp);
  });
  s.each("reach", [&](config::Section& r) {
    if (spec.reaches.size() >= static_cast<std::size_t>(kMaxReaches)) {
      r.error_here("more than " + std::to_string(kMaxReaches) + " reaches (the documented limit)");
      return;
    }
    HumanReach reach;
    r.real("start_s", reach.start_s, 0.0, 1e6, true);
    r.real("duration_s", reach.duration_s, 0.1, 60.0);
    r.vec3("target_base_m", reach.target_base_m, -20.0, 20.0, true);
    std::string arm = "right";
    r.text("arm", arm);
    if (arm != "right" && arm != "left") r.error_at("arm", "must be \"right\" or \"left\"");
    reach.right_arm = arm == "right";
    spec.reaches.push_back(reach);
  });
  scenario.scripted_humans.emplace_back(std::move(spec));
}

void read_recorded_human(config::Section& s, Scenario& scenario) {
  RecordedHumanSpec spec;
  s.choice("format", spec.format,
           {{"bvh", RecordingFormat::kBvh},
            {"cad60", RecordingFormat::kCad60},
            {"utkinect", RecordingFormat::kUtkinect}});
  if (!s.has("format")) s.error_here("format is required (bvh, cad60, utkinect)");
  s.text("file", spec.file, true);
  spec.file = resolve(scenario.file, spec.file);
  spec.position_base_m = read_vec2(s, "position_base_m", spec.position_base_m);
  double yaw_deg = 0.0;
  s.real("yaw_deg", yaw_deg, -360.0, 360.0);
  spec.yaw_rad = yaw_deg * M_PI / 180.0;
  s.real("start_s", spec.start_s, 0.0, 1e6);
  s.real("time_scale", spec.time_scale, 0.05, 20.0);
  s.boolean("loop", spec.loop);
  if (!s.errors().ok()) return;
  RecordedHuman human;
  std::string error;
  if (!human.load(spec, error)) {
    s.error_at("file", error);
    return;
  }
  scenario.recorded_humans.push_back(std::move(human));
}

void read_human(config::Section& s, Scenario& scenario) {
  if (scenario.scripted_humans.size() + scenario.recorded_humans.size() >=
      static_cast<std::size_t>(kMaxPeople)) {
    s.error_here("more than " + std::to_string(kMaxPeople) +
                 " people (the simulated cell's documented limit)");
    return;
  }
  std::string kind;
  s.text("kind", kind, true);
  if (kind == "scripted") {
    read_scripted_human(s, scenario);
  } else if (kind == "recording") {
    read_recorded_human(s, scenario);
  } else if (!kind.empty()) {
    s.error_at("kind", "must be \"scripted\" or \"recording\"");
  }
}

void read_sensor(config::Section& s, SensorSpec& out) {
  s.choice("camera", out.camera,
           {{"skeleton", SimCamera::kSkeleton}, {"depth", SimCamera::kDepth}});
  s.choice("resolution", out.resolution,
           {{"640x480", KinectResolution::k640x480}, {"320x240", KinectResolution::k320x240}});
  s.real("joint_noise_m", out.joint_noise_m, 0.0, 0.2);
  s.real("frame_dropout_probability", out.frame_dropout_probability, 0.0, 1.0);
  s.real("joint_dropout_probability", out.joint_dropout_probability, 0.0, 1.0);
  s.real("latency_ms", out.latency_ms, 0.0, SensorSpec::kMaxLatencyMs);
  s.real("latency_jitter_ms", out.latency_jitter_ms, 0.0, SensorSpec::kMaxLatencyJitterMs);
  s.finish();
}

}  // namespace

LatencySpec sensor_latency(const SensorSpec& spec, bool depth_camera) {
  // Skeleton: Livingston et al. 2012 (the Kinect SDK's skeleton, one person); depth: the raw
  // stream without the skeleton stage (docs/kinect_sim.md, "Latency"). Jitter: a quarter frame.
  const double default_ms = depth_camera ? kKinectDepthLatencyMs : kKinectSkeletonLatencyMs;
  const double mean_ms = spec.latency_ms >= 0.0 ? spec.latency_ms : default_ms;
  const double jitter_ms =
      spec.latency_jitter_ms >= 0.0 ? spec.latency_jitter_ms : kKinectLatencyJitterMs;
  return LatencySpec{static_cast<TimeNs>(mean_ms * 1e6), static_cast<TimeNs>(jitter_ms * 1e6)};
}

const char* to_string(FaultKind kind) {
  switch (kind) {
    case FaultKind::kSensorDropout:
      return "sensor_dropout";
    case FaultKind::kFrozenFrames:
      return "frozen_frames";
    case FaultKind::kNanJoint:
      return "nan_joint";
    case FaultKind::kDriveFault:
      return "drive_fault";
    case FaultKind::kHeartbeatLoss:
      return "heartbeat_loss";
    case FaultKind::kBusOff:
      return "bus_off";
    case FaultKind::kDriveRefusesEnable:
      return "drive_refuses_enable";
    case FaultKind::kBlankFrames:
      return "blank_frames";
    case FaultKind::kEstopPressed:
      return "estop_pressed";
    case FaultKind::kEnablingReleased:
      return "enabling_released";
    case FaultKind::kRelaySilent:
      return "relay_silent";
    case FaultKind::kOverrunBurst:
      return "overrun_burst";
    case FaultKind::kPerceptionHang:
      return "perception_hang";
    case FaultKind::kMasterKilled:
      return "master_killed";
  }
  return "?";
}

bool FaultSpec::active_at(TimeNs t) const {
  const TimeNs start = from_seconds(start_s);
  return t >= start && (duration_s == 0.0 || t < start + from_seconds(duration_s));
}

bool fault_active(const Scenario& scenario, FaultKind kind, TimeNs t) {
  for (const FaultSpec& f : scenario.faults) {
    if (f.kind == kind && f.active_at(t)) return true;
  }
  return false;
}

namespace {

ScenarioLoad read_scenario(const toml::table& table, const std::string& path,
                           config::ErrorSink& errors) {
  ScenarioLoad out;
  if (!errors.ok()) {
    out.error = errors.message();
    return out;
  }
  Scenario& s = out.scenario;
  s.file = path;
  config::Section root(errors, table, "");
  root.text("name", s.name);
  root.text("situation", s.situation);
  root.real("duration_s", s.duration_s, 0.004, kMaxDurationS, true);
  root.integer_as("seed", s.seed, 0, INT64_MAX);
  std::string config_path = "../config/sim.toml";
  root.text("config", config_path);
  s.config_path = resolve(path, config_path);
  // A directory would read as an empty config, i.e. defaults, silently.
  struct stat info {};
  if (root.has("config") && ::stat(s.config_path.c_str(), &info) == 0 && !S_ISREG(info.st_mode))
    root.error_at("config", "'" + s.config_path + "' is not a file");
  root.each("fault", [&](config::Section& f) { read_fault(f, s); });
  config::Section sensor = root.sub("sensor");
  read_sensor(sensor, s.sensor);
  root.each("human", [&](config::Section& h) { read_human(h, s); });
  root.finish();
  out.ok = errors.ok();
  out.error = errors.message();
  return out;
}

}  // namespace

namespace {

// Shortest round trip: the file reads back to the same double.
std::string exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string exact(const Eigen::Vector2d& v) {
  return "[" + exact(v.x()) + ", " + exact(v.y()) + "]";
}

std::string exact(const Eigen::Vector3d& v) {
  return "[" + exact(v.x()) + ", " + exact(v.y()) + ", " + exact(v.z()) + "]";
}

void write_scripted(std::ostream& out, const ScriptedHumanSpec& h) {
  out << "\n[[human]]\nkind = \"scripted\"\nstart_base_m = " << exact(h.start_base_m)
      << "\nenter_s = " << exact(h.enter_s) << "\nheight_m = " << exact(h.height_m) << "\n";
  if (h.leave_s >= 0.0) out << "leave_s = " << exact(h.leave_s) << "\n";
  if (h.repeat_s > 0.0) out << "repeat_s = " << exact(h.repeat_s) << "\n";
  if (h.girth > 0.0) out << "girth = " << exact(h.girth) << "\n";
  for (const HumanWaypoint& w : h.waypoints) {
    out << "  [[human.waypoint]]\n  to_base_m = " << exact(w.to_base_m)
        << "\n  speed_mps = " << exact(w.speed_mps) << "\n  pause_s = " << exact(w.pause_s) << "\n";
  }
  for (const HumanReach& r : h.reaches) {
    out << "  [[human.reach]]\n  start_s = " << exact(r.start_s)
        << "\n  duration_s = " << exact(r.duration_s)
        << "\n  target_base_m = " << exact(r.target_base_m) << "\n  arm = \""
        << (r.right_arm ? "right" : "left") << "\"\n";
  }
}

}  // namespace

std::string scenario_toml(const Scenario& s, const std::string& config) {
  std::ostringstream out;
  out << "name = \"" << s.name << "\"\n";
  if (!s.situation.empty()) out << "situation = \"" << s.situation << "\"\n";
  out << "duration_s = " << exact(s.duration_s) << "\nseed = " << s.seed << "\nconfig = \""
      << config << "\"\n";
  if (s.sensor.camera != SimCamera::kFromConfig) {
    out << "\n[sensor]\ncamera = \""
        << (s.sensor.camera == SimCamera::kDepth ? "depth" : "skeleton") << "\"\n";
  }
  for (const FaultSpec& f : s.faults) {
    out << "\n[[fault]]\nkind = \"" << to_string(f.kind) << "\"\nstart_s = " << exact(f.start_s)
        << "\nduration_s = " << exact(f.duration_s) << "\ntarget = " << f.target << "\n";
  }
  for (const ScriptedHuman& h : s.scripted_humans) write_scripted(out, h.spec());
  return out.str();
}

ScenarioLoad load_scenario(const std::string& path) {
  config::ErrorSink errors(path);
  const toml::table table = config::parse_file(path, errors);
  return read_scenario(table, path, errors);
}

ScenarioLoad load_scenario_text(std::string_view text, const std::string& path) {
  config::ErrorSink errors(path);
  const toml::table table = config::parse_text(text, path, errors);
  return read_scenario(table, path, errors);
}

}  // namespace aca::sim
