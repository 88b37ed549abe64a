// Request bodies of dupin-server: read under the size limits and the memory budget. gzip and
// deflate are inflated here, so a stream cut short is an error and not a shorter mesh; brotli is
// inflated by httplib.
#pragma once
#include <cstddef>
#include <optional>
#include <string>

#include "config.h"
#include "http.h"
#include "memory_budget.h"
#include "reply.h"

namespace dupin::server {

struct BodyLimits {
  size_t max_body = 0;      //!< bytes as sent (413 above)
  size_t max_inflated = 0;  //!< bytes once decompressed (413 above)
  //! Raw bytes read and dropped after a body went over its limit, so the 413 reaches the client.
  size_t drain_cap() const { return 4 * max_body + (16u << 20); }

  static BodyLimits from(const ServerConfig& c) {
    return {.max_body = static_cast<size_t>(c.max_body_mb * 1024 * 1024),
            .max_inflated = static_cast<size_t>(c.max_decompressed_mb * 1024 * 1024)};
  }
};

//! Reads the body into `body` while growing `mem` (in `budget`) to kBodyFactor bytes per body
//! byte. The declared length is checked before anything is read; chunked and inflated bodies are
//! counted as they arrive (httplib 0.11 bounds neither). Returns the failure when the body is
//! refused: 415 (multipart, an unknown Content-Encoding), 413 (too large), 400 (corrupt or cut
//! short), 503 or 413 (over the memory budget); request_log().body_bytes is set once reading ends.
std::optional<Failure> read_body(const httplib::Request& req, const httplib::ContentReader& reader,
                                 const BodyLimits& limits, const MemoryBudget& budget, std::string& body,
                                 Reservation& mem);

}  // namespace dupin::server
