// dupin-server: the REST service (docs/architecture.md). HTTP (cpp-httplib) in front of a
// bounded worker pool that runs run_pipeline; nothing is kept between requests.
//
// Endpoints: POST /v1/remesh, GET /v1/info, /livez, /readyz, /metrics; Grasshopper Hops at
// GET /, GET /remesh, POST /solve and POST /remesh. api/openapi.yaml describes them.
#pragma once
#include <functional>
#include <memory>
#include <string>

#include "config.h"
#include "core/cancel.h"

namespace dupin::server {

class Metrics;

class Server {
 public:
  explicit Server(ServerConfig config);
  ~Server();  //!< stops at once if still running (use drain_and_stop for a graceful end)
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  //! Binds the listening socket; returns the port (the chosen one when config.port == 0).
  //! Throws std::runtime_error when the address cannot be bound.
  int bind();
  //! Serves until stopped (blocks). Call bind() first.
  void listen();
  //! bind() + listen() on a background thread; returns the port once the server accepts.
  int start();

  //! Graceful stop (SIGTERM): /readyz answers 503 and new work 503, in-flight requests finish
  //! (at most config.effective_drain_timeout() seconds; then every job is cancelled and given
  //! one more second), then the listener closes and listen() returns. Safe to call from any
  //! thread, once. Returns whether every job ended; if not, the caller should exit without
  //! joining the workers (a stage that ignores its cancel token must not hold the process).
  bool drain_and_stop();
  //! Immediate stop: closes the listener; requests in handlers still finish.
  void stop();

  int port() const;
  bool draining() const;
  int busy_workers() const;  //!< pipelines running now
  const ServerConfig& config() const;
  Metrics& metrics();

  //! Test hook run on the worker before each pipeline (e.g. to block until released); gets the
  //! job's cancel token. Not reachable over HTTP.
  void set_test_hook(std::function<void(const CancelToken&)> hook);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dupin::server
