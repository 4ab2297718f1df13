#pragma once
// The perception configuration of a cell, one function for the control loop's boot and for the
// tools that run perception over recordings (aca calibrate --background, aca commission).
#include <Eigen/Geometry>

#include "firmware/control/config.hpp"
#include "firmware/perception/perception_config.hpp"

namespace aca {

// Perception's tunables are its defaults (docs/perception.md) but for the up direction, which
// comes from the Kinect's mount (base +z seen in the Kinect frame), the cell's fence (what may
// be learned without a stored background) and the camera keys.
inline perception::PerceptionConfig perception_config(const Config& config,
                                                      const Eigen::Isometry3d& base_from_kinect) {
  const CameraConfig& camera = config.camera;
  perception::PerceptionConfig c;
  c.fence_min_base_m = config.commissioning.cell_min_base_m.cast<float>();
  c.fence_max_base_m = config.commissioning.cell_max_base_m.cast<float>();
  c.model_fit = camera.model_fit;
  c.absorb_after_s = static_cast<float>(camera.absorb_after_s);
  c.up_kinect = (base_from_kinect.linear().transpose() * Eigen::Vector3d::UnitZ()).cast<float>();
  return c;
}

}  // namespace aca
