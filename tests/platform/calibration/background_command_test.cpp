// `aca calibrate --background` on the real recordings: it stores a background only from a
// recording of the empty cell, and refuses one in which people stand from the first frame.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "tests/support/command_output.hpp"
#include "tests/support/paths.hpp"

namespace aca {
namespace {

test::CommandOutput calibrate_background(const std::string& recording, const std::string& out) {
  return test::run_with_output("timeout 120 " + test::aca_binary() +
                               " calibrate --background --recording " + test::shared_dir() +
                               "/data/kinect/" + recording + " --out " + out);
}

// openiss-twopeople has no empty frame: both people are in view throughout (its labels.txt).
// Learning keeps them out of the background, sees them afterwards, and so nothing is stored.
TEST(CalibrateBackgroundCommand, RecordingWithPeopleFromTheFirstFrameIsNotStored) {
  const std::string out = std::filesystem::temp_directory_path() /
                          ("aca_bg_twopeople_" + std::to_string(getpid()) + ".bin");
  const test::CommandOutput r = calibrate_background("openiss-twopeople", out);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("not stored"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("a person in 270"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace aca
