// aca sim --suite with worker processes (--jobs), shards (--shard I/M) and aca suite-merge: the
// same suite gives the same report whichever way it is run, and every run in it is bit-identical
// (its telemetry hash) to the same run alone. Only "timing" may differ.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "tests/support/command_output.hpp"
#include "tests/support/paths.hpp"

namespace aca {
namespace {

// The skeleton sensor unless a test says otherwise: the same machinery, twenty times faster than
// the suite's default depth path.
std::string suite_command(const std::string& options) {
  const std::string camera =
      options.find("--camera") == std::string::npos ? "--camera skeleton " : "";
  return test::aca_binary() + " sim --suite 6 --seed 3 --config " + test::source_dir() +
         "/config/sim.toml " + camera + options;
}

std::string out_path(const std::string& name) {
  return test::binary_dir() + "/suite_cmd_" + name + ".json";
}

// Runs the command, expects exit 0, and returns the report it wrote.
nlohmann::json run_for_report(const std::string& command, const std::string& report) {
  std::remove(report.c_str());
  const test::CommandOutput out = test::run_with_output(command);
  EXPECT_EQ(out.exit_code, 0) << command << "\n" << out.output;
  std::ifstream in(report);
  return nlohmann::json::parse(in, nullptr, false);
}

// The report less what depends on the machine: every "timing" object.
nlohmann::json without_timing(nlohmann::json j) {
  if (j.is_object()) {
    j.erase("timing");
    for (auto& [key, value] : j.items()) value = without_timing(value);
  } else if (j.is_array()) {
    for (auto& value : j) value = without_timing(value);
  }
  return j;
}

TEST(SuiteCommand, WorkersShardsAndMergeGiveTheSameReport) {
  const nlohmann::json one_job =
      run_for_report(suite_command("--jobs 1 --report " + out_path("jobs1")), out_path("jobs1"));
  ASSERT_TRUE(one_job.is_object());
  ASSERT_EQ(one_job["runs"].size(), 6u);
  EXPECT_EQ(one_job["camera"], "skeleton");
  EXPECT_NE(one_job["runs"][0]["telemetry_hash"], one_job["runs"][1]["telemetry_hash"]);
  EXPECT_GT(one_job["timing"]["realtime_factor_min"].get<double>(), 0.0);
  EXPECT_GT(one_job["timing"]["runs_per_minute"].get<double>(), 0.0);
  // The split by situation covers every run once, each under its record's situation.
  int split = 0;
  for (const auto& [situation, figures] : one_job["by_situation"].items()) {
    split += figures["runs"].get<int>();
    int runs = 0;
    for (const auto& run : one_job["runs"]) runs += run["situation"] == situation ? 1 : 0;
    EXPECT_EQ(figures["runs"].get<int>(), runs) << situation;
  }
  EXPECT_EQ(split, 6);

  const nlohmann::json two_jobs =
      run_for_report(suite_command("--jobs 2 --report " + out_path("jobs2")), out_path("jobs2"));
  EXPECT_EQ(without_timing(two_jobs), without_timing(one_job));

  std::string merge = test::aca_binary() + " suite-merge";
  for (const char* shard : {"3/3", "1/3", "2/3"}) {  // any order
    const std::string path = out_path(std::string("shard") + shard[0]);
    const nlohmann::json part = run_for_report(
        suite_command("--jobs 2 --shard " + std::string(shard) + " --report " + path), path);
    EXPECT_EQ(part["runs"].size(), 2u) << shard;
    merge += " " + path;
  }
  const nlohmann::json merged =
      run_for_report(merge + " --report " + out_path("merged"), out_path("merged"));
  EXPECT_EQ(without_timing(merged), without_timing(one_job));
}

TEST(SuiteCommand, EveryRunIsBitIdenticalToTheRunAlone) {
  for (const char* camera : {"skeleton", "depth"}) {
    const std::string options = std::string("--camera ") + camera;
    const nlohmann::json suite =
        run_for_report(suite_command(options + " --shard 2/3 --jobs 2 --report " + out_path("bit")),
                       out_path("bit"));
    ASSERT_EQ(suite["runs"].size(), 2u);
    EXPECT_EQ(suite["camera"], camera);
    const nlohmann::json alone = run_for_report(
        suite_command(options + " --only 4 --report " + out_path("alone")), out_path("alone"));
    ASSERT_EQ(alone["runs"].size(), 1u);
    EXPECT_EQ(suite["runs"][1]["index"], 4);
    EXPECT_EQ(alone["runs"][0]["telemetry_hash"], suite["runs"][1]["telemetry_hash"]) << camera;
  }
}

// A suite's run with --strategy is the single run of the same scenario with that strategy
// (docs/avoidance.md: the Flacco suite's unchanged figures were not the suite bypassing the
// strategy or the guard): run K written as a file (--write-scenario) and run alone with aca sim
// --scenario gives the suite's telemetry hash, for both strategies, and the two differ.
TEST(SuiteCommand, AStrategyReachesASuitesRunAsItReachesASingleRun) {
  const std::string file = test::binary_dir() + "/suite_cmd_run4.toml";
  std::remove(file.c_str());
  ASSERT_EQ(test::run_with_output(suite_command("--only 4 --write-scenario " + file)).exit_code, 0);
  std::map<std::string, std::string> hashes;
  for (const char* strategy : {"expert", "flacco"}) {
    const std::string s = std::string(" --strategy ") + strategy;
    const nlohmann::json suite = run_for_report(
        suite_command("--only 4 --report " + out_path("strategy") + s), out_path("strategy"));
    ASSERT_EQ(suite["strategy"], strategy);
    const std::string single = test::binary_dir() + "/suite_cmd_single.json";
    const nlohmann::json alone = run_for_report(test::aca_binary() + " sim --scenario " + file +
                                                    " --camera skeleton --report " + single + s,
                                                single);
    ASSERT_TRUE(alone.is_object());
    // The suite writes its hashes with a 0x, the single run's report without.
    EXPECT_EQ("0x" + alone["telemetry_hash"].get<std::string>(),
              suite["runs"][0]["telemetry_hash"].get<std::string>())
        << strategy;
    hashes[strategy] = suite["runs"][0]["telemetry_hash"].get<std::string>();
  }
  EXPECT_NE(hashes["expert"], hashes["flacco"]);
}

// docs/suites.md: GNU parallel runs the shards, suite-merge joins them.
TEST(SuiteCommand, GnuParallelRoute) {
  const std::string dir = test::binary_dir();
  const std::string command =
      "parallel --will-cite --halt now,fail=1 " +
      suite_command("--jobs 1 --shard {}/3 --report " + dir + "/suite_par_{}.json") +
      " ::: 1 2 3 && " + test::aca_binary() + " suite-merge " + dir + "/suite_par_1.json " + dir +
      "/suite_par_2.json " + dir + "/suite_par_3.json --report " + out_path("parallel");
  const nlohmann::json merged = run_for_report(command, out_path("parallel"));
  const nlohmann::json whole =
      run_for_report(suite_command("--report " + out_path("whole")), out_path("whole"));
  ASSERT_TRUE(merged.is_object());
  EXPECT_EQ(without_timing(merged), without_timing(whole));
}

TEST(SuiteCommand, MergeRefusesWhatIsNotOneWholeSuite) {
  for (const char* shard : {"1/2", "2/2"}) {
    const std::string path = out_path(std::string("half") + shard[0]);
    run_for_report(suite_command("--shard " + std::string(shard) + " --report " + path), path);
  }
  const std::string other_seed = out_path("seed9");
  run_for_report(test::aca_binary() + " sim --suite 6 --seed 9 --shard 2/2 --camera skeleton " +
                     "--config " + test::source_dir() + "/config/sim.toml --report " + other_seed,
                 other_seed);
  const std::string garbage = out_path("garbage");
  std::ofstream(garbage) << "{\"scenarios\": 6, \"runs\": [";
  const std::string merge = test::aca_binary() + " suite-merge ";
  const struct {
    std::string args, message;
  } cases[] = {
      {out_path("half1"), "1 of 2 shards given"},
      {out_path("half1") + " " + out_path("half1"), "1/2 is not a new shard of 2"},
      {out_path("half1") + " " + other_seed, "another suite"},
      {garbage, "not a JSON object"},
      {out_path("missing"), "cannot open"},
      {"", "no shard reports"},
  };
  for (const auto& c : cases) {
    const test::CommandOutput out = test::run_with_output(merge + c.args);
    EXPECT_EQ(out.exit_code, 2) << c.args << "\n" << out.output;
    EXPECT_NE(out.output.find(c.message), std::string::npos) << c.args << "\n" << out.output;
  }
  const test::CommandOutput both =
      test::run_with_output(merge + out_path("half1") + " " + out_path("half2"));
  EXPECT_EQ(both.exit_code, 0) << both.output;
}

TEST(SuiteCommand, BadJobsAndShardsExitTwo) {
  for (const char* options : {"--jobs 0", "--jobs x", "--jobs 100000", "--shard 0/2", "--shard 3/2",
                              "--shard 1", "--shard 1/2x", "--shard 1/2 --only 1"}) {
    const test::CommandOutput out = test::run_with_output(suite_command(options));
    EXPECT_EQ(out.exit_code, 2) << options << "\n" << out.output;
  }
}

}  // namespace
}  // namespace aca
