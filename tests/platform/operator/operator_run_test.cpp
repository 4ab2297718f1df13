// The operator interface of a real `aca run` child on simulated backends, with a person in the
// cell who walks to and fro: /status.json's fields, the status page in headless Chromium (a
// screenshot and the rendered text), and `aca ctl` stopping, resuming and slowing the arm. One
// child serves the whole suite (booting one costs ~1 s); the tests run in order: page first, then
// commands.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "tests/platform/operator/raw_client.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/command_output.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/temp_file.hpp"

namespace aca {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr double kRunSeconds = 120.0;  // far longer than the suite; ended by SIGTERM

// A person who walks to and fro in the Kinect's view 0.9 m and more from the arm for the whole
// run: tracked, never in the arm's way, so the run stays in RUN however long a loaded host takes
// to get through the suite (the paper's scenario ends at 24 s with a stop, and its person walks
// into the arm's way; which of them the commands met depended on the host's load).
std::string far_walker_scenario() {
  std::string text = "name = \"operator-far-walker\"\nduration_s = " + std::to_string(kRunSeconds) +
                     "\nseed = 1\n[[human]]\nkind = \"scripted\"\n"
                     "start_base_m = [0.4, -1.5]\nenter_s = 0.5\n";
  for (int leg = 0; leg < 40; ++leg) {
    text += std::string("  [[human.waypoint]]\n  to_base_m = ") +
            (leg % 2 == 0 ? "[-0.2, -1.7]" : "[0.4, -1.5]") +
            "\n  speed_mps = 0.3\n  pause_s = 1.0\n";
  }
  return text;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The sanitizer build's loop takes ~25 ms a cycle (measured), six periods: a real-time run's
// figures (cycle counts, compute times, RUN reached in time) are release-only. The servers'
// own tests above and below run under the sanitizers.
#if ACA_SANITIZE
constexpr bool kRealTimeRun = false;
#else
constexpr bool kRealTimeRun = true;
#endif

class OperatorRun : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!kRealTimeRun) GTEST_SKIP() << "a real-time aca run: release build only";
  }
  static void SetUpTestSuite() {
    if (!kRealTimeRun) return;
    port_ = test::free_tcp_port();
    socket_ =
        (fs::temp_directory_path() / ("aca_op_" + std::to_string(getpid()) + ".sock")).string();
    // A loaded host (ctest -j2 beside other builds) once kept the paced cell's skeleton stream
    // silent for 0.5 s (camera_stalled); these tests are about the interface, not that timing.
    std::string config = read_file(test::source_dir() + "/config/sim.toml");
    const std::string stall = "stall_timeout_s = 0.5";
    ASSERT_NE(config.find(stall), std::string::npos);
    config.replace(config.find(stall), stall.size(), "stall_timeout_s = 5.0");
    config += "\n[operator]\nsocket_path = \"" + socket_ +
              "\"\nstatus_port = " + std::to_string(port_) + "\n";
    const std::string config_path = test::write_temp_file("operator_run.toml", config);
    child_ = new test::ChildProcess(
        test::aca_binary() + " run --no-rt --config " + config_path + " --scenario " +
        test::write_temp_file("operator_far_walker.toml", far_walker_scenario()) + " --duration " +
        std::to_string(kRunSeconds));
  }
  static void TearDownTestSuite() {
    delete child_;
    child_ = nullptr;
  }

  // The newest /status.json, or null when the child does not answer or has published no
  // snapshot yet ({} before its loop's first cycle: a slow boot, e.g. under the sanitizers).
  static json status() {
    const test::RawReply r = test::http_get(port_, "/status.json");
    if (r.text.rfind("HTTP/1.1 200 ", 0) != 0) return json();
    json s = json::parse(test::http_body(r.text), nullptr, false);
    return s.is_object() && s.contains("state") ? s : json();
  }
  // Polls the status until pred holds (true) or timeout_s passes (false).
  static bool wait_for(const std::function<bool(const json&)>& pred, double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      const json s = status();
      if (s.is_object() && pred(s)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
  }
  static bool in_state(const std::string& state, double timeout_s) {
    return wait_for([&](const json& s) { return s["state"] == state; }, timeout_s);
  }
  static test::CommandOutput ctl(const std::string& command) {
    return test::run_with_output("timeout 10 " + test::aca_binary() + " ctl --socket " + socket_ +
                                 " " + command);
  }

  static inline std::uint16_t port_ = 0;
  static inline std::string socket_;
  static inline test::ChildProcess* child_ = nullptr;
};

TEST_F(OperatorRun, StatusJsonHasTheFieldsAndLiveFigures) {
  ASSERT_TRUE(in_state("RUN", 10.0)) << status().dump();
  const json s = status();
  for (const char* key : {"state", "stop_reason", "separation_m", "people", "drives",
                          "cycle_compute_us", "tcp_speed_mps", "reduced_speed"}) {
    EXPECT_TRUE(s.contains(key)) << key << " in " << s.dump();
  }
  EXPECT_TRUE(s["stop_reason"].is_null());
  ASSERT_EQ(s["drives"].size(), 6u);
  for (const json& d : s["drives"]) EXPECT_EQ(d["state"], "operation enabled") << s.dump();
  EXPECT_GT(s["cycle_compute_us"].get<double>(), 0.0);
  EXPECT_LT(s["cycle_compute_us"].get<double>(), 4000.0);
  // The snapshot is live: the cycle count moves on.
  const auto cycle = s["cycle"].get<std::uint64_t>();
  EXPECT_TRUE(
      wait_for([&](const json& t) { return t["cycle"].get<std::uint64_t>() > cycle; }, 1.0));
  // The person walks in: the controller sees and tracks him.
  EXPECT_TRUE(wait_for(
      [](const json& t) { return t["people"].get<int>() >= 1 && t["separation_m"].is_number(); },
      6.0))
      << status().dump();
}

bool has_chromium() {
  return test::run_with_output("command -v chromium").exit_code == 0;
}

// Headless Chromium renders the page for a few seconds of polling; the DOM it dumps shows the
// live figures, and the screenshot is kept in the build folder for a look.
TEST_F(OperatorRun, TheStatusPageRendersInHeadlessChromium) {
  if (!has_chromium()) GTEST_SKIP() << "chromium is not installed (tools/install_deps.sh)";
  ASSERT_TRUE(in_state("RUN", 10.0)) << status().dump();
  // Five seconds of the walk in the page's history, for the plot.
  ASSERT_TRUE(wait_for([](const json& s) { return s["time_s"] >= 0 && s["cycle"] >= 1250; }, 8.0));
  const json history =
      json::parse(test::http_body(test::http_get(port_, "/history.json").text), nullptr, false);
  ASSERT_TRUE(history.is_array());
  EXPECT_GE(history.size(), 20u);  // 5 Hz
  EXPECT_TRUE(history.back().contains("separation_m"));
  const std::string url = "http://127.0.0.1:" + std::to_string(port_) + "/";
  const std::string flags =
      "timeout 20 chromium --headless --no-sandbox --disable-gpu --disable-dev-shm-usage "
      "--no-first-run --user-data-dir=" +
      (fs::temp_directory_path() / ("aca_chromium_" + std::to_string(getpid()))).string() +
      " --virtual-time-budget=3000 ";
  const test::CommandOutput dom = test::run_with_output(flags + "--dump-dom " + url);
  ASSERT_EQ(dom.exit_code, 0) << dom.output;
  EXPECT_NE(dom.output.find("ACA controller"), std::string::npos);
  // The state badge (which state depends on where the shared run is on a loaded host).
  EXPECT_NE(dom.output.find("class=\"state "), std::string::npos) << dom.output;
  EXPECT_NE(dom.output.find("<td>J6</td>"), std::string::npos) << dom.output;  // the drive rows
  EXPECT_NE(dom.output.find("<canvas"), std::string::npos);
  EXPECT_NE(dom.output.find("<span id=\"err\"></span>"), std::string::npos);  // every poll answered
  const std::string png = test::binary_dir() + "/status_page.png";
  fs::remove(png);
  const test::CommandOutput shot = test::run_with_output(
      flags + "--window-size=800,720 --hide-scrollbars --screenshot=" + png + " " + url);
  ASSERT_EQ(shot.exit_code, 0) << shot.output;
  ASSERT_TRUE(fs::exists(png)) << shot.output;
  // A rendered page, not a blank one: a PNG of some size.
  EXPECT_EQ(read_file(png).substr(1, 3), "PNG");
  EXPECT_GT(fs::file_size(png), 10000u);
}

TEST_F(OperatorRun, CtlStopsResumesAndSlowsTheArm) {
  ASSERT_TRUE(in_state("RUN", 10.0)) << status().dump();
  struct stat st {};
  ASSERT_EQ(stat(socket_.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0660u);

  test::CommandOutput r = ctl("stop");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, "ok stop\n");
  ASSERT_TRUE(in_state("SAFE_STOP", 2.0));
  EXPECT_EQ(status()["stop_reason"], "stop_commanded");
  r = ctl("status");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(json::parse(r.output, nullptr, false)["state"], "SAFE_STOP") << r.output;

  EXPECT_EQ(ctl("resume").exit_code, 0);
  EXPECT_TRUE(in_state("RUN", 2.0));
  EXPECT_EQ(ctl("reduced-speed on").exit_code, 0);
  EXPECT_TRUE(wait_for([](const json& s) { return s["reduced_speed"] == true; }, 2.0));
  EXPECT_DOUBLE_EQ(status()["speed_limit_mps"].get<double>(), 0.25);
  EXPECT_EQ(ctl("reduced-speed off").exit_code, 0);
  EXPECT_TRUE(wait_for([](const json& s) { return s["reduced_speed"] == false; }, 2.0));

  // Bad usage: exit 2 with the usage, nothing sent.
  r = ctl("launch");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown command 'launch'"), std::string::npos) << r.output;
  r = test::run_with_output(test::aca_binary() + " ctl --socket /nonexistent/aca.sock status");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("is `aca run` running?"), std::string::npos) << r.output;
}

// SIGTERM ends the run; the socket file goes with it.
TEST_F(OperatorRun, TheSocketIsRemovedWhenTheRunEnds) {
  delete child_;
  child_ = nullptr;
  EXPECT_FALSE(fs::exists(socket_));
}

}  // namespace
}  // namespace aca
