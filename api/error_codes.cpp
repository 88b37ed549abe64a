// The one table from error codes to their wire tokens and HTTP statuses.
#include "error_codes.h"

#include <array>

namespace dupin::api {
namespace {

struct CodeInfo {
  ErrorCode code;
  const char* wire;
  int status;
};

// In enum order; the wire tokens are a public contract (clients and their tests match on them).
constexpr std::array<CodeInfo, size_t(ErrorCode::Internal) + 1> kCodes = {{
    {ErrorCode::InvalidInput, "invalid_input", 400},
    {ErrorCode::Io, "io", 400},
    {ErrorCode::TooLarge, "too_large", 413},
    {ErrorCode::UnsupportedMediaType, "unsupported_media_type", 415},
    {ErrorCode::Topology, "topology", 422},
    {ErrorCode::Solver, "solver", 422},
    {ErrorCode::OutputTooLarge, "output_too_large", 422},
    {ErrorCode::Busy, "busy", 503},
    {ErrorCode::Cancelled, "cancelled", 504},
    {ErrorCode::Timeout, "timeout", 504},
    {ErrorCode::Internal, "internal", 500},
}};

constexpr bool in_enum_order() {
  for (size_t i = 0; i < kCodes.size(); ++i)
    if (size_t(kCodes[i].code) != i) return false;
  return true;
}
static_assert(in_enum_order(), "kCodes must list every ErrorCode once, in enum order");

const CodeInfo& info(ErrorCode code) {
  const size_t i = size_t(code);
  return i < kCodes.size() ? kCodes[i] : kCodes.back();  // a value outside the enum is a bug: internal
}

}  // namespace

const char* wire_name(ErrorCode code) { return info(code).wire; }

int http_status(ErrorCode code) { return info(code).status; }

nlohmann::json error_json(const std::string& code, const std::string& message, const std::string& field) {
  nlohmann::json e = {{"code", code}, {"message", message}};
  e["field"] = field.empty() ? nlohmann::json(nullptr) : nlohmann::json(field);
  return {{"error", e}};
}

}  // namespace dupin::api
