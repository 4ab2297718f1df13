#pragma once
// The controller's side of `aca ctl`: the Unix socket (operator.socket_path, mode 0660, group
// operator.socket_group) and its handler. Only root, the controller's own user and members of
// the group are admitted (SO_PEERCRED); the file mode already keeps everyone else out, the
// credential check also covers a socket whose mode was changed behind our back.
#include <sys/types.h>
#include <atomic>
#include <string>
#include <string_view>

#include "firmware/control/operator_channel.hpp"
#include "platform/operator/socket_server.hpp"

namespace aca::op {

// Who may talk to the controller.
struct PeerPolicy {
  uid_t own_uid = 0;
  bool has_group = false;
  gid_t group = 0;
};

// Whether a peer (its uid, primary gid, and whether its user is in policy.group) is admitted.
bool peer_allowed(const PeerPolicy& policy, uid_t uid, gid_t gid, bool in_group);

class CtlHandler : public RequestHandler {
 public:
  CtlHandler(OperatorChannel& channel, PeerPolicy policy) : channel_(channel), policy_(policy) {}

  void set_status(std::string json) { status_json_ = std::move(json); }
  void set_policy(const PeerPolicy& policy) { policy_ = policy; }
  // From the loop's snapshot: without a valid commissioning record the loop ignores
  // `reduced-speed off`, so the operator is told so instead of an "ok" that changes nothing.
  void set_full_speed_locked(bool locked) { full_speed_locked_ = locked; }

  bool complete(std::string_view received) const override;
  std::string respond(std::string_view request) override;
  std::string refuse(Refusal why) const override;
  bool admit(int fd) const override;

 private:
  OperatorChannel& channel_;
  PeerPolicy policy_;
  std::string status_json_ = "{}";
  std::atomic<bool> full_speed_locked_{false};  // a test sets it beside the serving thread
};

// Creates the socket at path (a stale socket file of a dead controller is replaced; a live one
// is an error) with mode 0660 and the group; returns the listening fd or -1 with error.
int listen_unix(const std::string& path, const std::string& group_name, PeerPolicy& policy,
                std::string& error);

}  // namespace aca::op
