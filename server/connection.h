// The connection loop of dupin-server: httplib parses and routes each request, this class owns
// the socket between them. httplib 0.11's own loop makes a new stream object per request, so
// bytes a client pipelined behind its first request were read into a buffer that was then
// dropped (three GETs in one write got one answer and a 5 s wait); it bounds neither the number
// nor the total size of header lines (a million headers, 60 MB, were parsed and kept); and every
// connection, however slow or however many from one client, holds a thread until its read
// timeout. Here one buffered stream serves every request of a connection in order; each request
// head is read and measured before httplib sees it (431 above the limits, a deadline for the
// whole head); and a client holding more than `max_client_connections` connections gets 503 on
// the extra ones at once, except for the health probes and /metrics.
#pragma once
#include "http.h"

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <mutex>
#include <string>

namespace dupin::server {

//! The numeric address of a socket address (IPv4 or IPv6) and its port (-1 for other families).
std::string socket_address(const sockaddr_storage& a, int* port);

struct ConnectionLimits {
  int max_headers = 100;              //!< header lines per request (431 above)
  size_t max_head_bytes = 64 * 1024;  //!< request line + headers (431 above)
  double head_timeout_s = 30;         //!< the whole head must arrive within this (then closed)
  int max_client_connections = 64;   //!< open connections per client address (503 above; probes and /metrics exempt)
};

class HttpServer : public httplib::Server {
 public:
  explicit HttpServer(ConnectionLimits limits) : limits_(limits) { set_logger({}); }

  //! httplib's logger, wrapped: a response that says "Connection: close" (a handler that did not
  //! read its body, a refusal) must end the connection, which httplib 0.11 leaves to its caller.
  void set_logger(httplib::Logger logger);

  //! Called for every request refused here (431, 503 over the per-client cap): status and reason.
  std::function<void(int, const std::string&)> on_refused;

  //! A longer accept backlog than httplib's 5, so a burst of connections is not dropped at SYN.
  void raise_backlog(int backlog);

  int open_connections() const { return open_.load(); }

 private:
  bool process_and_close_socket(socket_t sock) override;
  bool enter(const std::string& client);
  void leave(const std::string& client);

  const ConnectionLimits limits_;
  std::mutex clients_mutex_;
  std::map<std::string, int> clients_;  //!< open connections per client address
  std::atomic<int> open_{0};
};

}  // namespace dupin::server
