// Layout alternatives (PipelineOptions::variant): on a flat plate, whose lattice translation and
// field direction the method leaves free, and on a closed curved surface, where only the integer
// rounding is free, each seed gives its own layout, the same seed the same one, variant 0 the
// plain run; every layout is as flat and as hexagonal as the plain one.
#include <gtest/gtest.h>

#include <cmath>

#include "generate/generators.h"
#include "pipeline.h"

using namespace dupin;

namespace {

PolyMesh plate() {
  GeneratorOptions g;
  g.resolution = 24;  // 2 × 1, about 1.2k triangles
  return to_poly_mesh(generate_shape("plate", g));
}

PipelineResult run(int variant) {
  PipelineOptions opt;
  opt.variant = variant;
  return run_pipeline(plate(), opt);
}

bool same_mesh(const PolyMesh& a, const PolyMesh& b) {
  if (a.F != b.F || a.V.size() != b.V.size()) return false;
  for (size_t v = 0; v < a.V.size(); ++v)
    if (a.V[v] != b.V[v]) return false;  // bit for bit
  return true;
}

int faces_of_degree(const PipelineResult& r, int degree) {
  const auto& d = r.statistics.structure.faces_by_degree;
  return d.count(degree) ? d.at(degree) : 0;
}

int interior_vertices_of_degree(const PipelineResult& r, int degree) {
  const auto& d = r.statistics.structure.interior_vertices_by_degree;
  return d.count(degree) ? d.at(degree) : 0;
}

}  // namespace

TEST(PipelineVariants, ChoicesAreZeroForVariantZeroAndSpreadOtherwise) {
  const VariantChoices zero = variant_choices(0);
  EXPECT_EQ(zero.lattice_offset_a, 0);
  EXPECT_EQ(zero.lattice_offset_b, 0);
  EXPECT_EQ(zero.rotation_deg, 0);
  EXPECT_EQ(zero.rounding_flip, -1);
  for (int n : {1, 2, 3, 7, kMaxVariantSeed}) {
    const VariantChoices c = variant_choices(n);
    EXPECT_GE(c.lattice_offset_a, 0);
    EXPECT_LT(c.lattice_offset_a, 1);
    EXPECT_GE(c.lattice_offset_b, 0);
    EXPECT_LT(c.lattice_offset_b, 1);
    EXPECT_GE(c.rotation_deg, 0);
    EXPECT_LT(c.rotation_deg, 60);
    EXPECT_GE(c.rounding_flip, 0);
    EXPECT_LT(c.rounding_flip, kRoundingChoices);
  }
  // Neighbouring seeds are far apart (a low-discrepancy sequence, not a slow drift).
  const VariantChoices one = variant_choices(1), two = variant_choices(2);
  EXPECT_GT(std::abs(one.lattice_offset_a - two.lattice_offset_a) + std::abs(one.lattice_offset_b - two.lattice_offset_b), 0.2);
  EXPECT_GT(std::abs(one.rotation_deg - two.rotation_deg), 10);
}

TEST(PipelineVariants, EachSeedIsItsOwnLayoutAndAsGoodAsThePlainOne) {
  const PipelineResult plain = run_pipeline(plate(), PipelineOptions{});
  const PipelineResult v0 = run(0), v1 = run(1), v2 = run(2), v1_again = run(1);
  EXPECT_TRUE(same_mesh(v0.mesh, plain.mesh)) << "variant 0 is the plain run";
  EXPECT_EQ(v0.planarity, plain.planarity);
  EXPECT_TRUE(same_mesh(v1.mesh, v1_again.mesh)) << "the same seed gives the same layout";
  EXPECT_EQ(v1.planarity, v1_again.planarity);
  EXPECT_FALSE(same_mesh(v1.mesh, plain.mesh));
  EXPECT_FALSE(same_mesh(v2.mesh, plain.mesh));
  EXPECT_FALSE(same_mesh(v1.mesh, v2.mesh));
  const int hex = faces_of_degree(plain, 6), deg3 = interior_vertices_of_degree(plain, 3);
  ASSERT_GT(hex, 20);
  for (const PipelineResult* r : {&v1, &v2}) {
    EXPECT_EQ(r->flatness.faces_above, 0) << "every face within the flatness tolerance";
    EXPECT_TRUE(r->statistics.structure.manifold);
    // The cells keep their size and shape: only those cut by the boundary change.
    EXPECT_NEAR(faces_of_degree(*r, 6), hex, 0.2 * hex);
    EXPECT_NEAR(interior_vertices_of_degree(*r, 3), deg3, 0.2 * deg3);
    EXPECT_EQ(r->statistics.structure.num_interior_non_hex, 0) << "a flat plate needs no singularity";
  }
}

// The two free choices each change the layout alone: the lattice's translation, and the turn of
// a field nothing guides.
TEST(PipelineVariants, OffsetAndTurnEachMoveTheCells) {
  PipelineOptions shifted;
  shifted.param.lattice_offset_a = 0.5;
  const PipelineResult plain = run_pipeline(plate(), PipelineOptions{});
  const PipelineResult moved = run_pipeline(plate(), shifted);
  EXPECT_FALSE(same_mesh(moved.mesh, plain.mesh));
  EXPECT_EQ(moved.flatness.faces_above, 0);
  PipelineOptions turned;
  turned.field.free_rotation_deg = 30;
  const PipelineResult rotated = run_pipeline(plate(), turned);
  EXPECT_FALSE(same_mesh(rotated.mesh, plain.mesh));
  EXPECT_EQ(rotated.flatness.faces_above, 0);
  // A given orientation aligns the free faces: the turn has nothing left to choose.
  PipelineOptions oriented;
  oriented.field.orientation = Vec3(1, 0.3, 0);
  PipelineOptions oriented_turned = oriented;
  oriented_turned.field.free_rotation_deg = 30;
  EXPECT_TRUE(same_mesh(run_pipeline(plate(), oriented).mesh, run_pipeline(plate(), oriented_turned).mesh));
}

// On a closed curved surface its 12 singularities pin the lattice (no translation is free) and
// the curvature aligns every face (no free field to turn): the seeds differ by the integer
// rounding, one unknown taken the other way, and by the turn of the elliptic faces' hexagons,
// with the same singularities and as flat as the plain layout.
TEST(PipelineVariants, SeedsDifferWhereSingularitiesPinTheLattice) {
  const PolyMesh ellipsoid = to_poly_mesh(generate_shape("ellipsoid", GeneratorOptions{}));
  auto run_seed = [&](int seed) {
    PipelineOptions opt;
    opt.variant = seed;
    return run_pipeline(ellipsoid, opt);
  };
  const PipelineResult plain = run_seed(0), v1 = run_seed(1), v2 = run_seed(2), v1_again = run_seed(1);
  ASSERT_GT(plain.num_singularities, 0);
  EXPECT_FALSE(same_mesh(v1.mesh, plain.mesh));
  EXPECT_FALSE(same_mesh(v2.mesh, plain.mesh));
  EXPECT_FALSE(same_mesh(v1.mesh, v2.mesh));
  EXPECT_TRUE(same_mesh(v1.mesh, v1_again.mesh)) << "the same seed gives the same layout";
  const int hex = faces_of_degree(plain, 6);
  for (const PipelineResult* r : {&v1, &v2}) {
    EXPECT_EQ(r->num_singularities, plain.num_singularities);
    EXPECT_EQ(r->flatness.faces_above, 0);
    EXPECT_TRUE(r->statistics.structure.manifold);
    EXPECT_NEAR(faces_of_degree(*r, 6), hex, 0.05 * hex);
  }
}

// Elliptic faces may take their hexagons turned (a regular hexagon discretises the curvature
// shape's circle at any turn): on a canopy, whose field keeps the turn, the cells move and stay
// as flat, with no more singularities and about as many hexagons.
TEST(PipelineVariants, EllipticTurnMovesTheCellsOfACanopy) {
  const PolyMesh canopy = to_poly_mesh(generate_shape("canopy", GeneratorOptions{}));
  const PipelineResult plain = run_pipeline(canopy, PipelineOptions{});
  PipelineOptions opt;
  opt.field.elliptic_rotation_deg = 45;
  const PipelineResult turned = run_pipeline(canopy, opt);
  EXPECT_FALSE(same_mesh(turned.mesh, plain.mesh));
  EXPECT_LE(turned.num_singularities, plain.num_singularities);
  EXPECT_EQ(turned.flatness.faces_above, 0);
  EXPECT_TRUE(turned.statistics.structure.manifold);
  const int hex = faces_of_degree(plain, 6);
  ASSERT_GT(hex, 100);
  EXPECT_NEAR(faces_of_degree(turned, 6), hex, 0.1 * hex);
  // Within the distance limit (0.5 % of the diagonal), where the plain canopy's seeds also end.
  EXPECT_LE(turned.statistics.distance.max, 0.5 + 1e-9) << "Hausdorff, % of the diagonal";
}

TEST(PipelineVariants, SeedOutsideItsRangeNamesTheParameter) {
  PipelineOptions opt;
  opt.variant = -1;
  try {
    validate_options(opt);
    FAIL() << "a negative seed passed";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "params.variant_seed");
  }
}
