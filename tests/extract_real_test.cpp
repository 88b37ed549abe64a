// Extraction on the real field + parametrization chain (sphere #non-hex =
// #singularities; open meshes manifold with the right boundary loops).
#include <gtest/gtest.h>

#include "extract_test_util.h"
#include "generate/generators.h"
#include "param_test_util.h"

namespace dupin {
namespace {

struct Chain {
  dupin::testing::StageInput in;
  FieldResult field;
  ParamResult param;
};

Chain run_chain(TriMesh mesh, bool isotropic, int target_faces) {
  Chain c;
  c.in = isotropic ? dupin::testing::make_isotropic_input(std::move(mesh), [](const Vec3& p, const Vec3&) {
    return Vec3(-p.y(), p.x(), 0.0);
  }, 0.01)
                   : dupin::testing::make_real_input(std::move(mesh));
  c.field = dupin::testing::run_field(c.in);
  ParamOptions opt;
  opt.target_faces = target_faces;
  c.param = compute_seamless_param(c.in.mesh, c.in.topo, c.in.metric, c.in.shape, c.field, opt);
  return c;
}

TEST(ExtractReal, SphereNonHexEqualsSingularities) {
  Chain c = run_chain(make_sphere(1.0, 40), true, 200);
  std::printf("sphere: F=%d sing=%zu flips=%d\n", c.in.mesh.num_faces(), c.param.singularities.size(),
              c.param.report.flipped_triangles);
  const HexMesh hm = extract_hex_mesh(c.in.mesh, c.in.topo, testutil::uniform_curvature(c.in.mesh, CurvatureClass::Elliptic), c.param);
  const testutil::PolyCheck pc = testutil::check_polymesh(hm.mesh);
  ASSERT_TRUE(pc.ok) << pc.why;
  EXPECT_EQ(pc.euler, 2);
  EXPECT_EQ(pc.boundary_loops, 0);
  int nonhex = 0;
  for (const auto& F : hm.mesh.F) nonhex += F.size() != 6;
  std::printf("sphere: %d faces, %d non-hex, degrees:", hm.mesh.num_faces(), nonhex);
  for (auto [d, n] : pc.face_degree) std::printf(" %d:%d", d, n);
  std::printf("\n");
  EXPECT_EQ(nonhex, static_cast<int>(c.param.singularities.size()));
  EXPECT_EQ(hm.report.num_singular_faces, static_cast<int>(c.param.singularities.size()));
  EXPECT_EQ(pc.interior_not_degree3, 0);
}

TEST(ExtractReal, GeneratedShapesRealChain) {
  struct Case {
    const char* name;
    TriMesh mesh;
    int loops, euler;
  };
  std::vector<Case> cases;
  cases.push_back({"torus", make_torus(3.0, 1.0, 60, 24), 0, 0});
  cases.push_back({"cylinder", make_cylinder(1.0, 2.0, 48, 16), 2, 0});
  cases.push_back({"hyperbolic_paraboloid", make_hyperbolic_paraboloid(1.0, 32), 1, 1});
  cases.push_back({"ellipsoid", make_ellipsoid(1.5, 1.0, 0.7, 40), 0, 2});
  cases.push_back({"genus2", make_genus2(24), 0, -2});
  for (auto& cs : cases) {
    Chain c = run_chain(cs.mesh, false, 0);
    std::printf("%s: F=%d sing=%zu flips=%d\n", cs.name, c.in.mesh.num_faces(), c.param.singularities.size(),
                c.param.report.flipped_triangles);
    try {
      const HexMesh hm = extract_hex_mesh(c.in.mesh, c.in.topo, c.in.curvature, c.param);
      const testutil::PolyCheck pc = testutil::check_polymesh(hm.mesh);
      int nonhex_inner = 0;
      for (auto [d, n] : testutil::interior_face_degrees(hm.mesh, pc)) nonhex_inner += d != 6 ? n : 0;
      std::printf("  %d faces, non-hex interior %d, singular %d, loops %d, euler %d, ok %d %s\n",
                  hm.mesh.num_faces(), nonhex_inner, hm.report.num_singular_faces, pc.boundary_loops, pc.euler,
                  pc.ok, pc.why.c_str());
      EXPECT_TRUE(pc.ok) << cs.name << ": " << pc.why;
      EXPECT_EQ(pc.boundary_loops, cs.loops) << cs.name;
      EXPECT_EQ(pc.euler, cs.euler) << cs.name;
      EXPECT_EQ(pc.interior_not_degree3, 0) << cs.name;
    } catch (const Error& e) {
      ADD_FAILURE() << cs.name << ": " << e.what();
    }
  }
}

}  // namespace
}  // namespace dupin
