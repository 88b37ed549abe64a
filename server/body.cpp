// Request bodies of dupin-server: limits, memory reservation, gzip/deflate inflation.
#include "body.h"

#include <zlib.h>

#include <algorithm>
#include <cstdlib>

#include "access_log.h"
#include "api.h"
#include "memory_estimate.h"

namespace dupin::server {
namespace {

// Streaming gzip / zlib inflater for request bodies. httplib 0.11 inflates bodies itself but
// never checks that the stream reached its end, so a body cut short arrives as a silently
// shortened mesh ("bad OBJ line"); this one sees the raw bytes and tells the two apart.
class BodyInflater {
 public:
  BodyInflater() { ok_ = inflateInit2(&z_, 15 + 32) == Z_OK; }  // gzip or zlib header
  ~BodyInflater() { inflateEnd(&z_); }
  BodyInflater(const BodyInflater&) = delete;
  BodyInflater& operator=(const BodyInflater&) = delete;

  //! Inflates `n` more raw bytes into `out`; false on corrupt data or when `out` would exceed
  //! `limit` (then over() is true). Concatenated gzip members (RFC 1952) are read in turn.
  bool feed(const char* data, size_t n, std::string& out, size_t limit) {
    if (!ok_) return fail("zlib could not be initialised");
    raw_ += n;
    z_.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data));
    z_.avail_in = static_cast<uInt>(n);
    char buf[16384];
    // Also loop while the output buffer came back full: zlib may hold more output for it.
    do {
      if (ended_ && z_.avail_in > 0) {  // another member after a complete one, or trailing bytes
        if (inflateReset(&z_) != Z_OK) return fail("zlib reset failed");
        ended_ = false;
      }
      z_.next_out = reinterpret_cast<Bytef*>(buf);
      z_.avail_out = sizeof(buf);
      const int rc = inflate(&z_, Z_NO_FLUSH);
      if (rc != Z_OK && rc != Z_STREAM_END && rc != Z_BUF_ERROR)
        return fail(z_.msg ? z_.msg : "inflate error " + std::to_string(rc));
      const size_t got = sizeof(buf) - z_.avail_out;
      if (out.size() + got > limit) {
        over_ = true;
        return false;
      }
      out.append(buf, got);
      if (rc == Z_STREAM_END) ended_ = true;
      if (rc == Z_BUF_ERROR) break;  // no progress possible: needs more input
    } while (z_.avail_in > 0 || z_.avail_out == 0);
    return true;
  }
  //! Whether the last member reached its end marker (and checksum) exactly at the last byte.
  bool complete() const { return ended_; }
  bool over() const { return over_; }
  size_t raw_bytes() const { return raw_; }
  const std::string& error() const { return error_; }

 private:
  bool fail(std::string why) {
    error_ = std::move(why);
    return false;
  }
  z_stream z_{};
  bool ok_ = false, ended_ = false, over_ = false;
  size_t raw_ = 0;
  std::string error_;
};

Failure unsupported(std::string message, std::string field) {
  return Failure(ErrorCode::UnsupportedMediaType, std::move(message), std::move(field)).close_connection();
}

Failure bad_body(std::string message) {
  return Failure(ErrorCode::InvalidInput, std::move(message), "body").close_connection();
}

Failure too_large(std::string message, bool close) {
  Failure f(413, "too_large", std::move(message), "body");
  f.close = close;
  return f;
}

// What can be refused from the headers alone, before reading: multipart bodies, encodings other
// than gzip/deflate/br, a declared length above the limit.
std::optional<Failure> check_headers(const httplib::Request& req, const httplib::ContentReader& reader,
                                     const BodyLimits& limits, const std::string& enc, bool compressed) {
  // httplib's ContentReader needs a multipart receiver for multipart bodies (a plain one throws
  // std::bad_function_call): refuse them before reading.
  if (req.is_multipart_form_data())
    return unsupported("request: multipart/form-data is not supported; send the mesh itself as the body", "Content-Type");
  if (compressed && enc != "gzip" && enc != "deflate" && enc != "br" && enc != "x-gzip")
    return unsupported("request: Content-Encoding '" + enc + "' is not supported (use gzip)", "Content-Encoding");
  if (enc == "x-gzip") return unsupported("request: use Content-Encoding: gzip", "Content-Encoding");
  if (!req.has_header("Content-Length")) return std::nullopt;
  const auto len = std::strtoull(req.get_header_value("Content-Length").c_str(), nullptr, 10);
  if (len <= limits.max_body) return std::nullopt;
  // A client that does not wait for 100 Continue is already sending: if the excess is moderate,
  // read and drop it so the answer reaches the client (closing on unread data resets the
  // connection before the client reads); otherwise close.
  const bool drain = len <= limits.drain_cap();
  if (drain) reader([](const char*, size_t) { return true; });
  return too_large("request: body of " + std::to_string(len) + " bytes exceeds the limit of " +
                       std::to_string(limits.max_body) + " bytes", !drain);
}

// A gzip or deflate body, inflated here (see BodyInflater) up to `limit` inflated bytes.
std::optional<Failure> read_inflated(const httplib::Request& req, const httplib::ContentReader& reader,
                                     const BodyLimits& limits, const MemoryBudget& budget, const std::string& enc,
                                     size_t limit, std::string& body, Reservation& mem) {
  // httplib decides whether to inflate when the reader runs, from the request's headers, so
  // without the header it hands us the raw bytes. The request object is the server's own
  // (non-const) one.
  const_cast<httplib::Request&>(req).headers.erase("Content-Encoding");
  BodyInflater inf;
  size_t seen = 0, no_memory_at = 0;
  bool stop = false, no_memory = false;  // corrupt, over a limit: the rest is read and dropped, as in read_plain
  const bool ok = reader([&](const char* data, size_t n) {
    seen += n;
    if (stop) return seen <= limits.drain_cap();
    if (inf.feed(data, n, body, limit)) {
      if (mem.resize(kBodyFactor * body.size())) return true;
      no_memory = true;
    }
    stop = true;
    if (no_memory) no_memory_at = kBodyFactor * body.size();
    std::string().swap(body);
    return seen <= limits.drain_cap();
  });
  if (no_memory) return over_budget(budget, no_memory_at);
  request_log().body_bytes = inf.over() ? limit : std::max(seen, body.size());
  if (inf.over())
    return too_large("request: body exceeds the limit of " + std::to_string(limit) + " bytes once decompressed", true);
  if (!inf.error().empty())
    return bad_body("request: the body is not valid " + enc + " data (zlib: " + inf.error() + ")");
  if (!ok) return bad_body("request: could not read the body (cut short?)");
  if (!inf.complete())
    return bad_body("request: " + enc + " body cut short: the compressed stream stops after " +
                    std::to_string(inf.raw_bytes()) + " bytes without its end marker (" +
                    std::to_string(body.size()) + " bytes inflated so far)");
  return std::nullopt;
}

// A plain body, or a brotli one that httplib inflates before it reaches the receiver. Past the
// limit the rest is read and dropped (up to drain_cap()), as for a declared length above it: a
// chunked upload cut off mid-stream resets the connection before the client reads the 413 (seen
// as a flaky ServerTest.BodyTooLargeIs413 under ASan).
std::optional<Failure> read_plain(const httplib::ContentReader& reader, const BodyLimits& limits,
                                  const MemoryBudget& budget, const std::string& enc, bool compressed, size_t limit,
                                  std::string& body, Reservation& mem) {
  bool over = false, no_memory = false;
  size_t seen = 0, no_memory_at = 0;
  const bool ok = reader([&](const char* data, size_t n) {
    seen += n;
    if (over || no_memory) return seen <= limits.drain_cap();
    if (body.size() + n > limit) {
      over = true;
      std::string().swap(body);
      return seen <= limits.drain_cap();
    }
    if (!mem.resize(kBodyFactor * (body.size() + n))) {
      no_memory = true;
      no_memory_at = kBodyFactor * (body.size() + n);
      std::string().swap(body);
      return seen <= limits.drain_cap();
    }
    body.append(data, n);
    return true;
  });
  if (no_memory) return over_budget(budget, no_memory_at);
  request_log().body_bytes = over ? limit : seen;
  if (over)
    return too_large(std::string("request: body exceeds the limit of ") + std::to_string(limit) +
                         (compressed ? " bytes once decompressed" : " bytes"), true);
  if (!ok)
    return bad_body(compressed ? "request: the body is not valid " + enc + " data (or was cut short)"
                               : "request: could not read the body (cut short?)");
  return std::nullopt;
}

}  // namespace

std::optional<Failure> read_body(const httplib::Request& req, const httplib::ContentReader& reader,
                                 const BodyLimits& limits, const MemoryBudget& budget, std::string& body,
                                 Reservation& mem) {
  const std::string enc = api::media_type(req.get_header_value("Content-Encoding"));
  const bool compressed = !enc.empty() && enc != "identity";
  if (auto f = check_headers(req, reader, limits, enc, compressed)) return f;
  const size_t limit = compressed ? limits.max_inflated : limits.max_body;
  if (enc == "gzip" || enc == "deflate") return read_inflated(req, reader, limits, budget, enc, limit, body, mem);
  return read_plain(reader, limits, budget, enc, compressed, limit, body, mem);
}

}  // namespace dupin::server
