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
// runs it: the frames it learns the background from, then what it sees in the rest. With
// out_file, the learned background is stored there (background_file.hpp) when the rest showed
// the empty cell (commission::empty_cell_confirmed), else nothing is written and error says why.
// aca calibrate --background and aca commission's background step both store it this way.
bool background_from_recording(const std::string& recording, const Config& config,
                               commission::BackgroundSummary& summary, std::string& error,
                               const std::string& out_file = "");

}  // namespace aca::app
