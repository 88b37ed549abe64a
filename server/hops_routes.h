// The Grasshopper Hops endpoints of dupin-server: GET / (the component list), GET /remesh (its
// inputs and outputs), POST /solve and POST /remesh (run it). Hops answers are always
// {"values", "errors", "warnings"} with status 200: a stock Hops component shows the errors on
// the canvas instead of a bare HTTP failure.
#pragma once
#include "connection.h"
#include "context.h"
#include "http.h"

namespace dupin::server {

class HopsRoutes {
 public:
  explicit HopsRoutes(ServerContext& ctx) : ctx_(ctx) {}

  //! `viewer`: /viewer/ is served (a browser opening the root is sent there).
  void install(HttpServer& http, bool viewer);

 private:
  //! `check_pointer`: /solve names the component in the body's "pointer"; /remesh is it.
  void solve(const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader,
             bool check_pointer);
  //! The failure as a Hops answer; the error code and the status the REST API would have used go
  //! in X-Dupin-Error / X-Dupin-Status.
  void send_failure(httplib::Response& res, const Failure& f) const;

  ServerContext& ctx_;
};

}  // namespace dupin::server
