#include "platform/config/operator_config_reader.hpp"

#include <cstring>
#include <string>

namespace aca::config {
namespace {

// A string key into a fixed, zero-terminated array (the firmware's config holds no heap).
template <std::size_t N>
void read_fixed_text(Section& s, std::string_view key, std::array<char, N>& out) {
  std::string value(out.data());
  s.text(key, value);
  if (value.size() >= N) {
    s.error_at(key, "must be at most " + std::to_string(N - 1) + " characters");
    return;
  }
  out.fill('\0');
  std::memcpy(out.data(), value.data(), value.size());
}

}  // namespace

void read_operator_config(Section& s, OperatorConfig& out) {
  s.doc("Unix domain socket of `aca ctl` (created with permissions 0660); \"\": no socket");
  read_fixed_text(s, "socket_path", out.socket_path);
  s.doc(
      "group that owns the socket and may use it, besides root and the controller's user (\"\": "
      "the controller's group, no one else)");
  read_fixed_text(s, "socket_group", out.socket_group);
  s.doc("TCP port of the status page on 127.0.0.1 (GET / and /status.json); 0 = off")
      .integer_as("status_port", out.status_port, 0, 65535);
  s.doc("start as soon as the drives are enabled; false: motion waits for `aca ctl start`")
      .boolean("start_at_boot", out.start_at_boot);
  s.doc("motion starts in reduced speed (ISO 10218-1; `aca ctl reduced-speed on|off` switches)")
      .boolean("reduced_speed_at_start", out.reduced_speed_at_start);
  s.doc("the TCP's speed limit in reduced speed (ISO 10218-1: at most 0.25 m/s)")
      .real("reduced_speed_mps", out.reduced_speed_mps, 0.01, kIsoReducedSpeedMps);
  s.finish();
}

}  // namespace aca::config
