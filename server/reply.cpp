// Responses of dupin-server: JSON bodies and REST error answers.
#include "reply.h"

#include <cmath>

#include "access_log.h"
#include "api.h"
#include "core/errors.h"
#include "metrics.h"

namespace dupin::server {

Failure::Failure(ErrorCode error_code, std::string what, std::string element)
    : Failure(api::http_status(error_code), api::wire_name(error_code), std::move(what), std::move(element)) {}

Failure failure_from(const Error& e) {
  Failure f(e.code(), e.what(), e.field());
  f.retry_after = e.code() == ErrorCode::Busy;
  return f;
}

std::string safe_dump(const nlohmann::json& j) { return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace); }

void send_json(httplib::Response& res, int status, const nlohmann::json& j) {
  res.status = status;
  res.set_content(safe_dump(j), "application/json");
}

std::string retry_after_header(double seconds) { return std::to_string(static_cast<int>(std::ceil(seconds))); }

Failure FailureReplies::record(Failure f, bool* internal) const {
  *internal = f.status >= 500 && f.code != api::wire_name(ErrorCode::Busy) &&
              f.code != api::wire_name(ErrorCode::Timeout) && f.code != api::wire_name(ErrorCode::Cancelled);
  if (*internal) {
    log_.log_internal(f.message);
    f.message = "internal error (id " + request_log().error_id + ")";
  }
  request_log().error_code = f.code;
  metrics_.error(f.code);
  return f;
}

void FailureReplies::set_headers(httplib::Response& res, const Failure& f) const {
  if (f.retry_after) res.set_header("Retry-After", retry_after_header(retry_after_s_));
  if (f.close) res.set_header("Connection", "close");
}

void FailureReplies::send(httplib::Response& res, const Failure& f) const {
  bool internal = false;
  Failure g = record(f, &internal);
  if (internal) g.field.clear();
  send_json(res, g.status, api::error_json(g.code, g.message, g.field));
  set_headers(res, g);
}

}  // namespace dupin::server
