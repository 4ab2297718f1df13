#pragma once
// The arm's links as capsules in the base frame at a joint vector.
#include <array>

#include "firmware/robot/capsule.hpp"
#include "firmware/robot/kinematics.hpp"

namespace aca {

using ArmCapsules = std::array<Capsule, kMaxArmCapsules>;

// Fills out[0 .. n) with the configured capsules at q and returns n (the rest are zeroed).
// Capsule i is fixed to link model.config().capsules.capsules[i].link (for point Jacobians).
int arm_capsules(const RobotModel& model, const JointVector& q, ArmCapsules& out);
int arm_capsules(const RobotModel& model, const LinkFrames& frames, ArmCapsules& out);

}  // namespace aca
