// dupin-server: routes, the worker-pool hand-off and the server's lifecycle (docs/design.md
// "Service"); bodies, replies, the access log and memory estimates have their own files.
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
#include "reply.h"
#include "worker_pool.h"

// After Eigen (via pipeline.h): httplib pulls in <resolv.h>, whose `_res` macro breaks Eigen.
#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include "connection.h"
#include "gzip.h"
#include "http_pool.h"
#include "peer.h"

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

// One pipeline run handed from a connection thread to a worker.
struct Job {
  CancelToken token;
  api::RemeshRequest request;
  std::mutex mutex;
  std::condition_variable cv;
  bool done = false;
  std::optional<PipelineResult> result;
  std::exception_ptr error;
  Clock::time_point submitted = Clock::now(), started, finished;
  std::unique_ptr<Reservation> memory;  //!< the pipeline's estimate, held until the job ends (not the answer)
};

}  // namespace

// ---------------------------------------------------------------------------------------------

struct Server::Impl {
  ServerConfig cfg;
  WorkerPool pool;
  Metrics metrics;
  MemoryBudget budget;
  const BodyLimits limits;
  AccessLog log;
  FailureReplies replies;
  HttpServer http;
  std::thread thread;
  int port = -1;
  std::atomic<bool> draining{false};
  std::atomic<int> in_flight{0};
  std::mutex hook_mutex;
  std::function<void(const CancelToken&)> test_hook;
  // Tokens of every job submitted and not finished, so the drain can cancel them at its deadline.
  std::mutex jobs_mutex;
  std::set<CancelToken*> job_tokens;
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
      : cfg(std::move(c)), pool(cfg.effective_workers(), cfg.queue), budget(cfg.memory_budget_bytes()),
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

  // -- running a pipeline -------------------------------------------------------------------

  struct Outcome {
    std::optional<PipelineResult> result;
    Failure failure;
  };

  void apply_limits(api::RemeshRequest& r) {
    if (r.request_params.is_object())
      for (auto it = r.request_params.begin(); it != r.request_params.end(); ++it)
        if (it.key().rfind("_test_", 0) == 0 && !cfg.test_hooks)
          throw InvalidInput("params: unknown parameter '" + it.key() + "' (GET /v1/info lists them)", "params." + it.key());
    r.options.validate.max_faces = std::min(r.options.validate.max_faces, cfg.max_faces);
    const long long max_f = r.options.validate.max_faces;
    // Each face is at least one triangle: a raw count above the limit is too large already.
    if (static_cast<long long>(r.mesh.F.size()) > max_f)
      throw TooLarge("request: " + std::to_string(r.mesh.F.size()) + " faces exceed the limit of " + std::to_string(max_f), "faces");
    if (static_cast<long long>(r.mesh.V.size()) > 3 * max_f + 3)
      throw TooLarge("request: " + std::to_string(r.mesh.V.size()) + " vertices exceed the limit of " +
                         std::to_string(3 * max_f + 3), "vertices");
    request_log().faces_in = static_cast<int>(r.mesh.F.size());
  }

  // No draining check here: the handlers refuse new requests on arrival, and one that arrived
  // before SIGTERM is in flight (drain waits for it) even while its body is still being parsed.
  Outcome run(const httplib::Request& req, api::RemeshRequest&& request, Reservation& parse_mem) {
    Outcome out;
    apply_limits(request);
    const double timeout = request.timeout_s > 0 ? std::min(request.timeout_s, cfg.timeout_s) : cfg.timeout_s;
    double sleep_ms = 0;
    if (cfg.test_hooks && request.request_params.contains("_test_sleep_ms")) {
      const auto& v = request.request_params["_test_sleep_ms"];
      sleep_ms = v.is_number() ? v.get<double>() : std::atof(v.is_string() ? v.get<std::string>().c_str() : "0");
    }
    // _test_fail_stage=<stage> (test hooks only): the pipeline throws a plain std::runtime_error
    // when that stage starts, as a bug in a stage would (reliability tests: 500 with an id).
    ProgressCallback progress;
    if (cfg.test_hooks && request.request_params.contains("_test_fail_stage")) {
      const auto& v = request.request_params["_test_fail_stage"];
      std::string stage = v.is_string() ? v.get<std::string>() : v.dump();
      progress = [stage](const std::string& name, double) {
        if (name == stage) throw std::runtime_error("test hook: failure injected into stage " + name);
      };
    }
    std::function<void(const CancelToken&)> hook;
    {
      std::lock_guard<std::mutex> lock(hook_mutex);
      hook = test_hook;
    }
    auto job = std::make_shared<Job>();
    job->request = std::move(request);
    job->request.options.max_output_faces = cfg.max_output_faces;
    // The job holds its pipeline's estimate (which includes its mesh) until it ends, even after
    // a 504: a cancelled stage still holds its memory until it notices.
    parse_mem.resize(0);
    job->memory = std::make_unique<Reservation>(budget);
    if (const size_t est = pipeline_estimate(job->request); !job->memory->resize(est)) {
      metrics.rejected("memory");
      out.failure = over_budget(budget, est);
      out.failure.close = false;
      return out;
    }
    {
      std::lock_guard<std::mutex> lock(jobs_mutex);
      job_tokens.insert(&job->token);
    }
    const bool accepted = pool.try_submit([this, job, hook, sleep_ms, progress] {
      job->started = Clock::now();
      try {
        check_cancel(&job->token, "server");
        if (hook) hook(job->token);
        for (auto until = Clock::now() + std::chrono::microseconds(static_cast<long long>(sleep_ms * 1000));
             Clock::now() < until;) {
          check_cancel(&job->token, "server");
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        auto r = run_pipeline(job->request.mesh, job->request.options, progress, &job->token);
        std::lock_guard<std::mutex> lock(job->mutex);
        job->result = std::move(r);
      } catch (...) {
        std::lock_guard<std::mutex> lock(job->mutex);
        job->error = std::current_exception();
      }
      {
        std::lock_guard<std::mutex> lock(jobs_mutex);
        job_tokens.erase(&job->token);
      }
      job->memory.reset();
      std::lock_guard<std::mutex> lock(job->mutex);
      job->finished = Clock::now();
      job->done = true;
      job->cv.notify_all();
    });
    if (!accepted) {
      {
        std::lock_guard<std::mutex> lock(jobs_mutex);
        job_tokens.erase(&job->token);
      }
      metrics.rejected("queue_full");
      out.failure = Failure(503, "busy", "server: all " + std::to_string(pool.workers()) + " workers busy and " +
                                      std::to_string(pool.capacity()) + " jobs queued; retry later").retry_later();
      return out;
    }
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout));
    int fd = -2;  // looked up on the first tick: most requests finish before
    std::unique_lock<std::mutex> lock(job->mutex);
    while (!job->done) {
      job->cv.wait_for(lock, std::chrono::milliseconds(25));
      if (job->done) break;
      if (Clock::now() >= deadline) {
        job->token.cancel();
        metrics.cancelled("timeout");
        std::ostringstream m;
        m << "server: the request took longer than " << timeout << " s and was cancelled";
        out.failure = {504, "timeout", m.str(), "params.timeout_s"};
        return out;
      }
      if (fd == -2) {
        lock.unlock();
        fd = find_connection_fd(req);
        lock.lock();
      }
      if (peer_gone(fd)) {
        job->token.cancel();
        metrics.cancelled("disconnect");
        out.failure = Failure(499, "cancelled", "server: client closed the connection").close_connection();
        return out;
      }
    }
    if (job->result) {
      out.result = std::move(job->result);
      for (auto& t : out.result->times) metrics.stage(t.stage, t.seconds);
      request_log().faces_out = out.result->mesh.num_faces();
      request_log().queue_s = std::chrono::duration<double>(job->started - job->submitted).count();
      request_log().pipeline_s = std::chrono::duration<double>(job->finished - job->started).count();
      return out;
    }
    try {
      std::rethrow_exception(job->error);
    } catch (const Error& e) {
      out.failure = failure_from(e);
    } catch (const std::bad_alloc&) {
      out.failure = {500, "internal", "out of memory"};
    } catch (const std::exception& e) {
      out.failure = {500, "internal", std::string("pipeline: ") + e.what()};
    } catch (...) {
      out.failure = {500, "internal", "pipeline: unknown exception"};
    }
    return out;
  }

  // Parses with `parse`, runs, and turns every exception into a Failure.
  template <class Parse>
  Outcome parse_and_run(const httplib::Request& req, Reservation& mem, Parse&& parse) {
    Outcome out;
    try {
      api::RemeshRequest r = parse();
      return run(req, std::move(r), mem);
    } catch (const Error& e) {
      out.failure = failure_from(e);
    } catch (const nlohmann::json::exception& e) {
      out.failure = {400, "invalid_input", std::string("request: ") + e.what(), "body"};
    } catch (const std::bad_alloc&) {
      out.failure = {413, "too_large", "request: not enough memory for this mesh", "body"};
    } catch (const std::exception& e) {
      out.failure = {500, "internal", std::string("request: ") + e.what()};
    }
    return out;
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

    Outcome out = parse_and_run(req, mem, [&] {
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
    Outcome out = parse_and_run(req, mem, [&] {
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
                        {"workers", pool.workers()},
                        {"queue", pool.capacity()}}},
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
      nlohmann::json j = {{"workers", pool.workers()}, {"workers_busy", pool.busy()}, {"queue_depth", pool.queued()},
                          {"queue_capacity", pool.capacity()}};
      if (draining) {
        j["status"] = "draining";
        send_json(res, 503, j);
      } else if (pool.saturated()) {
        j["status"] = "saturated";
        send_json(res, 503, j);
        res.set_header("Retry-After", retry_after_header(cfg.retry_after_s));
      } else {
        j["status"] = "ready";
        send_json(res, 200, j);
      }
    });
    http.Get("/metrics", [this](const Request&, Response& res) {
      res.set_content(metrics.render(pool.queued(), pool.capacity(), pool.busy(), pool.workers(), in_flight, draining),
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
  const auto idle = [&] { return i.in_flight == 0 && i.pool.busy() == 0 && i.pool.queued() == 0; };
  const auto wait_until = [&](Clock::time_point until) {
    while (Clock::now() < until && !idle()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  };
  wait_until(Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(i.cfg.effective_drain_timeout())));
  if (!idle()) {
    // The deadline is a bound on exit: cancel what is left and give the stages a second to notice.
    {
      std::lock_guard<std::mutex> lock(i.jobs_mutex);
      for (CancelToken* t : i.job_tokens) t->cancel();
    }
    wait_until(Clock::now() + std::chrono::seconds(1));
  }
  const bool clean = i.pool.busy() == 0 && i.pool.queued() == 0;
  i.http.stop();
  return clean;
}

void Server::stop() {
  if (impl_->http.is_running()) impl_->http.stop();
}

int Server::port() const { return impl_->port; }
bool Server::draining() const { return impl_->draining; }
int Server::busy_workers() const { return impl_->pool.busy() + impl_->pool.queued(); }
const ServerConfig& Server::config() const { return impl_->cfg; }
Metrics& Server::metrics() { return impl_->metrics; }

void Server::set_test_hook(std::function<void(const CancelToken&)> hook) {
  std::lock_guard<std::mutex> lock(impl_->hook_mutex);
  impl_->test_hook = std::move(hook);
}

}  // namespace dupin::server
