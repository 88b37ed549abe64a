// The access log of dupin-server: one line per request on stderr (json or text) with what the
// handlers noted in the request's context, the request metrics, and internal errors under an id.
#pragma once
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>
#include <utility>

#include "http.h"

namespace dupin::server {

class Metrics;

//! What one request's handlers note for its log line.
struct RequestLog {
  bool started = false;
  std::chrono::steady_clock::time_point start;
  int faces_in = -1, faces_out = -1;
  size_t body_bytes = 0;                 //!< as read (inflated)
  double queue_s = -1, pipeline_s = -1;  //!< waiting for a worker; run_pipeline itself
  std::string error_code, error_id;
};

//! The current request's context. httplib runs routing, the handler and the logger of one
//! request on the same connection thread, so a thread_local carries it.
RequestLog& request_log();

class AccessLog {
 public:
  //! `format`: "json", "text" or "none" (no lines; the metrics are still counted).
  AccessLog(std::string format, Metrics& metrics) : format_(std::move(format)), metrics_(metrics) {}
  AccessLog(const AccessLog&) = delete;
  AccessLog& operator=(const AccessLog&) = delete;

  //! A request arrives (before routing): a fresh request_log() whose clock starts now.
  void begin();
  //! The response is sent: the request metrics, the log line, memory back to the system after a
  //! big request; then request_log() is reset.
  void finish(const httplib::Request& req, const httplib::Response& res);
  //! Logs an internal error's detail under a new id, which becomes request_log().error_id.
  void log_internal(const std::string& what);

 private:
  std::string line(const httplib::Request& req, const httplib::Response& res, double seconds) const;
  void write(std::string line);

  const std::string format_;
  Metrics& metrics_;
  std::mutex mutex_;  //!< one line at a time
};

}  // namespace dupin::server
