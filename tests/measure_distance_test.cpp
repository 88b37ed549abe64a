// Measures: two-sided surface distance on known offsets.
#include <gtest/gtest.h>

#include <algorithm>

#include <Eigen/Geometry>
#include <cmath>

#include "core/errors.h"
#include "core/mesh.h"
#include "generate/generators.h"
#include "measure/measure.h"

using namespace dupin;

// Two icospheres with the same connectivity, radii 1 and 1 + ε: the outer is the inner scaled
// about the origin. Both are convex polyhedra; for a point on face f of one, the distance to
// the other is at least ε·d_min (distance to the other's parallel face plane, d_f = distance of
// face f's plane from the origin) and at most ε (the radial segment to the scaled copy, |p| ≤ 1).
// So every sample, hence mean, RMS and max, lies in [ε·d_min, ε] (× 100 / bbox diagonal), where
// d_min = min_f √(1 − R_f²) with R_f the circumradius of face f: the chordal error of the mesh.
TEST(Distance, SphereVsOffsetSphere) {
  const double eps = 0.01;
  const TriMesh ref = make_sphere(1.0, 32);
  const TriMesh out = make_sphere(1.0 + eps, 32);
  double d_min = 1;
  for (const auto& f : ref.F) {
    const Vec3 a = ref.V[f[0]], b = ref.V[f[1]], c = ref.V[f[2]];
    d_min = std::min(d_min, std::abs((b - a).cross(c - a).normalized().dot(a)));
  }
  ASSERT_GT(d_min, 0.99);
  const double pct = 100 / bbox_diagonal(ref.V);
  const double lo = eps * d_min * pct - 1e-9, hi = eps * pct + 1e-9;
  const auto s = measure_distance(ref, to_poly_mesh(out), 8);
  for (double v : {s.mean, s.rms, s.max, s.mean_out_to_in, s.max_out_to_in, s.mean_in_to_out, s.max_in_to_out}) {
    EXPECT_GE(v, lo);
    EXPECT_LE(v, hi);
  }
  EXPECT_GE(s.max, s.mean);
}

// A flat grid and its copy lifted by δ cover the same xy square: every closest point is the
// vertical foot, so every sampled distance is exactly δ.
TEST(Distance, FlatPatchOffsetIsExact) {
  TriMesh ref = make_roof(1.0, 16);
  for (auto& p : ref.V) p.z() = 0;
  TriMesh lifted = ref;
  const double delta = 0.03;
  for (auto& p : lifted.V) p.z() = delta;
  const double expected = delta * 100 / bbox_diagonal(ref.V);
  const auto s = measure_distance(ref, to_poly_mesh(lifted), 5);
  EXPECT_NEAR(s.mean, expected, 1e-9);
  EXPECT_NEAR(s.rms, expected, 1e-9);
  EXPECT_NEAR(s.max, expected, 1e-9);
  EXPECT_NEAR(s.max_in_to_out, expected, 1e-9);
  ASSERT_EQ(s.face_max.size(), lifted.F.size());
  for (double d : s.face_max) EXPECT_NEAR(d, expected, 1e-9);
}

// Per face: lifting one vertex of a flat patch moves only the faces around it, and the farthest
// face is the one-sided max.
TEST(Distance, PerFaceMaxIsLocal) {
  TriMesh ref = make_roof(1.0, 16);
  for (auto& p : ref.V) p.z() = 0;
  PolyMesh out = to_poly_mesh(ref);
  const int lifted = 100;
  out.V[lifted].z() = 0.05;
  const auto s = measure_distance(ref, out, 5);
  ASSERT_EQ(s.face_max.size(), out.F.size());
  double mx = 0;
  for (int f = 0; f < out.num_faces(); ++f) {
    const bool around = std::find(out.F[f].begin(), out.F[f].end(), lifted) != out.F[f].end();
    if (around) EXPECT_NEAR(s.face_max[f], 0.05 * 100 / bbox_diagonal(ref.V), 1e-9) << f;
    else EXPECT_NEAR(s.face_max[f], 0, 1e-12) << f;
    mx = std::max(mx, s.face_max[f]);
  }
  EXPECT_NEAR(mx, s.max_out_to_in, 1e-12);
}

// A smaller output covering part of the reference: out → in is 0, in → out sees the uncovered part.
TEST(Distance, OneSidedCoverage) {
  TriMesh ref = make_roof(1.0, 16);
  for (auto& p : ref.V) p.z() = 0;
  TriMesh half = ref;
  for (auto& p : half.V) p.x() = 0.5 * (p.x() - 1);  // covers x ∈ [−1, 0]
  const auto s = measure_distance(ref, to_poly_mesh(half));
  EXPECT_NEAR(s.max_out_to_in, 0, 1e-9);
  // Farthest reference point from the half is on the edge x = 1: distance 1 (diag 2√2).
  EXPECT_NEAR(s.max_in_to_out, 100 / (2 * std::sqrt(2.0)), 1e-6);
  EXPECT_NEAR(s.max, s.max_in_to_out, 1e-12);
}

TEST(Distance, IdenticalIsZeroAndEmptyThrows) {
  const TriMesh ref = make_torus(3, 1, 24, 10);
  const auto s = measure_distance(ref, to_poly_mesh(ref));
  EXPECT_NEAR(s.max, 0, 1e-9);
  EXPECT_THROW(measure_distance(ref, PolyMesh{}), InvalidInput);
}
