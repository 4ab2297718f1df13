#pragma once
// One cycle's assessment of the human-robot situation: the closest pair (skeleton), the nearest
// depth point (skeleton-free) and anyone untracked, the governing separation (the smallest), the
// approach speed, time to contact, the protective separation distance S_p, and whether the human
// stands in the way of the working path ahead. It produces the rule table's facts.
#include <Eigen/Core>
#include <array>

#include "firmware/robot/kinematics.hpp"
#include "firmware/safety/human_robot_geometry.hpp"
#include "firmware/safety/rule_table.hpp"
#include "firmware/safety/separation_guard.hpp"
#include "firmware/tracking/human_tracker.hpp"

namespace aca {

inline constexpr int kPathAheadPoints = 8;

struct SceneInput {
  const RobotModel* model = nullptr;
  JointVector q_rad = JointVector::Zero();
  JointVector qd_radps = JointVector::Zero();  // the last commanded joint velocity
  const HumanEstimate* human = nullptr;        // nullptr or !tracked: nobody
  bool has_depth_point = false;                // nearest raw depth point of the person
  Eigen::Vector3d depth_point_base_m = Eigen::Vector3d::Zero();
  // The nearest point of each person nobody tracks (other depth candidates, the sensor's
  // second skeleton and position-only players), each kept away from at the worst-case human
  // speed; a point's z_d_m is raised to at least the depth noise (z_d_min_m).
  UntrackedPoints untracked;
  // The working path's flange positions over the next second or so, the first one the current
  // target (WorkingPath::sample at increasing progress); the "impedes" test sweeps them.
  std::array<Eigen::Vector3d, kPathAheadPoints> path_ahead_base_m{};
  int path_ahead_count = 0;
  // The tracked joint velocities low-passed (HumanSpeedFilter) for the rule table's speed tests;
  // nullptr: the raw estimate's.
  const JointPositions* decision_velocity_base_mps = nullptr;
  // The second tracked person (the loop's second tracker): the same three inputs as the first's.
  // His S_p is taken with second_track_config (his fusion waits kSecondTrackLagCycles more).
  const HumanEstimate* second = nullptr;
  bool has_second_depth_point = false;
  Eigen::Vector3d second_depth_point_base_m = Eigen::Vector3d::Zero();
  const JointPositions* second_decision_velocity_base_mps = nullptr;
};

struct Situation {
  bool present = false;
  // Of two tracked people the nearer one governs: pair, speeds, path, speed and protective
  // below are his (the rule table decides on him); the other is in obstacle.second for the guard
  // (with his own S_p) and the planners. governing: 0 the first track,
  // 1 the second; human / decision_velocity_base_mps: his estimate and low-passed velocities
  // (nullptr: not tracked); other_human: the other one's.
  int governing = 0;
  const HumanEstimate* human = nullptr;
  const JointPositions* decision_velocity_base_mps = nullptr;
  const HumanEstimate* other_human = nullptr;
  const JointPositions* other_decision_velocity_base_mps = nullptr;
  double other_separation_m = 1e9;  // the other tracked person's own separation
  HumanRobotPair pair;              // skeleton closest pair (valid when tracked)
  DepthPointPair depth;             // depth-point distance (valid when given)
  DepthPointPair untracked;         // the nearest untracked person's point (valid when any)
  int untracked_slot = -1;          // his slot in obstacle.untracked
  double separation_m = 1e9;        // governing: min(pair, depth, every untracked)
  double approach_speed_mps = 0.0;  // raw: closest pair, UKF velocities (worst case)
  double human_speed_mps = 0.0;     // raw: fastest tracked joint (the guard's growth)
  // What the rule table decides on (approach_speed.hpp), from the low-passed velocities: the
  // approach component blended over the bones near the arm, and the body's speed (mean joint
  // velocity) for the "static" test.
  double decision_approach_speed_mps = 0.0;
  double decision_human_speed_mps = 0.0;
  double robot_speed_towards_mps = 0.0;  // closest robot point's speed towards the human (>= 0)
  // The same point's velocity along the human-robot line, signed: + = away from the human (the
  // robot component of the paper's Fig. 7; KEEP_AWAY makes it match the approach component).
  double robot_avoid_speed_mps = 0.0;
  double time_to_contact_s = 1e9;
  double path_clearance_m = 1e9;  // body cylinders to the path ahead (EE capsule)
  bool impedes_path = false;
  HumanSpeed speed;  // v_h of the tracked person (or of nobody tracked: the ISO speed)
  ProtectiveSeparation protective;
  HumanObstacle obstacle;  // for the guard and the planners (points into the HumanEstimate)

  SituationFacts facts(bool all_blocked, bool on_path) const;
};

Situation assess(const SafetyConfig& config, const SceneInput& in);

}  // namespace aca
