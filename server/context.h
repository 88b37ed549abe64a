// What dupin-server's handlers share: configuration and limits, the memory budget, metrics, the
// access log, the pipeline runner, and the drain state. Server::Impl owns one and wires the
// routes to it.
#pragma once
#include <atomic>

#include "access_log.h"
#include "body.h"
#include "config.h"
#include "memory_budget.h"
#include "metrics.h"
#include "pipeline_runner.h"
#include "reply.h"

namespace dupin::server {

struct ServerContext {
  explicit ServerContext(ServerConfig c)
      : cfg(std::move(c)), limits(BodyLimits::from(cfg)), budget(cfg.memory_budget_bytes()), log(cfg.log_format, metrics),
        replies(log, metrics, cfg.retry_after_s), runner(cfg, budget, metrics) {}
  ServerContext(const ServerContext&) = delete;
  ServerContext& operator=(const ServerContext&) = delete;

  const ServerConfig cfg;
  const BodyLimits limits;
  Metrics metrics;
  MemoryBudget budget;
  AccessLog log;
  FailureReplies replies;
  PipelineRunner runner;  //!< after the budget: queued jobs hold reservations in it
  std::atomic<bool> draining{false};
  std::atomic<int> in_flight{0};  //!< requests inside a remesh or solve handler
};

//! Counts a request in ServerContext::in_flight for its handler's lifetime.
class InFlight {
 public:
  explicit InFlight(std::atomic<int>& n) : n_(n) { ++n_; }
  ~InFlight() { --n_; }
  InFlight(const InFlight&) = delete;
  InFlight& operator=(const InFlight&) = delete;

 private:
  std::atomic<int>& n_;
};

}  // namespace dupin::server
