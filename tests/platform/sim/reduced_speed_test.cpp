// Reduced speed (ISO 10218-1: at most 0.25 m/s at the tool) in the simulated cell: the TCP's
// measured speed (the flange at the drives' measured joints, cycle to cycle) stays under the
// limit through the paper's approach and avoidance, while full speed exceeds it on the same
// scenario (so the measurement can fail).
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "platform/config/config_loader.hpp"
#include "platform/sim/sim_runner.hpp"
#include "tests/support/paths.hpp"

namespace aca {
namespace {

struct SpeedFigures {
  double max_tcp_speed_mps = 0.0;
  double run_time_s = 0.0;  // time in RUN
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) fields.push_back(field);
  return fields;
}

// The flange's speed between consecutive cycles both in RUN, from the telemetry.
SpeedFigures speeds_from(const std::string& csv_path) {
  std::ifstream in(csv_path);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split(line);
  auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    ADD_FAILURE() << "no column " << name;
    return std::size_t{0};
  };
  const std::size_t t = column("t_s"), state = column("state"), x = column("ee_x_m");
  SpeedFigures f;
  std::vector<std::string> last;
  while (std::getline(in, line)) {
    const std::vector<std::string> row = split(line);
    if (!last.empty() && row[state] == "RUN" && last[state] == "RUN") {
      const double dt = std::stod(row[t]) - std::stod(last[t]);
      double d2 = 0.0;
      for (std::size_t k = 0; k < 3; ++k) {
        const double d = std::stod(row[x + k]) - std::stod(last[x + k]);
        d2 += d * d;
      }
      f.max_tcp_speed_mps = std::max(f.max_tcp_speed_mps, std::sqrt(d2) / dt);
      f.run_time_s += dt;
    }
    last = row;
  }
  return f;
}

SpeedFigures run_paper(bool reduced) {
  auto config = config::load_config(test::source_dir() + "/config/sim.toml");
  EXPECT_TRUE(config.config.has_value());
  config.config->operator_ui.reduced_speed_at_start = reduced;
  sim::ScenarioLoad s = sim::load_scenario(test::source_dir() + "/scenarios/paper.toml");
  EXPECT_TRUE(s.ok) << s.error;
  s.scenario.duration_s = 10.0;  // the approach, the avoidance and the retreat
  sim::SimOutputs outputs;
  outputs.empty_cell_reference = false;
  outputs.telemetry_csv = ::testing::TempDir() + "reduced_speed_" + std::to_string(getpid()) +
                          (reduced ? "_on.csv" : "_off.csv");
  const sim::SimRun run = sim::run_scenario(*config.config, s.scenario, outputs);
  EXPECT_TRUE(run.ok) << run.error;
  const SpeedFigures f = speeds_from(outputs.telemetry_csv);
  std::remove(outputs.telemetry_csv.c_str());
  return f;
}

TEST(ReducedSpeed, TheMeasuredTcpSpeedStaysUnder250MmPerSecond) {
  const SpeedFigures reduced = run_paper(true);
  EXPECT_GT(reduced.run_time_s, 8.0);         // it did run
  EXPECT_GT(reduced.max_tcp_speed_mps, 0.1);  // and moved
  EXPECT_LE(reduced.max_tcp_speed_mps, kIsoReducedSpeedMps);
  const SpeedFigures full = run_paper(false);
  EXPECT_GT(full.max_tcp_speed_mps, kIsoReducedSpeedMps);
  std::printf("max TCP speed: reduced %.3f m/s, full %.3f m/s\n", reduced.max_tcp_speed_mps,
              full.max_tcp_speed_mps);
}

}  // namespace
}  // namespace aca
