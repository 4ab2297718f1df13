#include "platform/operator/http_status_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "platform/operator/status_page.hpp"

namespace aca::op {
namespace {

const char* reason_phrase(int code) {
  switch (code) {
    case 200:
      return "OK";
    case 400:
      return "Bad Request";
    case 404:
      return "Not Found";
    case 405:
      return "Method Not Allowed";
    case 408:
      return "Request Timeout";
    case 431:
      return "Request Header Fields Too Large";
    default:
      return "Forbidden";
  }
}

// The request line's method and target ("GET /status.json HTTP/1.1").
bool parse_request_line(std::string_view request, std::string_view& method,
                        std::string_view& target) {
  const std::size_t end = request.find("\r\n");
  const std::string_view line = request.substr(0, end);
  const std::size_t sp1 = line.find(' ');
  const std::size_t sp2 = sp1 == std::string_view::npos ? sp1 : line.find(' ', sp1 + 1);
  if (sp2 == std::string_view::npos || line.substr(sp2 + 1).rfind("HTTP/1.", 0) != 0) {
    return false;
  }
  method = line.substr(0, sp1);
  target = line.substr(sp1 + 1, sp2 - sp1 - 1);
  return true;
}

}  // namespace

std::string http_response(int code, std::string_view content_type, std::string_view body) {
  std::string r = "HTTP/1.1 " + std::to_string(code) + " " + reason_phrase(code) + "\r\n";
  r += "Content-Type: ";
  r += content_type;
  r += "\r\nContent-Length: " + std::to_string(body.size()) +
       "\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n";
  r += body;
  return r;
}

// Headers end with an empty line; a GET has no body.
bool HttpStatusHandler::complete(std::string_view received) const {
  return received.find("\r\n\r\n") != std::string_view::npos;
}

std::string HttpStatusHandler::respond(std::string_view request) {
  std::string_view method, target;
  if (!parse_request_line(request, method, target)) {
    return http_response(400, "text/plain", "bad request line\n");
  }
  if (method != "GET") return http_response(405, "text/plain", "only GET\n");
  // The query string (a cache buster) does not change the resource.
  target = target.substr(0, target.find('?'));
  if (target == "/") return http_response(200, "text/html; charset=utf-8", status_page_html());
  if (target == "/status.json") return http_response(200, "application/json", status_json_);
  if (target == "/history.json") return http_response(200, "application/json", history_json_);
  return http_response(404, "text/plain", "not found: GET /, /status.json or /history.json\n");
}

std::string HttpStatusHandler::refuse(Refusal why) const {
  if (why == Refusal::kTooLarge) {
    return http_response(431, "text/plain", "request larger than 8192 bytes\n");
  }
  if (why == Refusal::kTimeout) return http_response(408, "text/plain", "request incomplete\n");
  return http_response(403, "text/plain", "not allowed\n");
}

int listen_tcp_localhost(std::uint16_t port, std::string& error) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    error = std::string("status page: socket: ") + std::strerror(errno);
    return -1;
  }
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(port);
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);  // never on the cell's network
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0 ||
      ::listen(fd, 16) != 0) {
    error = "status page: 127.0.0.1:" + std::to_string(port) + ": " + std::strerror(errno);
    ::close(fd);
    return -1;
  }
  return fd;
}

}  // namespace aca::op
