// dupin-server: the wiring of its parts (docs/architecture.md): the HTTP server and its
// connection limits, the REST and Hops routes, the hooks around them, start and graceful stop.
#include "server.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "connection.h"
#include "context.h"
#include "hops_routes.h"
#include "http_hooks.h"
#include "http_pool.h"
#include "rest_routes.h"

namespace dupin::server {

using Clock = std::chrono::steady_clock;

struct Server::Impl {
  ServerContext ctx;
  RestRoutes rest{ctx};
  HopsRoutes hops{ctx};
  HttpServer http;
  std::thread thread;
  int port = -1;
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

  explicit Impl(ServerConfig c) : ctx(std::move(c)), http(connection_limits(ctx.cfg)) {
    http.on_refused = [this](int status, const std::string& code) {
      ctx.metrics.error(code);
      if (status == 503) ctx.metrics.rejected("client_connections");
    };
    const int threads = ctx.cfg.effective_http_threads();
    // Elastic (http_pool.h): slow clients hold only their own threads, up to 8x the core count.
    http.new_task_queue = [threads] {
      return new ElasticThreadPool(static_cast<size_t>(threads), static_cast<size_t>(std::max(8 * threads, 128)));
    };
    http.set_keep_alive_max_count(100);
    http.set_read_timeout(30, 0);
    http.set_write_timeout(30, 0);
    http.set_payload_max_length(ctx.limits.max_body);
    const bool viewer = !ctx.cfg.viewer_dir.empty() && std::filesystem::is_directory(ctx.cfg.viewer_dir);
    install_http_hooks(http, ctx, viewer);
    rest.install(http, viewer);
    hops.install(http, viewer);
  }

  bool idle() const {
    const WorkerPool& pool = ctx.runner.pool();
    return ctx.in_flight == 0 && pool.busy() == 0 && pool.queued() == 0 && pool.retiring() == 0;
  }
  void wait_until_idle(Clock::time_point until) const {
    while (Clock::now() < until && !idle()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
};

Server::Server(ServerConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {}

Server::~Server() {
  stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

int Server::bind() {
  auto& i = *impl_;
  if (i.ctx.cfg.port == 0) {
    i.port = i.http.bind_to_any_port(i.ctx.cfg.host);
    if (i.port < 0) throw std::runtime_error("dupin-server: cannot bind " + i.ctx.cfg.host);
  } else {
    if (!i.http.bind_to_port(i.ctx.cfg.host, i.ctx.cfg.port))
      throw std::runtime_error("dupin-server: cannot bind " + i.ctx.cfg.host + ":" + std::to_string(i.ctx.cfg.port));
    i.port = i.ctx.cfg.port;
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
  i.ctx.draining = true;
  i.wait_until_idle(Clock::now() +
                    std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(i.ctx.cfg.effective_drain_timeout())));
  if (!i.idle()) {
    // The deadline is a bound on exit: cancel what is left and give the stages a second to notice.
    i.ctx.runner.cancel_all();
    i.wait_until_idle(Clock::now() + std::chrono::seconds(1));
  }
  const WorkerPool& pool = i.ctx.runner.pool();
  const bool clean = pool.busy() == 0 && pool.queued() == 0 && pool.retiring() == 0;
  i.http.stop();
  return clean;
}

void Server::stop() {
  if (impl_->http.is_running()) impl_->http.stop();
}

int Server::port() const { return impl_->port; }
bool Server::draining() const { return impl_->ctx.draining; }
int Server::busy_workers() const {
  const WorkerPool& pool = impl_->ctx.runner.pool();
  return pool.busy() + pool.queued() + pool.retiring();
}
const ServerConfig& Server::config() const { return impl_->ctx.cfg; }
Metrics& Server::metrics() { return impl_->ctx.metrics; }

void Server::set_test_hook(std::function<void(const CancelToken&)> hook) { impl_->ctx.runner.set_test_hook(std::move(hook)); }

}  // namespace dupin::server
