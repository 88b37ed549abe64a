// Error hierarchy of the dupin pipeline (pmp-style). Each error carries an ErrorCode; api/ maps
// codes to their wire names and to HTTP status in one table (api/error_codes.cpp).
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>

namespace dupin {

//! What went wrong, as a client can act on it. The pipeline throws the first seven; the service
//! layers add the rest (busy, timeout, unsupported media type, internal).
enum class ErrorCode : uint8_t {
  InvalidInput,          //!< malformed input or option value
  Io,                    //!< reading or writing a file or buffer failed
  TooLarge,              //!< input above a configured limit
  UnsupportedMediaType,  //!< the body's format is not one the service reads
  Topology,              //!< well-formed mesh that cannot be remeshed
  Solver,                //!< a numerical stage failed
  OutputTooLarge,        //!< the output would exceed max_output_faces
  Busy,                  //!< no capacity now; the same request may succeed later
  Cancelled,             //!< the cancel token fired
  Timeout,               //!< the request's deadline passed
  Internal,              //!< a bug; stays last (tests walk every code up to it)
};

//! Base of every error the pipeline throws on purpose. `code` is stable and machine-readable,
//! `field` names the offending element or option ("faces[12]", "params.hex_size") or is empty.
class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, const std::string& message, std::string field = {})
      : std::runtime_error(message), code_(code), field_(std::move(field)) {}
  ErrorCode code() const { return code_; }
  const std::string& field() const { return field_; }

 private:
  ErrorCode code_;
  std::string field_;
};

//! Malformed input: bad syntax, NaN coordinates, indices out of range, bad option values.
struct InvalidInput : Error {
  explicit InvalidInput(const std::string& msg, std::string field = {})
      : Error(ErrorCode::InvalidInput, msg, std::move(field)) {}
};
//! Input is well-formed but exceeds a configured limit.
struct TooLarge : Error {
  explicit TooLarge(const std::string& msg, std::string field = {})
      : Error(ErrorCode::TooLarge, msg, std::move(field)) {}
};
//! Well-formed mesh that cannot be remeshed: non-manifold, empty after repair, ...
struct TopologyError : Error {
  explicit TopologyError(const std::string& msg, std::string field = {})
      : Error(ErrorCode::Topology, msg, std::move(field)) {}
};
//! A numerical stage failed (factorisation, no convergence).
struct SolverError : Error {
  explicit SolverError(const std::string& msg, std::string field = {})
      : Error(ErrorCode::Solver, msg, std::move(field)) {}
};
//! Well-formed request whose output would exceed a configured limit (max_output_faces).
struct OutputTooLarge : Error {
  explicit OutputTooLarge(const std::string& msg, std::string field = {})
      : Error(ErrorCode::OutputTooLarge, msg, std::move(field)) {}
};
//! The cancel token fired (client gone, deadline).
struct Cancelled : Error {
  explicit Cancelled(const std::string& msg = "cancelled") : Error(ErrorCode::Cancelled, msg) {}
};
//! Reading or writing a file or buffer failed.
struct IOError : Error {
  explicit IOError(const std::string& msg, std::string field = {})
      : Error(ErrorCode::Io, msg, std::move(field)) {}
};

}  // namespace dupin
