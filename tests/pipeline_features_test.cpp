// Feature curves through the whole pipeline on generated shapes with creases: the output covers
// every crease with edges, no face bends over one (all its vertices on one side), vertices stay on
// the piecewise-planar surfaces, and the flatness guarantee still holds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "features/features.h"
#include "features/given_curves.h"
#include "generate/generators.h"
#include "pipeline.h"

using namespace dupin;

namespace {

struct Plane {
  Vec3 n;
  double d;  // n·x = d
};

double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

PipelineResult remesh(const TriMesh& m, bool features = true) {
  PipelineOptions opt;
  opt.features.detect = features;
  return run_pipeline(to_poly_mesh(m), opt);
}

// Input feature edges (vertex pairs of `in`) sampled at 1/4, 1/2, 3/4: each sample lies on an
// output edge whose both ends are on the feature edges. Returns the number of samples not covered.
int uncovered_samples(const TriMesh& in, const std::vector<std::array<int, 2>>& creases, const PolyMesh& out,
                      double eps) {
  auto on_crease = [&](const Vec3& p) {
    for (auto [a, b] : creases)
      if (segment_distance(p, in.V[a], in.V[b]) < eps) return true;
    return false;
  };
  std::vector<std::pair<Vec3, Vec3>> crease_edges;
  for (const auto& f : out.F)
    for (size_t i = 0; i < f.size(); ++i) {
      const Vec3 &p = out.V[f[i]], &q = out.V[f[(i + 1) % f.size()]];
      if (on_crease(p) && on_crease(q)) crease_edges.push_back({p, q});
    }
  int uncovered = 0;
  for (auto [a, b] : creases)
    for (double s : {0.25, 0.5, 0.75}) {
      const Vec3 x = (1 - s) * in.V[a] + s * in.V[b];
      bool covered = false;
      for (const auto& [p, q] : crease_edges) covered = covered || segment_distance(x, p, q) < eps;
      uncovered += !covered;
    }
  return uncovered;
}

// The same for the creases the features stage detects on `in`.
int uncovered_crease_samples(const TriMesh& in, const PolyMesh& out, double eps) {
  const TriTopology t = build_topology(in);
  return uncovered_samples(in, detect_feature_curves(in, t).edge_list(in, t), out, eps);
}

// Faces not lying in one of the pieces' planes (a face bent over a crease lies in none).
int faces_off_every_plane(const PolyMesh& out, const std::vector<Plane>& planes, double eps) {
  int bad = 0;
  for (const auto& f : out.F) {
    bool in_one = false;
    for (const auto& pl : planes) {
      bool all = true;
      for (int v : f) all = all && std::abs(pl.n.dot(out.V[v]) - pl.d) < eps;
      in_one = in_one || all;
    }
    bad += !in_one;
  }
  return bad;
}

// Vertices off the union of the planes (within the box [lo, hi]).
int vertices_off_surface(const PolyMesh& out, const std::vector<Plane>& planes, double eps) {
  int off = 0;
  for (const auto& x : out.V) {
    bool on = false;
    for (const auto& pl : planes) on = on || std::abs(pl.n.dot(x) - pl.d) < eps;
    off += !on;
  }
  return off;
}

std::vector<Plane> box_planes(double a, double b, double c, bool open) {
  std::vector<Plane> p{{Vec3::UnitX(), 0}, {Vec3::UnitX(), a}, {Vec3::UnitY(), 0},
                       {Vec3::UnitY(), b}, {Vec3::UnitZ(), 0}};
  if (!open) p.push_back({Vec3::UnitZ(), c});
  return p;
}

void expect_flat_and_crease_true(const TriMesh& in, const PipelineResult& r, const std::vector<Plane>& planes,
                                 const std::string& name) {
  const double diag = bbox_diagonal(in.V), eps = 1e-6 * diag;
  EXPECT_EQ(uncovered_crease_samples(in, r.mesh, eps), 0) << name;
  EXPECT_EQ(faces_off_every_plane(r.mesh, planes, eps), 0) << name;
  EXPECT_EQ(vertices_off_surface(r.mesh, planes, eps), 0) << name;
  EXPECT_LE(r.statistics.distance.max, 0.1) << name;  // percent of the diagonal
  EXPECT_EQ(r.flatness.faces_above, 0) << name;
}

}  // namespace

TEST(PipelineFeatures, OpenBoxKeepsItsEdges) {
  const TriMesh in = make_box(2, 1, 1, 24, true);
  const PipelineResult r = remesh(in);
  expect_flat_and_crease_true(in, r, box_planes(2, 1, 1, true), "open box");
  // Without features the edges are chamfered by bent or off-surface cells.
  const PipelineResult plain = remesh(in, false);
  EXPECT_GT(faces_off_every_plane(plain.mesh, box_planes(2, 1, 1, true), 1e-6 * bbox_diagonal(in.V)), 0);
}

TEST(PipelineFeatures, ClosedCubeKeepsItsEdgesAndCorners) {
  const TriMesh in = make_box(1, 1, 1, 20, false);
  const PipelineResult r = remesh(in);
  expect_flat_and_crease_true(in, r, box_planes(1, 1, 1, false), "cube");
  // Every cube corner is an output vertex.
  for (int i = 0; i < 8; ++i) {
    const Vec3 corner((i & 1) ? 1 : 0, (i & 2) ? 1 : 0, (i & 4) ? 1 : 0);
    double best = 1e9;
    for (const auto& x : r.mesh.V) best = std::min(best, (x - corner).norm());
    EXPECT_LT(best, 1e-9) << "corner " << i;
  }
}

TEST(PipelineFeatures, LShapedRoofValleysAndRidges) {
  const double w = 1;
  const TriMesh in = make_l_roof(w, 24);
  const std::vector<Plane> planes{{Vec3(0, -0.5, 1).normalized(), 0},
                                  {Vec3(0, 0.5, 1).normalized(), 0.5 * w / Vec3(0, 0.5, 1).norm()},
                                  {Vec3(-0.5, 0, 1).normalized(), 0},
                                  {Vec3(0.5, 0, 1).normalized(), 0.5 * w / Vec3(0.5, 0, 1).norm()}};
  const PipelineResult r = remesh(in);
  expect_flat_and_crease_true(in, r, planes, "l_roof");
}

TEST(PipelineFeatures, FoldedPlateNoFaceStraddlesTheFold) {
  for (double angle : {30.0, 60.0, 90.0}) {
    const TriMesh in = make_folded_plate(1, 40, angle);
    const PipelineResult r = run_pipeline(to_poly_mesh(in), PipelineOptions{});  // 30° found by default
    const double eps = 1e-6 * bbox_diagonal(in.V);
    // The fold is a parabola (z = 0.15 y² on x = 0): the output follows it with chords between the
    // cells' crossings, a sagitta of about 1e-4 of the diagonal.
    EXPECT_EQ(uncovered_crease_samples(in, r.mesh, 1e-3 * bbox_diagonal(in.V)), 0) << angle;
    int straddling = 0;
    for (const auto& f : r.mesh.F) {
      bool neg = false, pos = false;
      for (int v : f) neg = neg || r.mesh.V[v].x() < -eps, pos = pos || r.mesh.V[v].x() > eps;
      straddling += neg && pos;
    }
    EXPECT_EQ(straddling, 0) << angle;
    // Every face flat to the tolerance, the thin quads beside the fold and the nearly degenerate
    // boundary cells too (features are no excuse for bent panels).
    EXPECT_EQ(r.flatness.faces_above, 0) << angle;
    EXPECT_LE(r.statistics.distance.max, 0.5) << angle;
    // Mostly hexagons still.
    EXPECT_GT(r.statistics.structure.faces_by_degree.at(6), 0.8 * r.statistics.structure.num_faces) << angle;
  }
}

TEST(PipelineFeatures, DetectionOffLeavesSmoothShapesUnchanged) {
  // No crease on a smooth shape: the features stage changes nothing.
  const TriMesh in = generate_shape("roof");
  PipelineOptions on, off;
  off.features.detect = false;
  const PipelineResult a = run_pipeline(to_poly_mesh(in), on), b = run_pipeline(to_poly_mesh(in), off);
  ASSERT_EQ(a.mesh.num_vertices(), b.mesh.num_vertices());
  for (int v = 0; v < a.mesh.num_vertices(); ++v) EXPECT_EQ(a.mesh.V[v], b.mesh.V[v]);
}

TEST(PipelineFeatures, UserPolylineAcrossASmoothDomeIsCovered) {
  // A wavy curve from rim to rim over the apex of a spherical cap (radius 1, half-angle 60°: the
  // rim at z = 0), its points on the sphere; no crease is detected on it. (A curve that ends inside
  // the surface leaves the cell it ends in whole: its last stretch is not covered.)
  const TriMesh in = generate_shape("dome");
  const double pi = std::numbers::pi;
  std::vector<Vec3> line;
  for (int i = 0; i <= 12; ++i) {
    const double t = -1 + 2.0 * i / 12, theta = t * pi / 3, phi = 0.25 * std::sin(pi * t);
    line.emplace_back(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta) - 0.5);
  }
  const TriTopology t = build_topology(in);
  const MappedPolylines mapped = map_feature_polylines(in, t, {line});
  ASSERT_GT(mapped.edges.size(), 12u);
  PipelineOptions opt;
  opt.features.detect = false;  // only the given curve
  opt.feature_polylines = {line};
  const PipelineResult r = run_pipeline(to_poly_mesh(in), opt);
  EXPECT_EQ(r.features.given_polylines, 1);
  EXPECT_EQ(r.features.given_edges, int(mapped.edges.size()));
  ASSERT_EQ(r.features.given_chains.size(), 1u);
  // The output's edges follow the chain up to the sagitta of a cell-long chord on the sphere.
  const double eps = 2e-3 * bbox_diagonal(in.V);
  EXPECT_EQ(uncovered_samples(in, mapped.edges, r.mesh, eps), 0);
  // Small cells where the curve meets the rim may stay above the tolerance (named in warnings).
  EXPECT_GE(r.flatness.fraction_within, 0.98);
  // Without it the cells cross the curve where they fall.
  PipelineOptions plain;
  plain.features.detect = false;
  EXPECT_GT(uncovered_samples(in, mapped.edges, run_pipeline(to_poly_mesh(in), plain).mesh, eps), 0);
  // The same edges given as input vertex pairs.
  PipelineOptions pairs;
  pairs.features.detect = false;
  pairs.features.edges = mapped.edges;
  const PipelineResult rp = run_pipeline(to_poly_mesh(in), pairs);
  EXPECT_EQ(rp.features.given_edges, int(mapped.edges.size()));
  EXPECT_EQ(uncovered_samples(in, mapped.edges, rp.mesh, eps), 0);
}

TEST(PipelineFeatures, GivenEdgesReachEveryComponentInItsOwnIndices) {
  // Two domes side by side: an edge given in the second one's input indices is followed there.
  const TriMesh one = generate_shape("dome", {.resolution = 24});
  PolyMesh two = to_poly_mesh(one);
  const int nv = two.num_vertices();
  for (int v = 0; v < nv; ++v) two.V.push_back(one.V[v] + Vec3(3, 0, 0));
  for (int f = 0; f < one.num_faces(); ++f) two.F.push_back({one.F[f][0] + nv, one.F[f][1] + nv, one.F[f][2] + nv});
  const TriTopology t = build_topology(one);
  const std::vector<Vec3> line{{-std::sqrt(0.75), 0, 0}, {0, 0, 0.5}, {std::sqrt(0.75), 0, 0}};  // rim to rim
  const auto edges = map_feature_polylines(one, t, {line}).edges;
  PipelineOptions opt;
  opt.features.detect = false;
  for (auto [a, b] : edges) opt.features.edges.push_back({a + nv, b + nv});
  const PipelineResult r = run_pipeline(two, opt);
  EXPECT_EQ(r.features.given_edges, int(edges.size()));
  EXPECT_EQ(uncovered_samples(to_tri_mesh(two), opt.features.edges, r.mesh, 2e-3 * bbox_diagonal(one.V)), 0);
  EXPECT_GT(r.features.edges, 0);
}
