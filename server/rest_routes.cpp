// The REST API of dupin-server: /v1/remesh, /v1/info, probes, metrics, the viewer.
#include "rest_routes.h"

#include <cstdio>

#include "api.h"
#include "core/errors.h"
#include "gzip.h"
#include "io/json_stream.h"
#include "io/mesh_io.h"
#include "io/sheets.h"
#include "media_type.h"
#include "memory_estimate.h"
#include "progress_stream.h"

#ifndef DUPIN_VERSION
#define DUPIN_VERSION "0.0.0"
#endif

namespace dupin::server {

using httplib::Request;
using httplib::Response;

namespace {

// The fabrication stage's cut sheets as SVG or DXF, with its summary in X-Dupin-* headers.
void send_sheets(Response& res, const PipelineResult& r, const api::ResponseFormat& want) {
  res.set_header("X-Dupin-Faces", std::to_string(r.mesh.num_faces()));
  res.set_header("X-Dupin-Panel-Types", std::to_string(r.fabrication.statistics.panel_types));
  res.set_header("X-Dupin-Sheets", std::to_string(r.fabrication.sheets.num_sheets));
  res.set_header("X-Dupin-Warnings", std::to_string(r.warnings.size()));
  res.status = 200;
  res.set_content(write_sheets_to_memory(r.fabrication.sheets, want.sheet_format), want.content_type.c_str());
}

}  // namespace

void RestRoutes::install(HttpServer& http, bool viewer) {
  http.Get("/livez", [](const Request&, Response& res) { send_json(res, 200, {{"status", "ok"}}); });
  // The web viewer (clients/viewer, built by scripts/build.sh) as static files under /viewer/.
  if (viewer) {
    http.set_file_extension_and_mimetype_mapping("js", "text/javascript");
    http.set_file_extension_and_mimetype_mapping("mjs", "text/javascript");
    http.set_mount_point("/viewer/", ctx_.cfg.viewer_dir);
  }
  http.Get("/viewer", [viewer](const Request&, Response& res) {
    if (!viewer)
      return send_json(res, 404, api::error_json("not_found", "the web viewer is not built here: run scripts/build.sh "
                                                 "(needs npm) or set --viewer-dir", "viewer_dir"));
    res.set_redirect("/viewer/");
  });
  http.Get("/readyz", [this](const Request&, Response& res) { readyz(res); });
  http.Get("/metrics", [this](const Request&, Response& res) {
    const WorkerPool& pool = ctx_.runner.pool();
    res.set_content(ctx_.metrics.render(pool.queued(), pool.capacity(), pool.busy(), pool.workers(), ctx_.in_flight,
                                        ctx_.draining),
                    "text/plain; version=0.0.4; charset=utf-8");
  });
  http.Get("/v1/info", [this](const Request&, Response& res) { send_json(res, 200, info()); });
  http.Get("/v1/remesh", [this](const Request&, Response& res) {
    res.set_header("Allow", "POST");
    ctx_.replies.send(res, Failure(405, "method_not_allowed",
                                   "POST a mesh to /v1/remesh (GET /v1/info describes the parameters)"));
  });
  http.Post("/v1/remesh", [this](const Request& req, Response& res, const httplib::ContentReader& reader) {
    remesh(req, res, reader);
  });
}

void RestRoutes::readyz(Response& res) const {
  const WorkerPool& pool = ctx_.runner.pool();
  nlohmann::json j = {{"workers", pool.workers()}, {"workers_busy", pool.busy()}, {"queue_depth", pool.queued()},
                      {"queue_capacity", pool.capacity()}};
  if (ctx_.draining) {
    j["status"] = "draining";
    send_json(res, 503, j);
  } else if (pool.saturated()) {
    j["status"] = "saturated";
    send_json(res, 503, j);
    res.set_header("Retry-After", retry_after_header(ctx_.cfg.retry_after_s));
  } else {
    j["status"] = "ready";
    send_json(res, 200, j);
  }
}

void RestRoutes::remesh(const Request& req, Response& res, const httplib::ContentReader& reader) {
  auto guard = std::make_shared<InFlight>(ctx_.in_flight);  // a stream holds it until its end
  if (ctx_.draining) {
    ctx_.metrics.rejected("draining");
    return ctx_.replies.send(
        res, Failure(ErrorCode::Busy, "server: shutting down, retry on another instance").retry_later().close_connection());
  }
  std::string body;
  Reservation mem(ctx_.budget);
  if (auto f = read_body(req, reader, ctx_.limits, ctx_.budget, body, mem)) return ctx_.replies.send(res, *f);
  const api::ResponseFormat want = api::response_format(req.get_header_value("Accept"));
  if (want.kind == api::ResponseKind::Progress) {
    auto events = std::make_shared<ProgressEvents>();
    PipelineRunner::Submission s =
        ctx_.runner.parse_and_submit(req, mem, [&] { return parse(req, body, mem); }, events->callback());
    if (!s.job) return ctx_.replies.send(res, s.failure);  // known before the job starts: a plain answer
    return stream_progress(ctx_, req, res, std::move(s), std::move(events), std::move(guard),
                           want.content_type == "text/event-stream");
  }
  PipelineRunner::Outcome out = ctx_.runner.parse_and_run(req, mem, [&] { return parse(req, body, mem); });
  if (!out.result) return ctx_.replies.send(res, out.failure);
  const RequestLog& log = request_log();
  char timing[96];
  std::snprintf(timing, sizeof timing, "queue;dur=%.1f, pipeline;dur=%.1f", log.queue_s * 1e3, log.pipeline_s * 1e3);
  res.set_header("Server-Timing", timing);
  try {
    send_result(req, res, out, want);
  } catch (const Error& e) {
    ctx_.replies.send(res, failure_from(e));
  } catch (const std::exception& e) {
    ctx_.replies.send(res, Failure(ErrorCode::Internal, std::string("response: ") + e.what()));
  }
}

// The body as JSON ({"mesh", "params"}) or as a mesh file (params in the query string), by its
// Content-Type or, without one, by its first bytes. The body is released once parsed.
api::RemeshRequest RestRoutes::parse(const Request& req, std::string& body, Reservation& mem) const {
  const std::string ct = api::media_type(req.get_header_value("Content-Type"));
  const nlohmann::json qp = api::params_from_query(req.params);
  const MeshFormat fmt = ct.empty() ? sniff_format(body) : api::format_from_content_type(ct);
  if (fmt == MeshFormat::Unknown)
    throw Error(ErrorCode::UnsupportedMediaType,
                "request: Content-Type '" + ct + "' is not supported (application/json, model/obj, text/plain, "
                "model/ply, model/off, model/stl, application/octet-stream for Draco)", "Content-Type");
  const size_t held = kBodyFactor * body.size();
  api::RemeshRequest r;
  if (fmt == MeshFormat::Json) {
    r = api::parse_json_request(body, qp, ctx_.cfg.max_faces,
                                [&](size_t mesh) { reserve_or_throw(mem, ctx_.budget, held + mesh); });
  } else {
    reserve_or_throw(mem, ctx_.budget, held + kMeshPerBodyByte * body.size());
    r = api::parse_mesh_request(body, fmt, qp, ctx_.cfg.max_faces);
  }
  std::string().swap(body);  // not held while the pipeline runs
  const api::ResponseKind kind = api::response_format(req.get_header_value("Accept")).kind;
  // cut sheets are the fabrication stage's output
  if (kind == api::ResponseKind::Sheets) r.options.fabrication = true;
  if (r.variants > 1 && kind != api::ResponseKind::Json && kind != api::ResponseKind::Progress)
    throw InvalidInput("params: variants above 1 need a JSON answer (Accept: application/json, or a progress "
                       "stream): a mesh file or a cut sheet holds one layout",
                       "params.variants");
  return r;
}

void RestRoutes::send_result(const Request& req, Response& res, const PipelineRunner::Outcome& out,
                             const api::ResponseFormat& want) const {
  const PipelineResult& r = *out.result;
  if (want.kind == api::ResponseKind::Json) return send_json(res, 200, api::answer_to_json(r, out.more, out.seed));
  if (want.kind == api::ResponseKind::Sheets) return send_sheets(res, r, want);
  send_mesh(req, res, r, want);
}

// A mesh file with the result's summary in X-Dupin-* headers.
void RestRoutes::send_mesh(const Request& req, Response& res, const PipelineResult& r,
                           const api::ResponseFormat& want) const {
  FaceAttributes attr;
  attr.planarity = r.planarity;
  std::string mesh = write_mesh_to_memory(r.mesh, want.mesh_format, attr);
  double total = 0;
  for (auto& t : r.times) total += t.seconds;
  res.set_header("X-Dupin-Vertices", std::to_string(r.mesh.num_vertices()));
  res.set_header("X-Dupin-Faces", std::to_string(r.mesh.num_faces()));
  res.set_header("X-Dupin-Planarity-Max", std::to_string(r.statistics.planarity_max));
  res.set_header("X-Dupin-Planarity-Mean", std::to_string(r.statistics.planarity_mean));
  res.set_header("X-Dupin-Time-S", std::to_string(total));
  res.set_header("X-Dupin-Warnings", std::to_string(r.warnings.size()));
  res.set_header("X-Dupin-Statistics", api::statistics_to_json(r.statistics, false).dump());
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
}

nlohmann::json RestRoutes::info() const {
  const ServerConfig& cfg = ctx_.cfg;
  const WorkerPool& pool = ctx_.runner.pool();
  nlohmann::json params = api::describe_options();
  params["timeout_s"] = {{"type", "number"}, {"default", cfg.timeout_s}, {"min", api::kMinTimeoutS}, {"max", cfg.timeout_s},
                         {"description", "time limit for this request in seconds (504 and cancelled above; capped by the server)"}};
  params["variants"] = {{"type", "integer"}, {"default", 1}, {"min", 1}, {"max", api::kMaxVariants},
                        {"description", "layout alternatives: the pipeline runs this many times with seeds variant_seed, "
                                        "variant_seed + 1, ... (only the choices the method leaves free change); above 1 "
                                        "the answer adds variants [{seed, mesh, faces, statistics, warnings}], the first "
                                        "also at the top level; all share timeout_s and max_output_faces (each gets its "
                                        "share); JSON answers only"}};
  params["include"] = {{"type", "string"}, {"default", ""}, {"choices", api::kIncludeChoices},
                       {"description", "extra members of the JSON result, comma-separated: fabrication = panels, nodes, "
                                       "beams and panel types (the fabrication stage; Accept: image/svg+xml or "
                                       "application/dxf returns its cut sheets instead)"}};
  return {{"name", "dupin"},
          {"version", DUPIN_VERSION},
          {"api", "v1"},
          {"description", "planar hex-dominant remeshing (Dupin meshing)"},
          {"params", params},
          {"limits", {{"max_body_bytes", ctx_.limits.max_body},
                      {"max_decompressed_bytes", ctx_.limits.max_inflated},
                      {"max_faces", cfg.max_faces},
                      {"max_output_faces", cfg.max_output_faces},
                      {"max_json_depth", kMaxJsonDepth},
                      {"max_json_values_outside_mesh", kMaxJsonDomValues},
                      {"drain_timeout_s", cfg.effective_drain_timeout()},
                      {"max_headers", cfg.max_headers},
                      {"max_header_bytes", cfg.max_header_kb * 1024},
                      {"max_client_connections", cfg.max_client_connections},
                      {"head_timeout_s", ConnectionLimits{}.head_timeout_s},
                      {"memory_budget_bytes", ctx_.budget.capacity()},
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
                                     "application/octet-stream", "application/x-ndjson", "text/event-stream",
                                     "image/svg+xml", "application/dxf"}},
                       {"content_encoding", {"gzip"}}}},
          {"endpoints", {"POST /v1/remesh", "GET /v1/info", "GET /livez", "GET /readyz", "GET /metrics", "GET /",
                         "GET /remesh", "POST /remesh", "POST /solve"}}};
}

}  // namespace dupin::server
