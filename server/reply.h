// Responses of dupin-server: JSON bodies, and the Failure a handler builds when a request fails,
// sent as the REST error body (an internal error is logged under an id and only the id is sent).
#pragma once
#include <nlohmann/json.hpp>

#include <string>
#include <utility>

#include "core/errors.h"
#include "http.h"

namespace dupin::server {

class AccessLog;
class Metrics;

//! A request's failure: status, the error JSON's members, and what else the response carries.
struct Failure {
  Failure() = default;
  Failure(int status_code, std::string error_code, std::string what, std::string element = {})
      : status(status_code), code(std::move(error_code)), message(std::move(what)), field(std::move(element)) {}
  //! With the code's HTTP status and wire token (api/error_codes.h).
  Failure(ErrorCode error_code, std::string what, std::string element = {});
  //! Also sends Retry-After: the server is busy, the same request may succeed later.
  Failure& retry_later() {
    retry_after = true;
    return *this;
  }
  //! Also closes the connection: the body was not read completely.
  Failure& close_connection() {
    close = true;
    return *this;
  }

  int status = 500;
  std::string code, message, field;
  bool retry_after = false;
  bool close = false;
};

//! The status and members of a dupin::Error (api/error_codes.h); busy ones say Retry-After.
Failure failure_from(const Error& e);

//! Messages and logged paths may carry the client's bytes (invalid UTF-8): nlohmann's dump()
//! would throw (a 500, or std::terminate in the access logger); this replaces them with U+FFFD.
std::string safe_dump(const nlohmann::json& j);

void send_json(httplib::Response& res, int status, const nlohmann::json& j);

class FailureReplies {
 public:
  FailureReplies(AccessLog& log, Metrics& metrics, double retry_after_s)
      : log_(log), metrics_(metrics), retry_after_s_(retry_after_s) {}

  //! The REST answer: `f.status` with {"error": {"code", "message", "field"}}.
  void send(httplib::Response& res, const Failure& f) const;
  //! Counts `f` and notes its code for the access log. An internal failure (5xx other than busy,
  //! timeout, cancelled) is logged with its detail under a new id and comes back with a message
  //! naming only the id; *internal says whether it was one.
  Failure record(Failure f, bool* internal) const;
  //! Retry-After and Connection: close, as `f` asks.
  void set_headers(httplib::Response& res, const Failure& f) const;

 private:
  AccessLog& log_;
  Metrics& metrics_;
  const double retry_after_s_;
};

//! Retry-After in whole seconds, rounded up.
std::string retry_after_header(double seconds);

}  // namespace dupin::server
