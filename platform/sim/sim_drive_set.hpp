#pragma once
// The six simulated drives of the arm on their own simulated bus: what the sim cell owns. The
// controller talks to them through port(); the cell reads the true joint angles for rendering
// and ground truth.
#include <array>

#include "core/arm.hpp"
#include "firmware/drives/drive_config.hpp"
#include "firmware/robot/robot_config.hpp"
#include "platform/sim/sim_can_bus.hpp"
#include "platform/sim/sim_drive.hpp"

namespace aca::sim {

// The cell's drives can do a little more than the controller ever asks (its joint limits come
// from the robot config), as real drives are sized to.
SimDriveDynamics cell_drive_dynamics(const RobotConfig& robot);

class SimDriveSet {
 public:
  SimDriveSet(const DriveConfig& config, const SimDriveDynamics& dynamics, const JointVector& q0);

  // Advances the bus and every drive to now; call before the controller's cycle at now.
  void advance(TimeNs now) { bus_.advance(now); }
  // Every drive powered at time t (SimDrive::power_on_at).
  void power_on_at(TimeNs t) {
    for (SimDrive& d : drives_) d.power_on_at(t);
  }
  hal::CanPort& port() { return bus_.port(); }
  SimCanBus& bus() { return bus_; }
  SimDrive& drive(int joint) { return drives_[static_cast<std::size_t>(joint)]; }
  const SimDrive& drive(int joint) const { return drives_[static_cast<std::size_t>(joint)]; }
  JointVector true_q_rad() const;

 private:
  static std::array<SimDrive, kArmJoints> make_drives(SimCanBus& bus, const DriveConfig& config,
                                                      const SimDriveDynamics& dynamics,
                                                      const JointVector& q0);
  SimCanBus bus_;
  std::array<SimDrive, kArmJoints> drives_;
};

}  // namespace aca::sim
