// The status page's HTTP server in this process, on a free port: the two resources, and the
// requests it must refuse without crashing or hanging.
#include "platform/operator/http_status_server.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "tests/platform/operator/raw_client.hpp"
#include "tests/platform/operator/serving_thread.hpp"

namespace aca {
namespace {

using namespace std::chrono_literals;

class HttpServer : public ::testing::Test {
 protected:
  void SetUp() override {
    port_ = test::free_tcp_port();
    std::string error;
    const int fd = op::listen_tcp_localhost(port_, error);
    ASSERT_GE(fd, 0) << error;
    server_.adopt(fd);
    handler_.set_status(R"({"state":"RUN"})");
    handler_.set_history(R"([{"time_s":1}])");
    serving_ = std::make_unique<test::ServingThread>([this] { server_.service(); });
  }
  void TearDown() override { serving_.reset(); }

  std::uint16_t port_ = 0;
  op::HttpStatusHandler handler_;
  // A short client timeout keeps the silent-client case fast.
  op::SocketServer server_{handler_, op::HttpStatusHandler::kMaxRequestBytes, 300ms};
  std::unique_ptr<test::ServingThread> serving_;
};

TEST_F(HttpServer, ServesTheStatusJsonAndThePage) {
  const test::RawReply json = test::http_get(port_, "/status.json");
  ASSERT_TRUE(json.closed) << json.text;
  EXPECT_EQ(json.text.rfind("HTTP/1.1 200 OK\r\n", 0), 0u) << json.text;
  EXPECT_NE(json.text.find("Content-Type: application/json"), std::string::npos);
  EXPECT_EQ(test::http_body(json.text), R"({"state":"RUN"})");
  EXPECT_EQ(test::http_body(test::http_get(port_, "/history.json").text), R"([{"time_s":1}])");
  const test::RawReply page = test::http_get(port_, "/?t=1");
  EXPECT_EQ(page.text.rfind("HTTP/1.1 200 OK\r\n", 0), 0u);
  const std::string body = test::http_body(page.text);
  EXPECT_NE(body.find("<canvas"), std::string::npos);
  EXPECT_NE(body.find("/status.json"), std::string::npos);
  // No external assets: everything the page needs is in it.
  EXPECT_EQ(body.find("src="), std::string::npos);
  EXPECT_EQ(body.find("http://"), std::string::npos);
  EXPECT_EQ(body.find("https://"), std::string::npos);
}

struct BadRequest {
  const char* request;
  const char* status_line;
};

TEST_F(HttpServer, RefusesWhatItDoesNotServe) {
  const BadRequest cases[] = {
      {"GET /nothing HTTP/1.1\r\n\r\n", "HTTP/1.1 404 "},
      {"POST /status.json HTTP/1.1\r\nContent-Length: 0\r\n\r\n", "HTTP/1.1 405 "},
      {"garbage\r\n\r\n", "HTTP/1.1 400 "},
      {"GET / SPDY/3\r\n\r\n", "HTTP/1.1 400 "},
      {"\r\n\r\n", "HTTP/1.1 400 "},
  };
  for (const BadRequest& c : cases) {
    const test::RawReply r = test::tcp_exchange(port_, c.request);
    EXPECT_TRUE(r.closed) << c.request;
    EXPECT_EQ(r.text.rfind(c.status_line, 0), 0u) << c.request << " -> " << r.text;
  }
}

TEST_F(HttpServer, AnOversizedRequestGets431AndTheServerLivesOn) {
  const std::string huge = "GET /" + std::string(100000, 'a') + " HTTP/1.1\r\n\r\n";
  const test::RawReply r = test::tcp_exchange(port_, huge);
  EXPECT_EQ(r.text.rfind("HTTP/1.1 431 ", 0), 0u) << r.text.substr(0, 80);
  EXPECT_EQ(test::http_get(port_, "/status.json").text.rfind("HTTP/1.1 200 ", 0), 0u);
}

TEST_F(HttpServer, AClientThatNeverSendsGets408AtTheDeadlineWhileOthersAreServed) {
  const auto start = std::chrono::steady_clock::now();
  test::RawReply silent;
  std::thread silent_client([&] { silent = test::tcp_exchange(port_, "", 2000); });
  std::this_thread::sleep_for(50ms);
  // Served while the silent client holds its connection.
  EXPECT_EQ(test::http_get(port_, "/status.json").text.rfind("HTTP/1.1 200 ", 0), 0u);
  silent_client.join();
  const double waited_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(silent.closed);
  EXPECT_EQ(silent.text.rfind("HTTP/1.1 408 ", 0), 0u) << silent.text;
  EXPECT_LT(waited_s, 1.5);
}

TEST_F(HttpServer, MoreClientsThanSlotsAreClosedNotQueuedForever) {
  std::vector<std::thread> clients;
  std::vector<test::RawReply> replies(3 * op::SocketServer::kMaxConnections);
  for (test::RawReply& r : replies) {
    clients.emplace_back([&r, this] { r = test::tcp_exchange(port_, "", 2000); });
  }
  for (std::thread& t : clients) t.join();
  for (const test::RawReply& r : replies) EXPECT_TRUE(r.closed);  // 408 or closed at once
  EXPECT_EQ(test::http_get(port_, "/status.json").text.rfind("HTTP/1.1 200 ", 0), 0u);
}

}  // namespace
}  // namespace aca
