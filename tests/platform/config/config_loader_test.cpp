#include "platform/config/config_loader.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "firmware/drives/bus_load.hpp"
#include "tests/support/bad_input_cases.hpp"
#include "tests/support/paths.hpp"

namespace aca {
namespace {

TEST(ConfigLoader, ShippedConfigsAreValid) {
  for (const char* name :
       {"/config/sim.toml", "/config/box.toml", "/config/fakenect_walkin.toml"}) {
    const auto result = config::load_config(test::source_dir() + name);
    EXPECT_TRUE(result.config.has_value()) << result.error;
  }
}

TEST(ConfigLoader, ReadsValuesIntoTheStruct) {
  const auto result = config::load_config(test::source_dir() + "/config/sim.toml");
  ASSERT_TRUE(result.config.has_value()) << result.error;
  const Config& c = *result.config;
  EXPECT_EQ(c.loop.period_ns, 4 * kNsPerMs);
  EXPECT_EQ(c.loop.overrun_stop_cycles, 0);
  EXPECT_EQ(c.camera.backend, CameraBackend::kSimSkeleton);
  EXPECT_NEAR(c.camera.mount.pitch_rad, 20.7 * M_PI / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.safety.v_h_danger_mps, 0.2);
  EXPECT_DOUBLE_EQ(c.safety.v_r_max_mps, 2.0);
  EXPECT_DOUBLE_EQ(c.safety.d_hr_min_m, 0.2);
  EXPECT_DOUBLE_EQ(c.camera.perception_latency_s, 0.003);  // absent: the default
}

// [safety.*] and [planning.*] tuning keys land in the structs the avoidance module is configured
// with; absent keys keep their defaults.
TEST(ConfigLoader, ReadsTheAvoidanceTuning) {
  const std::string path = testing::TempDir() + "/aca_avoidance_tuning.toml";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(
        "[safety.rules]\nmin_dwell_s = 0.7\n[safety.separation]\nvelocity_sigma_k = "
        "2.5\n[loop]\nperiod_ms = 5.0\n[drives.joints]\nquick_stop_decel_radps2 = [5, 6, 7, 8, 9, "
        "10]\n[safety.speed_filter]\ntime_constant_s = 0.25\n[planning]\nstrategy = "
        "\"flacco\"\non_path_tolerance_m = 0.02\n[planning.apf]\nprojection_sweeps = 9\n"
        "[planning.flacco]\nrho_m = 0.5\n",
        f);
    std::fclose(f);
  }
  const auto result = config::load_config(path);
  ASSERT_TRUE(result.config.has_value()) << result.error;
  const Config& c = *result.config;
  EXPECT_DOUBLE_EQ(c.rules.min_dwell_s, 0.7);
  EXPECT_DOUBLE_EQ(c.separation.velocity_sigma_k, 2.5);
  EXPECT_DOUBLE_EQ(c.speed_filter.time_constant_s, 0.25);
  EXPECT_EQ(c.strategy, Strategy::kFlacco);
  EXPECT_DOUBLE_EQ(c.planning.on_path_tolerance_m, 0.02);
  EXPECT_EQ(c.planning.apf.projection_sweeps, 9);
  EXPECT_DOUBLE_EQ(c.planning.flacco.rho_m, 0.5);
  EXPECT_DOUBLE_EQ(c.planning.apf.d_obs_m, ApfConfig{}.d_obs_m);  // absent: the default
  const SafetyConfig s = safety_config(c);
  EXPECT_DOUBLE_EQ(s.rules.min_dwell_s, 0.7);
  EXPECT_DOUBLE_EQ(s.params.d_hr_min_m, c.safety.d_hr_min_m);
  // Derived, not keys: the guard's cycle from the loop period, T_s's deceleration from the
  // drives' quick stop, the dropout gap from the tracker's.
  EXPECT_DOUBLE_EQ(s.separation.cycle_s, 0.005);
  EXPECT_DOUBLE_EQ(s.separation.stop_decel_radps2(0), 5.0);
  EXPECT_DOUBLE_EQ(s.separation.stop_decel_radps2(5), 10.0);
  EXPECT_DOUBLE_EQ(s.separation.dropout_gap_s, c.tracking.dropout_gap_s);
  std::remove(path.c_str());
}

TEST(ConfigLoader, MissingFileIsAnError) {
  const auto result = config::load_config("/nonexistent/aca.toml");
  EXPECT_FALSE(result.config.has_value());
  EXPECT_NE(result.error.find("/nonexistent/aca.toml"), std::string::npos);
}

// A test bench may pair real drives with a simulated camera, when the config says so; the
// lifecycle keys reach the drive config.
TEST(ConfigLoader, BenchAcceptsRealDrivesWithASimulatedCamera) {
  const auto result = config::load_config_text(
      "[camera]\nbackend = \"sim_skeleton\"\n[drives]\nbench = true\nquick_stop_option = 2\n"
      "[drives.identity]\nvendor_id = 0x1234\nproduct_code = 7\n[drives.bus]\n"
      "backend = \"socketcan\"\nmaster_node_id = 100\nmaster_heartbeat_period_s = 0.02\n"
      "master_heartbeat_timeout_s = 0.1\n",
      "bench.toml");
  ASSERT_TRUE(result.config.has_value()) << result.error;
  const DriveConfig& d = result.config->drives;
  EXPECT_TRUE(d.bench);
  EXPECT_EQ(d.quick_stop_option, 2);
  EXPECT_EQ(d.identity.vendor_id, 0x1234u);
  EXPECT_EQ(d.identity.product_code, 7u);
  EXPECT_EQ(d.bus.master_node_id, 100);
  EXPECT_DOUBLE_EQ(d.bus.master_heartbeat_period_s, 0.02);
  EXPECT_DOUBLE_EQ(d.bus.master_heartbeat_timeout_s, 0.1);
}

// Every malformed example is rejected with its one expected FILE:LINE: KEY: message.
TEST(ConfigLoader, RejectsEachMalformedExampleAtTheRightLine) {
  const auto cases = test::bad_input_cases("bad_configs");
  ASSERT_GE(cases.size(), 10u);
  for (const auto& c : cases) {
    const auto result = config::load_config(c.path);
    EXPECT_FALSE(result.config.has_value()) << c.path;
    EXPECT_EQ(result.error.rfind(c.expected_prefix, 0), 0u)
        << "got: " << result.error << "\nwant prefix: " << c.expected_prefix;
    EXPECT_NE(result.error.find(c.expected_text), std::string::npos)
        << "got: " << result.error << "\nwant text: " << c.expected_text;
  }
}

TEST(CheckConfigCommand, ExitsTwoWithOneLineOnEachMalformedExample) {
  for (const auto& c : test::bad_input_cases("bad_configs")) {
    std::string err;
    EXPECT_EQ(test::run_command(test::aca_binary() + " check-config " + c.path, &err), 2) << c.path;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_EQ(err.rfind(c.expected_prefix, 0), 0u) << err;
  }
  EXPECT_EQ(
      test::run_command(
          test::aca_binary() + " check-config " + test::source_dir() + "/config/sim.toml", nullptr),
      0);
}

TEST(BusLoad, DefaultPeriodFitsAndOneKilohertzDoesNot) {
  CanBusConfig bus;
  EXPECT_LT(cyclic_bus_load(bus, 4 * kNsPerMs), 0.70);
  EXPECT_GT(cyclic_bus_load(bus, 1 * kNsPerMs), 1.0);  // the brief: 1 kHz needs > 1 Mbit/s
  // SYNC + 6 x (RPDO + TPDO) per 4 ms + 6 heartbeats (1 data byte) per 0.1 s, 1 Mbit/s.
  const double per_cycle =
      can_frame_bits_worst_case(0) +
      6 * (can_frame_bits_worst_case(kRpdoBytes) + can_frame_bits_worst_case(kTpdoBytes));
  EXPECT_NEAR(cyclic_bus_load(bus, 4 * kNsPerMs), (per_cycle / 0.004 + 6 * 65 / 0.1) / 1e6, 1e-12);
  EXPECT_EQ(can_frame_bits_worst_case(8), 135);  // 8-byte standard frame, worst-case stuffing
}

}  // namespace
}  // namespace aca

namespace aca {
namespace {

// The guard's reaction time counts the loop's own period: an 8 ms loop gives an 8 ms T_r term.
TEST(ConfigLoader, SeparationCycleIsTheLoopPeriod) {
  const std::string path = testing::TempDir() + "/aca_period.toml";
  std::FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("[loop]\nperiod_ms = 8\n", f);
  std::fclose(f);
  const auto result = config::load_config(path);
  ASSERT_TRUE(result.config.has_value()) << result.error;
  EXPECT_DOUBLE_EQ(safety_config(*result.config).separation.cycle_s, 0.008);
}

// docs/config.md is generated from the readers (make config-doc); a reader change without the
// regenerated document fails here.
TEST(ParameterCatalog, DocsConfigMdIsCurrent) {
  std::ifstream in(test::source_dir() + "/docs/config.md");
  ASSERT_TRUE(in) << "docs/config.md is missing: run make config-doc";
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), config::config_markdown(config::describe_config()))
      << "docs/config.md is stale: run make config-doc";
}

// Every key has a meaning, and every key's default is inside its own range (the catalog is read
// from the same calls that validate a file, so a default outside the range is a reader bug).
TEST(ParameterCatalog, EveryKeyIsDocumentedOnce) {
  const config::ParameterCatalog catalog = config::describe_config();
  ASSERT_GE(catalog.size(), 100u);
  std::set<std::string> keys;
  for (const config::ParameterRow& row : catalog) {
    EXPECT_FALSE(row.doc.empty()) << row.key;
    EXPECT_TRUE(keys.insert(row.key).second) << "twice: " << row.key;
  }
  EXPECT_TRUE(keys.count("loop.period_ms"));
  EXPECT_TRUE(keys.count("drives.joint[].gear_ratio") || keys.count("drives.joints.gear_ratio"));
  EXPECT_FALSE(keys.count("safety.separation.cycle_s"));
}

TEST(ParameterCatalog, UnitsFollowTheKeysSuffix) {
  EXPECT_EQ(config::unit_of("period_ms"), "ms");
  EXPECT_EQ(config::unit_of("v_h_danger_mps"), "m/s");
  EXPECT_EQ(config::unit_of("accel_mps2"), "m/s²");
  EXPECT_EQ(config::unit_of("attract_gain_per_s"), "1/s");
  EXPECT_EQ(config::unit_of("d_obs_m"), "m");
  EXPECT_EQ(config::unit_of("alpha"), "");
}

}  // namespace
}  // namespace aca
