#pragma once
// A scripted human: a standing 15-joint body (50th-percentile adult proportions) that walks
// along floor waypoints with a given speed per leg, pauses, turns towards the next leg over half
// a second, changes speed abruptly (a sudden acceleration is a speed step at a waypoint), swings
// arms and legs with its gait, and reaches towards points with its right or left arm.
// Deterministic: a pure function of time.
#include <Eigen/Core>
#include <vector>

#include "platform/sim/human/human_truth.hpp"

namespace aca::sim {

struct HumanWaypoint {
  Eigen::Vector2d to_base_m = Eigen::Vector2d::Zero();  // floor position (base frame x, y)
  double speed_mps = 1.0;                               // walking speed on the way there
  double pause_s = 0.0;                                 // standing still after arriving
};

struct HumanReach {
  double start_s = 0.0;
  double duration_s = 1.0;  // out, hold, back: a third each
  Eigen::Vector3d target_base_m = Eigen::Vector3d::Zero();
  bool right_arm = true;
};

struct ScriptedHumanSpec {
  Eigen::Vector2d start_base_m = Eigen::Vector2d(3.0, 0.0);
  double enter_s = 0.0;   // appears at the start point at this time
  double leave_s = -1.0;  // disappears at this time (< 0: stays)
  // > 0: the whole script (walk, reaches, leave) repeats with this period from enter_s on, so a
  // soak has people coming and going for hours from one short script.
  double repeat_s = 0.0;
  double height_m = 1.75;  // scales the body
  double girth = -1.0;     // the cell's body (truth_body.hpp); < 0: drawn from the run's seed
  std::vector<HumanWaypoint> waypoints;
  std::vector<HumanReach> reaches;
};

class ScriptedHuman {
 public:
  explicit ScriptedHuman(ScriptedHumanSpec spec);
  HumanTruth at(double t_s) const;
  const ScriptedHumanSpec& spec() const { return spec_; }

 private:
  struct Pose {
    Eigen::Vector2d position;
    double heading_rad;
    double gait_phase_rad;
    double speed_mps;
  };
  Pose pose_at(double t_s) const;
  void joints_at(double t_s, std::array<Eigen::Vector3d, kJointCount>& out) const;

  ScriptedHumanSpec spec_;
  struct Leg {
    Eigen::Vector2d from, to;
    double start_s, arrive_s, leave_s, speed_mps, distance_at_start_m;
  };
  std::vector<Leg> legs_;
};

}  // namespace aca::sim
