#pragma once
// A simulation scenario (TOML, docs/scenarios.md): how long, which seed, which controller config,
// and the faults to inject. Parsed at boot; bad files give "FILE:LINE: KEY: what is wrong".
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/kinect_intrinsics.hpp"
#include "core/time.hpp"
#include "platform/sim/human/recorded_human.hpp"
#include "platform/sim/human/scripted_human.hpp"
#include "platform/sim/sensor_latency.hpp"

namespace aca::sim {

enum class FaultKind : std::uint8_t {
  kSensorDropout,  // the camera delivers nothing
  kFrozenFrames,   // the camera repeats its last frame
  kNanJoint,       // one joint of the measurement becomes NaN
  kDriveFault,
  kHeartbeatLoss,
  kBusOff,
  kDriveRefusesEnable,  // a drive that never leaves "switch on disabled"
  kBlankFrames,         // depth camera: frames arrive with every reading missing (covered lens)
  kEstopPressed,        // the safety relay reports the e-stop pressed (inputs.backend = "sim")
  kEnablingReleased,    // the relay reports the enabling device released
  kRelaySilent,         // the relay sends nothing (a dead relay, a cut cable)
  // The control cycle takes longer than its period (a host stall): each cycle of the fault's
  // window counts 1.5 periods of compute (the lockstep runner's stopwatch, nothing else changes).
  kOverrunBurst,
  kPerceptionHang,  // depth camera: the perception task takes no frame any more (a hung thread)
  kMasterKilled,    // the controller stops cycling (killed): no RPDO, no SYNC, no heartbeat
};

const char* to_string(FaultKind kind);

// Documented limits (docs/scenarios.md, "Limits"): the simulated cell holds at most kMaxPeople
// people and remembers kMaxScenarioFaults faults; a file beyond a limit is refused at the line of
// the first element too many, never truncated silently.
inline constexpr int kMaxPeople = 4;
inline constexpr int kMaxScenarioFaults = 32;
inline constexpr int kMaxWaypoints = 1000;  // per scripted person
inline constexpr int kMaxReaches = 100;     // per scripted person
// Two hours of cell time (1.8 million cycles, minutes of wall time); a day would run for hours.
inline constexpr double kMaxDurationS = 7200.0;

struct FaultSpec {
  FaultKind kind = FaultKind::kSensorDropout;
  double start_s = 0.0;
  double duration_s = 0.0;  // 0 = until the end
  int target = 0;           // joint (NaN) or drive (0..5) the fault hits
  // Active on [start, start + duration) of scenario time t, duration 0 meaning until the end.
  bool active_at(TimeNs t) const;
};

// Which simulated camera serves the controller: the config's [camera] backend (sim_skeleton or
// sim_depth) unless the scenario names one.
enum class SimCamera : std::uint8_t { kFromConfig, kSkeleton, kDepth };

// The simulated skeleton sensor's imperfections (the depth-noise model of the Kinect is always
// applied along the optical axis on top of these), and the camera choice.
struct SensorSpec {
  SimCamera camera = SimCamera::kFromConfig;
  // The depth camera's rendering: 320x240 by default (docs/scenarios.md: perception reads every
  // second pixel of every second row, and 640x480 runs the paper scenario below 20x real time).
  KinectResolution resolution = KinectResolution::k320x240;
  double joint_noise_m = 0.015;            // isotropic skeleton-fit jitter per joint (1 sigma)
  double frame_dropout_probability = 0.0;  // a whole frame lost
  double joint_dropout_probability = 0.0;  // one joint unseen in a frame
  // End-to-end latency, capture to host, and its jitter (1 sigma); < 0: the camera's default
  // (sensor_latency(), docs/kinect_sim.md "Latency").
  double latency_ms = -1.0;
  double latency_jitter_ms = -1.0;
  static constexpr double kMaxLatencyMs = 300.0;
  static constexpr double kMaxLatencyJitterMs = 30.0;
};

// The latency a simulated camera delivers with: the scenario's, or the published figure for the
// Kinect v1's depth stream or its SDK skeleton.
LatencySpec sensor_latency(const SensorSpec& spec, bool depth_camera);

struct Scenario;
// Whether a fault of this kind is active at scenario time t.
bool fault_active(const Scenario& scenario, FaultKind kind, TimeNs t);

struct Scenario {
  std::string file;
  std::string name;
  std::string
      situation;  // a suite's scenarios: what its people do (scenario_suite.hpp); "": a file
  double duration_s = 60.0;
  std::uint64_t seed = 1;
  std::string config_path;  // controller config, relative paths from the scenario's folder
  std::vector<FaultSpec> faults;
  SensorSpec sensor;
  std::vector<ScriptedHuman> scripted_humans;
  std::vector<RecordedHuman> recorded_humans;  // loaded and placed at scenario load
};

struct ScenarioLoad {
  bool ok = false;
  Scenario scenario;
  std::string error;
};

ScenarioLoad load_scenario(const std::string& path);
// The scenario as a file load_scenario reads back to the same scripts (its scripted people and
// faults, the sensor's camera; numbers written exactly): a suite's run as a file to edit.
// config: the file's `config` key, relative to where the file will be.
std::string scenario_toml(const Scenario& scenario, const std::string& config);
// The same from text already in memory (path names it in messages and anchors relative paths):
// the fuzzers' entry.
ScenarioLoad load_scenario_text(std::string_view text, const std::string& path);

}  // namespace aca::sim
