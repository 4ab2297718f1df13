#include "platform/operator/status_text.hpp"

#include <cstdio>

#include "platform/report/json_writer.hpp"

namespace aca::op {
namespace {

int enabled_drives(const StatusSnapshot& s) {
  int n = 0;
  for (cia402::State d : s.drive_state) n += d == cia402::State::kOperationEnabled ? 1 : 0;
  return n;
}

}  // namespace

std::string status_json(const StatusSnapshot& s) {
  report::JsonWriter json;
  json.begin_object()
      .integer("cycle", static_cast<std::int64_t>(s.cycle))
      .number("time_s", to_seconds(s.time_ns))
      .text("state", to_string(s.state));
  if (s.has_stop_reason) {
    json.text("stop_reason", to_string(s.stop_reason));
  } else {
    json.null("stop_reason");
  }
  if (s.separation_m >= 0.0) {
    json.number("separation_m", s.separation_m);
  } else {
    json.null("separation_m");
  }
  json.integer("people", s.people).begin_array("drives");
  for (std::size_t j = 0; j < s.drive_state.size(); ++j) {
    json.begin_object()
        .integer("joint", static_cast<std::int64_t>(j + 1))
        .text("state", cia402::state_name(s.drive_state[j]))
        .end_object();
  }
  json.end_array()
      .number("cycle_compute_us", s.cycle_compute_us)
      .number("cycle_compute_max_us", s.cycle_compute_max_us)
      .integer("overruns", static_cast<std::int64_t>(s.overruns))
      .number("tcp_speed_mps", s.tcp_speed_mps)
      .boolean("reduced_speed", s.reduced_speed)
      .boolean("full_speed_locked", s.full_speed_locked)
      .number("speed_limit_mps", s.speed_limit_mps)
      .boolean("start_requested", s.start_requested)
      .end_object();
  return json.str();
}

PlotPoint plot_point(const StatusSnapshot& s) {
  return {to_seconds(s.time_ns), s.separation_m, s.tcp_speed_mps,
          s.reduced_speed ? s.speed_limit_mps : 0.0};
}

std::string history_json(const PlotPoint* points, std::size_t count) {
  report::JsonWriter json;
  json.begin_array();
  for (std::size_t i = 0; i < count; ++i) {
    const PlotPoint& p = points[i];
    json.begin_object().number("time_s", p.time_s);
    if (p.separation_m >= 0.0) {
      json.number("separation_m", p.separation_m);
    } else {
      json.null("separation_m");
    }
    json.number("tcp_speed_mps", p.tcp_speed_mps)
        .boolean("reduced_speed", p.speed_limit_mps > 0.0)
        .number("speed_limit_mps", p.speed_limit_mps)
        .end_object();
  }
  json.end_array();
  return json.str();
}

std::string status_line(const StatusSnapshot& s) {
  char separation[32] = "-";
  if (s.separation_m >= 0.0) std::snprintf(separation, sizeof separation, "%.2f m", s.separation_m);
  char speed[48];
  std::snprintf(speed, sizeof speed, s.reduced_speed ? "%.2f m/s (reduced %.2f)" : "%.2f m/s",
                s.tcp_speed_mps, s.speed_limit_mps);
  char line[256];
  std::snprintf(line, sizeof line,
                "%-9s stop %-15s sep %-7s people %d  tcp %s  cycle %.0f us  drives %d/%d enabled",
                to_string(s.state), s.has_stop_reason ? to_string(s.stop_reason) : "-", separation,
                s.people, speed, s.cycle_compute_us, enabled_drives(s), kArmJoints);
  return line;
}

}  // namespace aca::op
