#pragma once
// Device wiring, in one place: which backend serves each device of the loop's ControlIo, from the
// config and, when there is one, a simulated cell. Both runners call it: the simulator takes every
// device from its cell; the box runner takes the real backends the config names (SocketCAN,
// libfreenect) and the simulated cell's devices for the rest (a dry run on a host, or a bench with
// a real Kinect and simulated drives). The real backends are static here, one per process, opened
// at boot and closed by release_devices().
#include <string>

#include "core/time.hpp"
#include "firmware/control/control_loop.hpp"
#include "hal/can_port.hpp"
#include "hal/clock.hpp"
#include "hal/depth_camera.hpp"
#include "hal/digital_input.hpp"
#include "hal/skeleton_sensor.hpp"

namespace aca::wiring {

// A simulated cell's devices, as the HAL sees them (platform/sim provides them).
struct CellDevices {
  hal::CanPort* can = nullptr;
  hal::DepthCamera* depth = nullptr;        // the simulated Kinect, when the cell renders depth
  hal::SkeletonSensor* skeleton = nullptr;  // the simulated skeleton sensor
  hal::DigitalInput* enabling = nullptr;    // the cell's safety relay: enabling device
  hal::DigitalInput* estop = nullptr;       // and e-stop
};

// A simulated cell that a real-time runner paces: the box runner steps it before every cycle.
class PacedCell {
 public:
  virtual ~PacedCell() = default;
  // Before the loop boots: the cell starts at the clock's now and follows it (the clock outlives
  // the run).
  virtual void boot(const hal::Clock& clock) = 0;
  virtual CellDevices devices() = 0;
  // Moves the cell's drives, people and sensors on to now.
  virtual void step_to(TimeNs now) = 0;
};

enum class Backends : bool {
  kFromConfig,    // real backends where the config names them (the box runner)
  kAllSimulated,  // every device from the cell, whatever the config names (the simulator)
};

// Fills io's devices (clock and stopwatch are the caller's). cell may be nullptr when every device
// the config names is real. False with error set when a backend cannot be opened or a simulated
// device is named without a cell.
bool wire_devices(const Config& config, const CellDevices* cell, Backends backends,
                  hal::Clock& clock, ControlIo& io, std::string& error);

// Whether the config names a simulated device (drives.bus.backend = "sim", or a camera other than
// "freenect"): then the runner needs a simulated cell.
bool names_simulated_device(const Config& config);

// Closes the real backends that wire_devices opened (after the loop and its threads stopped).
void release_devices();

}  // namespace aca::wiring
