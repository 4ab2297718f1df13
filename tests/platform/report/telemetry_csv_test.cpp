// The box's telemetry file is size-capped: it rotates FILE -> FILE.1 -> ... and never keeps more
// than `keep` old files, each a CSV with its own header.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "platform/report/telemetry_csv.hpp"

namespace aca::report {
namespace {

namespace fs = std::filesystem;

std::string first_line(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

class TelemetryRotation : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("aca_telemetry_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(TelemetryRotation, RotatesAtTheCapAndKeepsAtMostKeepFiles) {
  const fs::path path = dir_ / "telemetry.csv";
  TelemetryCsvWriter csv;
  constexpr std::uint64_t kCap = 16 * 1024;
  ASSERT_TRUE(csv.open(path.string(), kCap, 3));
  TelemetryRecord r{};
  for (std::uint64_t cycle = 0; cycle < 2000; ++cycle) {
    r.cycle = cycle;
    csv.write(r);
  }
  csv.close();
  EXPECT_GE(csv.rotations(), 4);  // enough to drop the oldest
  const std::string header = first_line(dir_ / "telemetry.csv.3");
  EXPECT_EQ(header.rfind("cycle,t_s,", 0), 0u) << header;
  for (const char* name :
       {"telemetry.csv", "telemetry.csv.1", "telemetry.csv.2", "telemetry.csv.3"}) {
    ASSERT_TRUE(fs::exists(dir_ / name)) << name;
    EXPECT_EQ(first_line(dir_ / name), header) << name;
    // A file is closed at the first line past the cap: never more than a line over it.
    EXPECT_LE(fs::file_size(dir_ / name), kCap + 1024) << name;
  }
  EXPECT_FALSE(fs::exists(dir_ / "telemetry.csv.4"));
  // The newest records are in the current file, the older ones in .1.
  std::ifstream current(path);
  std::string line, last;
  while (std::getline(current, line)) last = line;
  EXPECT_EQ(last.rfind("1999,", 0), 0u) << last;
}

TEST_F(TelemetryRotation, UnlimitedNeverRotates) {
  const fs::path path = dir_ / "sim.csv";
  TelemetryCsvWriter csv;
  ASSERT_TRUE(csv.open(path.string()));
  TelemetryRecord r{};
  for (int i = 0; i < 500; ++i) csv.write(r);
  csv.close();
  EXPECT_EQ(csv.rotations(), 0);
  EXPECT_FALSE(fs::exists(dir_ / "sim.csv.1"));
}

TEST_F(TelemetryRotation, AFolderThatDoesNotExistIsAnError) {
  TelemetryCsvWriter csv;
  EXPECT_FALSE(csv.open((dir_ / "missing" / "t.csv").string(), 1024, 2));
  EXPECT_FALSE(csv.is_open());
}

}  // namespace
}  // namespace aca::report
