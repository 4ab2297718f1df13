#include <gtest/gtest.h>

#include <fstream>

#include "platform/config/drive_config_reader.hpp"
#include "tests/support/paths.hpp"

namespace aca::test {
namespace {

struct Read {
  DriveConfig config;
  std::string error;
};

Read read(const std::string& text) {
  const std::string path = binary_dir() + "/drive_config_reader_test.toml";
  std::ofstream(path) << text;
  config::ErrorSink errors(path);
  const toml::table table = config::parse_file(path, errors);
  Read r;
  config::Section root(errors, table, "");
  config::Section drives = root.sub("drives");
  config::read_drive_config(drives, r.config);
  drives.finish();
  root.finish();
  r.error = errors.message();
  return r;
}

TEST(DriveConfigReader, JointsAndTimeouts) {
  const Read r = read(R"([drives]
sdo_timeout_s = 0.02
sdo_retries = 3
transition_timeout_s = 0.5
heartbeat_timeout_s = 0.3
boot_timeout_s = 5.0
following_error_window_rad = 0.02
[drives.bus]
heartbeat_period_s = 0.1
[drives.joints]
gear_ratio = [120, 120, 100, 80, 80, 50]
encoder_counts_per_rev = [131072, 131072, 131072, 65536, 65536, 65536]
direction = [1, -1, 1, 1, -1, 1]
offset_rad = [0, -1.5708, 0, 0, -1.5708, 0]
)");
  ASSERT_EQ(r.error, "");
  EXPECT_EQ(r.config.sdo_retries, 3);
  EXPECT_DOUBLE_EQ(r.config.sdo_timeout_s, 0.02);
  EXPECT_DOUBLE_EQ(r.config.heartbeat_timeout_s, 0.3);
  EXPECT_DOUBLE_EQ(r.config.joints[5].gear_ratio, 50.0);
  EXPECT_EQ(r.config.joints[3].encoder_counts_per_rev, 65536);
  EXPECT_EQ(r.config.joints[1].direction, -1);
  EXPECT_DOUBLE_EQ(r.config.joints[4].offset_rad, -1.5708);
}

TEST(DriveConfigReader, Rejections) {
  EXPECT_NE(read("[drives.joints]\ndirection = [1, 0, 1, 1, 1, 1]\n").error.find("direction"),
            std::string::npos);
  EXPECT_NE(read("[drives.joints]\nencoder_counts_per_rev = [100.5, 64, 64, 64, 64, 64]\n")
                .error.find("must be integers"),
            std::string::npos);
  EXPECT_NE(read("[drives]\nheartbeat_timeout_s = 0.12\n").error.find("1.5 x"), std::string::npos);
  EXPECT_NE(read("[drives.joints]\ngear_ratio = [1000, 1, 1, 1, 1, 1]\n"
                 "encoder_counts_per_rev = [16777216, 16, 16, 16, 16, 16]\n")
                .error.find("2^31"),
            std::string::npos);
  EXPECT_NE(read("[drives]\nsdo_timeout = 0.1\n").error.find("sdo_timeout"), std::string::npos);
}

}  // namespace
}  // namespace aca::test
