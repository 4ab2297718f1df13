// The keys to measure on the real cell: one list in code (platform/config/measured_keys.cpp),
// and config/box.toml marks exactly those keys with `# MEASURE`; on the shipped box.toml every
// one is still at its default, and a measured value is no longer.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <string>

#include "platform/config/config_loader.hpp"
#include "platform/config/measured_keys.hpp"
#include "tests/support/paths.hpp"

namespace aca::config {
namespace {

// "section.key" of every `key = value  # MEASURE...` line of the file.
std::set<std::string> marked_keys(const std::string& path) {
  std::ifstream in(path);
  std::set<std::string> keys;
  std::string section;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("[", 0) == 0) {
      section = line.substr(1, line.find(']') - 1);
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos || line[0] == '#' || line.find("# MEASURE") == std::string::npos)
      continue;
    std::string key = line.substr(0, eq);
    key.erase(key.find_last_not_of(' ') + 1);
    keys.insert(section + "." + key);
  }
  return keys;
}

TEST(MeasuredKeys, BoxTomlMarksExactlyTheList) {
  std::set<std::string> listed;
  for (const MeasuredKey& k : measured_keys()) listed.insert(k.key);
  EXPECT_EQ(marked_keys(test::source_dir() + "/config/box.toml"), listed);
}

TEST(MeasuredKeys, AllAtTheirDefaultInTheShippedBoxToml) {
  const LoadResult box = load_config(test::source_dir() + "/config/box.toml");
  ASSERT_TRUE(box.config.has_value()) << box.error;
  EXPECT_EQ(measured_keys_at_default(*box.config).size(), measured_keys().size());
}

TEST(MeasuredKeys, AMeasuredValueIsNoLongerAtItsDefault) {
  const LoadResult r = load_config_text(
      "[drives.joints]\ndirection = [1, -1, 1, 1, 1, 1]\n"
      "[camera.mount]\nrpy_deg = [0.0, 21.5, -142.6894]\n"
      "[inputs]\ncan_id = 0x1A1\n",
      "t.toml");
  ASSERT_TRUE(r.config.has_value()) << r.error;
  std::set<std::string> left;
  for (const MeasuredKey* k : measured_keys_at_default(*r.config)) left.insert(k->key);
  EXPECT_EQ(left.count("drives.joints.direction"), 0u);
  EXPECT_EQ(left.count("camera.mount.rpy_deg"), 0u);
  EXPECT_EQ(left.count("inputs.can_id"), 0u);
  EXPECT_EQ(left.count("drives.joints.offset_rad"), 1u);
  EXPECT_EQ(left.size(), measured_keys().size() - 3);
}

}  // namespace
}  // namespace aca::config
