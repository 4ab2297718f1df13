#pragma once
// The report of one run of the control loop (sim or box): what the issue trackers and the
// Table 2 comparison read. Built once after the run from the loop's own statistics.
#include <array>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "firmware/control/control_loop.hpp"
#include "platform/report/error_histogram.hpp"
#include "platform/report/json_writer.hpp"

namespace aca::report {

struct LatencySummary {
  std::uint64_t count = 0;
  std::uint64_t overflow = 0;
  double min_us = 0, mean_us = 0, p50_us = 0, p99_us = 0, p999_us = 0, max_us = 0;
};

LatencySummary summarize(const CycleHistogram& h);

struct RunReport {
  std::uint64_t cycles = 0;
  double period_us = 0;
  std::uint64_t overruns = 0;
  std::uint64_t heap_allocations_in_loop = 0;
  std::size_t stack_size_bytes = 0;
  std::size_t stack_high_water_bytes = 0;
  std::size_t rt_state_bytes = 0;
  LatencySummary compute;
  LatencySummary wake_latency;
  std::array<LatencySummary, kStageCount> stages{};
  std::string final_state;
  std::string stop_reason;  // empty: never stopped
  std::vector<SupervisorTransition> transitions;
  std::uint64_t telemetry_hash = 0;
  std::uint64_t telemetry_dropped = 0;
  // Telemetry records with a NaN or an infinity in a real field (telemetry_finite(); the
  // simulation counts them as it drains the ring, the box does not look: 0).
  std::uint64_t non_finite_records = 0;
  double sim_time_s = 0;
  double wall_time_s = 0;
  double realtime_factor = 0;       // simulated seconds per wall-clock second
  double ee_path_error_max_mm = 0;  // flange vs the working path while no avoidance is active
  double path_cycles = 0;           // working-path cycles completed
  double path_progress_m = 0;       // working-path progress (arc length) over the run
  // Production figures. throughput_ratio: path_progress_m over the progress the same arm makes
  // in the same simulated time in the same cell without people (1 = undisturbed; the simulation
  // fills it from its empty-cell reference run, -1: not known, e.g. on the box).
  static constexpr double kNoThroughput = -1.0;
  double empty_cell_progress_m = -1;
  double throughput_ratio = kNoThroughput;
  std::int64_t mode_changes = 0;    // changes of the rule table's action
  double mode_changes_per_min = 0;  // ... per simulated minute
  std::uint64_t measurements = 0;   // skeleton measurements fused
  // Second-track measurements (a person in them) a newer frame replaced before their step began
  // (RunStatistics::second_frames_superseded).
  std::uint64_t second_frames_superseded = 0;
  std::uint64_t second_forced_parts = 0;  // RunStatistics::second_forced_parts
  // Table 2 (Du et al. 2018) and the safety figures.
  double avoidance_time_s = 0;
  std::int64_t avoidance_number = 0;
  double increased_route_mm = 0;
  // kNoSeparation: never saw anyone / nobody in the cell. Overlapping shapes give negative
  // separations, so "none" is a value no overlap of a limb and a link can reach.
  static constexpr double kNoSeparation = -1.0;
  double min_separation_m = kNoSeparation;       // estimated by the controller
  double true_min_separation_m = kNoSeparation;  // ground truth (sim)
  double time_under_dmin_s = 0;                  // ground truth below D_HR_min
  std::int64_t contacts = 0;                     // cycles with true contact (separation <= 0)
  std::int64_t robot_caused_violations = 0;      // under D_HR_min cycles where the arm closed in
  std::int64_t human_caused_violations = 0;      // ... where the person walked into the arm
  // ... where the arm closed in only by braking as hard as its drives can (the guard's or the
  // protective stop): counted apart from robot_caused_violations.
  std::int64_t braking_violations = 0;
  // The camera path ("sim_skeleton", "sim_depth 640x480", ...) and, for depth runs, perception
  // against the cell's ground truth: frames processed while a person was in the cell, those
  // with a detection, and the mean error of each fused joint (mm; -1: never seen).
  std::string camera = "sim_skeleton";
  // The simulated camera's end-to-end latency, capture to host (mean and 1-sigma jitter, ms;
  // -1: not a simulated camera).
  double sensor_latency_ms = -1;
  double sensor_latency_jitter_ms = -1;
  std::int64_t person_frames = 0;
  std::int64_t person_frames_detected = 0;
  std::array<double, kJointCount> skeleton_error_mm{};
  // ... and the median of each joint's error (mm; -1: never seen), the share of the detected
  // frames in which it was reported visible, and the mean and median over the visible joints
  // of each group (torso, arms, legs; error_histogram.hpp).
  std::array<double, kJointCount> skeleton_error_median_mm{};
  std::array<double, kJointCount> skeleton_visible_share{};
  struct GroupError {
    double mean_mm = -1, median_mm = -1;
  };
  std::array<GroupError, kJointGroupCount> skeleton_group_error{};
  // Depth runs: frames of each perception verdict (truncated, no readings, scene shifted, ...).
  perception::VerdictCounts perception_verdicts{};
  // Time from the run's origin (the simulation's start; `aca run`: the process start) until all
  // six drives were enabled (-1: never), and whether any drive ever reported operation enabled.
  double drives_enabled_s = -1;
  bool drives_ever_enabled = false;
  struct Fault {
    double t_s;
    std::string kind;
    int joint;
    std::int64_t reaction_cycles;  // detection to the quick stop going out
  };
  std::vector<Fault> faults;
};

// Fills everything the loop itself knows; the caller adds memory, hash and timing figures.
// origin_ns: the clock time the report's times count from.
RunReport collect_report(const ControlLoop& loop, const Config& config, TimeNs origin_ns = 0);

// Writes the report's fields into an open JSON object (callers add their own fields around).
void write_fields(JsonWriter& json, const RunReport& r);
void write_latency(JsonWriter& json, const char* key, const LatencySummary& s);
// The histogram's 1 us bucket counts up to the last non-empty one, and the overflow count.
void write_histogram(JsonWriter& json, const char* key, const CycleHistogram& h);
// A short human-readable summary.
void print_summary(std::FILE* out, const RunReport& r);

}  // namespace aca::report
