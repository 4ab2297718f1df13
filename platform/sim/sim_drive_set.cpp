#include "platform/sim/sim_drive_set.hpp"

#include <utility>

namespace aca::sim {

namespace {

template <std::size_t... J>
std::array<SimDrive, kArmJoints> build(SimCanBus& bus, const DriveConfig& config,
                                       const SimDriveDynamics& dynamics, const JointVector& q0,
                                       std::index_sequence<J...>) {
  return {SimDrive(bus, config.bus.node_ids[J], config.joints[J], dynamics,
                   q0[static_cast<int>(J)])...};
}

}  // namespace

SimDriveDynamics cell_drive_dynamics(const RobotConfig& robot) {
  SimDriveDynamics dynamics;
  dynamics.velocity_limit_rad_s = 1.1 * robot.limits.qd_max_radps.maxCoeff();
  dynamics.acceleration_limit_rad_s2 = 1.5 * robot.limits.qdd_max_radps2.maxCoeff();
  return dynamics;
}

std::array<SimDrive, kArmJoints> SimDriveSet::make_drives(SimCanBus& bus, const DriveConfig& config,
                                                          const SimDriveDynamics& dynamics,
                                                          const JointVector& q0) {
  return build(bus, config, dynamics, q0, std::make_index_sequence<kArmJoints>{});
}

SimDriveSet::SimDriveSet(const DriveConfig& config, const SimDriveDynamics& dynamics,
                         const JointVector& q0)
    : drives_(make_drives(bus_, config, dynamics, q0)) {}

JointVector SimDriveSet::true_q_rad() const {
  JointVector q;
  for (int j = 0; j < kArmJoints; ++j) q[j] = drives_[static_cast<std::size_t>(j)].q_rad();
  return q;
}

}  // namespace aca::sim
