// 200 seeded random walk-ins per strategy (speeds 0 to 1.5 m/s, random directions and paths
// past the arm): the arm itself never moves to within D_HR_min of the person. A person who walks
// into an arm that does not move closer is counted apart (not robot-caused), and so is the arm's
// braking at its deceleration limits once the person is inside (the drives cannot stop in one
// cycle; the set-points respect that since issue 6's guard). Zero heap.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "cell.hpp"
#include "firmware/safety/separation_guard.hpp"
#include "platform/memory/alloc_counter.hpp"

namespace aca::test {
namespace {

using Eigen::Vector3d;

struct Tally {
  int robot_caused = 0;  // cycles where the arm's own step ended inside D_HR_min closer
  int human_caused = 0;  // cycles inside D_HR_min without the arm closing in
  // Cycles inside D_HR_min where the arm was braking at the drives' limits (the protective stop
  // after the person walked in, or the guard's stop) and the braking still closed in: counted
  // apart, no set-point the drives can follow could have avoided them.
  int braking = 0;
  double min_separation_m = 1e9;
  std::uint64_t allocations = 0;
};

void one_scenario(Strategy strategy, std::uint64_t seed, Tally& tally) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Cell cell(strategy);
  // Start 1.5-2.5 m from the arm's working area, in front or to a side, heading for a point
  // near the path (within 0.3 m), at 0 to 1.5 m/s; stop there after a random time.
  const double bearing = (u(rng) - 0.5) * 2.4;  // +-69 deg about +x
  const Vector3d aim(0.75 + 0.3 * (u(rng) - 0.5), 0.6 * (u(rng) - 0.5), 0.0);
  const double r0 = 1.5 + u(rng);
  const Vector3d start = aim + r0 * Vector3d(std::cos(bearing), std::sin(bearing), 0);
  const double speed = 1.5 * u(rng);
  const Vector3d dir = (aim - start).normalized();
  const double walk_s = 1.0 + 3.0 * u(rng);
  HumanEstimate h = standing_person({start.x(), start.y(), 0.3}, speed * dir);
  const RobotModel& model = cell.model();
  const double d_min = cell.safety.params.d_hr_min_m;
  memory::arm_allocation_counter();
  const std::uint64_t before = memory::counted_allocations();
  for (int i = 0; i < 1500; ++i) {  // 6 s
    const JointVector q = cell.q();
    const JointVector qd_before = cell.planner().last_qd_radps;
    const PlanStep step = cell.cycle(&h);
    HumanObstacle obstacle;
    obstacle.present = true;
    obstacle.cylinders = &h.cylinders;
    const double before_step = arm_separation(model, q, obstacle);
    const double after_step = arm_separation(model, cell.q(), obstacle);
    tally.min_separation_m = std::min(tally.min_separation_m, after_step);
    if (after_step < d_min) {
      // Braking as hard as the drives can (the protective stop, STOP, or the guard's stop when
      // no slower step passes).
      const bool braking_at_limit =
          braking_at_limits(model.limits(), qd_before, step.qd_radps, Cell::kDt);
      if (after_step < before_step - 1e-9 && braking_at_limit) {
        ++tally.braking;
      } else if (after_step < before_step - 1e-9) {
        ++tally.robot_caused;
      } else {
        ++tally.human_caused;
      }
    }
    const Vector3d v = cell.now_s() < walk_s ? Vector3d(speed * dir) : Vector3d::Zero();
    move_person(h, v, Cell::kDt);
  }
  tally.allocations += memory::counted_allocations() - before;
  memory::disarm_allocation_counter();
}

void check(Strategy strategy, const char* name) {
  Tally t;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) one_scenario(strategy, seed, t);
  std::printf(
      "%s: 200 scenarios, min separation %.3f m, robot-caused cycles %d, "
      "human-caused cycles %d, braking at the limits inside D_HR_min %d\n",
      name, t.min_separation_m, t.robot_caused, t.human_caused, t.braking);
  EXPECT_EQ(t.robot_caused, 0);
  EXPECT_EQ(t.allocations, 0u);
}

TEST(RandomScenarios, ExpertNeverMovesTheArmIntoDmin) {
  check(Strategy::kExpert, "expert");
}
TEST(RandomScenarios, FlaccoNeverMovesTheArmIntoDmin) {
  check(Strategy::kFlacco, "flacco");
}

}  // namespace
}  // namespace aca::test
