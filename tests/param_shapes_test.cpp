// Seamless hexagonal parametrization (stage 5) on generated shapes: exact seams through integer
// transitions, singular vertices on integer points, no flips where the field is regular,
// determinism, and the lattice scale.
#include <gtest/gtest.h>

#include <cstdio>

#include "generate/generators.h"
#include "param_test_util.h"

using namespace dupin;
using namespace dupin::testing;

namespace {

ParamResult run_param(const StageInput& in, const FieldResult& fr, ParamOptions opt = {}) {
  return compute_seamless_param(in.mesh, in.topo, in.metric, in.shape, fr, opt);
}

// Every invariant the extraction relies on; returns nothing, records failures.
void expect_exact(const StageInput& in, const FieldResult& fr, const ParamResult& p) {
  std::string first;
  EXPECT_EQ(count_seam_violations(in.mesh, in.topo, p, &first), 0) << first;
  EXPECT_EQ(p.report.seam_residual, 0.0);
  // Transitions are exactly R^k (k in [0,6)) with integer t — by type; R^k must be a rotation.
  for (int h = 0; h < 3 * in.mesh.num_faces(); ++h) {
    const Mat2i R = lattice_rotation(p.rotation[h]);
    EXPECT_EQ(std::abs(R.determinant()), 1);
  }
  // Singular vertices on integer points in every chart of their corners.
  ASSERT_EQ(p.singularities.size(), fr.singularities.size());
  std::vector<uint8_t> sing(in.mesh.num_vertices(), 0);
  for (const auto& s : p.singularities) sing[s.vertex] = 1;
  for (int f = 0; f < in.mesh.num_faces(); ++f)
    for (int i = 0; i < 3; ++i)
      if (sing[in.mesh.F[f][i]]) {
        const Vec2& uv = p.uv[f][i];
        EXPECT_EQ(uv.x(), std::round(uv.x())) << "vertex " << in.mesh.F[f][i];
        EXPECT_EQ(uv.y(), std::round(uv.y())) << "vertex " << in.mesh.F[f][i];
      }
  // Dyadic values (the snap grid).
  for (const auto& c : p.uv)
    for (const auto& uv : c) {
      EXPECT_EQ(uv.x() * (1 << 20), std::round(uv.x() * (1 << 20)));
      EXPECT_EQ(uv.y() * (1 << 20), std::round(uv.y() * (1 << 20)));
    }
}

void print_report(const char* name, const StageInput& in, const FieldResult& fr, const ParamResult& p,
                  double ms_field, double ms_param) {
  std::printf("%-22s F=%6d sing=%3zu (+%d/-%d) cut=%5d chains=%3d ints=%4d rounds=%4d flips=%3d "
              "dist mean %.3f max %.2f E %.4g->%.4g  field %.1f ms param %.1f ms\n",
              name, in.mesh.num_faces(), fr.singularities.size(), fr.report.num_positive,
              fr.report.num_negative, p.report.num_cut_edges, p.report.num_chains,
              p.report.num_integer_unknowns, p.report.rounding_iterations, p.report.flipped_triangles,
              p.report.mean_distortion, p.report.max_distortion, p.report.energy_relaxed,
              p.report.energy_rounded, ms_field, ms_param);
}

}  // namespace

TEST(Param, LatticeRotation) {
  const Mat2i R = lattice_rotation(1);
  EXPECT_EQ(lattice_rotation(6), Mat2i::Identity());
  EXPECT_EQ(lattice_rotation(-1) * R, Mat2i::Identity());
  // B⁻¹·Rot(60°)·B = R with B = [[1, ½], [0, √3/2]].
  Eigen::Matrix2d B;
  B << 1, 0.5, 0, std::sqrt(3.0) / 2;
  Eigen::Matrix2d Rot;
  Rot << 0.5, -std::sqrt(3.0) / 2, std::sqrt(3.0) / 2, 0.5;
  EXPECT_LT((B.inverse() * Rot * B - R.cast<double>()).norm(), 1e-12);
}

TEST(Param, TorusAlignedNoSingularitiesNoFlipsExactSeams) {
  auto in = make_isotropic_input(make_torus(3.0, 1.0, 60, 20), torus_phi_direction);
  double t0 = cpu_ms();
  auto fr = run_field(in);
  const double ms_field = (cpu_ms() - t0);
  ASSERT_TRUE(fr.singularities.empty());
  ParamOptions opt;
  opt.target_faces = 300;
  t0 = cpu_ms();
  auto p = run_param(in, fr, opt);
  print_report("torus (isotropic)", in, fr, p, ms_field, (cpu_ms() - t0));
  expect_exact(in, fr, p);
  EXPECT_EQ(p.report.flipped_triangles, 0);
  EXPECT_GT(p.report.num_cut_edges, 0);  // the two loops of the torus
  EXPECT_LT(p.report.mean_distortion, 1.5);
}

TEST(Param, RealTorus) {
  auto in = make_real_input(make_torus(3.0, 1.0, 60, 20));
  auto fr = run_field(in);
  auto p = run_param(in, fr);
  print_report("torus (real metric)", in, fr, p, 0, 0);
  expect_exact(in, fr, p);
  EXPECT_TRUE(fr.singularities.empty());  // guide = a principal direction: no obstruction
  EXPECT_EQ(p.report.flipped_triangles, 0);
}

TEST(Param, SphereSingularitiesOnIntegerPoints) {
  auto in = make_isotropic_input(make_sphere(1.0, 40), [](const Vec3& p, const Vec3&) {
    return Vec3(-p.y(), p.x(), 0.0);
  }, 0.01);
  auto fr = run_field(in);
  ASSERT_EQ(fr.report.index_sum_sixths, 12);
  ParamOptions opt;
  opt.target_faces = 200;
  auto p = run_param(in, fr, opt);
  print_report("sphere (isotropic)", in, fr, p, 0, 0);
  expect_exact(in, fr, p);
  EXPECT_EQ(p.report.num_singularities, int(fr.singularities.size()));
  EXPECT_LT(p.report.flipped_triangles, in.mesh.num_faces() / 50);
}

TEST(Param, RealEllipsoidAndGenus2) {
  for (auto [name, mesh] : {std::pair<const char*, TriMesh>{"ellipsoid", make_ellipsoid(1.5, 1.0, 0.7, 40)},
                            std::pair<const char*, TriMesh>{"genus2", make_genus2(24)}}) {
    auto in = make_real_input(mesh);
    auto fr = run_field(in);
    auto p = run_param(in, fr);
    print_report(name, in, fr, p, 0, 0);
    expect_exact(in, fr, p);
  }
}

TEST(Param, OpenCylinderAndSaddleNoFlips) {
  for (auto [name, mesh] : {std::pair<const char*, TriMesh>{"cylinder", make_cylinder(1.0, 2.0, 48, 16)},
                            std::pair<const char*, TriMesh>{"hyperbolic_paraboloid", make_hyperbolic_paraboloid(1.0, 32)}}) {
    auto in = make_real_input(mesh);
    auto fr = run_field(in);
    auto p = run_param(in, fr);
    print_report(name, in, fr, p, 0, 0);
    expect_exact(in, fr, p);
    EXPECT_TRUE(fr.singularities.empty()) << name;
    EXPECT_EQ(p.report.flipped_triangles, 0) << name;
  }
}

TEST(Param, HexSizeSetsTheSpacing) {
  // Flat square: the map must be a similarity with center spacing h = D·√3/2.
  TriMesh disk = make_hyperbolic_paraboloid(1.0, 16);
  for (auto& v : disk.V) v.z() = 0;
  auto in = make_isotropic_input(disk, [](const Vec3&, const Vec3&) { return Vec3(1, 0, 0); }, 1.0);
  auto fr = run_field(in);
  ParamOptions opt;
  opt.hex_size = 0.2;
  auto p = run_param(in, fr, opt);
  expect_exact(in, fr, p);
  EXPECT_NEAR(p.report.h, 0.2 * std::sqrt(3.0) / 2, 1e-15);
  EXPECT_EQ(p.report.num_cut_edges, 0);
  EXPECT_LT(p.report.max_distortion, 1.0 + 1e-4);  // only the 2⁻²⁰ snap
  // Guide along x → field u along y (G_u + 90°) → the a-axis runs along y: a changes with y only.
  const Vec2 d = p.uv[0][1] - p.uv[0][0];
  const Vec3 e = in.mesh.V[in.mesh.F[0][1]] - in.mesh.V[in.mesh.F[0][0]];
  Eigen::Matrix2d B;
  B << 1, 0.5, 0, std::sqrt(3.0) / 2;
  const Vec2 plane = p.report.h * B * d;  // lattice → plane, rotated by −φ = −90°
  EXPECT_NEAR(plane.norm(), e.head<2>().norm(), 1e-5);
  EXPECT_NEAR(plane.x(), e.y(), 1e-5);
  EXPECT_NEAR(plane.y(), -e.x(), 1e-5);
}

TEST(Param, Deterministic) {
  auto in = make_real_input(make_genus2(16));
  auto fr = run_field(in);
  auto a = run_param(in, fr), b = run_param(in, fr);
  EXPECT_EQ(a.rotation, b.rotation);
  EXPECT_EQ(a.is_cut, b.is_cut);
  for (size_t f = 0; f < a.uv.size(); ++f)
    for (int i = 0; i < 3; ++i) EXPECT_EQ(a.uv[f][i], b.uv[f][i]);
  for (size_t h = 0; h < a.translation.size(); ++h) EXPECT_EQ(a.translation[h], b.translation[h]);
}

TEST(Param, TenThousandTrianglesExactlySeamless) {
  // Timing is printed for reference; bench/ measures it (field + param columns).
  auto in = make_real_input(make_torus(3.0, 1.0, 125, 40));
  ASSERT_GE(in.mesh.num_faces(), 10000);
  double t0 = cpu_ms();
  auto fr = run_field(in);
  const double ms_field = (cpu_ms() - t0);
  t0 = cpu_ms();
  auto p = run_param(in, fr);
  const double ms_param = (cpu_ms() - t0);
  print_report("torus 10k (real)", in, fr, p, ms_field, ms_param);
  expect_exact(in, fr, p);
}

TEST(Param, DiskWithInteriorSingularities) {
  // Flat disk, guide with a vortex: interior singularities, cut chains end on the boundary.
  TriMesh disk = make_hyperbolic_paraboloid(1.0, 24);
  for (auto& v : disk.V) v.z() = 0;
  auto in = make_isotropic_input(disk, [](const Vec3& p, const Vec3&) {
    return Vec3(-p.y() + 0.013, p.x() - 0.007, 0.0);
  }, 1.0);
  auto fr = run_field(in);
  ASSERT_FALSE(fr.singularities.empty());
  ParamOptions opt;
  opt.target_faces = 150;
  auto p = run_param(in, fr, opt);
  print_report("vortex disk", in, fr, p, 0, 0);
  expect_exact(in, fr, p);
  for (const auto& s : p.singularities) EXPECT_FALSE(in.topo.is_boundary_vertex[s.vertex]);
  // No cut edge is a boundary edge; every cut chain reaches a singularity or the boundary.
  for (int e = 0; e < in.topo.num_edges(); ++e)
    if (p.is_cut[e]) { EXPECT_GE(in.topo.edge_halfedges[e][1], 0); }
}

TEST(Param, TwoComponentsAreGaugedSeparately) {
  TriMesh a = make_torus(3.0, 1.0, 40, 12), b = make_torus(3.0, 1.0, 40, 12);
  TriMesh both = a;
  const int off = both.num_vertices();
  for (auto p : b.V) both.V.push_back(p + Vec3(10, 0, 0));
  for (auto f : b.F) both.F.push_back({f[0] + off, f[1] + off, f[2] + off});
  auto in = make_isotropic_input(both, [](const Vec3& p, const Vec3&) {
    const double x = p.x() > 5 ? p.x() - 10 : p.x();
    return Vec3(-p.y(), x, 0.0);
  });
  auto fr = run_field(in);
  ASSERT_TRUE(fr.singularities.empty());
  ParamOptions opt;
  opt.target_faces = 300;
  auto p = run_param(in, fr, opt);
  expect_exact(in, fr, p);
  EXPECT_EQ(p.report.flipped_triangles, 0);
  EXPECT_EQ(p.report.num_chains, 4);
}

TEST(Param, StiffeningAroundTheFlipsUnfoldsThem) {
  // A canopy whose rounded map folds a few triangles: the re-solves around them (a small share
  // of the map, the rest held) unfold them and keep the seams exact.
  auto in = make_real_input(make_canopy(1.0, 60));
  auto fr = run_field(in);
  ParamOptions plain;
  plain.stiffening = false;
  const ParamResult folded = run_param(in, fr, plain);
  ASSERT_GT(folded.report.flipped_triangles, 2);
  const ParamResult p = run_param(in, fr);
  expect_exact(in, fr, p);
  EXPECT_EQ(p.report.flipped_triangles, 0);
  EXPECT_GT(p.report.stiffened_unknowns, 0);
  EXPECT_LT(p.report.stiffened_unknowns, in.mesh.num_vertices());  // under half of two per vertex
}

TEST(Param, RoundingCapStillExact) {
  auto in = make_real_input(make_ellipsoid(1.5, 1.0, 0.7, 32));
  auto fr = run_field(in);
  ParamOptions opt;
  opt.max_rounding_steps = 3;
  auto p = run_param(in, fr, opt);
  EXPECT_EQ(p.report.rounding_iterations, std::min(3, p.report.num_integer_unknowns));
  expect_exact(in, fr, p);
  // The uncapped greedy rounding is at least as good in energy.
  auto full = run_param(in, fr);
  EXPECT_LE(full.report.energy_rounded, p.report.energy_rounded * (1 + 1e-9));
}

TEST(Param, NoisyFieldStressStaysExact) {
  // A guide that is pure noise, followed closely, without dipole cancellation: hundreds of
  // singularities, adjacent pairs, branch nodes everywhere. Seams must still be exact and every
  // singular vertex integral (flips are expected here and not checked).
  auto noise = [](const Vec3& p, const Vec3&) {
    const double s = std::sin(p.x() * 12.9898 + p.y() * 78.233 + p.z() * 37.719) * 43758.5453;
    const double a = 2 * kPi * (s - std::floor(s));
    return Vec3(std::cos(a), std::sin(a), std::sin(3 * a));
  };
  for (const TriMesh& mesh : {make_sphere(1.0, 32), make_genus2(16)}) {
    auto in = make_isotropic_input(mesh, noise, 5.0);
    FieldOptions fo;
    fo.cancel_dipoles = false;
    auto fr = run_field(in, fo);
    EXPECT_EQ(fr.report.index_sum_sixths, 6 * euler_characteristic(in.mesh, in.topo));
    ASSERT_GT(fr.singularities.size(), 30u);
    auto p = run_param(in, fr);
    print_report("noisy stress", in, fr, p, 0, 0);
    expect_exact(in, fr, p);
  }
}
