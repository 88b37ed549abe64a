// The access log of dupin-server: request lines, internal errors, request metrics.
#include "access_log.h"

#include <malloc.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <random>
#include <sstream>

#include "metrics.h"
#include "reply.h"

namespace dupin::server {
namespace {

thread_local RequestLog t_log;

constexpr size_t kTrimAfterBytes = 1 << 20;
constexpr int kTrimAfterFaces = 100'000;

// The route label of the request metrics: unknown paths share one, so a scan cannot grow them.
std::string route_of(const std::string& path) {
  static const char* known[] = {"/v1/remesh", "/v1/info", "/livez", "/readyz", "/metrics", "/", "/remesh", "/solve"};
  for (const char* k : known)
    if (path == k) return k;
  return "other";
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

double tenths_of_ms(double seconds) { return std::round(seconds * 1e4) / 10; }

}  // namespace

RequestLog& request_log() { return t_log; }

void AccessLog::begin() {
  t_log = RequestLog{};
  t_log.started = true;
  t_log.start = std::chrono::steady_clock::now();
}

void AccessLog::finish(const httplib::Request& req, const httplib::Response& res) {
  const double seconds =
      t_log.started ? std::chrono::duration<double>(std::chrono::steady_clock::now() - t_log.start).count() : 0.0;
  metrics_.request(route_of(req.path), req.method, res.status, seconds);
  if (format_ != "none") write(line(req, res, seconds) + '\n');
  // After a big request (the response is sent): glibc keeps freed memory in each thread's arena,
  // and connections run on many threads, so RSS ratcheted up by each big request's peak
  // (2,000,001-face 413s: +76 MB each). malloc_trim returns the free pages of every arena.
  if (t_log.body_bytes >= kTrimAfterBytes || t_log.faces_in >= kTrimAfterFaces || t_log.faces_out >= kTrimAfterFaces)
    malloc_trim(0);
  t_log = RequestLog{};
}

std::string AccessLog::line(const httplib::Request& req, const httplib::Response& res, double seconds) const {
  if (format_ == "json") {
    nlohmann::json j = {{"ts", iso_now()}, {"method", req.method}, {"path", req.path}, {"status", res.status},
                        {"ms", tenths_of_ms(seconds)}, {"remote", req.remote_addr}};
    if (t_log.faces_in >= 0) j["faces_in"] = t_log.faces_in;
    if (t_log.faces_out >= 0) j["faces"] = t_log.faces_out;
    if (t_log.pipeline_s >= 0) {
      j["queue_ms"] = tenths_of_ms(t_log.queue_s);
      j["pipeline_ms"] = tenths_of_ms(t_log.pipeline_s);
    }
    if (!t_log.error_code.empty()) j["error"] = t_log.error_code;
    if (!t_log.error_id.empty()) j["id"] = t_log.error_id;
    return safe_dump(j);
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1fms", seconds * 1e3);
  std::ostringstream s;
  s << iso_now() << " " << req.method << " " << req.path << " " << res.status << " " << buf;
  if (t_log.faces_in >= 0) s << " faces_in=" << t_log.faces_in;
  if (t_log.faces_out >= 0) s << " faces=" << t_log.faces_out;
  if (t_log.pipeline_s >= 0) s << " queue_ms=" << tenths_of_ms(t_log.queue_s) << " pipeline_ms=" << tenths_of_ms(t_log.pipeline_s);
  if (!t_log.error_code.empty()) s << " error=" << t_log.error_code;
  if (!t_log.error_id.empty()) s << " id=" << t_log.error_id;
  return s.str();
}

void AccessLog::log_internal(const std::string& what) {
  t_log.error_id = new_error_id();
  if (format_ == "none") return;
  if (format_ == "json")
    write(safe_dump(nlohmann::json{{"ts", iso_now()}, {"level", "error"}, {"id", t_log.error_id}, {"message", what}}) + "\n");
  else
    write(iso_now() + " ERROR id=" + t_log.error_id + " " + what + "\n");
}

// One write per line (std::cerr is unbuffered): main.cpp's own messages cannot land between the
// line and its newline (seen as two records on one line under ASan).
void AccessLog::write(std::string line) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::cerr << line << std::flush;
}

}  // namespace dupin::server
