// The REST API of dupin-server: POST /v1/remesh (JSON or a mesh file in, JSON or a mesh file
// out), GET /v1/info, the probes /livez and /readyz, /metrics, and the web viewer under /viewer/.
#pragma once
#include <nlohmann/json.hpp>

#include <string>

#include "connection.h"
#include "context.h"
#include "http.h"
#include "pipeline.h"
#include "request.h"

namespace dupin::server {

class RestRoutes {
 public:
  explicit RestRoutes(ServerContext& ctx) : ctx_(ctx) {}

  //! Registers the routes; `viewer`: the viewer's folder exists and is served at /viewer/.
  void install(HttpServer& http, bool viewer);

 private:
  void readyz(httplib::Response& res) const;
  void remesh(const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader);
  api::RemeshRequest parse(const httplib::Request& req, std::string& body, Reservation& mem) const;
  void send_result(const httplib::Request& req, httplib::Response& res, const PipelineRunner::Outcome& out,
                   const api::ResponseFormat& want) const;
  void send_mesh(const httplib::Request& req, httplib::Response& res, const PipelineResult& r,
                 const api::ResponseFormat& want) const;
  nlohmann::json info() const;

  ServerContext& ctx_;
};

}  // namespace dupin::server
