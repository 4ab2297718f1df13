#pragma once
// A representative frame for benchmarks and smoke tests: the arm's links as capsules in a
// working pose and one standing person (a cylinder per bone of the 15-joint skeleton, arms
// half raised) about 1.2 m in front of the robot, seen from the paper's camera pose. The values
// are plausible, not the GRB3016's exact geometry.
#include <array>

#include "platform/sim/kinect/kinect_renderer.hpp"

namespace aca::sim {

struct ExampleScene {
  std::array<Capsule, 6> arm;
  std::array<Cylinder, 14> human;
  // human, then the same body again 1.56 m along the cell, beside the robot (both in view: at
  // its earlier place, (0.8, -1.3), the second body was almost out of the paper camera's view).
  std::array<Cylinder, 28> two_humans;
  KinectScene scene() const { return KinectScene{arm, human}; }
  // The arm and 0, 1 or 2 people.
  KinectScene scene(int people) const {
    if (people <= 0) return KinectScene{arm, {}};
    if (people == 1) return scene();
    return KinectScene{arm, two_humans};
  }
};

inline ExampleScene example_scene() {
  using V = Eigen::Vector3d;
  ExampleScene s;
  const V base(0, 0, 0), shoulder(0, 0, 0.45), elbow(0.25, 0.1, 0.85), wrist(0.6, 0.2, 0.75);
  const V flange(0.7, 0.25, 0.6), tool(0.72, 0.26, 0.5);
  s.arm = {Capsule{base, shoulder, 0.14}, Capsule{shoulder, elbow, 0.09},
           Capsule{elbow, wrist, 0.07},   Capsule{wrist, flange, 0.06},
           Capsule{flange, tool, 0.04},   Capsule{V(0, 0, 0.45), V(0, 0.15, 0.45), 0.1}};
  // The person stands at (1.2, -0.4) facing the robot (-x).
  const V o(1.2, -0.4, 0.0);
  const V head = o + V(0, 0, 1.62), neck = o + V(0, 0, 1.45), torso = o + V(0, 0, 1.2);
  const V l_sh = o + V(0, 0.2, 1.42), r_sh = o + V(0, -0.2, 1.42);
  const V l_el = o + V(-0.15, 0.3, 1.2), r_el = o + V(-0.15, -0.3, 1.2);
  const V l_ha = o + V(-0.4, 0.3, 1.15), r_ha = o + V(-0.4, -0.3, 1.15);
  const V l_hip = o + V(0, 0.1, 0.92), r_hip = o + V(0, -0.1, 0.92);
  const V l_kn = o + V(0, 0.11, 0.5), r_kn = o + V(0, -0.11, 0.5);
  const V l_ft = o + V(0, 0.12, 0.05), r_ft = o + V(0, -0.12, 0.05);
  s.human = {
      Cylinder{neck, head, 0.1},    Cylinder{torso, neck, 0.16}, Cylinder{neck, l_sh, 0.06},
      Cylinder{neck, r_sh, 0.06},   Cylinder{l_sh, l_el, 0.05},  Cylinder{r_sh, r_el, 0.05},
      Cylinder{l_el, l_ha, 0.04},   Cylinder{r_el, r_ha, 0.04},  Cylinder{torso, l_hip, 0.14},
      Cylinder{torso, r_hip, 0.14}, Cylinder{l_hip, l_kn, 0.08}, Cylinder{r_hip, r_kn, 0.08},
      Cylinder{l_kn, l_ft, 0.06},   Cylinder{r_kn, r_ft, 0.06}};
  const V second(-1.0, 1.2, 0.0);  // the other person stands at (0.2, 0.8)
  for (std::size_t i = 0; i < s.human.size(); ++i) {
    const Cylinder& c = s.human[i];
    s.two_humans[i] = c;
    s.two_humans[i + s.human.size()] =
        Cylinder{c.a_base_m + second, c.b_base_m + second, c.radius_m};
  }
  return s;
}

}  // namespace aca::sim
