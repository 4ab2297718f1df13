#pragma once
// A human replayed from a recording: CMU BVH, CAD-60 or UTKinect. The recording is turned into
// a body-fixed floor frame (z up, the first frame's hip centre at the origin, its lowest ankle at
// ankle height), then placed in the cell by a yaw and a floor position, and replayed with a time
// scale (linear interpolation between frames). After its end it loops or leaves the cell.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "platform/sim/human/human_truth.hpp"

namespace aca::sim {

enum class RecordingFormat { kBvh, kCad60, kUtkinect };

struct RecordedHumanSpec {
  RecordingFormat format = RecordingFormat::kBvh;
  std::string file;
  Eigen::Vector2d position_base_m = Eigen::Vector2d(2.5, 0.0);
  double yaw_rad = 0.0;
  double start_s = 0.0;
  double time_scale = 1.0;  // recording seconds per simulated second
  bool loop = false;
};

class RecordedHuman {
 public:
  // Loads and places the recording; false with a one-line error when the file is bad.
  bool load(const RecordedHumanSpec& spec, std::string& error);
  HumanTruth at(double t_s) const;
  double duration_s() const;

 private:
  void joints_at(double recording_t_s, std::array<Eigen::Vector3d, kJointCount>& out) const;

  RecordedHumanSpec spec_;
  double frame_period_s_ = 1.0 / 30.0;
  std::vector<std::array<Eigen::Vector3d, kJointCount>> frames_base_m_;
};

}  // namespace aca::sim
