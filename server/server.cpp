// dupin-server: routes and the server's lifecycle (docs/design.md "Service"); the worker-pool
// hand-off, bodies, replies, the access log and memory estimates have their own files.
#include "server.h"

#include <filesystem>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <mutex>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "access_log.h"
#include "api.h"
#include "body.h"
#include "core/errors.h"
#include "hops.h"
#include "io/json_stream.h"
#include "io/mesh_io.h"
#include "metrics.h"
#include "pipeline.h"
#include "request.h"
#include "memory_budget.h"
#include "memory_estimate.h"
#include "pipeline_runner.h"
#include "reply.h"
#include "worker_pool.h"

// After Eigen (via pipeline.h): httplib pulls in <resolv.h>, whose `_res` macro breaks Eigen.
#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include "connection.h"
#include "gzip.h"
#include "http_pool.h"

#ifndef DUPIN_VERSION
#define DUPIN_VERSION "0.0.0"
#endif

namespace dupin::server {

using Clock = std::chrono::steady_clock;

namespace {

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

}  // namespace

// ---------------------------------------------------------------------------------------------

struct Server::Impl {
  ServerConfig cfg;
  Metrics metrics;
  MemoryBudget budget;
  PipelineRunner runner;  // after the budget: queued jobs hold reservations in it
  const BodyLimits limits;
  AccessLog log;
  FailureReplies replies;
  HttpServer http;
  std::thread thread;
  int port = -1;
  std::atomic<bool> draining{false};
  std::atomic<int> in_flight{0};
  std::mutex listen_mutex;
  std::condition_variable listen_cv;
  bool listening = false;

  static ConnectionLimits connection_limits(const ServerConfig& c) {
    ConnectionLimits l;
    l.max_headers = c.max_headers;
    l.max_head_bytes = static_cast<size_t>(c.max_header_kb) * 1024;
    l.max_client_connections = c.max_client_connections;
    return l;
  }

  explicit Impl(ServerConfig c)
      : cfg(std::move(c)), budget(cfg.memory_budget_bytes()), runner(cfg, budget, metrics),
        limits(BodyLimits::from(cfg)), log(cfg.log_format, metrics), replies(log, metrics, cfg.retry_after_s),
        http(connection_limits(cfg)) {
    http.on_refused = [this](int status, const std::string& code) {
      metrics.error(code);
      if (status == 503) metrics.rejected("client_connections");
    };
    const int threads = cfg.effective_http_threads();
    // Elastic (http_pool.h): slow clients hold only their own threads, up to 8x the core count.
    http.new_task_queue = [threads] {
      return new ElasticThreadPool(static_cast<size_t>(threads), static_cast<size_t>(std::max(8 * threads, 128)));
    };
    http.set_keep_alive_max_count(100);
    http.set_read_timeout(30, 0);
    http.set_write_timeout(30, 0);
    http.set_payload_max_length(limits.max_body);
    routes();
  }

  // -- endpoints ----------------------------------------------------------------------------

  struct InFlight {
    std::atomic<int>& n;
    explicit InFlight(std::atomic<int>& c) : n(c) { ++n; }
    ~InFlight() { --n; }
  };

  void remesh(const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader) {
    InFlight guard(in_flight);
    if (draining) {
      metrics.rejected("draining");
      return replies.send(res, Failure(503, "busy", "server: shutting down, retry on another instance").retry_later().close_connection());
    }
    std::string body;
    Reservation mem(budget);
    if (auto f = read_body(req, reader, limits, budget, body, mem)) return replies.send(res, *f);
    const std::string ct = api::media_type(req.get_header_value("Content-Type"));
    const api::ResponseFormat want = api::response_format(req.get_header_value("Accept"));
    std::multimap<std::string, std::string> query(req.params.begin(), req.params.end());

    PipelineRunner::Outcome out = runner.parse_and_run(req, mem, [&] {
      nlohmann::json qp = api::params_from_query(query);
      MeshFormat fmt = ct.empty() ? sniff_format(body) : format_from_content_type(ct);
      if (fmt == MeshFormat::Unknown)
        throw Error("unsupported_media_type",
                    "request: Content-Type '" + ct + "' is not supported (application/json, model/obj, text/plain, "
                    "model/ply, model/off, model/stl, application/octet-stream for Draco)", "Content-Type");
      const size_t held = kBodyFactor * body.size();
      api::RemeshRequest r;
      if (fmt == MeshFormat::Json) {
        r = api::parse_json_request(body, qp, cfg.max_faces, [&](size_t mesh) { reserve_or_throw(mem, budget, held + mesh); });
      } else {
        reserve_or_throw(mem, budget, held + kMeshPerBodyByte * body.size());
        r = api::parse_mesh_request(body, fmt, qp, cfg.max_faces);
      }
      std::string().swap(body);  // not held while the pipeline runs
      return r;
    });
    if (!out.result) return replies.send(res, out.failure);
    const PipelineResult& r = *out.result;
    {
      char timing[96];
      std::snprintf(timing, sizeof timing, "queue;dur=%.1f, pipeline;dur=%.1f", request_log().queue_s * 1e3, request_log().pipeline_s * 1e3);
      res.set_header("Server-Timing", timing);
    }
    try {
      if (want.kind == api::ResponseKind::Json) {
        send_json(res, 200, api::result_to_json(r));
        return;
      }
      FaceAttributes attr;
      attr.planarity = r.planarity;
      std::string mesh = write_mesh_to_memory(r.mesh, want.mesh_format, attr);
      // Not statistics.planarity_mean: without compute_distance the pipeline sums p / n, which can
      // round differently.
      double psum = 0;
      for (double p : r.planarity) psum += p;
      double total = 0;
      for (auto& t : r.times) total += t.seconds;
      res.set_header("X-Dupin-Vertices", std::to_string(r.mesh.num_vertices()));
      res.set_header("X-Dupin-Faces", std::to_string(r.mesh.num_faces()));
      res.set_header("X-Dupin-Planarity-Max", std::to_string(r.statistics.planarity_max));
      res.set_header("X-Dupin-Planarity-Mean",
                     std::to_string(r.planarity.empty() ? 0.0 : psum / static_cast<double>(r.planarity.size())));
      res.set_header("X-Dupin-Time-S", std::to_string(total));
      res.set_header("X-Dupin-Warnings", std::to_string(r.warnings.size()));
      res.set_header("X-Dupin-Statistics", to_json(r.statistics, false).dump());
      res.status = 200;
      const bool text = want.mesh_format == MeshFormat::Obj || want.mesh_format == MeshFormat::Off;
      if (text && req.get_header_value("Accept-Encoding").find("gzip") != std::string::npos) {
        // httplib compresses only text/* and JSON by itself.
        res.set_header("Content-Encoding", "gzip");
        res.set_header("Vary", "Accept-Encoding");
        res.set_content(gzip_compress(mesh), want.content_type.c_str());
      } else {
        res.set_content(std::move(mesh), want.content_type.c_str());
      }
    } catch (const Error& e) {
      replies.send(res, failure_from(e));
    } catch (const std::exception& e) {
      replies.send(res, {500, "internal", std::string("response: ") + e.what()});
    }
  }

  // Hops answers are always {"values", "errors", "warnings"} with status 200: a stock Hops
  // component shows the errors on the canvas instead of a bare HTTP failure. The error code and
  // the status the REST API would have used go in X-Dupin-Error / X-Dupin-Status.
  void hops_failure(httplib::Response& res, const Failure& f) {
    bool internal = false;
    const Failure g = replies.record(f, &internal);
    std::string msg = g.message;
    if (!g.field.empty()) msg += " [" + g.field + "]";
    send_json(res, 200, api::hops::failure_answer({msg}));
    res.set_header("X-Dupin-Error", g.code);
    res.set_header("X-Dupin-Status", std::to_string(g.status));
    replies.set_headers(res, g);
  }

  void hops_solve(const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader, bool check_pointer) {
    InFlight guard(in_flight);
    if (draining) {
      metrics.rejected("draining");
      return hops_failure(res, Failure(503, "busy", "server: shutting down, retry on another instance").retry_later().close_connection());
    }
    std::string body;
    Reservation mem(budget);
    if (auto f = read_body(req, reader, limits, budget, body, mem)) return hops_failure(res, *f);
    PipelineRunner::Outcome out = runner.parse_and_run(req, mem, [&] {
      reserve_or_throw(mem, budget, (kBodyFactor + kHopsDomPerBodyByte) * body.size());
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
    if (!out.result) return hops_failure(res, out.failure);
    send_json(res, 200, api::hops::solve_answer(*out.result));
  }

  nlohmann::json info() const {
    nlohmann::json params = api::describe_options();
    params["timeout_s"] = {{"type", "number"}, {"default", cfg.timeout_s}, {"min", 0.001}, {"max", cfg.timeout_s},
                           {"description", "time limit for this request in seconds (504 and cancelled above; capped by the server)"}};
    return {{"name", "dupin"},
            {"version", DUPIN_VERSION},
            {"api", "v1"},
            {"description", "planar hex-dominant remeshing (Dupin meshing)"},
            {"params", params},
            {"limits", {{"max_body_bytes", limits.max_body},
                        {"max_decompressed_bytes", limits.max_inflated},
                        {"max_faces", cfg.max_faces},
                        {"max_output_faces", cfg.max_output_faces},
                        {"max_json_depth", kMaxJsonDepth},
                        {"max_json_values_outside_mesh", kMaxJsonDomValues},
                        {"drain_timeout_s", cfg.effective_drain_timeout()},
                        {"max_headers", cfg.max_headers},
                        {"max_header_bytes", cfg.max_header_kb * 1024},
                        {"max_client_connections", cfg.max_client_connections},
                        {"head_timeout_s", ConnectionLimits{}.head_timeout_s},
                        {"memory_budget_bytes", budget.capacity()},
                        {"memory_estimate", {{"bytes_per_body_byte", kBodyFactor},
                                             {"bytes_per_body_byte_parsed_mesh", kMeshPerBodyByte},
                                             {"bytes_per_body_byte_hops", kBodyFactor + kHopsDomPerBodyByte},
                                             {"pipeline_base_bytes", kPipelineBase},
                                             {"bytes_per_triangle", kPerTriangle},
                                             {"bytes_per_triangle_tpi", kPerTriangleTpi},
                                             {"bytes_per_output_face", kPerOutputFace}}},
                        {"timeout_s", cfg.timeout_s},
                        {"workers", runner.pool().workers()},
                        {"queue", runner.pool().capacity()}}},
            {"formats", {{"request", {"application/json", "model/obj", "text/plain", "model/ply", "model/off", "model/stl",
                                      "application/octet-stream"}},
                         {"response", {"application/json", "model/obj", "model/ply", "model/off", "model/stl",
                                       "application/octet-stream"}},
                         {"content_encoding", {"gzip"}}}},
            {"endpoints", {"POST /v1/remesh", "GET /v1/info", "GET /livez", "GET /readyz", "GET /metrics", "GET /",
                           "GET /remesh", "POST /remesh", "POST /solve"}}};
  }

  void routes() {
    using httplib::Request;
    using httplib::Response;
    const bool viewer = !cfg.viewer_dir.empty() && std::filesystem::is_directory(cfg.viewer_dir);
    http.set_pre_routing_handler([this, viewer](const Request& req, Response& res) {
      log.begin();
      // Decoded paths with a NUL or control byte name no resource (and would be truncated).
      for (unsigned char c : req.path)
        if (c < 0x20 || c == 0x7f) {
          replies.send(res, {400, "invalid_input", "request: the path holds a control character", "path"});
          return httplib::Server::HandlerResponse::Handled;
        }
      if (viewer && req.path.rfind("/viewer/", 0) == 0 && !static_path_ok(req.path, "/viewer/", cfg.viewer_dir)) {
        replies.send(res, {404, "not_found", "no such file under /viewer/", "path"});
        return httplib::Server::HandlerResponse::Handled;
      }
      return httplib::Server::HandlerResponse::Unhandled;
    });
    http.Get("/livez", [this](const Request&, Response& res) { send_json(res, 200, {{"status", "ok"}}); });
    // The web viewer (clients/viewer, built by scripts/build.sh) as static files under /viewer/.
    if (viewer) {
      http.set_file_extension_and_mimetype_mapping("js", "text/javascript");
      http.set_file_extension_and_mimetype_mapping("mjs", "text/javascript");
      http.set_mount_point("/viewer/", cfg.viewer_dir);
    }
    http.Get("/viewer", [this, viewer](const Request&, Response& res) {
      if (!viewer)
        return send_json(res, 404, api::error_json("not_found", "the web viewer is not built here: run scripts/build.sh "
                                                   "(needs npm) or set --viewer-dir", "viewer_dir"));
      res.set_redirect("/viewer/");
    });
    http.Get("/readyz", [this](const Request&, Response& res) {
      nlohmann::json j = {{"workers", runner.pool().workers()}, {"workers_busy", runner.pool().busy()}, {"queue_depth", runner.pool().queued()},
                          {"queue_capacity", runner.pool().capacity()}};
      if (draining) {
        j["status"] = "draining";
        send_json(res, 503, j);
      } else if (runner.pool().saturated()) {
        j["status"] = "saturated";
        send_json(res, 503, j);
        res.set_header("Retry-After", retry_after_header(cfg.retry_after_s));
      } else {
        j["status"] = "ready";
        send_json(res, 200, j);
      }
    });
    http.Get("/metrics", [this](const Request&, Response& res) {
      res.set_content(metrics.render(runner.pool().queued(), runner.pool().capacity(), runner.pool().busy(), runner.pool().workers(), in_flight, draining),
                      "text/plain; version=0.0.4; charset=utf-8");
    });
    http.Get("/v1/info", [this](const Request&, Response& res) { send_json(res, 200, info()); });
    http.Get("/v1/remesh", [this](const Request&, Response& res) {
      res.set_header("Allow", "POST");
      replies.send(res, {405, "method_not_allowed", "POST a mesh to /v1/remesh (GET /v1/info describes the parameters)", ""});
    });
    http.Post("/v1/remesh", [this](const Request& req, Response& res, const httplib::ContentReader& reader) { remesh(req, res, reader); });
    // Hops
    http.Get("/", [this](const Request&, Response& res) { send_json(res, 200, api::hops::components()); });
    http.Get("/remesh", [this](const Request&, Response& res) { send_json(res, 200, api::hops::remesh_metadata()); });
    http.Post("/solve", [this](const Request& req, Response& res, const httplib::ContentReader& reader) { hops_solve(req, res, reader, true); });
    http.Post("/remesh", [this](const Request& req, Response& res, const httplib::ContentReader& reader) { hops_solve(req, res, reader, false); });

    // Statuses httplib sets by itself (404, 400 on a bad request line, 413 from the
    // expect-100 check, ...) get the JSON error body too.
    http.set_error_handler(httplib::Server::HandlerWithResponse([this](const Request& req, Response& res) {
      if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
      // A known endpoint asked with a method it does not answer: 405 naming the ones it does.
      if (const std::string allow = allowed_methods(req.path); res.status == 404 && !allow.empty()) {
        res.set_header("Allow", allow);
        replies.send(res, {405, "method_not_allowed", req.method + " is not allowed on " + req.path + " (use " + allow + ")", "method"});
        return httplib::Server::HandlerResponse::Handled;
      }
      const int s = res.status;
      std::string code = s == 404 ? "not_found" : s == 413 ? "too_large" : s == 415 ? "unsupported_media_type"
                       : s == 405 ? "method_not_allowed" : s < 500 ? "invalid_input" : "internal";
      std::string msg = s == 404 ? "no such endpoint (GET /v1/info lists them)"
                      : s == 413 ? "request body too large" : "request rejected with HTTP status " + std::to_string(s);
      request_log().error_code = code;
      res.set_content(safe_dump(api::error_json(code, msg, s == 413 ? "body" : "")), "application/json");
      return httplib::Server::HandlerResponse::Handled;
    }));
    http.set_exception_handler([this](const Request&, Response& res, std::exception_ptr ep) {
      std::string what = "unknown exception";
      try {
        if (ep) std::rethrow_exception(ep);
      } catch (const std::exception& e) {
        what = e.what();
      } catch (...) {
      }
      replies.send(res, {500, "internal", what});
    });
    // Refuse an oversized upload before the client sends it (curl waits for 100 Continue).
    http.set_expect_100_continue_handler([this](const Request& req, Response& res) {
      if (req.has_header("Content-Length") &&
          std::strtoull(req.get_header_value("Content-Length").c_str(), nullptr, 10) > limits.max_body) {
        res.status = 413;
        res.set_header("Connection", "close");
        return 413;
      }
      return 100;
    });
    http.set_logger([this](const Request& req, const Response& res) { log.finish(req, res); });
  }

};

// ---------------------------------------------------------------------------------------------

Server::Server(ServerConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {}

Server::~Server() {
  stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

int Server::bind() {
  auto& i = *impl_;
  if (i.cfg.port == 0) {
    i.port = i.http.bind_to_any_port(i.cfg.host);
    if (i.port < 0) throw std::runtime_error("dupin-server: cannot bind " + i.cfg.host);
  } else {
    if (!i.http.bind_to_port(i.cfg.host, i.cfg.port))
      throw std::runtime_error("dupin-server: cannot bind " + i.cfg.host + ":" + std::to_string(i.cfg.port));
    i.port = i.cfg.port;
  }
  i.http.raise_backlog(1024);
  return i.port;
}

void Server::listen() {
  {
    std::lock_guard<std::mutex> lock(impl_->listen_mutex);
    impl_->listening = true;
  }
  impl_->listen_cv.notify_all();
  impl_->http.listen_after_bind();
}

int Server::start() {
  int p = bind();
  impl_->thread = std::thread([this] { listen(); });
  std::unique_lock<std::mutex> lock(impl_->listen_mutex);
  impl_->listen_cv.wait(lock, [&] { return impl_->listening; });
  lock.unlock();
  // listen_after_bind sets is_running before its accept loop; wait for it.
  for (int k = 0; k < 400 && !impl_->http.is_running(); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  return p;
}

bool Server::drain_and_stop() {
  auto& i = *impl_;
  i.draining = true;
  const auto idle = [&] { return i.in_flight == 0 && i.runner.pool().busy() == 0 && i.runner.pool().queued() == 0; };
  const auto wait_until = [&](Clock::time_point until) {
    while (Clock::now() < until && !idle()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  };
  wait_until(Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(i.cfg.effective_drain_timeout())));
  if (!idle()) {
    // The deadline is a bound on exit: cancel what is left and give the stages a second to notice.
    i.runner.cancel_all();
    wait_until(Clock::now() + std::chrono::seconds(1));
  }
  const bool clean = i.runner.pool().busy() == 0 && i.runner.pool().queued() == 0;
  i.http.stop();
  return clean;
}

void Server::stop() {
  if (impl_->http.is_running()) impl_->http.stop();
}

int Server::port() const { return impl_->port; }
bool Server::draining() const { return impl_->draining; }
int Server::busy_workers() const { return impl_->runner.pool().busy() + impl_->runner.pool().queued(); }
const ServerConfig& Server::config() const { return impl_->cfg; }
Metrics& Server::metrics() { return impl_->metrics; }

void Server::set_test_hook(std::function<void(const CancelToken&)> hook) {
  impl_->runner.set_test_hook(std::move(hook));
}

}  // namespace dupin::server
