// libFuzzer entry point fuzz_pipeline: the body is in pipeline_body.h (shared with the regression tests).
#include "pipeline_body.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  dupin::fuzz::pipeline(data, size);
  return 0;
}
