// What dupin-server runs around its routes: before routing, the request's log context, a guard
// on the decoded path and the answer to OPTIONS (CORS preflights); the CORS headers after; JSON error bodies for the statuses httplib sets by itself and for
// exceptions that escape a handler; the early 413 on Expect: 100-continue; the access log after.
#pragma once
#include "connection.h"
#include "context.h"

namespace dupin::server {

//! `viewer`: the viewer's folder is served at /viewer/ (its paths are checked before routing).
void install_http_hooks(HttpServer& http, ServerContext& ctx, bool viewer);

}  // namespace dupin::server
