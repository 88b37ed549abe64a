// Cross-origin resource sharing: which browser pages (origins) may call the API, and the
// headers that tell the browser so. Off unless an allow-list is configured.
#pragma once
#include <string>
#include <vector>

namespace dupin::server {

struct CorsPolicy {
  std::vector<std::string> origins;  //!< "scheme://host[:port]" in lower case, or "*" (any origin)

  bool enabled() const { return !origins.empty(); }
  bool allows(const std::string& origin) const;
};

//! A comma-separated allow-list ("" = none; "*" = any origin). Throws std::invalid_argument
//! naming the entry that is not an origin (a path, a missing scheme, ...).
CorsPolicy parse_cors_origins(const std::string& list);

//! The response headers of a preflight (OPTIONS with Access-Control-Request-Method) from an
//! allowed origin: the endpoint's methods, the headers asked for, and how long to cache.
struct PreflightHeaders {
  std::string allow_methods, allow_headers;
  int max_age_s = 600;
};
PreflightHeaders preflight_headers(const std::string& endpoint_methods, const std::string& requested_headers);

//! Response headers the page's script may read besides the CORS-safelisted ones.
const char* exposed_headers();

}  // namespace dupin::server
