#pragma once
// The camera's commissioning steps through the commands' own code (built with libfreenect only):
// aca calibrate's pose from views (cmd_calibrate.cpp) and aca perceive's background learning
// (cmd_perceive.cpp), for aca commission's kinect_pose and background steps.
#include <Eigen/Geometry>
#include <string>

#include "firmware/control/config.hpp"
#include "platform/commission/commissioner.hpp"

namespace aca::app {

// The Kinect's pose in the base frame from the views FILE lists (aca calibrate --views FILE).
bool kinect_pose_from_views(const std::string& views_path, const Config& config,
                            Eigen::Isometry3d& base_from_kinect, std::string& error);
// Perception over every depth frame of a fakenect recording of the empty cell, as aca perceive
// runs it: the frames it learns the background from, then what it sees in the rest.
bool background_from_recording(const std::string& recording, const Config& config,
                               commission::BackgroundSummary& summary, std::string& error);

}  // namespace aca::app
