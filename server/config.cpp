// dupin-server configuration from flags and DUPIN_* environment variables.
#include "config.h"

#include "cors.h"
#include "viewer_dir.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <thread>

namespace dupin::server {
namespace {

struct Setting {
  const char* flag;
  std::vector<const char*> env;
  std::function<void(ServerConfig&, const std::string&, const std::string&)> set;
  bool empty_is_a_value = false;  //!< an empty variable sets "" (turns the feature off) instead of being ignored
};

int to_int(const std::string& v, const std::string& name, int lo, int hi) {
  char* end = nullptr;
  long x = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || end != v.c_str() + v.size() || x < lo || x > hi)
    throw std::invalid_argument(name + " must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                "] (got '" + v + "')");
  return static_cast<int>(x);
}

double to_double(const std::string& v, const std::string& name, double lo) {
  char* end = nullptr;
  double x = std::strtod(v.c_str(), &end);
  if (v.empty() || end != v.c_str() + v.size() || !(x >= lo))
    throw std::invalid_argument(name + " must be a number >= " + std::to_string(lo) + " (got '" + v + "')");
  return x;
}

bool to_bool(const std::string& v, const std::string& name) {
  if (v == "1" || v == "true" || v == "yes" || v == "on") return true;
  if (v == "0" || v == "false" || v == "no" || v == "off") return false;
  throw std::invalid_argument(name + " must be true or false (got '" + v + "')");
}

const std::vector<Setting>& settings() {
  static const std::vector<Setting> s = {
      {"bind", {"DUPIN_BIND", "DUPIN_HOST"}, [](ServerConfig& c, const std::string& v, const std::string&) { c.host = v; }},
      {"host", {}, [](ServerConfig& c, const std::string& v, const std::string&) { c.host = v; }},
      {"port", {"DUPIN_PORT"}, [](ServerConfig& c, const std::string& v, const std::string& n) { c.port = to_int(v, n, 0, 65535); }},
      {"workers", {"DUPIN_WORKERS"}, [](ServerConfig& c, const std::string& v, const std::string& n) { c.workers = to_int(v, n, 0, 1024); }},
      {"cores", {"DUPIN_CORES"}, [](ServerConfig& c, const std::string& v, const std::string& n) { c.cores = to_int(v, n, 0, 1024); }},
      {"queue", {"DUPIN_QUEUE"}, [](ServerConfig& c, const std::string& v, const std::string& n) { c.queue = to_int(v, n, 0, 100000); }},
      {"http-threads", {"DUPIN_HTTP_THREADS"}, [](ServerConfig& c, const std::string& v, const std::string& n) { c.http_threads = to_int(v, n, 0, 10000); }},
      {"max-body-mb", {"DUPIN_MAX_BODY_MB"}, [](ServerConfig& c, const std::string& v, const std::string& n) { c.max_body_mb = to_double(v, n, 0); }},
      {"max-decompressed-mb", {"DUPIN_MAX_DECOMPRESSED_MB"}, [](ServerConfig& c, const std::string& v, const std::string& n) { c.max_decompressed_mb = to_double(v, n, 0); }},
      {"max-faces", {"DUPIN_MAX_FACES"}, [](ServerConfig& c, const std::string& v, const std::string& n) { c.max_faces = to_int(v, n, 1, 100'000'000); }},
      {"max-output-faces", {"DUPIN_MAX_OUTPUT_FACES"}, [](ServerConfig& c, const std::string& v, const std::string& n) { c.max_output_faces = to_int(v, n, 1, 100'000'000); }},
      {"max-headers", {"DUPIN_MAX_HEADERS"}, [](ServerConfig& c, const std::string& v, const std::string& n) { c.max_headers = to_int(v, n, 1, 100000); }},
      {"max-header-kb", {"DUPIN_MAX_HEADER_KB"}, [](ServerConfig& c, const std::string& v, const std::string& n) { c.max_header_kb = to_int(v, n, 1, 1 << 20); }},
      {"max-client-connections", {"DUPIN_MAX_CLIENT_CONNECTIONS"}, [](ServerConfig& c, const std::string& v, const std::string& n) { c.max_client_connections = to_int(v, n, 0, 1 << 20); }},
      {"memory-mb", {"DUPIN_MEMORY_MB"}, [](ServerConfig& c, const std::string& v, const std::string& n) { c.memory_mb = to_double(v, n, 0); }},
      {"timeout-s", {"DUPIN_TIMEOUT_S"}, [](ServerConfig& c, const std::string& v, const std::string& n) { c.timeout_s = to_double(v, n, 0.001); }},
      {"retry-after-s", {"DUPIN_RETRY_AFTER_S"}, [](ServerConfig& c, const std::string& v, const std::string& n) { c.retry_after_s = to_double(v, n, 0); }},
      {"drain-timeout-s", {"DUPIN_DRAIN_TIMEOUT_S"}, [](ServerConfig& c, const std::string& v, const std::string& n) { c.drain_timeout_s = to_double(v, n, 0); }},
      {"log-format", {"DUPIN_LOG_FORMAT"}, [](ServerConfig& c, const std::string& v, const std::string& n) {
         if (v != "json" && v != "text" && v != "none") throw std::invalid_argument(n + " must be json, text or none (got '" + v + "')");
         c.log_format = v;
       }},
      {"viewer-dir", {"DUPIN_VIEWER_DIR"}, [](ServerConfig& c, const std::string& v, const std::string& n) {
         c.viewer_dir = v;
         c.viewer_dir_set_by = n;
       }, true},
      {"cors-origins", {"DUPIN_CORS_ORIGINS"}, [](ServerConfig& c, const std::string& v, const std::string& n) {
         try {
           parse_cors_origins(v);
         } catch (const std::invalid_argument& e) {
           throw std::invalid_argument(n + ": " + e.what());
         }
         c.cors_origins = v;
       }},
      {"test-hooks", {"DUPIN_TEST_HOOKS"}, [](ServerConfig& c, const std::string& v, const std::string& n) { c.test_hooks = to_bool(v, n); }},
  };
  return s;
}

}  // namespace

int ServerConfig::effective_workers() const {
  if (workers > 0) return workers;
  return std::max(1u, std::thread::hardware_concurrency());
}

int ServerConfig::effective_http_threads() const {
  if (http_threads > 0) return http_threads;
  // Every queued or running job holds a connection thread while it waits; the rest answer
  // health checks, metrics and 503s at once.
  return 2 * (effective_workers() + queue) + 8;
}

// The cgroup's memory limit (v2, then v1), else the machine's RAM; 0 when neither can be read.
static size_t memory_limit_bytes() {
  size_t limit = 0;
  for (const char* path : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    std::ifstream f(path);
    unsigned long long v = 0;
    if (f >> v && v > 0 && v < (1ull << 50)) {
      limit = static_cast<size_t>(v);
      break;
    }
  }
  std::ifstream mem("/proc/meminfo");
  std::string key;
  unsigned long long kb = 0;
  while (mem >> key >> kb) {
    if (key == "MemTotal:") {
      const size_t ram = static_cast<size_t>(kb) * 1024;
      if (limit == 0 || ram < limit) limit = ram;
      break;
    }
    mem.ignore(256, '\n');
  }
  return limit;
}

size_t ServerConfig::memory_budget_bytes() const {
  if (memory_mb > 0) return static_cast<size_t>(memory_mb * 1024 * 1024);
  return memory_limit_bytes() / 5 * 4;
}

double ServerConfig::effective_drain_timeout() const { return drain_timeout_s > 0 ? drain_timeout_s : timeout_s + 5; }

ServerConfig parse_config(int argc, const char* const* argv, bool* help) {
  ServerConfig c;
  for (auto& s : settings())
    for (const char* e : s.env)
      if (const char* v = std::getenv(e); v && (*v || s.empty_is_a_value)) {
        s.set(c, v, e);
        break;  // the first variable of the list wins (DUPIN_BIND over DUPIN_HOST)
      }
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      if (help) *help = true;
      continue;
    }
    if (a.rfind("--", 0) != 0) throw std::invalid_argument("unexpected argument '" + a + "' (see --help)");
    std::string key = a.substr(2), value;
    bool has_value = false;
    if (auto eq = key.find('='); eq != std::string::npos) {
      value = key.substr(eq + 1);
      key = key.substr(0, eq);
      has_value = true;
    }
    std::replace(key.begin(), key.end(), '_', '-');
    const Setting* found = nullptr;
    for (auto& s : settings())
      if (key == s.flag) found = &s;
    if (!found) throw std::invalid_argument("unknown flag --" + key + " (see --help)");
    if (!has_value) {
      if (key == "test-hooks") {
        value = "true";
      } else if (i + 1 < argc) {
        value = argv[++i];
      } else {
        throw std::invalid_argument("--" + key + " needs a value");
      }
    }
    found->set(c, value, "--" + key);
  }
  return c;
}

std::string default_viewer_dir() { return first_viewer_dir(default_viewer_dir_candidates()); }

std::string usage() {
  return R"(dupin-server: the dupin REST service (POST /v1/remesh, GET /v1/info, Hops at /remesh)

usage: dupin-server [flags]        every flag also reads from the environment variable shown

  --port N               DUPIN_PORT            listen port (default 8080; 0 = any free port)
  --bind ADDR            DUPIN_BIND/DUPIN_HOST  listen address (default 0.0.0.0)
  --workers N            DUPIN_WORKERS         pipeline worker threads (default: number of cores)
  --cores N              DUPIN_CORES           cores the requests use together, workers and the helper threads of their
                         parallel loops (default: number of cores; one request alone takes the idle workers' cores)
  --queue N              DUPIN_QUEUE           jobs waiting for a worker before 503 (default 16)
  --http-threads N       DUPIN_HTTP_THREADS    connection threads kept ready (default 2*(workers+queue)+8; up to max(8x, 128) under slow clients)
  --max-body-mb X        DUPIN_MAX_BODY_MB     largest request body (default 64; 413 above)
  --max-decompressed-mb X DUPIN_MAX_DECOMPRESSED_MB  largest gzip body once inflated (default 512)
  --max-faces N          DUPIN_MAX_FACES       largest mesh in triangles (default 2000000; 413 above)
  --max-output-faces N   DUPIN_MAX_OUTPUT_FACES  largest estimated output in faces (default 2000000; 422 naming the smallest hex_size)
  --max-headers N        DUPIN_MAX_HEADERS     header lines per request (default 100; 431 above)
  --max-header-kb N      DUPIN_MAX_HEADER_KB   request line + headers in KiB (default 64; 431 above)
  --max-client-connections N DUPIN_MAX_CLIENT_CONNECTIONS  open connections per client address (default 64; 503 above,
                         /livez and /readyz exempt; 0 = no cap; behind a proxy every request comes from its address)
  --memory-mb X          DUPIN_MEMORY_MB       memory budget for all requests together (default 80% of the cgroup limit or RAM);
                         a request whose estimate does not fit gets 503 (413 if it alone exceeds the budget)
  --timeout-s X          DUPIN_TIMEOUT_S       default and maximum time per request (default 300; 504)
  --retry-after-s X      DUPIN_RETRY_AFTER_S   Retry-After sent with 503 (default 2)
  --drain-timeout-s X    DUPIN_DRAIN_TIMEOUT_S on SIGTERM, wait this long for in-flight work (default timeout+5), then cancel it and exit within 1 s more
  --log-format F         DUPIN_LOG_FORMAT      json | text | none (default json), one line per request on stderr
  --viewer-dir DIR       DUPIN_VIEWER_DIR      web viewer files served at /viewer/ (default: ../share/dupin/viewer next to
                                               the executable, else the source tree's clients/viewer/dist; "" = off)
  --cors-origins LIST    DUPIN_CORS_ORIGINS    browser pages allowed to call the API from another origin: comma-separated
                                               scheme://host[:port] entries, or * for any (default: none)
  --test-hooks           DUPIN_TEST_HOOKS      accept the _test_sleep_ms and _test_fail_stage params (tests only)
)";
}

}  // namespace dupin::server
