// dupin-server entry point: configuration, signals (SIGTERM/SIGINT → graceful drain), serve.
#include <atomic>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <iostream>
#include <malloc.h>
#include <pthread.h>
#include <thread>

#include "config.h"
#include "core/parallel.h"
#include "server.h"
#include "viewer_dir.h"

int main(int argc, char** argv) {
  using namespace dupin::server;
  ServerConfig cfg;
  try {
    bool help = false;
    cfg = parse_config(argc, argv, &help);
    if (help) {
      std::cout << usage();
      return 0;
    }
  } catch (const std::exception& e) {
    std::cerr << "dupin-server: " << e.what() << "\n";
    return 2;
  }
  // Fewer malloc arenas than glibc's 8 per core: connections run on up to hundreds of threads,
  // and every arena keeps its own freed memory (see the malloc_trim after big requests).
  if (!std::getenv("MALLOC_ARENA_MAX")) mallopt(M_ARENA_MAX, 4);
  if (cfg.cores > 0) dupin::set_parallel_cores(cfg.cores);
  // Block the signals in every thread (the pool threads inherit the mask); one thread waits for them.
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::signal(SIGPIPE, SIG_IGN);

  try {
    Server server(cfg);
    int port = server.bind();
    std::fprintf(stderr,
                 "dupin-server listening on %s:%d (%d workers, queue %d)\n"
                 "  try: curl -s http://127.0.0.1:%d/v1/info\n",
                 cfg.host.c_str(), port, cfg.effective_workers(), cfg.queue, port);
    // Where /viewer/ is served from, or why it is off: a missing viewer shows here, not as a 404 later.
    std::fprintf(stderr, "  %s\n",
                 describe_viewer_dir(cfg.viewer_dir, cfg.viewer_dir_set_by, default_viewer_dir_candidates()).c_str());
    std::atomic<bool> clean{true};
    std::thread signals([&server, &clean, set] {
      int sig = 0;
      sigwait(&set, &sig);
      std::fprintf(stderr, "dupin-server: signal %d, draining\n", sig);
      clean = server.drain_and_stop();
    });
    server.listen();
    // listen() returns after drain_and_stop(); if it ended for another reason, wake the waiter.
    if (!server.draining()) pthread_kill(signals.native_handle(), SIGTERM);
    signals.join();
    if (!clean && server.busy_workers() > 0) {
      // Joining the workers would wait for a stage that ignores its cancel token: the drain
      // timeout bounds the exit, so leave without them.
      std::fprintf(stderr, "dupin-server: stopped (%d jobs abandoned at the drain timeout)\n", server.busy_workers());
      std::fflush(stderr);
      std::_Exit(0);
    }
    std::fprintf(stderr, "dupin-server: stopped\n");
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
