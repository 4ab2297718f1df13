#include "platform/operator/ctl_protocol.hpp"

#include <array>
#include <utility>

namespace aca::op {
namespace {

std::string_view trimmed(std::string_view s) {
  const std::size_t first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r\n") - first + 1);
}

constexpr std::array<std::pair<std::string_view, OperatorCommand>, 6> kCommands{{
    {"start", OperatorCommand::kStart},
    {"stop", OperatorCommand::kStop},
    {"resume", OperatorCommand::kResume},
    {"fault-reset", OperatorCommand::kFaultReset},
    {"reduced-speed on", OperatorCommand::kReducedSpeedOn},
    {"reduced-speed off", OperatorCommand::kReducedSpeedOff},
}};

}  // namespace

std::optional<CtlRequest> parse_ctl_request(std::string_view line) {
  const std::string_view request = trimmed(line);
  if (request == "status") return CtlRequest{true, OperatorCommand::kStop};
  for (const auto& [name, command] : kCommands) {
    if (request == name) return CtlRequest{false, command};
  }
  return std::nullopt;
}

}  // namespace aca::op
