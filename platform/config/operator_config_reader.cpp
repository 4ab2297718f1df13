#include "platform/config/operator_config_reader.hpp"

#include <cstring>
#include <string>

#include "platform/config/fixed_text.hpp"

namespace aca::config {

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

void read_inputs_config(Section& s, SafetyInputsConfig& out) {
  s.doc(
       "the enabling and e-stop inputs: none, the simulated cell's relay (scenario faults "
       "estop_pressed, enabling_released, relay_silent), or a safety relay's CAN message")
      .choice("backend", out.backend,
              {{"none", InputBackend::kNone},
               {"sim", InputBackend::kSim},
               {"socketcan", InputBackend::kSocketCan}});
  s.doc("SocketCAN interface of the safety relay");
  read_fixed_text(s, "interface", out.interface);
  s.doc("11-bit CAN id of the relay's status message").integer_as("can_id", out.can_id, 1, 0x7FF);
  s.doc("bit of data byte 0 that is 1 while the enabling device is held")
      .integer_as("enabling_bit", out.enabling_bit, 0, 7);
  s.doc("bit of data byte 0 that is 1 while the e-stop is released (healthy)")
      .integer_as("estop_bit", out.estop_bit, 0, 7);
  s.doc("an input not confirmed by a message for this long is lost (FAULT, safety_input_lost)")
      .real("timeout_s", out.timeout_s, 0.01, 1.0);
  if (out.enabling_bit == out.estop_bit) s.error_at("estop_bit", "must differ from enabling_bit");
  s.finish();
}

void read_commissioning_config(Section& s, CommissioningConfig& out) {
  s.doc(
       "aca run needs a valid commissioning record before full speed (always with "
       "drives.bus.backend = \"socketcan\"); without one it runs in reduced speed only")
      .boolean("required", out.required);
  s.doc("the commissioning record `aca commission` writes and `aca run` reads (\"\": none)");
  read_fixed_text(s, "record", out.record);
  s.doc("the cell's fence, lower corner in the base frame: the working path stays inside")
      .vec3("cell_min_base_m", out.cell_min_base_m, -10.0, 10.0);
  s.doc("the cell's fence, upper corner in the base frame")
      .vec3("cell_max_base_m", out.cell_max_base_m, -10.0, 10.0);
  if (!(out.cell_min_base_m.array() < out.cell_max_base_m.array()).all())
    s.error_at("cell_max_base_m", "must exceed cell_min_base_m on every axis");
  s.finish();
}

}  // namespace aca::config
