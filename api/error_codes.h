// Error codes on the wire: each dupin::ErrorCode's token (the "code" of an error body) and its
// HTTP status, from one table; and the error body itself.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "core/errors.h"

namespace dupin::api {

//! The stable token clients see: "invalid_input", "io", "too_large", "unsupported_media_type",
//! "topology", "solver", "output_too_large", "busy", "cancelled", "timeout", "internal".
const char* wire_name(ErrorCode code);

//! HTTP status of a code: 400 invalid_input/io, 413 too_large, 415 unsupported_media_type,
//! 422 topology/solver/output_too_large, 503 busy, 504 cancelled/timeout, 500 internal.
int http_status(ErrorCode code);

//! {"error": {"code", "message", "field"}}; `field` is null when empty.
nlohmann::json error_json(const std::string& code, const std::string& message, const std::string& field = {});

}  // namespace dupin::api
