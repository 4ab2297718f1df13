#include "platform/wiring/device_wiring.hpp"

#include <optional>

#include "hal/socketcan/can_relay_inputs.hpp"
#include "hal/socketcan/socketcan_port.hpp"
#include "platform/calibration/background_file.hpp"
#if ACA_WITH_FREENECT
#include "hal/freenect/freenect_camera.hpp"
#endif

namespace aca::wiring {
namespace {

// The real backends: static like the rest of the box's devices, built at boot on its clock.
std::optional<hal::SocketCanPort> g_socketcan;
#if ACA_WITH_FREENECT
std::optional<hal::FreenectCamera> g_freenect;
#endif
std::optional<hal::SocketCanPort> g_relay_port;  // the safety relay's message, its own socket
std::optional<hal::CanRelayInputs> g_relay;
perception::StoredBackground g_background;  // camera.background_file, ~0.75 MB

// The enabling and e-stop inputs: none, the cell's relay, or a relay's CAN message.
bool wire_inputs(const Config& config, const CellDevices* cell, Backends backends,
                 hal::Clock& clock, ControlIo& io, std::string& error) {
  const SafetyInputsConfig& c = config.inputs;
  if (c.backend == InputBackend::kNone) return true;
  if (backends == Backends::kFromConfig && c.backend == InputBackend::kSocketCan) {
    g_relay_port.emplace(clock);
    char reason[160] = {};
    if (!g_relay_port->open_id(c.interface.data(), c.can_id, reason, sizeof reason)) {
      error = std::string("inputs: CAN interface ") + c.interface.data() + ": " + reason;
      return false;
    }
    g_relay.emplace(*g_relay_port, c.can_id, c.enabling_bit, c.estop_bit);
    io.enabling = &g_relay->enabling();
    io.estop = &g_relay->estop();
    return true;
  }
  if (cell == nullptr || cell->enabling == nullptr || cell->estop == nullptr) {
    error = "inputs.backend = \"sim\" needs the simulated cell";
    return false;
  }
  io.enabling = cell->enabling;
  io.estop = cell->estop;
  return true;
}

bool wire_can(const Config& config, const CellDevices* cell, Backends backends, hal::Clock& clock,
              ControlIo& io, std::string& error) {
  if (backends == Backends::kFromConfig && config.drives.bus.backend == CanBackend::kSocketCan) {
    g_socketcan.emplace(clock);
    char reason[160] = {};
    if (!g_socketcan->open(config.drives.bus.interface.data(), config.drives.bus.node_ids, reason,
                           sizeof reason)) {
      error = std::string("CAN interface ") + config.drives.bus.interface.data() + ": " + reason;
      return false;
    }
    io.can = &*g_socketcan;
    return true;
  }
  if (cell == nullptr || cell->can == nullptr) {
    error = "drives.bus.backend = \"sim\" needs the simulated cell";
    return false;
  }
  io.can = cell->can;
  return true;
}

bool wire_freenect(const Config& config, hal::Clock& clock, ControlIo& io, std::string& error) {
#if ACA_WITH_FREENECT
  g_freenect.emplace(clock);
  hal::FreenectOptions options;
  options.device_index = config.camera.device_index;
  options.stall_timeout_ns = from_seconds(config.camera.stall_timeout_s);
  if (!g_freenect->open(options)) {
    error = std::string("camera: ") + g_freenect->error();
    return false;
  }
  io.camera = &*g_freenect;
  return true;
#else
  (void)config, (void)clock, (void)io;
  error = "camera.backend = \"freenect\": this aca was built without libfreenect";
  return false;
#endif
}

// The cell's simulated Kinect when it renders depth, else a Kinect through libfreenect when the
// config names one, else the cell's simulated skeleton sensor.
bool wire_camera(const Config& config, const CellDevices* cell, Backends backends,
                 hal::Clock& clock, ControlIo& io, std::string& error) {
  if (cell != nullptr && cell->depth != nullptr) {
    io.camera = cell->depth;
    return true;
  }
  if (backends == Backends::kFromConfig && config.camera.backend == CameraBackend::kFreenect) {
    return wire_freenect(config, clock, io, error);
  }
  if (cell == nullptr || cell->skeleton == nullptr) {
    error = "camera.backend = \"sim_skeleton\" needs the simulated cell";
    return false;
  }
  io.skeleton = cell->skeleton;
  return true;
}

// The stored background the config names, for a depth camera; a file that cannot be used stops
// the boot (it never falls back on learning, which could take a person in).
bool wire_background(const Config& config, ControlIo& io, std::string& error) {
  io.background = nullptr;
  if (config.camera.background_file[0] == '\0' || io.camera == nullptr) return true;
  if (!calibration::read_background_file(config.camera.background_file.data(), g_background,
                                         error)) {
    error = "camera.background_file: " + error;
    return false;
  }
  io.background = &g_background;
  return true;
}

}  // namespace

bool wire_devices(const Config& config, const CellDevices* cell, Backends backends,
                  hal::Clock& clock, ControlIo& io, std::string& error) {
  io.can = nullptr;
  io.camera = nullptr;
  io.skeleton = nullptr;
  io.enabling = nullptr;
  io.estop = nullptr;
  return wire_can(config, cell, backends, clock, io, error) &&
         wire_camera(config, cell, backends, clock, io, error) &&
         wire_background(config, io, error) &&
         wire_inputs(config, cell, backends, clock, io, error);
}

bool names_simulated_device(const Config& config) {
  return config.drives.bus.backend == CanBackend::kSim ||
         config.camera.backend != CameraBackend::kFreenect ||
         config.inputs.backend == InputBackend::kSim;
}

void release_devices() {
#if ACA_WITH_FREENECT
  if (g_freenect) g_freenect->close();
  g_freenect.reset();
#endif
  g_socketcan.reset();
  g_relay.reset();
  g_relay_port.reset();
}

}  // namespace aca::wiring
