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

namespace {

// A browser asks for HTML first; Hops (and curl) do not.
bool wants_html(const Request& req) {
  const std::string accept = req.get_header_value("Accept");
  return accept.find("text/html") != std::string::npos;
}

// Where a browser that opens the server's root lands when the viewer is off.
const char* kIndexPage = R"(<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>dupin-server</title><link rel="icon" href="data:,"></head>
<body style="font-family: sans-serif; max-width: 40em; margin: 2em auto">
<h1>dupin-server</h1>
<p>Planar hex-dominant remeshing as a service. The web viewer is not served here
(start the server with <code>DUPIN_VIEWER_DIR</code> pointing at a built viewer).</p>
<ul>
<li><code>POST /v1/remesh</code>: a triangle mesh in (JSON, OBJ, OFF, PLY, STL, Draco), the PHex mesh out</li>
<li><a href="/v1/info"><code>GET /v1/info</code></a>: every parameter with its default, range and meaning; the limits</li>
<li><a href="/readyz"><code>GET /readyz</code></a>, <a href="/livez"><code>/livez</code></a>, <a href="/metrics"><code>/metrics</code></a></li>
<li>Grasshopper Hops: point the Hops component at <code>/remesh</code></li>
</ul></body></html>
)";

}  // namespace

void HopsRoutes::install(HttpServer& http, bool viewer) {
  // Hops lists the components at the root; a browser goes to the viewer (or an index page).
  http.Get("/", [viewer](const Request& req, Response& res) {
    if (!wants_html(req)) return send_json(res, 200, api::hops::components());
    if (viewer) {
      res.status = 303;
      res.set_header("Location", "/viewer/");
      return;
    }
    res.set_content(kIndexPage, "text/html; charset=utf-8");
  });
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
