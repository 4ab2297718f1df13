// `aca perceive` end to end: the real backend on fakenect (the command re-executes itself with
// the fakenect library), perception, the JSON. Bad input must give exit status 2 and a reason.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/command_output.hpp"
#include "tests/support/paths.hpp"

namespace aca {
namespace {

namespace fs = std::filesystem;

using CommandRun = test::CommandOutput;

CommandRun run(const std::string& arguments) {
  return test::run_with_output("timeout 60 " + test::aca_binary() + " perceive " + arguments);
}

int count(const std::string& text, const std::string& needle) {
  int n = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos;
       at = text.find(needle, at + 1)) {
    ++n;
  }
  return n;
}

TEST(PerceiveCommand, ShortEmptyRecordingGivesOneJsonRecordPerFrame) {
  const fs::path dir = fs::temp_directory_path() / ("aca_perceive_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::vector<std::uint16_t> raw(640 * 480, 700);  // a wall at ~1.2 m
  std::ofstream index(dir / "INDEX.txt");
  constexpr int kFrames = 34;
  for (int i = 0; i < kFrames; ++i) {
    char name[64];
    std::snprintf(name, sizeof(name), "d-%.6f-%d.pgm", 100.0 + i / 30.0, i);
    std::ofstream file(dir / name, std::ios::binary);
    file << "P5 640 480 65535\n";
    file.write(reinterpret_cast<const char*>(raw.data()), raw.size() * 2);
    index << name << "\n";
  }
  index.close();
  const std::string json = (dir / "out.json").string();
  const CommandRun r = run("--recording " + dir.string() + " --json " + json);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(json);
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  EXPECT_EQ(count(s, "\"index\""), kFrames) << r.output;
  EXPECT_EQ(count(s, "\"learning\": true"), 30);
  EXPECT_EQ(count(s, "\"person_detected\": true"), 0);
  EXPECT_EQ(count(s, "\"nearest_point_m\": null"), kFrames);
  EXPECT_EQ(count(s, "\"people\": 0"), kFrames);
  fs::remove_all(dir);
}

TEST(PerceiveCommand, RecordingThatDoesNotExistIsBadInput) {
  const CommandRun r = run("--recording /nonexistent/recording");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("INDEX.txt:0: (file): cannot open"), std::string::npos) << r.output;
}

TEST(PerceiveCommand, ConfigThatCannotBeReadIsBadInput) {
  const CommandRun r = run("--recording " + test::shared_dir() +
                           "/data/kinect/openiss-walkin --config /nonexistent/cell.toml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("/nonexistent/cell.toml"), std::string::npos) << r.output;
}

TEST(PerceiveCommand, MissingRecordingOptionIsBadInput) {
  const CommandRun r = run("");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--recording is required"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace aca
