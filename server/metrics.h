// Prometheus metrics of dupin-server (text exposition format 0.0.4), kept in memory.
#pragma once
#include <map>
#include <mutex>
#include <string>
#include <tuple>
#include <vector>

namespace dupin::server {

class Histogram {
 public:
  explicit Histogram(std::vector<double> bounds);
  void observe(double x);
  //! Lines "name_bucket{labels,le=..} n", "_sum", "_count"; `labels` is `k="v",...` or empty.
  void write(std::string& out, const std::string& name, const std::string& labels) const;

 private:
  std::vector<double> bounds_;
  std::vector<long long> counts_;  //!< per bucket (not cumulative), last = +Inf
  double sum_ = 0;
  long long count_ = 0;
};

class Metrics {
 public:
  void request(const std::string& route, const std::string& method, int status, double seconds);
  void stage(const std::string& stage, double seconds);
  void rejected(const std::string& reason);   //!< "queue_full", "draining"
  void cancelled(const std::string& reason);  //!< "timeout", "disconnect"
  void error(const std::string& code);        //!< error code of a failed request

  //! The exposition text, with the gauges given by the caller.
  std::string render(int queue_depth, int queue_capacity, int busy_workers, int workers, int in_flight,
                     bool draining) const;

  //! Total of requests seen with this route and status (for tests).
  long long requests(const std::string& route, int status) const;

 private:
  mutable std::mutex mutex_;
  std::map<std::tuple<std::string, std::string, int>, long long> requests_;
  std::map<std::string, Histogram> request_seconds_;
  std::map<std::string, Histogram> stage_seconds_;
  std::map<std::string, long long> rejected_, cancelled_, errors_;
};

}  // namespace dupin::server
