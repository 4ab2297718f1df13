#include "platform/config/config_loader.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "firmware/drives/bus_load.hpp"
#include "tests/support/bad_input_cases.hpp"
#include "tests/support/paths.hpp"

namespace aca {
namespace {

TEST(ConfigLoader, ShippedConfigsAreValid) {
  for (const char* name : {"/config/sim.toml", "/config/box.toml"}) {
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
}

TEST(ConfigLoader, MissingFileIsAnError) {
  const auto result = config::load_config("/nonexistent/aca.toml");
  EXPECT_FALSE(result.config.has_value());
  EXPECT_NE(result.error.find("/nonexistent/aca.toml"), std::string::npos);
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
