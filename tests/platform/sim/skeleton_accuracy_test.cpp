// The person's own skeleton in the closed loop (issue 16 part 3; docs/perception.md, "The
// person's own skeleton"): the depth path's skeleton against the cell's truth body while a
// person walks away from the camera, and the accuracy scenarios (scenarios/skeleton/) load and
// report medians.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "platform/sim/sim_runner.hpp"
#include "tests/platform/sim/sim_test_inputs.hpp"
#include "tests/support/paths.hpp"

namespace aca {
namespace {

using test::scenario_from;
using test::sim_config;

double median_mm(const report::RunReport& r, Joint j) {
  return r.skeleton_error_median_mm[static_cast<std::size_t>(index(j))];
}

// He walks away from the camera (1.3 m to 3.3 m along a line of sight 20 degrees off its axis,
// away from the arm), 0.8 m/s, then stands with his back to it for 4 s. A skeleton that assumes
// he faces the camera has his left and right swapped: the old code's medians were 367-441 mm on
// the shoulders, elbows and wrists (a swap puts each 0.3-0.45 m from its own side). Kept: their
// medians' mean within 200 mm (measured 108 mm; his head is above the image at every distance,
// so his stature, 1.80 m, is the assumed 1.70 m and his height the fit's).
TEST(SkeletonAccuracy, WalkingAwayKeepsLeftAndRight) {
  const sim::Scenario s = scenario_from("walk_away.toml", R"(duration_s = 8.0
[sensor]
camera = "depth"
[[human]]
kind = "scripted"
start_base_m = [0.859, 1.213]
enter_s = 1.5
height_m = 1.80
girth = 1.0
  [[human.waypoint]]
  to_base_m = [-1.051, 0.619]
  speed_mps = 0.8
)");
  const sim::SimRun run = sim::run_scenario(sim_config(), s, {});
  ASSERT_TRUE(run.ok) << run.error;
  const report::RunReport& r = run.report;
  EXPECT_GT(r.person_frames_detected, 120);
  double sum = 0.0;
  int n = 0;
  for (Joint j : {Joint::kRightShoulder, Joint::kLeftShoulder, Joint::kRightElbow,
                  Joint::kLeftElbow, Joint::kRightWrist, Joint::kLeftWrist}) {
    std::printf("  %-12s median %5.0f mm, mean %5.0f mm, visible %.2f\n", kJointName[index(j)],
                median_mm(r, j), r.skeleton_error_mm[static_cast<std::size_t>(index(j))],
                r.skeleton_visible_share[static_cast<std::size_t>(index(j))]);
    ASSERT_GT(median_mm(r, j), 0.0) << kJointName[index(j)];
    sum += median_mm(r, j);
    ++n;
  }
  EXPECT_LT(sum / n, 200.0);
}

// Every accuracy scenario loads and runs; the report carries the medians, the groups and the
// visible shares (spot check on one: the full table is docs/perception.md's).
TEST(SkeletonAccuracy, ScenarioReportsMediansPerJointAndGroup) {
  const sim::ScenarioLoad load =
      sim::load_scenario(test::source_dir() + "/scenarios/skeleton/skeleton_stand_2m_160.toml");
  ASSERT_TRUE(load.ok) << load.error;
  const sim::SimRun run = sim::run_scenario(sim_config(), load.scenario, {});
  ASSERT_TRUE(run.ok) << run.error;
  const report::RunReport& r = run.report;
  EXPECT_GT(r.person_frames_detected, 200);
  const auto torso = static_cast<std::size_t>(report::JointGroup::kTorso);
  EXPECT_GT(r.skeleton_group_error[torso].median_mm, 0.0);
  EXPECT_LT(r.skeleton_group_error[torso].median_mm, 100.0);
  EXPECT_GT(r.skeleton_visible_share[static_cast<std::size_t>(index(Joint::kHipCenter))], 0.9);
  report::JsonWriter json;
  json.begin_object();
  report::write_fields(json, r);
  json.end_object();
  for (const char* key : {"\"skeleton_error_median_mm\"", "\"skeleton_visible_share\"",
                          "\"skeleton_group_error_mm\""})
    EXPECT_NE(json.str().find(key), std::string::npos) << key;
}

}  // namespace
}  // namespace aca
