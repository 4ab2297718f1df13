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

}  // namespace aca::sim
