// The CORS allow-list and the header values built from it (see cors.h).
#include "cors.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace dupin::server {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

// An origin as browsers send it: http(s)://host[:port], nothing after the authority.
std::string checked_origin(const std::string& entry) {
  std::string o = lower(entry);
  if (o.size() > 1 && o.back() == '/') o.pop_back();  // "http://x/" is a common way to write it
  const auto sep = o.find("://");
  const std::string scheme = sep == std::string::npos ? "" : o.substr(0, sep);
  const std::string authority = sep == std::string::npos ? "" : o.substr(sep + 3);
  const bool ok = (scheme == "http" || scheme == "https") && !authority.empty() &&
                  authority.find_first_of("/?#@ ") == std::string::npos;
  if (!ok)
    throw std::invalid_argument("cors origin '" + entry +
                                "' is not an origin: write scheme://host[:port] (e.g. http://localhost:5173) or *");
  return o;
}

}  // namespace

bool CorsPolicy::allows(const std::string& origin) const {
  if (origin.empty()) return false;
  const std::string o = lower(origin);
  return std::any_of(origins.begin(), origins.end(), [&](const std::string& a) { return a == "*" || a == o; });
}

CorsPolicy parse_cors_origins(const std::string& list) {
  CorsPolicy p;
  size_t start = 0;
  while (start <= list.size()) {
    size_t end = list.find(',', start);
    if (end == std::string::npos) end = list.size();
    const std::string entry = trim(list.substr(start, end - start));
    if (!entry.empty()) p.origins.push_back(entry == "*" ? entry : checked_origin(entry));
    start = end + 1;
  }
  return p;
}

PreflightHeaders preflight_headers(const std::string& endpoint_methods, const std::string& requested_headers) {
  PreflightHeaders h;
  h.allow_methods = endpoint_methods + ", OPTIONS";
  // Request headers carry no credentials here (the API has none), so whatever the page asks to
  // send (Content-Type: application/json, Content-Encoding, Accept, ...) is allowed.
  h.allow_headers = trim(requested_headers);
  return h;
}

const char* exposed_headers() {
  return "Retry-After, Server-Timing, X-Dupin-Vertices, X-Dupin-Faces, X-Dupin-Planarity-Max, "
         "X-Dupin-Planarity-Mean, X-Dupin-Time-S, X-Dupin-Warnings, X-Dupin-Statistics, X-Dupin-Error, X-Dupin-Status";
}

}  // namespace dupin::server
