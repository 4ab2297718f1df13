#pragma once
// Randomised scenarios for property tests and `aca sim --suite N --seed S` (issue 14 part 3).
// Each run is one situation with 1 to 3 people: the situation's own (one or two), and up to two
// random walkers besides, who approach from random directions inside the Kinect's view at 0 to
// 1.5 m/s, pause, speed up suddenly and leave. The situations (docs/suites.md):
//   random_approach   one such random walker (the suite's scenarios before the situations);
//   opposite_sides    two people from opposite ends of the working path, one fast, one slow;
//   stand_on_path     one walks up to the working path, stands on it for 20 s, then leaves;
//   reach_at_tool     one stands beside the path and reaches at the tool with a 1-2 m/s hand;
//   walk_at_base      one walks straight at the robot's base at 1.5 m/s;
//   hover_at_danger   one walks to and fro by the path at v_H_danger +- 10 % (the rules' case 1/2
//                     threshold, read from the config);
//   in_view_at_start  one is already in the Kinect's view at the first frame;
//   fault             a random walker and one injected fault, every kind in turn.
// Every block of consecutive runs (one per situation) holds each situation once, in an order
// drawn from (seed, block), and the fault situation's kind moves on by one kind per block, so a
// suite of 8 x 14 runs holds every situation and every fault kind. Scenario k of a suite
// depends only on (config, seed, k), so any one of them can be rerun alone.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "firmware/robot/capsule.hpp"

#include "firmware/control/config.hpp"
#include "platform/sim/scenario.hpp"

namespace aca::sim {

enum class Situation : std::uint8_t {
  kRandomApproach,
  kOppositeSides,
  kStandOnPath,
  kReachAtTool,
  kWalkAtBase,
  kHoverAtDanger,
  kInViewAtStart,
  kFault,
};
inline constexpr int kSituationCount = 8;

const char* to_string(Situation situation);

// The situations' own numbers, from issue 14 (not tuned to a run).
inline constexpr double kStandOnPathS = 20.0;       // standing on the path before leaving
inline constexpr double kBaseWalkerSpeedMps = 1.5;  // straight at the base
inline constexpr double kHoverBand = 0.1;           // v_H_danger +- 10 %
inline constexpr double kReachHandMinMps = 1.0;     // the reaching hand's peak speed
inline constexpr double kReachHandMaxMps = 2.0;
inline constexpr int kMaxSuitePeople = 3;

struct SuiteOptions {
  // Runs are at least this long; a situation that needs longer (the 20 s stand) gets its time.
  double duration_s = 20.0;
  bool faults = true;                // false: the fault situation is left out of the blocks
  int max_people = kMaxSuitePeople;  // 1..3: caps the random walkers besides the situation's
  double max_speed_mps = 1.5;        // the random walkers' fastest leg
  std::optional<Situation> only;     // every run this situation (a property test of one)
};

// The situation of scenario k.
Situation suite_situation(std::uint64_t seed, int index, const SuiteOptions& options = {});

Scenario random_scenario(const Config& config, std::uint64_t seed, int index,
                         const SuiteOptions& options = {});

// The working path as the situations place people by it, on the floor (base frame x, y).
struct PathFootprint {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Eigen::Vector2d axis = Eigen::Vector2d::UnitY();  // its long horizontal axis (unit)
  double half_length_m = 0.0;                       // the waypoints' extent along it
};
PathFootprint path_footprint(const Config& config);
// The floor distance from a point to the working path's polygon.
double floor_distance_to_path(const Config& config, const Eigen::Vector2d& p_base_m);
// How many of a person's joints are inside the Kinect's view (the config's mount).
int joints_in_view(const Config& config, const HumanTruth& truth);

// Walking in (docs/suites.md, "Walking in"): nobody appears next to the arm. Every scripted
// person but the in-view one appears where the camera cannot see him yet (fewer joints in its
// view than the skeleton sensor needs to detect a person) or at the cell's fence, at least
// entry_m from anywhere the arm goes on its working path, and the first frame that can detect
// him finds him at least entry_m away too; he walks along his situation's path from there. The
// in-view person (in_view_at_start) is seen at t = 0, when the arm has not moved yet: he stands
// at least at_start_m from it. Nobody's walk comes within kCameraClearanceM of the Kinect.
//
// entry_m = D_HR_min + S_p + v_h T_frame: ISO/TS 15066 5.5.4.2's protective separation with the
// config's own terms ([safety.separation]: T_r, C, Z_d's floor, Z_r), v_h = ISO 13855's K (the
// config's human_speed_mps, 1.6 m/s: an unseen person has no track to trust), the arm's speed
// v_r and stopping time T_s the fastest of its working path (its fastest capsule end point, its
// longest stop at the drives' quick-stop deceleration), plus one frame period at K (a person who
// steps into view just after a capture is first seen a frame later: the sensor's sampling, part
// of ISO 13855's response time t1). at_start_m: the same with the arm at rest (v_r = 0, T_s = 0).
inline constexpr double kCameraClearanceM = 1.5;  // the Kinect's floor point to anyone's hips
struct WalkInRule {
  std::vector<Capsule> arm;  // the cell's true arm along one lap of its path (every 80 ms)
  Eigen::Vector3d arm_centre_m = Eigen::Vector3d::Zero();  // a sphere that holds it
  double arm_radius_m = 0.0;
  double arm_speed_mps = 0.0;
  double arm_stop_s = 0.0;
  double entry_m = 0.0;
  double at_start_m = 0.0;
  Eigen::Vector2d camera_floor_m = Eigen::Vector2d::Zero();
};
WalkInRule walk_in_rule(const Config& config);
// The person's true body (his build) to the nearest point of rule.arm.
double separation_to_arm_path(const WalkInRule& rule, const HumanTruth& truth);
// Whether the skeleton sensor could detect him (kMinVisibleJoints of his joints in view).
bool detectable(const Config& config, const HumanTruth& truth);
// On or outside the cell's fence ([commissioning] cell_min/max_base_m), floor x and y.
bool at_fence(const Config& config, const Eigen::Vector2d& p_base_m);

struct WalkInCheck {
  bool ok = true;
  std::string why;        // what breaks the rule
  double appear_m = 0.0;  // separation where he appears
  double seen_m = -1.0;   // where a frame first could detect him (-1: never in the run)
  double seen_s = -1.0;
};
// The rule for person `person` of the scenario (in_view: the in_view_at_start person).
WalkInCheck check_walk_in(const Config& config, const WalkInRule& rule, const Scenario& s,
                          int person, bool in_view);

}  // namespace aca::sim
