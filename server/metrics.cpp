// Prometheus metrics of dupin-server: counters, histograms and the text exposition.
#include "metrics.h"

#include <cmath>
#include <sstream>

namespace dupin::server {
namespace {

// Seconds: from a health check to a large remesh.
const std::vector<double>& latency_bounds() {
  static const std::vector<double> b = {0.001, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10, 30, 60, 120, 300};
  return b;
}

std::string num(double x) {
  if (std::isinf(x)) return "+Inf";
  std::ostringstream s;
  s.precision(9);
  s << x;
  return s.str();
}

// Label values are route names and codes we chose, but escape anyway.
std::string esc(const std::string& v) {
  std::string o;
  for (char c : v) {
    if (c == '\\' || c == '"') o += '\\';
    if (c == '\n') {
      o += "\\n";
      continue;
    }
    o += c;
  }
  return o;
}

}  // namespace

Histogram::Histogram(std::vector<double> bounds) : bounds_(std::move(bounds)), counts_(bounds_.size() + 1, 0) {}

void Histogram::observe(double x) {
  size_t i = 0;
  while (i < bounds_.size() && x > bounds_[i]) ++i;
  ++counts_[i];
  sum_ += x;
  ++count_;
}

void Histogram::write(std::string& out, const std::string& name, const std::string& labels) const {
  long long cum = 0;
  std::string sep = labels.empty() ? "" : ",";
  for (size_t i = 0; i <= bounds_.size(); ++i) {
    cum += counts_[i];
    double le = i < bounds_.size() ? bounds_[i] : INFINITY;
    out += name + "_bucket{" + labels + sep + "le=\"" + num(le) + "\"} " + std::to_string(cum) + "\n";
  }
  std::string l = labels.empty() ? "" : "{" + labels + "}";
  out += name + "_sum" + l + " " + num(sum_) + "\n";
  out += name + "_count" + l + " " + std::to_string(count_) + "\n";
}

void Metrics::request(const std::string& route, const std::string& method, int status, double seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++requests_[{route, method, status}];
  request_seconds_.try_emplace(route, latency_bounds()).first->second.observe(seconds);
}

void Metrics::stage(const std::string& stage, double seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  stage_seconds_.try_emplace(stage, latency_bounds()).first->second.observe(seconds);
}

void Metrics::rejected(const std::string& reason) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++rejected_[reason];
}

void Metrics::cancelled(const std::string& reason) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++cancelled_[reason];
}

void Metrics::error(const std::string& code) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++errors_[code];
}

long long Metrics::requests(const std::string& route, int status) const {
  std::lock_guard<std::mutex> lock(mutex_);
  long long n = 0;
  for (auto& [k, v] : requests_)
    if (std::get<0>(k) == route && std::get<2>(k) == status) n += v;
  return n;
}

std::string Metrics::render(int queue_depth, int queue_capacity, int busy_workers, int workers, int in_flight,
                            bool draining) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string o;
  o += "# HELP dupin_http_requests_total HTTP requests answered, by route, method and status.\n";
  o += "# TYPE dupin_http_requests_total counter\n";
  for (auto& [k, v] : requests_)
    o += "dupin_http_requests_total{route=\"" + esc(std::get<0>(k)) + "\",method=\"" + esc(std::get<1>(k)) +
         "\",status=\"" + std::to_string(std::get<2>(k)) + "\"} " + std::to_string(v) + "\n";
  o += "# HELP dupin_http_request_duration_seconds Time from routing to the answer, by route.\n";
  o += "# TYPE dupin_http_request_duration_seconds histogram\n";
  for (auto& [route, h] : request_seconds_) h.write(o, "dupin_http_request_duration_seconds", "route=\"" + esc(route) + "\"");
  o += "# HELP dupin_stage_duration_seconds Pipeline stage time of successful remesh requests, by stage.\n";
  o += "# TYPE dupin_stage_duration_seconds histogram\n";
  for (auto& [stage, h] : stage_seconds_) h.write(o, "dupin_stage_duration_seconds", "stage=\"" + esc(stage) + "\"");
  o += "# HELP dupin_rejected_requests_total Requests answered 503 without running, by reason.\n";
  o += "# TYPE dupin_rejected_requests_total counter\n";
  if (rejected_.empty()) o += "dupin_rejected_requests_total{reason=\"queue_full\"} 0\n";
  for (auto& [r, v] : rejected_) o += "dupin_rejected_requests_total{reason=\"" + esc(r) + "\"} " + std::to_string(v) + "\n";
  o += "# HELP dupin_cancelled_jobs_total Pipelines cancelled, by reason.\n";
  o += "# TYPE dupin_cancelled_jobs_total counter\n";
  if (cancelled_.empty()) o += "dupin_cancelled_jobs_total{reason=\"timeout\"} 0\n";
  for (auto& [r, v] : cancelled_) o += "dupin_cancelled_jobs_total{reason=\"" + esc(r) + "\"} " + std::to_string(v) + "\n";
  o += "# HELP dupin_errors_total Failed requests by error code.\n";
  o += "# TYPE dupin_errors_total counter\n";
  for (auto& [r, v] : errors_) o += "dupin_errors_total{code=\"" + esc(r) + "\"} " + std::to_string(v) + "\n";
  o += "# HELP dupin_queue_depth Jobs waiting for a worker.\n# TYPE dupin_queue_depth gauge\n";
  o += "dupin_queue_depth " + std::to_string(queue_depth) + "\n";
  o += "# HELP dupin_queue_capacity Jobs that may wait before 503.\n# TYPE dupin_queue_capacity gauge\n";
  o += "dupin_queue_capacity " + std::to_string(queue_capacity) + "\n";
  o += "# HELP dupin_workers_busy Workers running a pipeline.\n# TYPE dupin_workers_busy gauge\n";
  o += "dupin_workers_busy " + std::to_string(busy_workers) + "\n";
  o += "# HELP dupin_workers Worker pool size.\n# TYPE dupin_workers gauge\n";
  o += "dupin_workers " + std::to_string(workers) + "\n";
  o += "# HELP dupin_in_flight_requests Remesh requests being read, queued, run or answered.\n# TYPE dupin_in_flight_requests gauge\n";
  o += "dupin_in_flight_requests " + std::to_string(in_flight) + "\n";
  o += "# HELP dupin_draining 1 after SIGTERM while in-flight work finishes.\n# TYPE dupin_draining gauge\n";
  o += std::string("dupin_draining ") + (draining ? "1" : "0") + "\n";
  return o;
}

}  // namespace dupin::server
