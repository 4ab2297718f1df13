// The [robot] table of the controller config: defaults, overrides and one-line errors.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "platform/config/config_loader.hpp"
#include "tests/support/paths.hpp"

namespace aca {
namespace {

// Writes text to a fresh temp file and loads it as a controller config.
struct TempConfig {
  std::string path;
  explicit TempConfig(const std::string& text) {
    char name[] = "/tmp/aca_robot_config_XXXXXX";
    const int fd = mkstemp(name);
    close(fd);
    path = name;
    std::ofstream(path) << text;
  }
  ~TempConfig() { std::remove(path.c_str()); }
  config::LoadResult load() const { return config::load_config(path); }
};

TEST(RobotConfigReader, EmptyRobotTableKeepsTheDocumentedDefaults) {
  const TempConfig file("[robot]\n");
  const config::LoadResult r = file.load();
  ASSERT_TRUE(r.config) << r.error;
  const RobotConfig defaults;
  const RobotConfig& c = r.config->robot;
  EXPECT_EQ(c.dh[1].a_m, 0.570);
  EXPECT_EQ(c.dh[5].d_m, -0.200);
  EXPECT_EQ(c.limits.q_max_rad, defaults.limits.q_max_rad);
  EXPECT_EQ(c.capsules.count, 6);
  EXPECT_EQ(c.path.count, 4);
  EXPECT_EQ(c.path.p_base_m[2], defaults.path.p_base_m[2]);
}

TEST(RobotConfigReader, ReadsEveryTable) {
  const TempConfig file(R"([robot]
home_deg = [0, 5, -5, 0, 10, 0]
[robot.limits]
q_min_deg = [-160, -70, -60, -170, -30, -260]
qd_max_degps = [100, 100, 100, 200, 200, 300]
[robot.ik]
damping_max = 0.05
joint_limit_margin_deg = 2
[[robot.capsule]]
link = 2
a_m = [-0.57, 0, 0]
b_m = [0, 0, 0]
radius_m = 0.085
[robot.path]
speed_mps = 0.3
rpy_deg = [0, 0, 90]
[[robot.path.waypoint]]
p_base_m = [0.6, -0.2, 0.5]
[[robot.path.waypoint]]
p_base_m = [0.6, 0.2, 0.5]
rpy_deg = [0, 0, 0]
)");
  const config::LoadResult r = file.load();
  ASSERT_TRUE(r.config) << r.error;
  const RobotConfig& c = r.config->robot;
  EXPECT_NEAR(c.home_q_rad(4), 10 * M_PI / 180, 1e-15);
  EXPECT_NEAR(c.limits.q_min_rad(0), -160 * M_PI / 180, 1e-15);
  EXPECT_NEAR(c.limits.qd_max_radps(5), 300 * M_PI / 180, 1e-15);
  EXPECT_EQ(c.ik.damping_max, 0.05);
  EXPECT_NEAR(c.ik.joint_limit_margin_rad, 2 * M_PI / 180, 1e-15);
  ASSERT_EQ(c.capsules.count, 1);
  EXPECT_EQ(c.capsules.capsules[0].link, 2);
  EXPECT_EQ(c.capsules.capsules[0].radius_m, 0.085);
  EXPECT_EQ(c.path.speed_mps, 0.3);
  ASSERT_EQ(c.path.count, 2);
  EXPECT_EQ(c.path.p_base_m[1], Eigen::Vector3d(0.6, 0.2, 0.5));
  // Waypoint 0 takes the path's rpy (yaw 90 deg), waypoint 1 its own.
  EXPECT_NEAR(Eigen::AngleAxisd(c.path.r_base[0]).angle(), M_PI / 2, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(c.path.r_base[1]).angle(), 0.0, 1e-12);
}

// The [robot] example in docs/robot.md is a valid config that states the defaults.
TEST(RobotConfigReader, TheDocumentedExampleLoadsAndMatchesTheDefaults) {
  std::ifstream doc(test::source_dir() + "/docs/robot.md");
  ASSERT_TRUE(doc) << "docs/robot.md";
  std::string line, toml;
  bool in_block = false, seen = false;
  while (std::getline(doc, line)) {
    if (!seen && line == "```toml") {
      in_block = seen = true;
    } else if (in_block && line == "```") {
      in_block = false;
    } else if (in_block) {
      toml += line + "\n";
    }
  }
  ASSERT_FALSE(toml.empty());
  const TempConfig file(toml);
  const config::LoadResult r = file.load();
  ASSERT_TRUE(r.config) << r.error;
  const RobotConfig defaults;
  const RobotConfig& c = r.config->robot;
  EXPECT_LT((c.limits.qd_max_radps - defaults.limits.qd_max_radps).norm(), 1e-3);
  EXPECT_LT((c.limits.q_min_rad - defaults.limits.q_min_rad).norm(), 1e-12);
  EXPECT_EQ(c.path.count, defaults.path.count);
  for (int i = 0; i < c.path.count; ++i) {
    EXPECT_EQ(c.path.p_base_m[static_cast<std::size_t>(i)],
              defaults.path.p_base_m[static_cast<std::size_t>(i)]);
  }
  for (int j = 0; j < kArmJoints; ++j) {
    EXPECT_NEAR(c.dh[static_cast<std::size_t>(j)].alpha_rad,
                defaults.dh[static_cast<std::size_t>(j)].alpha_rad, 1e-12);
  }
  EXPECT_EQ(c.capsules.count, 1);  // the example states one capsule, replacing the set
}

struct BadCase {
  const char* text;
  const char* expected;  // after "FILE:"
};

TEST(RobotConfigReader, MalformedValuesNameFileLineAndKey) {
  const BadCase cases[] = {
      {"[robot]\nhome_deg = [0, 0, 0]\n", "2: robot.home_deg: must be an array of 6 numbers"},
      {"[robot.limits]\nq_min_deg = [0, 0, 0, 0, 0, 0]\nq_max_deg = [10, 10, -5, 10, 10, 10]\n",
       "3: robot.limits.q_max_deg: joint 3: q_min_deg must be below q_max_deg"},
      {"[robot.limits]\nqd_max_degps = [100, 100, 100, 100, 100, 0]\n",
       "2: robot.limits.qd_max_degps: element 5 must be within [1, 2000]"},
      {"[robot.ik]\ndamping_max = \"big\"\n", "2: robot.ik.damping_max: must be a number"},
      {"[robot.ik]\ndampng_max = 0.1\n", "2: robot.ik.dampng_max: unknown key"},
      {"[[robot.capsule]]\nlink = 9\na_m = [0, 0, 0]\nb_m = [0, 0, 1]\nradius_m = 0.1\n",
       "2: robot.capsule[0].link: must be within [0, 6]"},
      {"[[robot.capsule]]\nlink = 2\na_m = [0, 0, 0]\nb_m = [0, 0, 1]\n",
       "1: robot.capsule[0].radius_m: required key is missing"},
      {"[robot.path]\nspeed_mps = 7\n", "2: robot.path.speed_mps: must be within [0.01, 2]"},
      {"[[robot.path.waypoint]]\np_base_m = [0.6, 0, 0.5]\n",
       "robot.path.waypoint: the path needs at least 2 waypoints"},
      {"[[robot.path.waypoint]]\np_base_m = [0.6, 0, 0.5]\n[[robot.path.waypoint]]\n"
       "p_base_m = [0.6, 0.005, 0.5]\n",
       "robot.path.waypoint: waypoints 0 and 1 are closer than 1 cm"},
      {"[robot]\nhome_deg = [0, 0, 0, 0, 300, 0]\n",
       "2: robot.home_deg: joint 5 is outside its limits"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.text);
    const TempConfig file(c.text);
    const config::LoadResult r = file.load();
    ASSERT_FALSE(r.config);
    EXPECT_EQ(r.error.rfind(file.path + ":", 0), 0u) << r.error;
    EXPECT_NE(r.error.find(c.expected), std::string::npos) << r.error;
  }
}

}  // namespace
}  // namespace aca
