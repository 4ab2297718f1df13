#pragma once
// The simulated cell's own arm: the GRB3016's true link envelopes, which the renderer draws and
// the true separation is measured to (sim_world). The controller keeps its own, larger capsules
// (robot_config.hpp CapsuleSet); tests/platform/sim/human/truth_arm_test.cpp proves over the joint range
// that they contain these.
//
// ASSUMPTION (no CAD of the GRB3016 is public, docs/robot.md): link tubes and joint housings of a
// ~1.2 m, 16 kg arm, each drawn as a sphere-swept segment or a sphere fixed to its link's D-H
// frame: thinner tubes than the controller's capsules (6.5 / 5.5 cm against 8 / 7 cm), the motor
// housings at joints 2 and 3 along their axes, a tool flange that ends 4 cm past the flange.
#include "firmware/robot/robot_config.hpp"

namespace aca::sim {

CapsuleSet true_link_envelopes();

// config with its capsules replaced by the true envelopes (the same D-H table and limits).
RobotConfig truth_arm_config(const RobotConfig& config);

}  // namespace aca::sim
