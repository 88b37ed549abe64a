// 6-RoSy field (stage 4) on generated shapes: index sums (Poincaré–Hopf, exact), the boundary
// rule, alignment to analytic and estimated principal directions, determinism.
#include <gtest/gtest.h>

#include "generate/generators.h"
#include "param_test_util.h"

using namespace dupin;
using namespace dupin::testing;

namespace {

// Real-valued boundary turning b_v = (Σ δ_j + defect_v) / 2π over the open fan of a boundary
// vertex (field.h "Boundary rule").
double boundary_turning(const StageInput& in, const FieldResult& fr, int v) {
  double s = in.shape.angle_defect[v];
  for (int h : outgoing_halfedges(in.mesh, in.topo, v)) {
    const int c = prev_halfedge(h), o = in.topo.opposite[c];
    if (o < 0) continue;
    const double d = fr.angle[face_of(o)] - fr.angle[face_of(c)] - in.shape.connection[c];
    s += d - (kPi / 3) * fr.period_jump[c];
  }
  return s / (2 * kPi);
}

void expect_closed_sum(const StageInput& in, const FieldResult& fr) {
  const int chi = euler_characteristic(in.mesh, in.topo);
  EXPECT_EQ(fr.report.index_sum_sixths, 6 * chi);
  int sum = 0;
  for (const auto& s : fr.singularities) sum += s.index_sixths;
  EXPECT_EQ(sum, 6 * chi);
  for (int h = 0; h < 3 * in.mesh.num_faces(); ++h)
    if (in.topo.opposite[h] >= 0) { EXPECT_EQ(fr.period_jump[h], -fr.period_jump[in.topo.opposite[h]]); }
  // No dipole survives (cancel_dipoles is on by default).
  for (int h = 0; h < 3 * in.mesh.num_faces(); ++h) {
    const int a = fr.vertex_index_sixths[tail_vertex(in.mesh, h)], b = fr.vertex_index_sixths[head_vertex(in.mesh, h)];
    EXPECT_FALSE(std::abs(a) == 1 && b == -a) << "dipole at half-edge " << h;
  }
}

}  // namespace

TEST(Field, TorusAlignedToPhiHasNoSingularities) {
  auto in = make_isotropic_input(make_torus(3.0, 1.0, 48, 16), torus_phi_direction);
  auto fr = run_field(in);
  EXPECT_EQ(fr.singularities.size(), 0u);
  EXPECT_EQ(fr.report.index_sum_sixths, 0);
  // The φ-direction has no intrinsic obstruction on the torus: alignment should be tight.
  EXPECT_LT(fr.report.mean_alignment_error_all_deg, 1.0);
  EXPECT_LT(fr.report.max_alignment_error_all_deg, 3.0);
  for (const auto& u : fr.power) EXPECT_NEAR(std::abs(u), 1.0, 1e-12);
}

TEST(Field, RealTorusIndexSumZero) {
  auto in = make_real_input(make_torus(3.0, 1.0, 48, 16));
  auto fr = run_field(in);
  expect_closed_sum(in, fr);
}

TEST(Field, SphereIndexSumIsTwelveSixths) {
  // Guide along the longitude (two poles of index +1 in the guide): the field smooths it out.
  auto in = make_isotropic_input(make_sphere(1.0, 16), [](const Vec3& p, const Vec3&) {
    return Vec3(-p.y(), p.x(), 0.0);
  }, 0.01);
  auto fr = run_field(in);
  expect_closed_sum(in, fr);
  EXPECT_EQ(fr.report.index_sum_sixths, 12);
  // A smooth field on the sphere: twelve +1/6, nothing else (the +1 poles split).
  EXPECT_EQ(fr.report.num_negative, 0);
  EXPECT_EQ(fr.report.num_positive, 12);
}

TEST(Field, RealSphereAndEllipsoidIndexSum) {
  for (const TriMesh& mesh : {make_sphere(1.0, 16), make_ellipsoid(1.5, 1.0, 0.7, 16)}) {
    auto in = make_real_input(mesh);
    auto fr = run_field(in);
    expect_closed_sum(in, fr);
    EXPECT_EQ(fr.report.index_sum_sixths, 12);
    EXPECT_GE(fr.report.num_positive, 12);
  }
}

TEST(Field, Genus2IndexSumIsMinusTwelveSixths) {
  auto in = make_real_input(make_genus2(24));
  ASSERT_EQ(euler_characteristic(in.mesh, in.topo), -2);
  auto fr = run_field(in);
  expect_closed_sum(in, fr);
  EXPECT_EQ(fr.report.index_sum_sixths, -12);
  EXPECT_GE(fr.report.num_negative, 12);
}

TEST(Field, OpenCylinderBoundaryRuleAndAlignment) {
  auto in = make_real_input(make_cylinder(1.0, 2.0, 48, 16));
  auto fr = run_field(in);
  const int chi = euler_characteristic(in.mesh, in.topo);
  double total = fr.report.index_sum_sixths / 6.0;
  for (int v = 0; v < in.mesh.num_vertices(); ++v) {
    if (in.topo.is_boundary_vertex[v]) {
      EXPECT_EQ(fr.vertex_index_sixths[v], 0);
      total += boundary_turning(in, fr, v);
    }
  }
  for (const auto& s : fr.singularities) EXPECT_FALSE(in.topo.is_boundary_vertex[s.vertex]);
  EXPECT_NEAR(total, chi, 1e-9);
  const int par = static_cast<int>(CurvatureClass::Parabolic);
  EXPECT_LT(fr.report.mean_alignment_error_deg[par], 2.0);
  EXPECT_EQ(fr.singularities.size(), 0u);
}

TEST(Field, HyperbolicParaboloidAlignment) {
  auto in = make_real_input(make_hyperbolic_paraboloid(1.0, 32));
  auto fr = run_field(in);
  const int hyp = static_cast<int>(CurvatureClass::Hyperbolic);
  int n_hyp = 0;
  for (auto c : in.face_class) n_hyp += c == CurvatureClass::Hyperbolic;
  ASSERT_GT(n_hyp, 0);
  EXPECT_LT(fr.report.mean_alignment_error_deg[hyp], 2.0);
  EXPECT_LT(fr.report.mean_alignment_error_all_deg, 2.0);
  // Boundary rule on a disk: Σ interior + Σ boundary turning = χ = 1.
  double total = fr.report.index_sum_sixths / 6.0;
  for (int v = 0; v < in.mesh.num_vertices(); ++v)
    if (in.topo.is_boundary_vertex[v]) total += boundary_turning(in, fr, v);
  EXPECT_NEAR(total, 1.0, 1e-9);
}

TEST(Field, BoundaryRuleOnAFlatDiskWithATwistedGuide) {
  // A planar disk and a guide that winds once around the center: the field must either carry
  // interior singularities or turn along the boundary; the identity holds either way.
  TriMesh disk = make_hyperbolic_paraboloid(1.0, 20);
  for (auto& v : disk.V) v.z() = 0;
  auto in = make_isotropic_input(disk, [](const Vec3& p, const Vec3&) {
    return Vec3(-p.y() + 0.013, p.x() - 0.007, 0.0);
  }, 1.0);
  auto fr = run_field(in);
  double total = fr.report.index_sum_sixths / 6.0;
  for (int v = 0; v < in.mesh.num_vertices(); ++v)
    if (in.topo.is_boundary_vertex[v]) total += boundary_turning(in, fr, v);
  EXPECT_NEAR(total, 1.0, 1e-9);
  EXPECT_EQ(fr.report.index_sum_sixths, 6);  // the guide's +1 vortex, as six +1/6 or fewer larger
}

TEST(Field, PlanarMeshWithoutAlignmentIsConstant) {
  TriMesh disk = make_hyperbolic_paraboloid(1.0, 12);
  for (auto& v : disk.V) v.z() = 0;
  auto in = make_isotropic_input(disk, [](const Vec3&, const Vec3&) { return Vec3(1, 0, 0); }, 0.0);
  auto fr = run_field(in);
  EXPECT_EQ(fr.report.eigen_components, 1);
  EXPECT_TRUE(fr.singularities.empty());
  EXPECT_LT(fr.report.smoothness_energy, 1e-8);
}

TEST(Field, Deterministic) {
  auto in = make_real_input(make_genus2(16));
  auto a = run_field(in), b = run_field(in);
  ASSERT_EQ(a.power.size(), b.power.size());
  for (size_t f = 0; f < a.power.size(); ++f) EXPECT_EQ(a.power[f], b.power[f]);
  EXPECT_EQ(a.period_jump, b.period_jump);
}

TEST(Field, DipoleCancellationKeepsTheIndexSum) {
  auto in = make_real_input(make_genus2(24));
  FieldOptions keep;
  keep.cancel_dipoles = false;
  auto raw = run_field(in, keep), fr = run_field(in);
  EXPECT_EQ(raw.report.index_sum_sixths, fr.report.index_sum_sixths);
  EXPECT_EQ(raw.singularities.size(), fr.singularities.size() + 2 * fr.report.cancelled_dipoles);
  EXPECT_EQ(raw.power, fr.power);  // the field itself is untouched
}

TEST(Field, SoftConstraintsInCurvedFaces) {
  auto in = make_real_input(make_hyperbolic_paraboloid(1.0, 24));
  FieldOptions soft;
  soft.hard_in_curved = false;
  auto hard = run_field(in), fr = run_field(in, soft);
  ASSERT_GT(hard.report.num_hard_faces, 0);
  // With hard constraints the curved faces follow the guide more tightly.
  EXPECT_LE(hard.report.mean_alignment_error_hard_deg, fr.report.mean_alignment_error_hard_deg + 1e-9);
  EXPECT_LT(hard.report.mean_alignment_error_hard_deg, 0.5);
}

TEST(Field, RowsRunAlongALongSideAndCrossTheShortOnesOfARectangle) {
  // A hexagonal lattice has rows at 0°, 60° and 120° only: on a rectangle the rows along its long
  // sides cross the short sides at 90° (30° modulo 60°) and cut them in zigzag.
  const TriMesh plate = make_plate(2, 1, 16);
  const TriTopology t = build_topology(plate);
  const std::vector<uint8_t> across = boundary_rows_across(plate, t);
  int along_long = 0, across_short = 0, other = 0;
  for (int e = 0; e < t.num_edges(); ++e) {
    const int h = t.edge_halfedges[e][0];
    if (t.edge_halfedges[e][1] >= 0) {
      other += across[e];
      continue;
    }
    const Vec3 a = plate.V[tail_vertex(plate, h)], b = plate.V[head_vertex(plate, h)];
    const bool short_side = std::abs(a.x() - b.x()) < 1e-12;
    if (short_side) across_short += across[e];
    else along_long += !across[e];
  }
  EXPECT_EQ(along_long, 2 * 16);
  EXPECT_EQ(across_short, 2 * 8);
  EXPECT_EQ(other, 0);
  // A circle has no corner: rows along it all round.
  const TriMesh disk = make_disk(1, 16);
  const std::vector<uint8_t> none = boundary_rows_across(disk, build_topology(disk));
  EXPECT_EQ(std::count(none.begin(), none.end(), 1), 0);
}

// Layout alternatives turn elliptic faces' hexagons (a regular hexagon discretises the curvature
// shape's circle at any turn). Where every aligned face is elliptic the field is linear in its
// targets, so the whole field turns by exactly that angle and keeps its singularities.
TEST(Field, EllipticTurnTurnsAWhollyEllipticFieldByThatAngle) {
  auto in = make_isotropic_input(make_torus(3.0, 1.0, 48, 16), torus_phi_direction);
  const FieldResult plain = run_field(in);
  FieldOptions opt;
  opt.elliptic_rotation_deg = 30;
  const FieldResult turned = run_field(in, opt);
  EXPECT_EQ(turned.report.elliptic_rotation_deg, 30);
  EXPECT_EQ(turned.singularities.size(), plain.singularities.size());
  double worst = 0;
  for (size_t f = 0; f < plain.angle.size(); ++f) {
    const double d = turned.angle[f] - plain.angle[f] - kPi / 6;
    worst = std::max(worst, std::abs(d - (kPi / 3) * std::round(d / (kPi / 3))));
  }
  EXPECT_LT(worst, 1e-6) << "radians off the 30° turn (modulo the lattice's 60°)";
  // The report measures alignment against the turned target.
  EXPECT_NEAR(turned.report.mean_alignment_error_all_deg, plain.report.mean_alignment_error_all_deg, 1e-6);
}

// On surfaces with parabolic or hyperbolic parts the turn stays only when it costs no
// singularity; otherwise the field is the plain one, bit for bit.
TEST(Field, EllipticTurnNeverAddsASingularity) {
  int kept = 0, declined = 0;
  for (const char* name : {"torus", "canopy", "dome", "roof", "hyperbolic_paraboloid", "monkey_saddle", "schwarz_p"}) {
    auto in = make_real_input(generate_shape(name, GeneratorOptions{}));
    const FieldResult plain = run_field(in);
    for (double turn : {20.0, 30.0, 45.0}) {
      FieldOptions opt;
      opt.elliptic_rotation_deg = turn;
      const FieldResult r = run_field(in, opt);
      EXPECT_LE(r.singularities.size(), plain.singularities.size()) << name << " turned by " << turn;
      if (r.report.elliptic_rotation_deg == 0) {
        ++declined;
        EXPECT_EQ(r.angle, plain.angle) << name << ": a declined turn leaves the plain field";
      } else {
        ++kept;
        std::printf("%s: turn %g kept\n", name, turn);
        EXPECT_EQ(r.report.elliptic_rotation_deg, turn);
        EXPECT_NE(r.angle, plain.angle) << name;
      }
    }
  }
  EXPECT_GT(kept, 0);
  EXPECT_GT(declined, 0);
}
