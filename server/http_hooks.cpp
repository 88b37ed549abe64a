// What dupin-server runs around its routes: path guards, OPTIONS and CORS, error bodies, Expect,
// the access log.
#include "http_hooks.h"

#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>

#include "api.h"
#include "cors.h"

namespace dupin::server {
namespace {

using httplib::Request;
using httplib::Response;
using HandlerResponse = httplib::Server::HandlerResponse;

// The methods each endpoint answers (for 405 and its Allow header); empty for unknown paths.
std::string allowed_methods(const std::string& path) {
  if (path == "/v1/remesh" || path == "/solve") return "POST";
  if (path == "/remesh") return "GET, POST";
  if (path == "/v1/info" || path == "/livez" || path == "/readyz" || path == "/metrics" || path == "/" || path == "/viewer")
    return "GET";
  return {};
}

// A static-file path the viewer may serve: httplib decodes %00 into a NUL that the file system
// call then truncates at ("index.html\0.png" opened index.html), so the decoded path is checked
// before it reaches the file handler: no control bytes, no backslash, no "." or ".." segment, and
// the resolved file (symlinks followed) inside the folder.
bool static_path_ok(const std::string& path, const std::string& prefix, const std::string& dir) {
  for (unsigned char c : path)
    if (c < 0x20 || c == 0x7f || c == '\\') return false;
  std::string rest = path.substr(prefix.size());
  size_t start = 0;
  while (start <= rest.size()) {
    size_t end = rest.find('/', start);
    if (end == std::string::npos) end = rest.size();
    const std::string seg = rest.substr(start, end - start);
    if (seg == "." || seg == "..") return false;
    start = end + 1;
  }
  std::error_code ec;
  const auto root = std::filesystem::weakly_canonical(dir, ec);
  if (ec) return false;
  const auto file = std::filesystem::weakly_canonical(root / rest, ec);
  if (ec) return false;
  const auto rel = file.lexically_relative(root);
  return !rel.empty() && *rel.begin() != "..";
}

// OPTIONS: a CORS preflight from an allowed origin gets the endpoint's methods and the headers
// asked for; from any other origin a 403 that says why (the browser then blocks the call). A
// plain OPTIONS (no preflight) lists the methods.
void answer_options(ServerContext& ctx, const CorsPolicy& cors, const Request& req, Response& res) {
  const std::string allow = allowed_methods(req.path);
  if (allow.empty()) {
    ctx.replies.send(res, Failure(404, "not_found", "no such endpoint (GET /v1/info lists them)", "path"));
    return;
  }
  const std::string origin = req.get_header_value("Origin");
  if (origin.empty() || !req.has_header("Access-Control-Request-Method")) {
    res.set_header("Allow", allow + ", OPTIONS");
    res.status = 204;
    return;
  }
  if (!cors.allows(origin)) {
    ctx.replies.send(res, Failure(403, "cors_origin_not_allowed",
                                  "cors: origin '" + origin + "' may not call this server from a browser " +
                                      (cors.enabled() ? "(not in DUPIN_CORS_ORIGINS)" : "(DUPIN_CORS_ORIGINS is not set)"),
                                  "Origin"));
    return;
  }
  const PreflightHeaders h = preflight_headers(allow, req.get_header_value("Access-Control-Request-Headers"));
  res.set_header("Access-Control-Allow-Methods", h.allow_methods);
  if (!h.allow_headers.empty()) res.set_header("Access-Control-Allow-Headers", h.allow_headers);
  res.set_header("Access-Control-Max-Age", std::to_string(h.max_age_s));
  res.status = 204;
}

// Every answer to an allowed origin says so (errors too: the page must be able to read them).
void add_cors_headers(const CorsPolicy& cors, const Request& req, Response& res) {
  const std::string origin = req.get_header_value("Origin");
  if (!cors.allows(origin)) return;
  res.set_header("Access-Control-Allow-Origin", origin);
  res.set_header("Vary", res.has_header("Vary") ? res.get_header_value("Vary") + ", Origin" : "Origin");
  if (req.method != "OPTIONS") res.set_header("Access-Control-Expose-Headers", exposed_headers());
}

HandlerResponse before_routing(ServerContext& ctx, const CorsPolicy& cors, bool viewer, const Request& req,
                               Response& res) {
  ctx.log.begin();
  // Decoded paths with a NUL or control byte name no resource (and would be truncated).
  for (unsigned char c : req.path)
    if (c < 0x20 || c == 0x7f) {
      ctx.replies.send(res, Failure(ErrorCode::InvalidInput, "request: the path holds a control character", "path"));
      return HandlerResponse::Handled;
    }
  if (req.method == "OPTIONS") {
    answer_options(ctx, cors, req, res);
    return HandlerResponse::Handled;
  }
  if (viewer && req.path.rfind("/viewer/", 0) == 0 && !static_path_ok(req.path, "/viewer/", ctx.cfg.viewer_dir)) {
    ctx.replies.send(res, Failure(404, "not_found", "no such file under /viewer/", "path"));
    return HandlerResponse::Handled;
  }
  return HandlerResponse::Unhandled;
}

// Statuses httplib sets by itself (404, 400 on a bad request line, 413 from the expect-100
// check, ...) get the JSON error body too.
HandlerResponse on_error_status(ServerContext& ctx, const Request& req, Response& res) {
  if (!res.body.empty()) return HandlerResponse::Unhandled;
  // A known endpoint asked with a method it does not answer: 405 naming the ones it does.
  if (const std::string allow = allowed_methods(req.path); res.status == 404 && !allow.empty()) {
    res.set_header("Allow", allow);
    ctx.replies.send(res, Failure(405, "method_not_allowed",
                                  req.method + " is not allowed on " + req.path + " (use " + allow + ")", "method"));
    return HandlerResponse::Handled;
  }
  const int s = res.status;
  std::string code = s == 404 ? "not_found" : s == 413 ? "too_large" : s == 415 ? "unsupported_media_type"
                   : s == 405 ? "method_not_allowed" : s < 500 ? "invalid_input" : "internal";
  std::string msg = s == 404 ? "no such endpoint (GET /v1/info lists them)"
                  : s == 413 ? "request body too large" : "request rejected with HTTP status " + std::to_string(s);
  request_log().error_code = code;
  res.set_content(safe_dump(api::error_json(code, msg, s == 413 ? "body" : "")), "application/json");
  return HandlerResponse::Handled;
}

void on_exception(ServerContext& ctx, Response& res, std::exception_ptr ep) {
  std::string what = "unknown exception";
  try {
    if (ep) std::rethrow_exception(ep);
  } catch (const std::exception& e) {
    what = e.what();
  } catch (...) {
  }
  ctx.replies.send(res, Failure(ErrorCode::Internal, what));
}

// Refuses an oversized upload before the client sends it (curl waits for 100 Continue).
int on_expect_100(const ServerContext& ctx, const Request& req, Response& res) {
  if (req.has_header("Content-Length") &&
      std::strtoull(req.get_header_value("Content-Length").c_str(), nullptr, 10) > ctx.limits.max_body) {
    res.status = 413;
    res.set_header("Connection", "close");
    return 413;
  }
  return 100;
}

}  // namespace

void install_http_hooks(HttpServer& http, ServerContext& ctx, bool viewer) {
  const CorsPolicy cors = parse_cors_origins(ctx.cfg.cors_origins);
  http.set_pre_routing_handler([&ctx, cors, viewer](const Request& req, Response& res) {
    return before_routing(ctx, cors, viewer, req, res);
  });
  if (cors.enabled())
    http.set_post_routing_handler([cors](const Request& req, Response& res) { add_cors_headers(cors, req, res); });
  http.set_error_handler(httplib::Server::HandlerWithResponse(
      [&ctx](const Request& req, Response& res) { return on_error_status(ctx, req, res); }));
  http.set_exception_handler(
      [&ctx](const Request&, Response& res, std::exception_ptr ep) { on_exception(ctx, res, std::move(ep)); });
  http.set_expect_100_continue_handler(
      [&ctx](const Request& req, Response& res) { return on_expect_100(ctx, req, res); });
  http.set_logger([&ctx](const Request& req, const Response& res) { ctx.log.finish(req, res); });
}

}  // namespace dupin::server
