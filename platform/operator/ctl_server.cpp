#include "platform/operator/ctl_server.hpp"

#include <grp.h>
#include <pwd.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

#include "platform/operator/ctl_protocol.hpp"

namespace aca::op {
namespace {

// Whether the user uid belongs to group (supplementary groups included).
bool user_in_group(uid_t uid, gid_t primary, gid_t group) {
  if (primary == group) return true;
  passwd entry{};
  passwd* found = nullptr;
  std::array<char, 4096> text{};
  if (getpwuid_r(uid, &entry, text.data(), text.size(), &found) != 0 || found == nullptr) {
    return false;
  }
  std::array<gid_t, 256> groups{};
  int count = static_cast<int>(groups.size());
  if (getgrouplist(entry.pw_name, primary, groups.data(), &count) < 0) return false;
  for (int i = 0; i < count; ++i) {
    if (groups[static_cast<std::size_t>(i)] == group) return true;
  }
  return false;
}

sockaddr_un unix_address(const std::string& path) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::memcpy(address.sun_path, path.data(), path.size());  // the config bounds it (< 108)
  return address;
}

// A socket file nobody answers on is a dead controller's: it may be replaced.
bool someone_listens(const sockaddr_un& address) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  const bool live = ::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0;
  ::close(fd);
  return live;
}

}  // namespace

bool peer_allowed(const PeerPolicy& policy, uid_t uid, gid_t gid, bool in_group) {
  return uid == 0 || uid == policy.own_uid ||
         (policy.has_group && (gid == policy.group || in_group));
}

bool CtlHandler::complete(std::string_view received) const {
  return received.find('\n') != std::string_view::npos;
}

std::string CtlHandler::respond(std::string_view request) {
  const std::optional<CtlRequest> r = parse_ctl_request(request.substr(0, request.find('\n')));
  if (!r) return "error: unknown request; expected " + std::string(kCtlUsage) + "\n";
  if (r->status) return status_json_ + "\n";
  if (r->command == OperatorCommand::kReducedSpeedOff && full_speed_locked_) {
    return "error: full speed is locked: no valid commissioning record (aca commission, "
           "docs/commissioning.md)\n";
  }
  if (!channel_.send(r->command)) return "error: the control loop is not taking commands\n";
  return "ok " + std::string(request.substr(0, request.find('\n'))) + "\n";
}

std::string CtlHandler::refuse(Refusal why) const {
  switch (why) {
    case Refusal::kTooLarge:
      return "error: request longer than " + std::to_string(kMaxCtlRequestBytes) + " bytes\n";
    case Refusal::kTimeout:
      return "error: no complete request line in time\n";
    case Refusal::kNotAllowed:
      break;
  }
  return "error: permission denied (neither root, the controller's user, nor its group)\n";
}

bool CtlHandler::admit(int fd) const {
  ucred peer{};
  socklen_t size = sizeof peer;
  if (getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &peer, &size) != 0) return false;
  const bool in_group = policy_.has_group && user_in_group(peer.uid, peer.gid, policy_.group);
  return peer_allowed(policy_, peer.uid, peer.gid, in_group);
}

int listen_unix(const std::string& path, const std::string& group_name, PeerPolicy& policy,
                std::string& error) {
  policy.own_uid = geteuid();
  policy.has_group = false;
  if (!group_name.empty()) {
    const struct group* g = getgrnam(group_name.c_str());
    if (g == nullptr) {
      error = "operator.socket_group: no group '" + group_name + "'";
      return -1;
    }
    policy.has_group = true;
    policy.group = g->gr_gid;
  }
  const sockaddr_un address = unix_address(path);
  struct stat existing {};
  if (::lstat(path.c_str(), &existing) == 0) {
    if (!S_ISSOCK(existing.st_mode) || someone_listens(address)) {
      error = path + ": " +
              (S_ISSOCK(existing.st_mode) ? "another controller listens there"
                                          : "exists and is not a socket");
      return -1;
    }
    ::unlink(path.c_str());
  }
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  // The mode is set on the path before anyone can connect: bind under a umask that leaves
  // 0660 at most, then chmod to exactly that.
  const mode_t old_mask = ::umask(0117);
  const bool bound = ::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0;
  ::umask(old_mask);
  if (!bound || ::chmod(path.c_str(), 0660) != 0 ||
      (policy.has_group && ::chown(path.c_str(), static_cast<uid_t>(-1), policy.group) != 0) ||
      ::listen(fd, 8) != 0) {
    error = path + ": " + std::strerror(errno);
    ::close(fd);
    if (bound) ::unlink(path.c_str());
    return -1;
  }
  return fd;
}

}  // namespace aca::op
