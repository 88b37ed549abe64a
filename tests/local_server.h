// A dupin-server in process on an ephemeral loopback port, for tests that need their own
// configuration (a CORS allow-list, no viewer, ...), and a client for it.
#pragma once
#include <memory>
#include <string>

#include "config.h"
#include "server.h"
// After Eigen: httplib pulls in <resolv.h>, whose `_res` macro breaks Eigen.
#include <httplib.h>

namespace dupin::test {

class LocalServer {
 public:
  //! `cfg`'s host, port and log format are set here; everything else is the caller's.
  explicit LocalServer(server::ServerConfig cfg) {
    cfg.host = "127.0.0.1";
    cfg.port = 0;
    cfg.log_format = "none";
    if (cfg.workers == 0) cfg.workers = 1;
    srv_ = std::make_unique<server::Server>(cfg);
    port_ = srv_->start();
  }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(60, 0);
    return c;
  }

 private:
  std::unique_ptr<server::Server> srv_;
  int port_ = 0;
};

}  // namespace dupin::test
