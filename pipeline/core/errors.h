// Error hierarchy of the dupin pipeline (pmp-style); the server maps it to HTTP status in one place.
#pragma once
#include <stdexcept>
#include <string>

namespace dupin {

//! Base of every error the pipeline throws on purpose. `code` is a stable machine-readable
//! token ("invalid_input", ...), `field` names the offending element or option ("faces[12]",
//! "params.hex_size") or is empty.
class Error : public std::runtime_error {
 public:
  Error(std::string code, const std::string& message, std::string field = {})
      : std::runtime_error(message), code_(std::move(code)), field_(std::move(field)) {}
  const std::string& code() const { return code_; }
  const std::string& field() const { return field_; }

 private:
  std::string code_;
  std::string field_;
};

//! Malformed input: bad syntax, NaN coordinates, indices out of range, bad option values (HTTP 400).
struct InvalidInput : Error {
  explicit InvalidInput(const std::string& msg, std::string field = {})
      : Error("invalid_input", msg, std::move(field)) {}
};
//! Input is well-formed but exceeds a configured limit (HTTP 413).
struct TooLarge : Error {
  explicit TooLarge(const std::string& msg, std::string field = {})
      : Error("too_large", msg, std::move(field)) {}
};
//! Well-formed mesh that cannot be remeshed: non-manifold, empty after repair, ... (HTTP 422).
struct TopologyError : Error {
  explicit TopologyError(const std::string& msg, std::string field = {})
      : Error("topology", msg, std::move(field)) {}
};
//! A numerical stage failed (factorisation, no convergence) (HTTP 422).
struct SolverError : Error {
  explicit SolverError(const std::string& msg, std::string field = {})
      : Error("solver", msg, std::move(field)) {}
};
//! Well-formed request whose output would exceed a configured limit (max_output_faces) (HTTP 422).
struct OutputTooLarge : Error {
  explicit OutputTooLarge(const std::string& msg, std::string field = {})
      : Error("output_too_large", msg, std::move(field)) {}
};
//! The cancel token fired (client gone, deadline) (HTTP 504 / 499).
struct Cancelled : Error {
  explicit Cancelled(const std::string& msg = "cancelled") : Error("cancelled", msg) {}
};
//! Reading or writing a file or buffer failed (HTTP 400 for input).
struct IOError : Error {
  explicit IOError(const std::string& msg, std::string field = {})
      : Error("io", msg, std::move(field)) {}
};

}  // namespace dupin
