#pragma once
// `aca ctl`'s protocol over the Unix socket: the client sends one line, the server answers once
// and closes. Requests: status | start | stop | resume | fault-reset |
// reduced-speed on | reduced-speed off. Answers: "ok COMMAND" (a command is queued for the
// loop's next cycle), the status JSON, or "error: WHY".
#include <optional>
#include <string>
#include <string_view>

#include "firmware/control/operator_channel.hpp"

namespace aca::op {

inline constexpr std::string_view kCtlUsage =
    "status | start | stop | resume | fault-reset | reduced-speed on|off";
inline constexpr std::size_t kMaxCtlRequestBytes = 256;

struct CtlRequest {
  bool status = false;  // a status query, no command
  OperatorCommand command = OperatorCommand::kStop;
};

// One request line (without its newline; surrounding blanks ignored); nullopt when malformed.
std::optional<CtlRequest> parse_ctl_request(std::string_view line);

}  // namespace aca::op
