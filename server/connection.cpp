// dupin-server's connection loop (connection.h): one buffered stream per connection, request
// heads measured before httplib parses them, a per-client connection cap.
#include "connection.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/select.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace dupin::server {
namespace {

using Clock = std::chrono::steady_clock;

int ms_until(Clock::time_point t) {
  const auto d = std::chrono::duration_cast<std::chrono::milliseconds>(t - Clock::now()).count();
  return static_cast<int>(std::clamp<long long>(d, 0, 1 << 30));
}

bool wait_fd(int fd, short events, int timeout_ms) {
  pollfd p{fd, events, 0};
  for (;;) {
    const int r = poll(&p, 1, timeout_ms);
    if (r < 0 && errno == EINTR) continue;
    return r > 0 && (p.revents & (events | POLLHUP | POLLERR));
  }
}

enum class Head { Ok, Closed, Timeout, TooLarge, TooManyHeaders };

// A socket stream whose read buffer lives as long as the connection (pipelined requests stay in
// it). Reads and writes poll, so descriptors above FD_SETSIZE work too.
class BufferedStream : public httplib::Stream {
 public:
  BufferedStream(int fd, int read_ms, int write_ms) : fd_(fd), read_ms_(read_ms), write_ms_(write_ms) {}

  bool is_readable() const override { return off_ < buf_.size() || wait_fd(fd_, POLLIN, read_ms_); }
  bool is_writable() const override { return wait_fd(fd_, POLLOUT, write_ms_); }

  ssize_t read(char* ptr, size_t size) override {
    if (off_ < buf_.size()) {
      const size_t n = std::min(size, buf_.size() - off_);
      std::memcpy(ptr, buf_.data() + off_, n);
      consume(n);
      return static_cast<ssize_t>(n);
    }
    if (!wait_fd(fd_, POLLIN, read_ms_)) return -1;
    // httplib reads lines (chunk sizes) a byte at a time: small reads go through the buffer
    // rather than one recv each; large body reads go straight into the caller's buffer.
    if (size >= kFill) return recv_some(ptr, size);
    const ssize_t got = fill();
    if (got <= 0) return got;
    return read(ptr, size);
  }

  ssize_t write(const char* ptr, size_t size) override {
    if (!is_writable()) return -1;
    for (;;) {
      const ssize_t n = ::send(fd_, ptr, size, MSG_NOSIGNAL);
      if (n < 0 && errno == EINTR) continue;
      return n;
    }
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    sockaddr_storage a{};
    socklen_t len = sizeof a;
    port = -1;
    if (getpeername(fd_, reinterpret_cast<sockaddr*>(&a), &len) == 0) ip = socket_address(a, &port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    sockaddr_storage a{};
    socklen_t len = sizeof a;
    port = -1;
    if (getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) == 0) ip = socket_address(a, &port);
  }
  // httplib (built without CPPHTTPLIB_USE_POLL) answers 500 to any request whose socket() is at
  // or above FD_SETSIZE, for fear of select(); this stream never selects, so report a small one.
  socket_t socket() const override { return fd_ < FD_SETSIZE ? fd_ : 0; }

  //! Waits for the first byte of a request (buffered already, or within `ms`).
  bool wait_request(int ms) {
    if (off_ < buf_.size()) return true;
    if (!wait_fd(fd_, POLLIN, ms)) return false;
    return fill() > 0;
  }

  //! Buffers the request head up to its blank line, under the limits. With `line_only`, only the
  //! request line.
  Head read_head(const ConnectionLimits& lim, Clock::time_point deadline, bool line_only) {
    size_t scanned = off_;
    int lines = 0;
    for (;;) {
      for (size_t nl; (nl = buf_.find('\n', scanned)) != std::string::npos; scanned = nl + 1) {
        const size_t begin = scanned;
        if (line_only) return Head::Ok;
        if (nl - begin <= 1 && lines > 0)  // the blank line ("\r\n") ends the head
          return nl + 1 - off_ > lim.max_head_bytes ? Head::TooLarge : Head::Ok;
        if (++lines > lim.max_headers + 1) return Head::TooManyHeaders;
      }
      if (buf_.size() - off_ > lim.max_head_bytes) return Head::TooLarge;
      const int ms = ms_until(deadline);
      if (ms == 0 || !wait_fd(fd_, POLLIN, std::min(ms, read_ms_))) return Head::Timeout;
      if (fill() <= 0) return Head::Closed;
    }
  }

  std::string request_line() const {
    const size_t nl = buf_.find('\n', off_);
    return buf_.substr(off_, nl == std::string::npos ? std::string::npos : nl - off_);
  }

 private:
  ssize_t recv_some(char* ptr, size_t size) {
    for (;;) {
      const ssize_t n = ::recv(fd_, ptr, size, 0);
      if (n < 0 && errno == EINTR) continue;
      return n;
    }
  }
  static constexpr size_t kFill = 16384;
  ssize_t fill() {
    char tmp[kFill];
    const ssize_t n = recv_some(tmp, sizeof tmp);
    if (n > 0) buf_.append(tmp, static_cast<size_t>(n));
    return n;
  }
  void consume(size_t n) {
    off_ += n;
    if (off_ == buf_.size()) {
      buf_.clear();
      off_ = 0;
    } else if (off_ > 65536) {
      buf_.erase(0, off_);
      off_ = 0;
    }
  }

  const int fd_, read_ms_, write_ms_;
  std::string buf_;
  size_t off_ = 0;
};

bool is_probe(const std::string& line) {
  for (const char* p : {"GET /livez ", "GET /readyz ", "GET /metrics ", "HEAD /livez ", "HEAD /readyz "})
    if (line.rfind(p, 0) == 0) return true;
  return false;
}

void write_error(httplib::Stream& s, int status, const char* reason, const std::string& code, const std::string& message,
                 bool retry_after) {
  std::string body = "{\"error\": {\"code\": \"" + code + "\", \"message\": \"" + message + "\", \"field\": null}}";
  std::string head = "HTTP/1.1 " + std::to_string(status) + " " + reason +
                     "\r\nContent-Type: application/json\r\nConnection: close\r\nContent-Length: " +
                     std::to_string(body.size()) + "\r\n" + (retry_after ? "Retry-After: 1\r\n" : "") + "\r\n";
  head += body;
  s.write(head.data(), head.size());
}

}  // namespace

std::string socket_address(const sockaddr_storage& a, int* port) {
  char buf[INET6_ADDRSTRLEN] = {0};
  *port = -1;
  if (a.ss_family == AF_INET) {
    auto* s = reinterpret_cast<const sockaddr_in*>(&a);
    inet_ntop(AF_INET, &s->sin_addr, buf, sizeof buf);
    *port = ntohs(s->sin_port);
  } else if (a.ss_family == AF_INET6) {
    auto* s = reinterpret_cast<const sockaddr_in6*>(&a);
    inet_ntop(AF_INET6, &s->sin6_addr, buf, sizeof buf);
    *port = ntohs(s->sin6_port);
  }
  return buf;
}


// Set by the logger (called after each response is written, on the connection's thread).
thread_local bool t_close_after = false;

void HttpServer::set_logger(httplib::Logger logger) {
  httplib::Server::set_logger([logger = std::move(logger)](const httplib::Request& req, const httplib::Response& res) {
    t_close_after = res.get_header_value("Connection") == "close";
    if (logger) logger(req, res);
  });
}

void HttpServer::raise_backlog(int backlog) {
  const socket_t s = svr_sock_;
  if (s != INVALID_SOCKET) ::listen(s, backlog);  // on a listening socket: only the backlog changes
}

bool HttpServer::enter(const std::string& client) {
  std::lock_guard<std::mutex> lock(clients_mutex_);
  ++open_;
  return ++clients_[client] <= limits_.max_client_connections || limits_.max_client_connections <= 0;
}

void HttpServer::leave(const std::string& client) {
  std::lock_guard<std::mutex> lock(clients_mutex_);
  --open_;
  if (--clients_[client] <= 0) clients_.erase(client);
}

bool HttpServer::process_and_close_socket(socket_t sock) {
  const int read_ms = static_cast<int>(read_timeout_sec_ * 1000 + read_timeout_usec_ / 1000);
  const int write_ms = static_cast<int>(write_timeout_sec_ * 1000 + write_timeout_usec_ / 1000);
  BufferedStream strm(sock, read_ms, write_ms);
  std::string client;
  int port = -1;
  strm.get_remote_ip_and_port(client, port);
  const bool within_cap = enter(client);
  // On every way out, an exception's too (a connection counted and never left would hold its
  // client's share of the cap for the server's lifetime): leave, then close, so that a client
  // that sees the close and connects again at once is not counted twice.
  struct Close {
    HttpServer* server;
    const std::string& client;
    socket_t sock;
    ~Close() {
      server->leave(client);
      ::shutdown(sock, SHUT_RDWR);
      ::close(sock);
    }
  } close_on_exit{this, client, sock};
  const auto refuse = [&](int status, const char* reason, const std::string& code, const std::string& msg, bool retry) {
    write_error(strm, status, reason, code, msg, retry);
    if (on_refused) on_refused(status, code);
  };
  const auto head_timeout = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(limits_.head_timeout_s));
  for (size_t n = 0; n < keep_alive_max_count_ && svr_sock_ != INVALID_SOCKET; ++n) {
    if (!strm.wait_request(n == 0 ? read_ms : static_cast<int>(keep_alive_timeout_sec_ * 1000))) break;
    const auto deadline = Clock::now() + head_timeout;
    if (!within_cap) {
      // Over the cap: only a probe is served, and the request line must come at once.
      const bool line = strm.read_head(limits_, std::min(deadline, Clock::now() + std::chrono::milliseconds(500)), true) == Head::Ok;
      if (!line || !is_probe(strm.request_line())) {
        refuse(503, "Service Unavailable", "busy",
               "server: more than " + std::to_string(limits_.max_client_connections) + " connections from this client", true);
        break;
      }
    }
    const Head h = strm.read_head(limits_, deadline, false);
    if (h == Head::Closed || h == Head::Timeout) break;
    if (h != Head::Ok) {
      refuse(431, "Request Header Fields Too Large", "headers_too_large",
             h == Head::TooLarge ? "request: the request line and headers exceed " + std::to_string(limits_.max_head_bytes) + " bytes"
                                 : "request: more than " + std::to_string(limits_.max_headers) + " header lines",
             false);
      break;
    }
    bool closed = false;
    const bool last = n + 1 == keep_alive_max_count_;
    t_close_after = false;
    if (!process_request(strm, last, closed, nullptr) || closed || t_close_after) break;
  }
  return true;
}

}  // namespace dupin::server
