// Reshaping on the real curvature → metric → field → param → extraction chain: the
// cylinder's hexes become rectangular, the saddle's concave, the ellipsoid's stay convex.
#include <gtest/gtest.h>

#include "extract_test_util.h"
#include "generate/generators.h"
#include "param_test_util.h"
#include "reshape/reshape.h"

namespace dupin {
namespace {

TEST(ReshapeReal, ShapesFollowTheCurvatureClasses) {
  struct Case {
    const char* name;
    TriMesh mesh;
    HexShape expected;
  };
  std::vector<Case> cases;
  cases.push_back({"cylinder", make_cylinder(1.0, 2.0, 48, 16), HexShape::Rectangular});
  cases.push_back({"hyperbolic_paraboloid", make_hyperbolic_paraboloid(1.0, 32), HexShape::Concave});
  cases.push_back({"ellipsoid", make_ellipsoid(1.5, 1.0, 0.7, 40), HexShape::Convex});
  for (auto& cs : cases) {
    auto in = dupin::testing::make_real_input(cs.mesh);
    auto fr = dupin::testing::run_field(in);
    auto p = compute_seamless_param(in.mesh, in.topo, in.metric, in.shape, fr, {});
    const HexMesh hm = extract_hex_mesh(in.mesh, in.topo, in.curvature, p);
    const ReshapeResult r = reshape_hexes(in.mesh, hm, in.curvature, in.metric);
    int total = 0, good = 0;
    for (int f = 0; f < hm.mesh.num_faces(); ++f) {
      const auto& F = hm.mesh.F[f];
      if (F.size() != 6) continue;
      bool all = true;
      for (int v : F) all &= r.vertex_line[v] >= 0;
      if (!all) continue;
      ++total;
      good += r.face_shape[f] == cs.expected;
    }
    std::printf("%s: %d faces, fully matched hexes %d, %s %d (convex %d rect %d concave %d, split %d, conflicts %d)\n",
                cs.name, hm.mesh.num_faces(), total, to_string(cs.expected), good, r.report.convex,
                r.report.rectangular, r.report.concave, r.report.split_votes, r.report.matching_conflicts);
    EXPECT_GT(total, hm.mesh.num_faces() / 3) << cs.name;
    EXPECT_GT(good, 0.8 * total) << cs.name;
  }
}

}  // namespace
}  // namespace dupin
