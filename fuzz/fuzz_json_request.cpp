// libFuzzer entry point fuzz_json_request: the body is in api_bodies.h (shared with the regression tests).
#include "api_bodies.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  dupin::fuzz::json_request(data, size);
  return 0;
}
