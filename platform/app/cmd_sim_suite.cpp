// aca sim --suite N --seed S [--shard I/M] [--jobs J]: N randomised scenarios (or one shard of
// them), each in its own worker process, J at a time; a line per finished run with the time
// left, and the aggregate: the report's Table 2 and safety fields summed (minima for the
// separations) over the suite, plus how many runs the arm itself closed in within D_HR_min and
// how many ended in a following error without an injected fault (issue 6's property).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>

#include "platform/app/commands.hpp"
#include "platform/sim/scenario_suite.hpp"
#include "platform/sim/sim_runner.hpp"
#include "platform/suite/worker_pool.hpp"

namespace aca::app {
namespace {

using Clock = std::chrono::steady_clock;

const char* camera_name(sim::SimCamera camera) {
  switch (camera) {
    case sim::SimCamera::kSkeleton:
      return "skeleton";
    case sim::SimCamera::kDepth:
      return "depth";
    case sim::SimCamera::kFromConfig:
      break;
  }
  return "config";
}

sim::Scenario suite_scenario(const Config& config, const SuiteRequest& request, std::uint64_t k) {
  sim::Scenario scenario = sim::random_scenario(config, request.seed, static_cast<int>(k));
  if (request.camera != sim::SimCamera::kFromConfig) scenario.sensor.camera = request.camera;
  return scenario;
}

// The empty cells of the suite's fault-free runs, one per duration, run once in this process
// before the workers fork: random_scenario varies a run's people, seed and faults, and an empty
// cell has no people and one seed (sim::empty_cell), so fault-free runs of one duration share
// it. Runs with a fault run their own. A third to a half of a suite's work was these references.
using EmptyCellMemo = std::map<double, double>;  // duration (s) -> progress (m)

bool memoise_empty_cells(const Config& config, const SuiteRequest& request,
                         const std::vector<std::uint64_t>& tasks, EmptyCellMemo& memo,
                         std::string& error) {
  for (const std::uint64_t k : tasks) {
    const sim::Scenario scenario = suite_scenario(config, request, k);
    if (!scenario.faults.empty() || memo.count(scenario.duration_s) != 0) continue;
    const double progress = sim::run_empty_cell(config, sim::empty_cell(scenario), error);
    if (progress < 0.0) return false;
    memo[scenario.duration_s] = progress;
  }
  return true;
}

// One run, in its worker: the record as JSON, or {"index": k, "error": ...}.
std::string run_one(const Config& config, const SuiteRequest& request, const EmptyCellMemo& memo,
                    std::uint64_t k) {
  const sim::Scenario scenario = suite_scenario(config, request, k);
  sim::SimOutputs outputs;
  if (request.only >= 0) outputs.telemetry_csv = request.telemetry_csv;
  const auto reference = memo.find(scenario.duration_s);
  if (scenario.faults.empty() && reference != memo.end()) {
    outputs.empty_cell_progress_m = reference->second;
  }
  const sim::SimRun run = sim::run_scenario(config, scenario, outputs);
  report::JsonWriter json;
  if (!run.ok) {
    json.begin_object()
        .integer("index", static_cast<std::int64_t>(k))
        .text("error", scenario.name + ": " + run.error)
        .end_object();
  } else {
    suite::write_record(json,
                        suite::make_record(static_cast<std::int64_t>(k), scenario, run.report));
  }
  return json.str();
}

// A line per finished run, led by how many are done and the time left; on a terminal the lines
// scroll above a progress bar instead. A run alone (--only) prints its line bare.
class Progress {
 public:
  Progress(std::size_t total, bool bare)
      : total_(total), bare_(bare), tty_(::isatty(STDOUT_FILENO) == 1), start_(Clock::now()) {}

  void finished(const suite::SuiteRunRecord& record) {
    ++done_;
    const std::string line = suite::run_line(record);
    if (bare_) {
      std::printf("%s\n", line.c_str());
    } else if (tty_) {
      std::printf("\r\033[K%s\n%s", line.c_str(), bar().c_str());
    } else {
      std::printf("[%*zu/%zu %s] %s\n", width(), done_, total_, time_left().c_str(), line.c_str());
    }
    std::fflush(stdout);
  }

  void close() const {
    if (tty_ && !bare_) std::printf("\r\033[K");
  }

 private:
  int width() const { return static_cast<int>(std::to_string(total_).size()); }

  std::string time_left() const {
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const double left = elapsed / static_cast<double>(done_) * static_cast<double>(total_ - done_);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f s left", left);
    return buf;
  }

  std::string bar() const {
    constexpr int kWidth = 40;
    const int filled = static_cast<int>(kWidth * done_ / std::max<std::size_t>(total_, 1));
    return "[" + std::string(static_cast<std::size_t>(filled), '#') +
           std::string(static_cast<std::size_t>(kWidth - filled), '.') + "] " +
           std::to_string(done_) + "/" + std::to_string(total_) + ", " + time_left();
  }

  std::size_t total_;
  std::size_t done_ = 0;
  bool bare_;
  bool tty_;
  Clock::time_point start_;
};

std::vector<std::uint64_t> runs_to_do(const SuiteRequest& request) {
  std::vector<std::uint64_t> tasks;
  for (std::uint64_t k = 0; k < request.count; ++k) {
    const bool wanted =
        request.only >= 0 ? k == static_cast<std::uint64_t>(request.only) : request.shard.holds(k);
    if (wanted) tasks.push_back(k);
  }
  return tasks;
}

}  // namespace

int run_suite(const Config& config, const SuiteRequest& request) {
  suite::SuiteReport report;
  report.suite = suite::SuiteIdentity{request.count, request.seed,
                                      config.strategy == Strategy::kFlacco ? "flacco" : "expert",
                                      camera_name(request.camera), request.config_path};
  report.shard = request.shard;
  report.timing.jobs = request.jobs;
  const std::vector<std::uint64_t> tasks = runs_to_do(request);
  Progress progress(tasks.size(), request.only >= 0);
  std::string run_error;
  const auto start = Clock::now();
  EmptyCellMemo memo;
  if (!memoise_empty_cells(config, request, tasks, memo, run_error)) {
    std::fprintf(stderr, "aca sim: the suite's empty cell: %s\n", run_error.c_str());
    return 1;
  }
  const suite::PoolOutcome pool = suite::run_in_workers(
      tasks, request.jobs, [&](std::uint64_t k) { return run_one(config, request, memo, k); },
      [&](std::uint64_t k, const std::string& text) {
        const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
        suite::SuiteRunRecord record;
        std::string error;
        if (j.is_object() && j.contains("error")) {
          error = j["error"].is_string() ? j["error"].get<std::string>() : "failed";
        } else if (!suite::read_record(j, &record, &error)) {
          error = "run " + std::to_string(k) + ": worker's record: " + error;
        }
        if (!error.empty()) {
          if (run_error.empty()) run_error = error;
          return;
        }
        progress.finished(record);
        report.runs.push_back(record);
      });
  progress.close();
  report.timing.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  if (!pool.ok || !run_error.empty()) {
    std::fprintf(stderr, "aca sim: %s\n", pool.ok ? run_error.c_str() : pool.error.c_str());
    return 1;
  }
  std::sort(report.runs.begin(), report.runs.end(),
            [](const auto& a, const auto& b) { return a.index < b.index; });
  suite::print_suite_summary(stdout, report);
  std::string error;
  if (!request.report_path.empty() &&
      !suite::write_suite_report(request.report_path, report, &error)) {
    std::fprintf(stderr, "aca sim: %s\n", error.c_str());
    return 1;
  }
  return 0;
}

}  // namespace aca::app
