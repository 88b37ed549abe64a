// Error codes on the wire: every ErrorCode has its token and HTTP status from the one table, the
// error classes carry their codes, and the error body has its three members.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "api.h"
#include "core/errors.h"

using namespace dupin;

namespace {

struct Expected {
  ErrorCode code;
  std::string wire;
  int status;
};

// Written out here, not read from the table: clients match on these tokens and statuses.
const std::vector<Expected>& expected() {
  static const std::vector<Expected> e = {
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
  };
  return e;
}

}  // namespace

TEST(ApiErrorCodes, EveryCodeHasItsWireNameAndStatus) {
  ASSERT_EQ(expected().size(), size_t(ErrorCode::Internal) + 1) << "a code was added: list it above";
  for (const auto& e : expected()) {
    EXPECT_EQ(api::wire_name(e.code), e.wire) << int(e.code);
    EXPECT_EQ(api::http_status(e.code), e.status) << e.wire;
  }
}

TEST(ApiErrorCodes, WireNamesAreDistinct) {
  std::set<std::string> names;
  for (int c = 0; c <= int(ErrorCode::Internal); ++c) names.insert(api::wire_name(ErrorCode(c)));
  EXPECT_EQ(names.size(), size_t(ErrorCode::Internal) + 1);
}

TEST(ApiErrorCodes, ErrorClassesCarryTheirCodes) {
  EXPECT_EQ(InvalidInput("x").code(), ErrorCode::InvalidInput);
  EXPECT_EQ(IOError("x").code(), ErrorCode::Io);
  EXPECT_EQ(TooLarge("x").code(), ErrorCode::TooLarge);
  EXPECT_EQ(TopologyError("x").code(), ErrorCode::Topology);
  EXPECT_EQ(SolverError("x").code(), ErrorCode::Solver);
  EXPECT_EQ(OutputTooLarge("x").code(), ErrorCode::OutputTooLarge);
  EXPECT_EQ(Cancelled().code(), ErrorCode::Cancelled);
  const Error busy(ErrorCode::Busy, "server: busy", "body");
  EXPECT_EQ(busy.code(), ErrorCode::Busy);
  EXPECT_EQ(busy.field(), "body");
  EXPECT_STREQ(busy.what(), "server: busy");
}

TEST(ApiErrorCodes, ErrorBody) {
  auto e = api::error_json(api::wire_name(ErrorCode::InvalidInput), "bad", "faces[3]");
  EXPECT_EQ(e["error"]["code"], "invalid_input");
  EXPECT_EQ(e["error"]["message"], "bad");
  EXPECT_EQ(e["error"]["field"], "faces[3]");
  EXPECT_TRUE(api::error_json("internal", "bug")["error"]["field"].is_null());
}
