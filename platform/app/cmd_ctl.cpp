// aca ctl: the operator's commands to a running `aca run`, over its Unix socket.
#include <cstdio>
#include <cstring>
#include <string>

#include "platform/app/commands.hpp"
#include "platform/config/config_loader.hpp"
#include "platform/operator/ctl_client.hpp"
#include "platform/operator/ctl_protocol.hpp"

namespace aca::app {
namespace {

constexpr const char* kUsage =
    "usage: aca ctl (--config FILE | --socket PATH) COMMAND\n"
    "  COMMAND: status | start | stop | resume | fault-reset | reduced-speed on|off\n"
    "  the socket is operator.socket_path of the config `aca run` runs with\n"
    "  exit status: 0 done, 1 the controller refused or did not answer, 2 bad usage\n";

struct CtlLine {
  std::string config, socket, request;
  std::string error;
};

// --config FILE / --socket PATH, and the request's words in order.
CtlLine parse_ctl_line(int argc, char** argv) {
  CtlLine line;
  for (int i = 1; i < argc; ++i) {
    const bool config = std::strcmp(argv[i], "--config") == 0;
    if (config || std::strcmp(argv[i], "--socket") == 0) {
      if (i + 1 >= argc) {
        line.error = std::string(argv[i]) + " needs a value";
        return line;
      }
      (config ? line.config : line.socket) = argv[++i];
    } else if (argv[i][0] == '-') {
      line.error = std::string("unknown option ") + argv[i];
      return line;
    } else {
      line.request += (line.request.empty() ? "" : " ") + std::string(argv[i]);
    }
  }
  if (line.config.empty() == line.socket.empty()) line.error = "give --config or --socket";
  return line;
}

}  // namespace

const char* const kCtlUsage = kUsage;

int cmd_ctl(int argc, char** argv) {
  CtlLine line = parse_ctl_line(argc, argv);
  if (line.error.empty() && !op::parse_ctl_request(line.request)) {
    line.error = "unknown command '" + line.request + "'";
  }
  if (!line.error.empty()) {
    std::fprintf(stderr, "aca ctl: %s\n%s", line.error.c_str(), kUsage);
    return 2;
  }
  if (!line.config.empty()) {
    const config::LoadResult config = config::load_config(line.config);
    if (!config.config) {
      std::fprintf(stderr, "%s\n", config.error.c_str());
      return 2;
    }
    line.socket = config.config->operator_ui.socket_path.data();
    if (line.socket.empty()) {
      std::fprintf(stderr, "aca ctl: %s: operator.socket_path is not set\n", line.config.c_str());
      return 2;
    }
  }
  const op::CtlReply reply = op::ctl_request(line.socket, line.request);
  std::fprintf(reply.ok ? stdout : stderr, "%s%s\n",
               reply.ok ? "" : "aca ctl: ", reply.text.c_str());
  return reply.ok ? 0 : 1;
}

}  // namespace aca::app
