// The Grasshopper Hops endpoints of dupin-server.
#include "hops_routes.h"

#include <string>

#include "core/errors.h"
#include "hops.h"
#include "io/json_stream.h"
#include "memory_estimate.h"

namespace dupin::server {

using httplib::Request;
using httplib::Response;

void HopsRoutes::install(HttpServer& http) {
  http.Get("/", [](const Request&, Response& res) { send_json(res, 200, api::hops::components()); });
  http.Get("/remesh", [](const Request&, Response& res) { send_json(res, 200, api::hops::remesh_metadata()); });
  http.Post("/solve", [this](const Request& req, Response& res, const httplib::ContentReader& reader) {
    solve(req, res, reader, true);
  });
  http.Post("/remesh", [this](const Request& req, Response& res, const httplib::ContentReader& reader) {
    solve(req, res, reader, false);
  });
}

void HopsRoutes::send_failure(Response& res, const Failure& f) const {
  bool internal = false;
  const Failure g = ctx_.replies.record(f, &internal);
  std::string msg = g.message;
  if (!g.field.empty()) msg += " [" + g.field + "]";
  send_json(res, 200, api::hops::failure_answer({msg}));
  res.set_header("X-Dupin-Error", g.code);
  res.set_header("X-Dupin-Status", std::to_string(g.status));
  ctx_.replies.set_headers(res, g);
}

void HopsRoutes::solve(const Request& req, Response& res, const httplib::ContentReader& reader, bool check_pointer) {
  InFlight guard(ctx_.in_flight);
  if (ctx_.draining) {
    ctx_.metrics.rejected("draining");
    return send_failure(res, Failure(ErrorCode::Busy, "server: shutting down, retry on another instance").retry_later().close_connection());
  }
  std::string body;
  Reservation mem(ctx_.budget);
  if (auto f = read_body(req, reader, ctx_.limits, ctx_.budget, body, mem)) return send_failure(res, *f);
  PipelineRunner::Outcome out = ctx_.runner.parse_and_run(req, mem, [&] {
    reserve_or_throw(mem, ctx_.budget, (kBodyFactor + kHopsDomPerBodyByte) * body.size());
    // Depth-bounded while parsing: a deep value would overflow the stack when copied.
    nlohmann::json j = parse_json_bounded(body, "hops", "body");
    std::string().swap(body);
    if (check_pointer) {
      std::string pointer = j.is_object() && j.contains("pointer") && j["pointer"].is_string() ? j["pointer"].get<std::string>() : "";
      if (!api::hops::pointer_is_remesh(pointer))
        throw InvalidInput("hops: unknown component '" + pointer + "' (this server offers /remesh)", "pointer");
    }
    return api::hops::parse_solve(j);
  });
  if (!out.result) return send_failure(res, out.failure);
  send_json(res, 200, api::hops::solve_answer(*out.result));
}

}  // namespace dupin::server
