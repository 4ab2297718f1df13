#pragma once
// The status snapshot as the operator reads it: JSON for the status page and `aca ctl status`,
// one line for the terminal.
#include <string>

#include "firmware/control/operator_channel.hpp"

namespace aca::op {

// {"state", "stop_reason" (null when none), "separation_m" (null when nobody is seen), "people",
//  "drives": [{"node_index", "state"}...], "cycle_compute_us", ...} on one line.
std::string status_json(const StatusSnapshot& s);
// "RUN  sep 1.23 m  people 1  tcp 0.20 m/s (reduced 0.25)  cycle 312 us  drives 6/6 enabled"
std::string status_line(const StatusSnapshot& s);

// One point of the status page's plot.
struct PlotPoint {
  double time_s = 0.0;
  double separation_m = -1.0;  // -1: nobody seen
  double tcp_speed_mps = 0.0;
  double speed_limit_mps = 0.0;  // 0: full speed
};
PlotPoint plot_point(const StatusSnapshot& s);
// [{"time_s", "separation_m" (null: nobody), "tcp_speed_mps", "reduced_speed",
//   "speed_limit_mps"}...], the fields the page's plot reads from status.json too.
std::string history_json(const PlotPoint* points, std::size_t count);

}  // namespace aca::op
