// Cancellation inside the stages: a token cancelled as a stage starts must stop that stage
// itself (the message names it), not the next one after it has run to the end. The server's
// deadline frees a worker only as fast as the running stage notices.
#include <gtest/gtest.h>

#include <string>

#include "core/errors.h"
#include "generate/generators.h"
#include "pipeline.h"

using namespace dupin;

namespace {

PolyMesh sphere() {
  const TriMesh t = make_sphere(1.0, 12);
  PolyMesh p;
  p.V = t.V;
  for (const auto& f : t.F) p.F.push_back({f[0], f[1], f[2]});
  return p;
}

// The stage whose own check saw the token cancelled when `stage` began.
std::string stopped_in(const std::string& stage) {
  CancelToken token;
  ProgressCallback progress = [&](const std::string& name, double at) {
    if (name == stage && at == 0.0) token.cancel();
  };
  try {
    run_pipeline(sphere(), {}, progress, &token);
  } catch (const Cancelled& e) {
    const std::string what = e.what();
    return what.substr(0, what.find(':'));
  }
  return "(not cancelled)";
}

}  // namespace

TEST(PipelineCancel, EachLongStageStopsItself) {
  for (const char* stage : {"validate", "curvature", "field", "param", "extract", "reshape", "planarize", "measure"})
    EXPECT_EQ(stopped_in(stage), stage);
}

TEST(PipelineCancel, UncancelledRunCompletes) { EXPECT_EQ(stopped_in("none"), "(not cancelled)"); }
