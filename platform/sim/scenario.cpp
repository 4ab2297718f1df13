#include "platform/sim/scenario.hpp"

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
            {"bus_off", FaultKind::kBusOff}});
  if (!s.has("kind")) s.error_here("kind is required");
  s.real("start_s", f.start_s, 0.0, 1e6, true);
  s.real("duration_s", f.duration_s, 0.0, 1e6);
  s.integer_as("target", f.target, 0, 14);
  if (f.start_s > scenario.duration_s) s.error_at("start_s", "is after the end of the scenario");
  scenario.faults.push_back(f);
}

}  // namespace

const char* to_string(FaultKind kind) {
  switch (kind) {
    case FaultKind::kSensorDropout: return "sensor_dropout";
    case FaultKind::kFrozenFrames: return "frozen_frames";
    case FaultKind::kNanJoint: return "nan_joint";
    case FaultKind::kDriveFault: return "drive_fault";
    case FaultKind::kHeartbeatLoss: return "heartbeat_loss";
    case FaultKind::kBusOff: return "bus_off";
  }
  return "?";
}

ScenarioLoad load_scenario(const std::string& path) {
  ScenarioLoad out;
  config::ErrorSink errors(path);
  const toml::table table = config::parse_file(path, errors);
  if (!errors.ok()) {
    out.error = errors.message();
    return out;
  }
  Scenario& s = out.scenario;
  s.file = path;
  config::Section root(errors, table, "");
  root.text("name", s.name);
  root.real("duration_s", s.duration_s, 0.004, 24 * 3600.0, true);
  root.integer_as("seed", s.seed, 0, INT64_MAX);
  std::string config_path = "../config/sim.toml";
  root.text("config", config_path);
  s.config_path = config_path.empty() || config_path[0] == '/'
                      ? config_path
                      : folder_of(path) + "/" + config_path;
  root.each("fault", [&](config::Section& f) { read_fault(f, s); });
  root.finish();
  out.ok = errors.ok();
  out.error = errors.message();
  return out;
}

}  // namespace aca::sim
