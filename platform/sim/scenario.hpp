#pragma once
// A simulation scenario (TOML, docs/scenarios.md): how long, which seed, which controller config,
// and the faults to inject. Parsed at boot; bad files give "FILE:LINE: KEY: what is wrong".
#include <cstdint>
#include <string>
#include <vector>

namespace aca::sim {

enum class FaultKind : std::uint8_t {
  kSensorDropout,  // the camera delivers nothing
  kFrozenFrames,   // the camera repeats its last frame
  kNanJoint,       // one joint of the measurement becomes NaN
  kDriveFault,
  kHeartbeatLoss,
  kBusOff,
};

const char* to_string(FaultKind kind);

struct FaultSpec {
  FaultKind kind = FaultKind::kSensorDropout;
  double start_s = 0.0;
  double duration_s = 0.0;  // 0 = until the end
  int target = 0;           // joint (NaN) or drive (0..5) the fault hits
};

struct Scenario {
  std::string file;
  std::string name;
  double duration_s = 60.0;
  std::uint64_t seed = 1;
  std::string config_path;  // controller config, relative paths from the scenario's folder
  std::vector<FaultSpec> faults;
};

struct ScenarioLoad {
  bool ok = false;
  Scenario scenario;
  std::string error;
};

ScenarioLoad load_scenario(const std::string& path);

}  // namespace aca::sim
