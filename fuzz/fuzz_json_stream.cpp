// libFuzzer entry point fuzz_json_stream: the body is in io_bodies.h (shared with the regression tests).
#include "io_bodies.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  dupin::fuzz::json_stream(data, size);
  return 0;
}
