#include "platform/sim/truth_arm.hpp"

namespace aca::sim {

CapsuleSet true_link_envelopes() {
  CapsuleSet set;
  set.count = 8;
  set.capsules = {{
      // Rotating column (frame 1: y1 = -z0), base floor to the shoulder.
      {1, {-0.150, 0.250, 0.0}, {-0.150, 0.020, 0.0}, 0.080},
      // Shoulder offset a1 to the joint-2 axis.
      {1, {-0.150, 0.0, 0.0}, {-0.020, 0.0, 0.0}, 0.075},
      // Joint-2 motor housing, along the joint-2 axis (z1).
      {1, {0.0, 0.0, -0.010}, {0.0, 0.0, 0.010}, 0.075},
      // Upper arm tube a2 (frame 2: back along -x2 to joint 2).
      {2, {-0.540, 0.0, 0.0}, {-0.030, 0.0, 0.0}, 0.065},
      // Joint-3 (elbow) housing, along the joint-3 axis (z2).
      {2, {0.0, 0.0, -0.005}, {0.0, 0.0, 0.005}, 0.070},
      // Elbow offset a3.
      {3, {-0.150, 0.0, 0.0}, {0.0, 0.0, 0.0}, 0.070},
      // Forearm tube d4 to the wrist centre.
      {3, {0.0, 0.0, 0.060}, {0.0, 0.0, 0.650}, 0.055},
      // Wrist and tool flange: wrist centre to 4 cm past the flange.
      {6, {0.0, 0.0, 0.200}, {0.0, 0.0, -0.040}, 0.050},
  }};
  return set;
}

RobotConfig truth_arm_config(const RobotConfig& config) {
  RobotConfig truth = config;
  truth.capsules = true_link_envelopes();
  return truth;
}

}  // namespace aca::sim
