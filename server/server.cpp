// dupin-server: routes, limits, the worker-pool hand-off, errors, logging and metrics
// (docs/design.md "Service").
#include "server.h"

#include <Eigen/Geometry>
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

#include "api.h"
#include "core/errors.h"
#include "hops.h"
#include "io/json_stream.h"
#include "io/mesh_io.h"
#include "media_type.h"
#include "metrics.h"
#include "pipeline.h"
#include "request.h"
#include "memory_budget.h"
#include "worker_pool.h"

// After Eigen (via pipeline.h): httplib pulls in <resolv.h>, whose `_res` macro breaks Eigen.
#include <arpa/inet.h>
#include <dirent.h>
#include <httplib.h>
#include <netinet/in.h>
#include "connection.h"
#include "http_pool.h"
#include <malloc.h>
#include <poll.h>
#include <sys/socket.h>
#include <zlib.h>

#ifndef DUPIN_VERSION
#define DUPIN_VERSION "0.0.0"
#endif

namespace dupin::server {

using Clock = std::chrono::steady_clock;

// ---------------------------------------------------------------------------------------------
// gzip

std::string gzip_compress(const std::string& data) {
  z_stream z{};
  if (deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("gzip: deflateInit2 failed");
  std::string out;
  out.resize(deflateBound(&z, data.size()) + 32);
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = static_cast<uInt>(data.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  int rc = deflate(&z, Z_FINISH);
  deflateEnd(&z);
  if (rc != Z_STREAM_END) throw std::runtime_error("gzip: deflate failed");
  out.resize(z.total_out);
  return out;
}

std::string gzip_decompress(const std::string& data, size_t max_bytes) {
  z_stream z{};
  if (inflateInit2(&z, 15 + 32) != Z_OK) throw std::runtime_error("gzip: inflateInit2 failed");  // gzip or zlib header
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = static_cast<uInt>(data.size());
  std::string out;
  char buf[65536];
  int rc = Z_OK;
  while (rc != Z_STREAM_END) {
    z.next_out = reinterpret_cast<Bytef*>(buf);
    z.avail_out = sizeof(buf);
    rc = inflate(&z, Z_NO_FLUSH);
    if (rc != Z_OK && rc != Z_STREAM_END) {
      inflateEnd(&z);
      throw std::runtime_error("gzip: corrupt or truncated data");
    }
    out.append(buf, sizeof(buf) - z.avail_out);
    if (out.size() > max_bytes) {
      inflateEnd(&z);
      throw std::runtime_error("gzip: inflated data exceeds the limit");
    }
    if (rc == Z_OK && z.avail_in == 0 && z.avail_out != 0) {
      inflateEnd(&z);
      throw std::runtime_error("gzip: truncated data");
    }
  }
  inflateEnd(&z);
  return out;
}

// Streaming gzip / zlib inflater for request bodies. httplib 0.11 inflates bodies
// itself but never checks that the stream reached its end, so a body cut short arrives as a
// silently shortened mesh ("bad OBJ line"); this one sees the raw bytes and tells the two apart.
class BodyInflater {
 public:
  BodyInflater() { ok_ = inflateInit2(&z_, 15 + 32) == Z_OK; }  // gzip or zlib header
  ~BodyInflater() { inflateEnd(&z_); }
  BodyInflater(const BodyInflater&) = delete;
  BodyInflater& operator=(const BodyInflater&) = delete;

  //! Inflates `n` more raw bytes into `out`; false on corrupt data or when `out` would exceed
  //! `limit` (then over() is true). Concatenated gzip members (RFC 1952) are read in turn.
  bool feed(const char* data, size_t n, std::string& out, size_t limit) {
    if (!ok_) return fail("zlib could not be initialised");
    raw_ += n;
    z_.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data));
    z_.avail_in = static_cast<uInt>(n);
    char buf[16384];
    // Also loop while the output buffer came back full: zlib may hold more output for it.
    do {
      if (ended_ && z_.avail_in > 0) {  // another member after a complete one, or trailing bytes
        if (inflateReset(&z_) != Z_OK) return fail("zlib reset failed");
        ended_ = false;
      }
      z_.next_out = reinterpret_cast<Bytef*>(buf);
      z_.avail_out = sizeof(buf);
      const int rc = inflate(&z_, Z_NO_FLUSH);
      if (rc != Z_OK && rc != Z_STREAM_END && rc != Z_BUF_ERROR)
        return fail(z_.msg ? z_.msg : "inflate error " + std::to_string(rc));
      const size_t got = sizeof(buf) - z_.avail_out;
      if (out.size() + got > limit) {
        over_ = true;
        return false;
      }
      out.append(buf, got);
      if (rc == Z_STREAM_END) ended_ = true;
      if (rc == Z_BUF_ERROR) break;  // no progress possible: needs more input
    } while (z_.avail_in > 0 || z_.avail_out == 0);
    return true;
  }
  //! Whether the last member reached its end marker (and checksum) exactly at the last byte.
  bool complete() const { return ended_; }
  bool over() const { return over_; }
  size_t raw_bytes() const { return raw_; }
  const std::string& error() const { return error_; }

 private:
  bool fail(std::string why) {
    error_ = std::move(why);
    return false;
  }
  z_stream z_{};
  bool ok_ = false, ended_ = false, over_ = false;
  size_t raw_ = 0;
  std::string error_;
};

namespace {

// ---------------------------------------------------------------------------------------------
// Per-request context for the access log. httplib runs routing, the handler and the logger of
// one request on the same connection thread, so a thread_local carries it.

struct RequestLog {
  bool started = false;
  Clock::time_point start;
  int faces_in = -1, faces_out = -1;
  size_t body_bytes = 0;  //!< as read (inflated)
  double queue_s = -1, pipeline_s = -1;  //!< waiting for a worker; run_pipeline itself
  std::string error_code, error_id;
};
thread_local RequestLog t_log;
constexpr size_t kTrimAfterBytes = 1 << 20;
constexpr int kTrimAfterFaces = 100'000;

std::string route_of(const std::string& path) {
  static const char* known[] = {"/v1/remesh", "/v1/info", "/livez", "/readyz", "/metrics", "/", "/remesh", "/solve"};
  for (const char* k : known)
    if (path == k) return k;
  return "other";
}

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

std::string new_error_id() {
  static std::atomic<unsigned> counter{0};
  static const unsigned seed = std::random_device{}();
  char buf[32];
  std::snprintf(buf, sizeof buf, "%08x-%06x", seed, counter.fetch_add(1) & 0xffffff);
  return buf;
}

std::string iso_now() {
  auto now = std::chrono::system_clock::now();
  std::time_t t = std::chrono::system_clock::to_time_t(now);
  auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03dZ", buf, static_cast<int>(ms));
  return out;
}

// A request's failure: status, the error JSON's members, and whether to send Retry-After.
struct Failure {
  int status = 500;
  std::string code, message, field;
  bool retry_after = false;
  bool close = false;  //!< the body was not read completely: close the connection
};

// Messages and logged paths may carry the client's bytes (invalid UTF-8): nlohmann's dump()
// would throw (a 500, or std::terminate in the access logger); replace them with U+FFFD instead.
std::string safe_dump(const nlohmann::json& j) { return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace); }

Failure failure_from(const Error& e) {
  return {api::http_status_for(e.code()), e.code(), e.what(), e.field(), e.code() == "busy"};
}

// ---------------------------------------------------------------------------------------------
// Memory estimates (upper bounds measured on the Release build; README "Reliability").

constexpr size_t kMiB = size_t(1) << 20;
//! A body held in a std::string that grows by doubling: up to 2 bytes per body byte.
constexpr size_t kBodyFactor = 2;
//! Parsed mesh from a non-JSON body: at most 8 bytes of mesh per body byte ("f 1 2 3" → a 56-byte
//! face); the JSON reader reports its actual growth instead. A Hops body is a DOM: 10 per byte.
constexpr size_t kMeshPerBodyByte = 8, kHopsDomPerBodyByte = 10;
//! Pipeline peak: a base, per input triangle and per estimated output face.
constexpr size_t kPipelineBase = 16 * kMiB, kPerTriangle = 5000, kPerTriangleTpi = 2500, kPerOutputFace = 8000;

// The pipeline's peak for a parsed request: triangles after fan triangulation, and the output
// faces from the hex size and the planar area (the parametrization's own check uses the
// metric's area; this only sizes the reservation).
size_t pipeline_estimate(const api::RemeshRequest& r) {
  double tri = 0, area = 0;
  const int n = static_cast<int>(r.mesh.V.size());
  for (const auto& f : r.mesh.F) {
    if (f.size() < 3) continue;
    tri += double(f.size() - 2);
    for (size_t k = 1; k + 1 < f.size(); ++k) {
      const int a = f[0], b = f[k], c = f[k + 1];
      if (a < 0 || b < 0 || c < 0 || a >= n || b >= n || c >= n) continue;
      const double t = 0.5 * (r.mesh.V[b] - r.mesh.V[a]).cross(r.mesh.V[c] - r.mesh.V[a]).norm();
      if (std::isfinite(t)) area += t;
    }
  }
  const PipelineOptions& o = r.options;
  if (o.method == Method::Tpi) return kPipelineBase + static_cast<size_t>(tri * kPerTriangleTpi);
  double out = o.hex_size > 0 ? area / (o.hex_size * o.hex_size * 3 * std::sqrt(3.0) / 8)
                              : o.target_faces > 0 ? o.target_faces : 0.4 * tri;
  out = std::min(out, double(o.max_output_faces));
  return kPipelineBase + static_cast<size_t>(tri * kPerTriangle + out * kPerOutputFace);
}

// ---------------------------------------------------------------------------------------------
// Client-disconnect detection. cpp-httplib 0.11 gives a handler no access to its socket (no
// is_connection_closed yet), so find the connection's fd by its address pair: the fd stays ours
// while the handler runs on its connection thread. Linux-specific (/proc/self/fd).

int find_connection_fd(const httplib::Request& req) {
  DIR* dir = opendir("/proc/self/fd");
  if (!dir) return -1;
  int found = -1;
  while (dirent* e = readdir(dir)) {
    char* end = nullptr;
    long fd = std::strtol(e->d_name, &end, 10);
    if (end == e->d_name || *end) continue;
    sockaddr_storage peer{}, local{};
    socklen_t pl = sizeof peer, ll = sizeof local;
    if (getpeername(static_cast<int>(fd), reinterpret_cast<sockaddr*>(&peer), &pl) != 0) continue;
    if (getsockname(static_cast<int>(fd), reinterpret_cast<sockaddr*>(&local), &ll) != 0) continue;
    int pport = -1, lport = -1;
    std::string paddr = socket_address(peer, &pport);
    socket_address(local, &lport);
    if (pport == req.remote_port && lport == req.local_port && paddr == req.remote_addr) {
      found = static_cast<int>(fd);
      break;
    }
  }
  closedir(dir);
  return found;
}

// The peer closed (or reset) the connection. A client that half-closes its sending side after
// the request counts as gone too; HTTP clients do not do that.
bool peer_gone(int fd) {
  if (fd < 0) return false;
  pollfd p{fd, static_cast<short>(POLLRDHUP), 0};
  if (poll(&p, 1, 0) <= 0) return false;
  return p.revents & (POLLRDHUP | POLLHUP | POLLERR | POLLNVAL);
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
  std::mutex log_mutex;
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
    http.set_payload_max_length(max_body());
    routes();
  }

  size_t max_body() const { return static_cast<size_t>(cfg.max_body_mb * 1024 * 1024); }
  size_t max_inflated() const { return static_cast<size_t>(cfg.max_decompressed_mb * 1024 * 1024); }
  //! Raw bytes read and dropped after a body went over its limit, so the 413 reaches the client.
  size_t drain_cap() const { return 4 * max_body() + (16u << 20); }

  // -- memory budget ----------------------------------------------------------------------------

  Failure over_budget(size_t wanted) const {
    const auto mb = [](size_t b) { return std::to_string((b + kMiB - 1) / kMiB); };
    if (budget.capacity() > 0 && wanted > budget.capacity())
      return {413, "too_large", "request: needs about " + mb(wanted) + " MB, more than the server's memory budget of " +
                                    mb(budget.capacity()) + " MB (DUPIN_MEMORY_MB)", "body", false, true};
    return {503, "busy", "server: memory budget in use (" + mb(budget.used()) + " of " + mb(budget.capacity()) +
                             " MB reserved); retry later", "", true, true};
  }
  //! Grows `mem` to `total` or throws the Error over_budget describes.
  void reserve_or_throw(Reservation& mem, size_t total) const {
    if (mem.resize(total)) return;
    const Failure f = over_budget(total);
    if (f.status == 413) throw TooLarge(f.message, f.field);
    throw Error("busy", f.message);
  }

  // -- responses ------------------------------------------------------------------------------

  void send_json(httplib::Response& res, int status, const nlohmann::json& j) {
    res.status = status;
    res.set_content(safe_dump(j), "application/json");
  }

  void send_failure(httplib::Response& res, const Failure& f) {
    Failure g = f;
    if (g.status >= 500 && g.code != "busy" && g.code != "timeout" && g.code != "cancelled") {
      // Internal: log the detail with an id, send only the id.
      t_log.error_id = new_error_id();
      log_internal(g.message);
      g.message = "internal error (id " + t_log.error_id + ")";
      g.field.clear();
    }
    t_log.error_code = g.code;
    metrics.error(g.code);
    send_json(res, g.status, api::error_json(g.code, g.message, g.field));
    if (g.retry_after) res.set_header("Retry-After", std::to_string(static_cast<int>(std::ceil(cfg.retry_after_s))));
    if (g.close) res.set_header("Connection", "close");
  }

  void log_internal(const std::string& what) {
    if (cfg.log_format == "none") return;
    std::lock_guard<std::mutex> lock(log_mutex);
    if (cfg.log_format == "json")
      std::cerr << safe_dump(nlohmann::json{{"ts", iso_now()}, {"level", "error"}, {"id", t_log.error_id}, {"message", what}}) + "\n";
    else
      std::cerr << iso_now() + " ERROR id=" + t_log.error_id + " " + what + "\n";
  }

  // -- body -------------------------------------------------------------------------------------

  // Reads the body under the limits: the declared length is checked before anything is read;
  // chunked bodies and inflated gzip bodies are counted as they arrive (httplib 0.11 bounds
  // neither). httplib inflates gzip/deflate/br bodies itself before they reach the receiver.
  std::optional<Failure> read_body(const httplib::Request& req, const httplib::ContentReader& reader, std::string& body,
                                   Reservation& mem) {
    const std::string enc = api::media_type(req.get_header_value("Content-Encoding"));
    const bool compressed = !enc.empty() && enc != "identity";
    // httplib's ContentReader needs a multipart receiver for multipart bodies (a plain one throws
    // std::bad_function_call): refuse them before reading.
    if (req.is_multipart_form_data())
      return Failure{415, "unsupported_media_type", "request: multipart/form-data is not supported; send the mesh itself as the body",
                     "Content-Type", false, true};
    if (compressed && enc != "gzip" && enc != "deflate" && enc != "br" && enc != "x-gzip")
      return Failure{415, "unsupported_media_type", "request: Content-Encoding '" + enc + "' is not supported (use gzip)", "Content-Encoding", false, true};
    if (enc == "x-gzip")
      return Failure{415, "unsupported_media_type", "request: use Content-Encoding: gzip", "Content-Encoding", false, true};
    if (req.has_header("Content-Length")) {
      const auto len = std::strtoull(req.get_header_value("Content-Length").c_str(), nullptr, 10);
      if (len > max_body()) {
        // A client that does not wait for 100 Continue is already sending: if the excess is
        // moderate, read and drop it so the answer reaches the client (closing on unread data
        // resets the connection before the client reads); otherwise close.
        const bool drain = len <= drain_cap();
        if (drain) reader([](const char*, size_t) { return true; });
        return Failure{413, "too_large", "request: body of " + std::to_string(len) + " bytes exceeds the limit of " +
                                             std::to_string(max_body()) + " bytes", "body", false, !drain};
      }
    }
    const size_t limit = compressed ? max_inflated() : max_body();
    size_t no_memory_at = 0;  // the reservation that did not fit
    if (enc == "gzip" || enc == "deflate") {
      // Inflate here, not in httplib (see BodyInflater): httplib decides whether to inflate when
      // the reader runs, from the request's headers, so without the header it hands us the raw
      // bytes. The request object is the server's own (non-const) one.
      const_cast<httplib::Request&>(req).headers.erase("Content-Encoding");
      BodyInflater inf;
      size_t seen = 0;
      bool stop = false, no_memory = false;  // corrupt, over a limit: the rest is read and dropped, as below
      const bool ok = reader([&](const char* data, size_t n) {
        seen += n;
        if (stop) return seen <= drain_cap();
        if (inf.feed(data, n, body, limit)) {
          if (mem.resize(kBodyFactor * body.size())) return true;
          no_memory = true;
        }
        stop = true;
        if (no_memory) no_memory_at = kBodyFactor * body.size();
        std::string().swap(body);
        return seen <= drain_cap();
      });
      if (no_memory) return over_budget(no_memory_at);
      t_log.body_bytes = inf.over() ? limit : std::max(seen, body.size());
      if (inf.over())
        return Failure{413, "too_large", "request: body exceeds the limit of " + std::to_string(limit) + " bytes once decompressed",
                       "body", false, true};
      if (!inf.error().empty())
        return Failure{400, "invalid_input", "request: the body is not valid " + enc + " data (zlib: " + inf.error() + ")",
                       "body", false, true};
      if (!ok) return Failure{400, "invalid_input", "request: could not read the body (cut short?)", "body", false, true};
      if (!inf.complete())
        return Failure{400, "invalid_input", "request: " + enc + " body cut short: the compressed stream stops after " +
                                                 std::to_string(inf.raw_bytes()) + " bytes without its end marker (" +
                                                 std::to_string(body.size()) + " bytes inflated so far)", "body", false, true};
      return std::nullopt;
    }
    // Past the limit the rest is read and dropped (up to drain_cap()), as for a declared length
    // above: a chunked upload cut off mid-stream resets the connection before the client reads
    // the 413 (seen as a flaky ServerTest.BodyTooLargeIs413 under ASan).
    bool over = false, no_memory = false;
    size_t seen = 0;
    const bool ok = reader([&](const char* data, size_t n) {
      seen += n;
      if (over || no_memory) return seen <= drain_cap();
      if (body.size() + n > limit) {
        over = true;
        std::string().swap(body);
        return seen <= drain_cap();
      }
      if (!mem.resize(kBodyFactor * (body.size() + n))) {
        no_memory = true;
        no_memory_at = kBodyFactor * (body.size() + n);
        std::string().swap(body);
        return seen <= drain_cap();
      }
      body.append(data, n);
      return true;
    });
    if (no_memory) return over_budget(no_memory_at);
    t_log.body_bytes = over ? limit : seen;
    if (over)
      return Failure{413, "too_large", std::string("request: body exceeds the limit of ") + std::to_string(limit) +
                                           (compressed ? " bytes once decompressed" : " bytes"), "body", false, true};
    if (!ok)
      return Failure{400, "invalid_input", compressed ? "request: the body is not valid " + enc + " data (or was cut short)"
                                                      : "request: could not read the body (cut short?)", "body", false, true};
    return std::nullopt;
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
    t_log.faces_in = static_cast<int>(r.mesh.F.size());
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
      out.failure = over_budget(est);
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
      out.failure = {503, "busy", "server: all " + std::to_string(pool.workers()) + " workers busy and " +
                                      std::to_string(pool.capacity()) + " jobs queued; retry later", "", true};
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
        out.failure = {499, "cancelled", "server: client closed the connection", "", false, true};
        return out;
      }
    }
    if (job->result) {
      out.result = std::move(job->result);
      for (auto& t : out.result->times) metrics.stage(t.stage, t.seconds);
      t_log.faces_out = out.result->mesh.num_faces();
      t_log.queue_s = std::chrono::duration<double>(job->started - job->submitted).count();
      t_log.pipeline_s = std::chrono::duration<double>(job->finished - job->started).count();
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
      return send_failure(res, {503, "busy", "server: shutting down, retry on another instance", "", true, true});
    }
    std::string body;
    Reservation mem(budget);
    if (auto f = read_body(req, reader, body, mem)) return send_failure(res, *f);
    const std::string ct = api::media_type(req.get_header_value("Content-Type"));
    const api::ResponseFormat want = api::response_format(req.get_header_value("Accept"));
    std::multimap<std::string, std::string> query(req.params.begin(), req.params.end());

    Outcome out = parse_and_run(req, mem, [&] {
      nlohmann::json qp = api::params_from_query(query);
      MeshFormat fmt = ct.empty() ? sniff_format(body) : api::format_from_content_type(ct);
      if (fmt == MeshFormat::Unknown)
        throw Error("unsupported_media_type",
                    "request: Content-Type '" + ct + "' is not supported (application/json, model/obj, text/plain, "
                    "model/ply, model/off, model/stl, application/octet-stream for Draco)", "Content-Type");
      const size_t held = kBodyFactor * body.size();
      api::RemeshRequest r;
      if (fmt == MeshFormat::Json) {
        r = api::parse_json_request(body, qp, cfg.max_faces, [&](size_t mesh) { reserve_or_throw(mem, held + mesh); });
      } else {
        reserve_or_throw(mem, held + kMeshPerBodyByte * body.size());
        r = api::parse_mesh_request(body, fmt, qp, cfg.max_faces);
      }
      std::string().swap(body);  // not held while the pipeline runs
      return r;
    });
    if (!out.result) return send_failure(res, out.failure);
    const PipelineResult& r = *out.result;
    {
      char timing[96];
      std::snprintf(timing, sizeof timing, "queue;dur=%.1f, pipeline;dur=%.1f", t_log.queue_s * 1e3, t_log.pipeline_s * 1e3);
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
      double pmax = 0, psum = 0;
      for (double p : r.planarity) {
        pmax = std::max(pmax, p);
        psum += p;
      }
      double total = 0;
      for (auto& t : r.times) total += t.seconds;
      res.set_header("X-Dupin-Vertices", std::to_string(r.mesh.num_vertices()));
      res.set_header("X-Dupin-Faces", std::to_string(r.mesh.num_faces()));
      res.set_header("X-Dupin-Planarity-Max", std::to_string(pmax));
      res.set_header("X-Dupin-Planarity-Mean", std::to_string(r.planarity.empty() ? 0.0 : psum / r.planarity.size()));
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
      send_failure(res, failure_from(e));
    } catch (const std::exception& e) {
      send_failure(res, {500, "internal", std::string("response: ") + e.what()});
    }
  }

  // Hops answers are always {"values", "errors", "warnings"} with status 200: a stock Hops
  // component shows the errors on the canvas instead of a bare HTTP failure. The error code and
  // the status the REST API would have used go in X-Dupin-Error / X-Dupin-Status.
  void hops_failure(httplib::Response& res, const Failure& f, const std::vector<std::string>& warnings = {}) {
    Failure g = f;
    if (g.status >= 500 && g.code != "busy" && g.code != "timeout" && g.code != "cancelled") {
      t_log.error_id = new_error_id();
      log_internal(g.message);
      g.message = "internal error (id " + t_log.error_id + ")";
    }
    t_log.error_code = g.code;
    metrics.error(g.code);
    std::string msg = g.message;
    if (!g.field.empty()) msg += " [" + g.field + "]";
    send_json(res, 200, api::hops::failure_answer({msg}, warnings));
    res.set_header("X-Dupin-Error", g.code);
    res.set_header("X-Dupin-Status", std::to_string(g.status));
    if (g.retry_after) res.set_header("Retry-After", std::to_string(static_cast<int>(std::ceil(cfg.retry_after_s))));
    if (g.close) res.set_header("Connection", "close");
  }

  void hops_solve(const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader, bool check_pointer) {
    InFlight guard(in_flight);
    if (draining) {
      metrics.rejected("draining");
      return hops_failure(res, {503, "busy", "server: shutting down, retry on another instance", "", true, true});
    }
    std::string body;
    Reservation mem(budget);
    if (auto f = read_body(req, reader, body, mem)) return hops_failure(res, *f);
    Outcome out = parse_and_run(req, mem, [&] {
      reserve_or_throw(mem, (kBodyFactor + kHopsDomPerBodyByte) * body.size());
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
            {"limits", {{"max_body_bytes", max_body()},
                        {"max_decompressed_bytes", max_inflated()},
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
      t_log = RequestLog{};
      t_log.started = true;
      t_log.start = Clock::now();
      // Decoded paths with a NUL or control byte name no resource (and would be truncated).
      for (unsigned char c : req.path)
        if (c < 0x20 || c == 0x7f) {
          send_failure(res, {400, "invalid_input", "request: the path holds a control character", "path"});
          return httplib::Server::HandlerResponse::Handled;
        }
      if (viewer && req.path.rfind("/viewer/", 0) == 0 && !static_path_ok(req.path, "/viewer/", cfg.viewer_dir)) {
        send_failure(res, {404, "not_found", "no such file under /viewer/", "path"});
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
        res.set_header("Retry-After", std::to_string(static_cast<int>(std::ceil(cfg.retry_after_s))));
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
      send_failure(res, {405, "method_not_allowed", "POST a mesh to /v1/remesh (GET /v1/info describes the parameters)", ""});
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
        send_failure(res, {405, "method_not_allowed", req.method + " is not allowed on " + req.path + " (use " + allow + ")", "method"});
        return httplib::Server::HandlerResponse::Handled;
      }
      const int s = res.status;
      std::string code = s == 404 ? "not_found" : s == 413 ? "too_large" : s == 415 ? "unsupported_media_type"
                       : s == 405 ? "method_not_allowed" : s < 500 ? "invalid_input" : "internal";
      std::string msg = s == 404 ? "no such endpoint (GET /v1/info lists them)"
                      : s == 413 ? "request body too large" : "request rejected with HTTP status " + std::to_string(s);
      t_log.error_code = code;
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
      send_failure(res, {500, "internal", what});
    });
    // Refuse an oversized upload before the client sends it (curl waits for 100 Continue).
    http.set_expect_100_continue_handler([this](const Request& req, Response& res) {
      if (req.has_header("Content-Length") &&
          std::strtoull(req.get_header_value("Content-Length").c_str(), nullptr, 10) > max_body()) {
        res.status = 413;
        res.set_header("Connection", "close");
        return 413;
      }
      return 100;
    });
    http.set_logger([this](const Request& req, const Response& res) { access_log(req, res); });
  }

  void access_log(const httplib::Request& req, const httplib::Response& res) {
    const double seconds = t_log.started ? std::chrono::duration<double>(Clock::now() - t_log.start).count() : 0.0;
    const std::string route = route_of(req.path);
    metrics.request(route, req.method, res.status, seconds);
    if (cfg.log_format != "none") {
      std::string line;
      if (cfg.log_format == "json") {
        nlohmann::json j = {{"ts", iso_now()}, {"method", req.method}, {"path", req.path}, {"status", res.status},
                            {"ms", std::round(seconds * 1e4) / 10}, {"remote", req.remote_addr}};
        if (t_log.faces_in >= 0) j["faces_in"] = t_log.faces_in;
        if (t_log.faces_out >= 0) j["faces"] = t_log.faces_out;
        if (t_log.pipeline_s >= 0) {
          j["queue_ms"] = std::round(t_log.queue_s * 1e4) / 10;
          j["pipeline_ms"] = std::round(t_log.pipeline_s * 1e4) / 10;
        }
        if (!t_log.error_code.empty()) j["error"] = t_log.error_code;
        if (!t_log.error_id.empty()) j["id"] = t_log.error_id;
        line = safe_dump(j);
      } else {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.1fms", seconds * 1e3);
        std::ostringstream s;
        s << iso_now() << " " << req.method << " " << req.path << " " << res.status << " " << buf;
        if (t_log.faces_in >= 0) s << " faces_in=" << t_log.faces_in;
        if (t_log.faces_out >= 0) s << " faces=" << t_log.faces_out;
        if (t_log.pipeline_s >= 0) s << " queue_ms=" << std::round(t_log.queue_s * 1e4) / 10
                                     << " pipeline_ms=" << std::round(t_log.pipeline_s * 1e4) / 10;
        if (!t_log.error_code.empty()) s << " error=" << t_log.error_code;
        if (!t_log.error_id.empty()) s << " id=" << t_log.error_id;
        line = s.str();
      }
      // One write per line (std::cerr is unbuffered): main.cpp's own messages cannot land
      // between the line and its newline (seen as two records on one line under ASan).
      line += '\n';
      std::lock_guard<std::mutex> lock(log_mutex);
      std::cerr << line << std::flush;
    }
    // After a big request (the response is sent): glibc keeps freed memory in each thread's arena,
    // and connections run on many threads, so RSS ratcheted up by each big request's peak
    // (2,000,001-face 413s: +76 MB each). malloc_trim returns the free pages of every arena.
    if (t_log.body_bytes >= kTrimAfterBytes || t_log.faces_in >= kTrimAfterFaces || t_log.faces_out >= kTrimAfterFaces)
      malloc_trim(0);
    t_log = RequestLog{};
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
