// The admission estimate of a request grows with what it asks for: the fabrication stage's
// records and their JSON are counted per output face.
#include <gtest/gtest.h>

#include "generate/generators.h"
#include "memory_estimate.h"
#include "request_size.h"

using namespace dupin;

TEST(ServerMemoryEstimate, FabricationCountsPerOutputFace) {
  api::RemeshRequest plain;
  plain.mesh = to_poly_mesh(generate_shape("roof"));
  api::RemeshRequest fab = plain;
  fab.options.fabrication = true;
  const size_t a = server::pipeline_estimate(plain), b = server::pipeline_estimate(fab);
  EXPECT_GT(b, a);
  const api::RequestSize s = api::estimate_request_size(plain);
  EXPECT_EQ(b - a, size_t(s.output_faces * server::kPerOutputFaceFabrication));
}
