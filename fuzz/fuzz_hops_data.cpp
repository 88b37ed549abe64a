// libFuzzer entry point fuzz_hops_data: the body is in api_bodies.h (shared with the regression tests).
#include "api_bodies.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  dupin::fuzz::hops_data(data, size);
  return 0;
}
