// dupin-server configuration: command-line flags and DUPIN_* environment variables (flags win).
#pragma once
#include <string>
#include <vector>

namespace dupin::server {

//! The built web viewer next to the executable (../share/dupin/viewer), else the source tree's
//! clients/viewer/dist; "" when neither is a folder (viewer_dir.h).
std::string default_viewer_dir();

struct ServerConfig {
  std::string host = "0.0.0.0";  //!< --bind / --host, DUPIN_BIND / DUPIN_HOST
  int port = 8080;               //!< --port, DUPIN_PORT; 0 = any free port
  int workers = 0;               //!< --workers, DUPIN_WORKERS: pipeline threads; 0 = #cores
  //! --cores, DUPIN_CORES: cores the running pipelines use together, their own threads and the
  //! helpers of their parallel loops (a lone request takes the cores idle workers leave); 0 = #cores
  int cores = 0;
  int queue = 16;                //!< --queue, DUPIN_QUEUE: jobs waiting for a worker before 503
  int http_threads = 0;          //!< --http-threads, DUPIN_HTTP_THREADS: connection threads; 0 = 2·(workers+queue)+8
  double max_body_mb = 64;       //!< --max-body-mb, DUPIN_MAX_BODY_MB: request body as sent (413 above)
  double max_decompressed_mb = 512;  //!< --max-decompressed-mb, DUPIN_MAX_DECOMPRESSED_MB: gzip body once inflated
  int max_faces = 2'000'000;     //!< --max-faces, DUPIN_MAX_FACES: triangles after triangulation (413 above)
  int max_output_faces = 2'000'000;  //!< --max-output-faces, DUPIN_MAX_OUTPUT_FACES: estimated output faces (422 above)
  int max_headers = 100;         //!< --max-headers, DUPIN_MAX_HEADERS: header lines per request (431 above)
  int max_header_kb = 64;        //!< --max-header-kb, DUPIN_MAX_HEADER_KB: request line + headers in KiB (431 above)
  int max_client_connections = 64;  //!< --max-client-connections, DUPIN_MAX_CLIENT_CONNECTIONS: per client address (503 above; 0 = no cap)
  double memory_mb = 0;          //!< --memory-mb, DUPIN_MEMORY_MB: memory budget for all requests; 0 = 80 % of the cgroup limit or RAM
  double timeout_s = 300;        //!< --timeout-s, DUPIN_TIMEOUT_S: default and maximum per-request deadline (504)
  double retry_after_s = 2;      //!< --retry-after-s, DUPIN_RETRY_AFTER_S: Retry-After on 503
  double drain_timeout_s = 0;    //!< --drain-timeout-s, DUPIN_DRAIN_TIMEOUT_S: SIGTERM wait for in-flight; 0 = timeout_s + 5
  std::string log_format = "json";  //!< --log-format, DUPIN_LOG_FORMAT: json | text | none
  std::string viewer_dir = default_viewer_dir();  //!< --viewer-dir, DUPIN_VIEWER_DIR: built web viewer served at /viewer/ ("" = off)
  std::string viewer_dir_set_by;  //!< the flag or variable that set viewer_dir; "" = default_viewer_dir()
  std::string cors_origins;      //!< --cors-origins, DUPIN_CORS_ORIGINS: browser origins allowed to call the API ("" = none, "*" = any)
  bool test_hooks = false;       //!< --test-hooks, DUPIN_TEST_HOOKS: honour _test_sleep_ms, _test_fail_stage (tests only)

  int effective_workers() const;
  int effective_http_threads() const;
  double effective_drain_timeout() const;
  size_t memory_budget_bytes() const;  //!< memory_mb, or 80 % of the container's limit (or of RAM)
};

//! Reads the environment, then the flags. Throws std::invalid_argument naming the flag or variable.
//! Sets *help when --help is given.
ServerConfig parse_config(int argc, const char* const* argv, bool* help = nullptr);

//! The --help text.
std::string usage();

}  // namespace dupin::server
