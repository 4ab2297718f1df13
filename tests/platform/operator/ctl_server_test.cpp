// aca ctl's protocol and server in this process: every request parsed or refused, commands
// reaching the loop's mailbox, the socket's mode, and who is admitted.
#include "platform/operator/ctl_server.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <memory>

#include "platform/operator/ctl_client.hpp"
#include "platform/operator/ctl_protocol.hpp"
#include "tests/platform/operator/raw_client.hpp"
#include "tests/platform/operator/serving_thread.hpp"

namespace aca {
namespace {

using namespace std::chrono_literals;

TEST(CtlProtocol, ParsesEveryCommandAndRefusesTheRest) {
  const std::pair<const char*, OperatorCommand> good[] = {
      {"start", OperatorCommand::kStart},
      {"stop\r", OperatorCommand::kStop},
      {"  resume ", OperatorCommand::kResume},
      {"fault-reset", OperatorCommand::kFaultReset},
      {"reduced-speed on", OperatorCommand::kReducedSpeedOn},
      {"reduced-speed off", OperatorCommand::kReducedSpeedOff},
  };
  for (const auto& [line, command] : good) {
    const auto r = op::parse_ctl_request(line);
    ASSERT_TRUE(r.has_value()) << line;
    EXPECT_FALSE(r->status);
    EXPECT_EQ(r->command, command) << line;
  }
  EXPECT_TRUE(op::parse_ctl_request("status")->status);
  for (const char* bad : {"", "go", "START", "reduced-speed", "reduced-speed maybe",
                          "reduced-speed  on", "start now", "stop\nstart", "\x01\xff"}) {
    EXPECT_FALSE(op::parse_ctl_request(bad).has_value()) << bad;
  }
}

TEST(CtlPeers, RootTheOwnUserAndTheGroupOnly) {
  const op::PeerPolicy with_group{1000, true, 50};
  EXPECT_TRUE(op::peer_allowed(with_group, 0, 0, false));        // root
  EXPECT_TRUE(op::peer_allowed(with_group, 1000, 1000, false));  // the controller's user
  EXPECT_TRUE(op::peer_allowed(with_group, 1001, 50, false));    // primary group
  EXPECT_TRUE(op::peer_allowed(with_group, 1001, 1001, true));   // supplementary group
  EXPECT_FALSE(op::peer_allowed(with_group, 1001, 1001, false));
  const op::PeerPolicy no_group{1000, false, 0};
  EXPECT_FALSE(op::peer_allowed(no_group, 1001, 0, true));
}

class CtlServer : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (std::filesystem::temp_directory_path() /
             ("aca_ctl_test_" + std::to_string(getpid()) + ".sock"))
                .string();
    channel_.reset();
    op::PeerPolicy policy;
    std::string error;
    const int fd = op::listen_unix(path_, "", policy, error);
    ASSERT_GE(fd, 0) << error;
    handler_.set_policy(policy);
    handler_.set_status(R"({"state":"READY"})");
    server_.adopt(fd);
    serving_ = std::make_unique<test::ServingThread>([this] { server_.service(); });
  }
  void TearDown() override {
    serving_.reset();
    server_.close();
    std::filesystem::remove(path_);
  }

  std::string path_;
  OperatorChannel channel_;
  op::CtlHandler handler_{channel_, op::PeerPolicy{}};
  op::SocketServer server_{handler_, op::kMaxCtlRequestBytes, 300ms};
  std::unique_ptr<test::ServingThread> serving_;
};

TEST_F(CtlServer, TheSocketIsMode0660) {
  struct stat s {};
  ASSERT_EQ(stat(path_.c_str(), &s), 0);
  EXPECT_TRUE(S_ISSOCK(s.st_mode));
  EXPECT_EQ(s.st_mode & 0777, 0660u);
}

TEST_F(CtlServer, CommandsReachTheMailboxInOrder) {
  EXPECT_EQ(op::ctl_request(path_, "stop").text, "ok stop");
  EXPECT_EQ(op::ctl_request(path_, "reduced-speed on").text, "ok reduced-speed on");
  OperatorCommand c;
  ASSERT_TRUE(channel_.take_command(c));
  EXPECT_EQ(c, OperatorCommand::kStop);
  ASSERT_TRUE(channel_.take_command(c));
  EXPECT_EQ(c, OperatorCommand::kReducedSpeedOn);
  EXPECT_FALSE(channel_.take_command(c));
  const op::CtlReply status = op::ctl_request(path_, "status");
  EXPECT_TRUE(status.ok);
  EXPECT_EQ(status.text, R"({"state":"READY"})");
}

TEST_F(CtlServer, FullSpeedIsRefusedWhileTheRecordLocksIt) {
  handler_.set_full_speed_locked(true);
  const op::CtlReply refused = op::ctl_request(path_, "reduced-speed off");
  EXPECT_FALSE(refused.ok);
  EXPECT_NE(refused.text.find("no valid commissioning record"), std::string::npos) << refused.text;
  EXPECT_EQ(op::ctl_request(path_, "reduced-speed on").text, "ok reduced-speed on");
  OperatorCommand c;
  ASSERT_TRUE(channel_.take_command(c));
  EXPECT_EQ(c, OperatorCommand::kReducedSpeedOn);
  EXPECT_FALSE(channel_.take_command(c));  // the refused command never reached the loop
  handler_.set_full_speed_locked(false);
  EXPECT_EQ(op::ctl_request(path_, "reduced-speed off").text, "ok reduced-speed off");
}

TEST_F(CtlServer, MalformedOversizedAndSilentClientsGetAnErrorAndAClose) {
  const op::CtlReply unknown = op::ctl_request(path_, "launch");
  EXPECT_FALSE(unknown.ok);
  EXPECT_NE(unknown.text.find("error: unknown request"), std::string::npos) << unknown.text;
  const test::RawReply huge = test::unix_exchange(path_, std::string(10000, 'x'));
  EXPECT_TRUE(huge.closed);
  EXPECT_EQ(huge.text.rfind("error: request longer than 256 bytes", 0), 0u) << huge.text;
  const test::RawReply silent = test::unix_exchange(path_, "", 2000);
  EXPECT_TRUE(silent.closed);
  EXPECT_EQ(silent.text.rfind("error: no complete request line", 0), 0u) << silent.text;
  OperatorCommand c;
  EXPECT_FALSE(channel_.take_command(c));  // none of them queued anything
}

TEST_F(CtlServer, AFullMailboxIsAnErrorNotALostCommand) {
  for (std::size_t i = 0; i < OperatorChannel::kCommandCapacity; ++i) {
    ASSERT_TRUE(op::ctl_request(path_, "stop").ok);
  }
  const op::CtlReply full = op::ctl_request(path_, "stop");
  EXPECT_FALSE(full.ok);
  EXPECT_NE(full.text.find("not taking commands"), std::string::npos);
}

TEST_F(CtlServer, ASecondControllerOnTheSamePathIsRefused) {
  op::PeerPolicy policy;
  std::string error;
  EXPECT_LT(op::listen_unix(path_, "", policy, error), 0);
  EXPECT_NE(error.find("another controller"), std::string::npos) << error;
  EXPECT_LT(op::listen_unix(path_, "no-such-group-aca", policy, error), 0);
  EXPECT_NE(error.find("no group 'no-such-group-aca'"), std::string::npos) << error;
}

// Another user (nobody) cannot use the socket: the mode keeps it out, and were it open the
// credential check would. Needs root to become another user.
TEST_F(CtlServer, AnotherUserIsRefused) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root to run a client as another user";
  chmod(path_.c_str(), 0666);  // as if the mode were changed: only SO_PEERCRED is left
  const pid_t child = fork();
  if (child == 0) {
    if (setgid(65534) != 0 || setuid(65534) != 0) _exit(3);
    const op::CtlReply r = op::ctl_request(path_, "stop");
    _exit(!r.ok && r.text.find("permission denied") != std::string::npos ? 0 : 1);
  }
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  OperatorCommand c;
  EXPECT_FALSE(channel_.take_command(c));
}

}  // namespace
}  // namespace aca
