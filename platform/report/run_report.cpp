#include "platform/report/run_report.hpp"

#include "core/rt_state.hpp"

namespace aca::report {

LatencySummary summarize(const CycleHistogram& h) {
  LatencySummary s;
  s.count = h.count();
  s.overflow = h.overflow();
  s.min_us = to_microseconds(h.min_ns());
  s.mean_us = h.mean_ns() * 1e-3;
  s.p50_us = to_microseconds(h.percentile_ns(0.50));
  s.p99_us = to_microseconds(h.percentile_ns(0.99));
  s.p999_us = to_microseconds(h.percentile_ns(0.999));
  s.max_us = to_microseconds(h.max_ns());
  return s;
}

RunReport collect_report(const ControlLoop& loop, const Config& config, TimeNs origin_ns) {
  RunReport r;
  const CycleTiming& t = loop.timing();
  r.cycles = loop.cycles();
  r.period_us = to_microseconds(config.loop.period_ns);
  r.overruns = t.overruns;
  r.compute = summarize(t.compute);
  r.wake_latency = summarize(t.wake_latency);
  for (int s = 0; s < kStageCount; ++s) {
    r.stages[static_cast<std::size_t>(s)] = summarize(t.stage[static_cast<std::size_t>(s)]);
  }
  const Supervisor& sup = loop.supervisor();
  r.final_state = to_string(sup.state());
  if (sup.has_stop_reason()) r.stop_reason = to_string(sup.stop_reason());
  for (int i = 0; i < sup.transition_count() && i < Supervisor::kLogCapacity; ++i) {
    r.transitions.push_back(sup.transition(i));
  }
  r.telemetry_dropped = loop.telemetry().dropped();
  r.rt_state_bytes = rt_state_bytes();
  r.ee_path_error_max_mm = loop.statistics().ee_path_error_max_m * 1e3;
  r.path_cycles = loop.statistics().path_cycles;
  r.path_progress_m = loop.statistics().path_progress_m;
  r.mode_changes = loop.statistics().action_changes;
  const double minutes = to_seconds(static_cast<TimeNs>(r.cycles) * config.loop.period_ns) / 60.0;
  r.mode_changes_per_min = minutes > 0.0 ? static_cast<double>(r.mode_changes) / minutes : 0.0;
  r.measurements = loop.statistics().measurements;
  r.second_frames_superseded = loop.statistics().second_frames_superseded;
  r.second_forced_parts = loop.statistics().second_forced_parts;
  r.perception_verdicts = loop.perception_task().verdict_counts();
  const RunStatistics& stats = loop.statistics();
  r.avoidance_time_s = stats.avoidance_time_s;
  r.avoidance_number = stats.avoidance_number;
  r.increased_route_mm = (stats.avoidance_route_m - stats.avoidance_path_m) * 1e3;
  r.min_separation_m =
      stats.min_separation_m < 1e8 ? stats.min_separation_m : RunReport::kNoSeparation;
  if (stats.drives_enabled_at >= 0) {
    r.drives_enabled_s = to_seconds(stats.drives_enabled_at - origin_ns);
  }
  r.drives_ever_enabled = loop.drives() != nullptr && loop.drives()->feedback().ever_enabled;
  for (int i = 0; i < stats.fault_count; ++i) {
    const FaultRecord& f = stats.faults[static_cast<std::size_t>(i)];
    r.faults.push_back({to_seconds(f.fault.detected_at - origin_ns), drive_fault_name(f.fault.kind),
                        f.fault.joint,
                        static_cast<std::int64_t>(f.quick_stop_cycle - f.detected_cycle)});
  }
  return r;
}

void write_latency(JsonWriter& json, const char* key, const LatencySummary& s) {
  json.begin_object(key)
      .number("min", s.min_us)
      .number("mean", s.mean_us)
      .number("p50", s.p50_us)
      .number("p99", s.p99_us)
      .number("p999", s.p999_us)
      .number("max", s.max_us)
      .integer("overflow", static_cast<std::int64_t>(s.overflow))
      .end_object();
}

void write_histogram(JsonWriter& json, const char* key, const CycleHistogram& h) {
  int last = -1;
  for (int us = 0; us < CycleHistogram::kBucketCount; ++us) {
    if (h.bucket(us) != 0) last = us;
  }
  json.begin_object(key)
      .number("bucket_us", 1.0)
      .integer("overflow", static_cast<std::int64_t>(h.overflow()));
  json.begin_array("counts");
  for (int us = 0; us <= last; ++us) json.integer({}, h.bucket(us));
  json.end_array().end_object();
}

void write_fields(JsonWriter& json, const RunReport& r) {
  json.integer("cycles", static_cast<std::int64_t>(r.cycles))
      .number("period_us", r.period_us)
      .integer("overruns", static_cast<std::int64_t>(r.overruns))
      .integer("deadline_misses", static_cast<std::int64_t>(r.overruns))
      .integer("heap_allocations_in_loop", static_cast<std::int64_t>(r.heap_allocations_in_loop))
      .integer("stack_size_bytes", static_cast<std::int64_t>(r.stack_size_bytes))
      .integer("stack_high_water_bytes", static_cast<std::int64_t>(r.stack_high_water_bytes))
      .integer("rt_state_bytes", static_cast<std::int64_t>(r.rt_state_bytes));
  write_latency(json, "cycle_compute_us", r.compute);
  write_latency(json, "wake_latency_us", r.wake_latency);
  json.begin_object("stages_us");
  for (int s = 0; s < kStageCount; ++s) {
    write_latency(json, kStageName[static_cast<std::size_t>(s)],
                  r.stages[static_cast<std::size_t>(s)]);
  }
  json.end_object();
  json.text("final_state", r.final_state);
  if (r.stop_reason.empty()) {
    json.null("stop_reason");
  } else {
    json.text("stop_reason", r.stop_reason);
  }
  json.begin_array("transitions");
  for (const SupervisorTransition& t : r.transitions) {
    json.begin_object()
        .number("t_s", to_seconds(t.time))
        .integer("cycle", static_cast<std::int64_t>(t.cycle))
        .text("from", to_string(t.from))
        .text("to", to_string(t.to))
        .text("reason", to_string(t.reason))
        .end_object();
  }
  json.end_array();
  char hash[24];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(r.telemetry_hash));
  json.text("telemetry_hash", hash)
      .integer("telemetry_dropped", static_cast<std::int64_t>(r.telemetry_dropped))
      .integer("non_finite_records", static_cast<std::int64_t>(r.non_finite_records))
      .number("sim_time_s", r.sim_time_s)
      .number("wall_time_s", r.wall_time_s)
      .number("realtime_factor", r.realtime_factor)
      .number("ee_path_error_max_mm", r.ee_path_error_max_mm)
      .number("path_cycles", r.path_cycles)
      .number("path_progress_m", r.path_progress_m)
      .number("empty_cell_progress_m", r.empty_cell_progress_m)
      .number("throughput_ratio", r.throughput_ratio)
      .integer("mode_changes", r.mode_changes)
      .number("mode_changes_per_min", r.mode_changes_per_min)
      .integer("measurements", static_cast<std::int64_t>(r.measurements))
      .integer("second_frames_superseded", static_cast<std::int64_t>(r.second_frames_superseded))
      .integer("second_forced_parts", static_cast<std::int64_t>(r.second_forced_parts));
  json.number("avoidance_time_s", r.avoidance_time_s)
      .integer("avoidance_number", r.avoidance_number)
      .number("increased_route_mm", r.increased_route_mm)
      .number("min_separation_m", r.min_separation_m)
      .number("true_min_separation_m", r.true_min_separation_m)
      .number("time_under_dmin_s", r.time_under_dmin_s)
      .integer("contacts", r.contacts)
      .integer("robot_caused_violations", r.robot_caused_violations)
      .integer("human_caused_violations", r.human_caused_violations)
      .integer("braking_violations", r.braking_violations);
  json.text("camera", r.camera);
  if (r.sensor_latency_ms >= 0) {
    json.number("sensor_latency_ms", r.sensor_latency_ms)
        .number("sensor_latency_jitter_ms", r.sensor_latency_jitter_ms);
  }
  if (r.camera != "sim_skeleton") {
    json.integer("person_frames", r.person_frames)
        .integer("person_frames_detected", r.person_frames_detected);
    json.begin_object("skeleton_error_mm");
    for (std::size_t j = 0; j < kJointCount; ++j) {
      if (r.skeleton_error_mm[j] < 0) {
        json.null(kJointName[j]);
      } else {
        json.number(kJointName[j], r.skeleton_error_mm[j]);
      }
    }
    json.end_object();
    const auto per_joint = [&json](const char* key, const std::array<double, kJointCount>& v) {
      json.begin_object(key);
      for (std::size_t j = 0; j < kJointCount; ++j) {
        if (v[j] < 0) {
          json.null(kJointName[j]);
        } else {
          json.number(kJointName[j], v[j]);
        }
      }
      json.end_object();
    };
    per_joint("skeleton_error_median_mm", r.skeleton_error_median_mm);
    per_joint("skeleton_visible_share", r.skeleton_visible_share);
    json.begin_object("skeleton_group_error_mm");
    for (std::size_t g = 0; g < kJointGroupCount; ++g) {
      json.begin_object(kJointGroupName[g]);
      const RunReport::GroupError& e = r.skeleton_group_error[g];
      if (e.median_mm < 0) {
        json.null("mean").null("median");
      } else {
        json.number("mean", e.mean_mm).number("median", e.median_mm);
      }
      json.end_object();
    }
    json.end_object();
    json.begin_object("perception_verdicts");
    for (int v = 0; v < perception::kFrameVerdictCount; ++v) {
      json.integer(perception::to_string(static_cast<perception::FrameVerdict>(v)),
                   r.perception_verdicts[static_cast<std::size_t>(v)]);
    }
    json.end_object();
  }
  if (r.drives_enabled_s < 0) {
    json.null("drives_enabled_s");
  } else {
    json.number("drives_enabled_s", r.drives_enabled_s);
  }
  json.boolean("drives_ever_enabled", r.drives_ever_enabled);
  json.begin_array("faults");
  for (const RunReport::Fault& f : r.faults) {
    json.begin_object()
        .number("t_s", f.t_s)
        .text("kind", f.kind)
        .integer("joint", f.joint)
        .integer("reaction_cycles", f.reaction_cycles)
        .end_object();
  }
  json.end_array();
}

void print_summary(std::FILE* out, const RunReport& r) {
  std::fprintf(out, "cycles %llu (%.1f s simulated in %.2f s wall, %.0fx real time)\n",
               static_cast<unsigned long long>(r.cycles), r.sim_time_s, r.wall_time_s,
               r.realtime_factor);
  std::fprintf(out, "final state %s, stop reason %s\n", r.final_state.c_str(),
               r.stop_reason.empty() ? "none" : r.stop_reason.c_str());
  std::fprintf(out,
               "cycle compute us: p50 %.0f  p99 %.0f  p99.9 %.0f  max %.0f  (period %.0f, "
               "overruns %llu)\n",
               r.compute.p50_us, r.compute.p99_us, r.compute.p999_us, r.compute.max_us, r.period_us,
               static_cast<unsigned long long>(r.overruns));
  if (r.drives_enabled_s >= 0) {
    std::fprintf(out, "drives enabled after %.3f s; ", r.drives_enabled_s);
  } else {
    std::fprintf(out, "drives never all enabled%s; ",
                 r.drives_ever_enabled ? " (some were)" : ", none ever");
  }
  std::fprintf(out, "working path: %.1f cycles, end effector within %.3f mm of the path\n",
               r.path_cycles, r.ee_path_error_max_mm);
  std::fprintf(out,
               "production: path progress %.2f m of %.2f m in an empty cell, throughput ratio "
               "%.3f; %lld action changes, %.1f per min\n",
               r.path_progress_m, r.empty_cell_progress_m, r.throughput_ratio,
               static_cast<long long>(r.mode_changes), r.mode_changes_per_min);
  for (const RunReport::Fault& f : r.faults) {
    std::fprintf(out, "fault at %.3f s: %s (joint %d), quick stop after %lld cycles\n", f.t_s,
                 f.kind.c_str(), f.joint, static_cast<long long>(f.reaction_cycles));
  }
  std::fprintf(out,
               "avoidance: %.2f s, %lld actions/re-plans, route +%.0f mm; separation min %.3f m "
               "(true %.3f m), %.2f s under D_HR_min (%lld robot-caused, %lld human-caused, "
               "%lld braking cycles), %lld contact cycles\n",
               r.avoidance_time_s, static_cast<long long>(r.avoidance_number), r.increased_route_mm,
               r.min_separation_m, r.true_min_separation_m, r.time_under_dmin_s,
               static_cast<long long>(r.robot_caused_violations),
               static_cast<long long>(r.human_caused_violations),
               static_cast<long long>(r.braking_violations), static_cast<long long>(r.contacts));
  if (r.sensor_latency_ms >= 0) {
    std::fprintf(out, "camera %s: latency %.0f ms (jitter %.0f ms, 1 sigma), capture to host\n",
                 r.camera.c_str(), r.sensor_latency_ms, r.sensor_latency_jitter_ms);
  }
  if (r.camera != "sim_skeleton") {
    std::fprintf(
        out, "camera %s: person detected in %lld of %lld frames; joint error mm:", r.camera.c_str(),
        static_cast<long long>(r.person_frames_detected), static_cast<long long>(r.person_frames));
    for (std::size_t j = 0; j < kJointCount; ++j) {
      std::fprintf(out, " %s %.0f", kJointName[j], r.skeleton_error_mm[j]);
    }
    std::fprintf(out, "\n");
    std::fprintf(out, "camera %s: visible joints' error mm, median / mean:", r.camera.c_str());
    for (std::size_t g = 0; g < kJointGroupCount; ++g) {
      std::fprintf(out, " %s %.0f / %.0f", kJointGroupName[g], r.skeleton_group_error[g].median_mm,
                   r.skeleton_group_error[g].mean_mm);
    }
    std::fprintf(out, "\n");
  }
  std::fprintf(out, "heap allocations in loop %llu, stack high water %zu of %zu bytes\n",
               static_cast<unsigned long long>(r.heap_allocations_in_loop),
               r.stack_high_water_bytes, r.stack_size_bytes);
}

}  // namespace aca::report
