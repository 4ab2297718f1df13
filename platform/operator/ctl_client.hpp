#pragma once
// The client side of `aca ctl`: one request line to the controller's socket, its one-line
// answer back. Bounded in time: a controller that does not answer is an error, not a hang.
#include <string>

namespace aca::op {

struct CtlReply {
  bool ok = false;   // an answer arrived and is not "error: ..."
  std::string text;  // the answer, or why there is none
};

CtlReply ctl_request(const std::string& socket_path, const std::string& request,
                     int timeout_ms = 2000);

}  // namespace aca::op
