// Planarization (stage 8): fixed vertices, already-planar input, input validation, cancellation,
// boundary warnings.
#include <gtest/gtest.h>

#include <iostream>
#include <limits>

#include "core/errors.h"
#include "planarize/planarize.h"
#include "planarize_test_util.h"

using namespace dupin;
using namespace dupin::planarize_test;

namespace {
const Shape& sphere() {
  static const Shape s = test_shapes()[0];
  return s;
}
const Shape& cylinder() {
  static const Shape s = test_shapes()[2];
  return s;
}
}  // namespace

TEST(PlanarizeOptions, FixedVerticesDoNotMove) {
  for (const Shape* s : {&sphere(), &cylinder()}) {
    PlanarizeOptions opt;
    // Every 11th vertex, including boundary ones on the cylinder (fixed wins over the
    // boundary projection).
    for (int v = 0; v < s->dual.num_vertices(); v += 11) opt.fixed_vertices.push_back(v);
    auto r = planarize(s->dual, s->reference, opt);
    for (int v : opt.fixed_vertices) {
      EXPECT_EQ(r.mesh.V[v].x(), s->dual.V[v].x()) << s->name << " vertex " << v;
      EXPECT_EQ(r.mesh.V[v].y(), s->dual.V[v].y());
      EXPECT_EQ(r.mesh.V[v].z(), s->dual.V[v].z());
    }
    EXPECT_TRUE(r.report.reached_target) << s->name << " max " << r.report.max_planarity_after;
    int moved = 0;
    for (int v = 0; v < s->dual.num_vertices(); ++v) moved += r.mesh.V[v] != s->dual.V[v];
    EXPECT_EQ(moved, s->dual.num_vertices() - int(opt.fixed_vertices.size()));
  }
}

TEST(PlanarizeOptions, AllFixedIsIdentity) {
  PlanarizeOptions opt;
  for (int v = 0; v < sphere().dual.num_vertices(); ++v) opt.fixed_vertices.push_back(v);
  auto r = planarize(sphere().dual, sphere().reference, opt);
  EXPECT_EQ(r.mesh.V, sphere().dual.V);
  EXPECT_EQ(r.report.iterations, 0);
  EXPECT_FALSE(r.report.reached_target);
  EXPECT_EQ(r.planarity_before, r.planarity_after);
}

// A planar mesh already meets the target: no iteration, nothing moves.
TEST(PlanarizeOptions, PlanarInputUnchanged) {
  auto first = planarize(sphere().dual, sphere().reference);
  ASSERT_TRUE(first.report.reached_target);
  auto again = planarize(first.mesh, sphere().reference);
  EXPECT_EQ(again.report.iterations, 0);
  EXPECT_EQ(again.mesh.V, first.mesh.V);
  EXPECT_TRUE(again.report.reached_target);
  EXPECT_DOUBLE_EQ(again.report.max_planarity_before, again.report.max_planarity_after);
}

TEST(PlanarizeOptions, ZeroIterationsReportsInput) {
  PlanarizeOptions opt;
  opt.warm_start_iterations = 0;
  opt.projection_iterations = 0;
  auto r = planarize(sphere().dual, sphere().reference, opt);
  EXPECT_EQ(r.mesh.V, sphere().dual.V);
  EXPECT_EQ(r.planarity_before, r.planarity_after);
  EXPECT_GT(r.report.max_planarity_before, 1.0);
  EXPECT_FALSE(r.report.reached_target);
}

TEST(PlanarizeOptions, RejectsBadInput) {
  const auto& s = sphere();
  {
    PlanarizeOptions opt;
    opt.fixed_vertices = {s.dual.num_vertices()};
    try {
      planarize(s.dual, s.reference, opt);
      FAIL() << "no exception";
    } catch (const InvalidInput& e) {
      EXPECT_EQ(e.field(), "planarize.fixed_vertices[0]");
      EXPECT_EQ(std::string(e.what()).rfind("planarize:", 0), 0u) << e.what();
    }
  }
  {
    PlanarizeOptions opt;
    opt.target_planarity = 0;
    EXPECT_THROW(planarize(s.dual, s.reference, opt), InvalidInput);
    // Named as the request parameters are (planarize.h's table), not by member.
    auto field_of = [&](const PlanarizeOptions& o) {
      try {
        planarize(s.dual, s.reference, o);
      } catch (const InvalidInput& e) {
        return e.field();
      }
      return std::string("no error");
    };
    opt = {};
    opt.w_closeness = -1;
    EXPECT_EQ(field_of(opt), "planarize.closeness_weight");
    opt = {};
    opt.w_closeness = 0;  // singular without fixed vertices
    EXPECT_EQ(field_of(opt), "planarize.closeness_weight");
    opt = {};
    opt.w_fairness = -1;
    EXPECT_EQ(field_of(opt), "planarize.fairness_weight");
    opt = {};
    opt.target_planarity = 200;
    EXPECT_EQ(field_of(opt), "planarize.planarity_target");
  }
  {
    PolyMesh bad = s.dual;
    bad.V[5].x() = std::numeric_limits<double>::quiet_NaN();
    try {
      planarize(bad, s.reference);
      FAIL() << "no exception";
    } catch (const InvalidInput& e) {
      EXPECT_EQ(e.field(), "vertices[5]");
    }
    bad = s.dual;
    bad.F[3].push_back(bad.num_vertices());
    EXPECT_THROW(planarize(bad, s.reference), InvalidInput);
    bad = s.dual;
    bad.F[3].resize(2);
    EXPECT_THROW(planarize(bad, s.reference), InvalidInput);
  }
  EXPECT_THROW(planarize(s.dual, TriMesh{}), InvalidInput);
}

TEST(PlanarizeOptions, Cancelled) {
  CancelToken token;
  token.cancel();
  EXPECT_THROW(planarize(sphere().dual, sphere().reference, {}, &token), Cancelled);
}

// A mesh with a hole over a closed reference: its boundary cannot be matched, say so.
TEST(PlanarizeOptions, WarnsWhenReferenceHasNoBoundary) {
  PolyMesh holed = sphere().dual;
  holed.F.erase(holed.F.begin() + 10);
  auto r = planarize(holed, sphere().reference);
  ASSERT_EQ(r.report.warnings.size(), 1u);
  EXPECT_NE(r.report.warnings[0].find("closed"), std::string::npos);
  EXPECT_TRUE(r.report.reached_target);
}

// Faces that do not fit the local curvature (convex hexagons with axial edges on a cylinder,
// convex hexagons on a saddle) can only be made planar far from the surface. No vertex ever
// leaves the distance limit: by default the vertices that reach it are held on it while the
// others go on (the target is reached here); without holding the solver stops and says so.
TEST(PlanarizeOptions, DistanceGuardOnIllShapedFaces) {
  std::vector<std::pair<std::string, TriMesh>> inputs = {
      {"cylinder", make_cylinder(1.0, 3.0, 32, 16)},
      {"hyperbolic_paraboloid", make_hyperbolic_paraboloid(1.0, 24)}};
  for (auto& [name, ref] : inputs) {
    normalize(ref);
    PolyMesh dual = centroid_dual(ref);
    add_noise(dual, 0.05);
    for (bool hold : {true, false}) {
      PlanarizeOptions opt;
      opt.max_surface_distance_edge_fraction = 0;  // the absolute limit alone (its room for big panels: below)
      opt.hold_at_distance_limit = hold;
      auto r = planarize(dual, ref, opt);
      // The stage's own measure (plane distance over diameter) always improves; the paper's
      // measure too when vertices are held and the solver goes on.
      EXPECT_LT(r.report.max_relative_distance_after, r.report.max_relative_distance_before) << name;
      if (hold) { EXPECT_LT(r.report.max_planarity_after, r.report.max_planarity_before) << name; }
      double max_d = 0;
      for (const auto& v : r.mesh.V) max_d = std::max(max_d, distance_to_surface(ref, v));
      EXPECT_LE(max_d, opt.max_surface_distance + 1e-12) << name;
      if (hold) {
        EXPECT_TRUE(r.report.reached_target) << name;
      } else if (r.report.stopped_by_distance) {
        EXPECT_FALSE(r.report.warnings.empty()) << name;
      }
      std::cout << name << " convex dual, hold " << hold << ": max " << r.report.max_planarity_before << " -> "
                << r.report.max_planarity_after << " %, mean " << r.report.mean_planarity_after
                << " %, stopped by distance " << r.report.stopped_by_distance << ", held "
                << r.report.held_vertices << ", distance " << max_d << "\n";
    }
  }
}


// Over the flop budget guided projection is skipped before its first factorisation: the result
// is the soft solver's alone, and the warning says so (a request stays bounded in time).
TEST(PlanarizeOptions, OverTheFlopBudgetFallsBackOnTheSoftSolver) {
  PlanarizeOptions opt;
  opt.projection_max_flops = 1;
  auto r = planarize(sphere().dual, sphere().reference, opt);
  EXPECT_TRUE(r.report.projection_too_large);
  EXPECT_EQ(r.report.projection_iterations, 0);
  ASSERT_FALSE(r.report.warnings.empty());
  EXPECT_NE(r.report.warnings[0].find("skipped"), std::string::npos);
  PlanarizeOptions soft;
  soft.solver = PlanarizeSolver::LocalGlobal;
  EXPECT_EQ(r.mesh.V, planarize(sphere().dual, sphere().reference, soft).mesh.V);
  EXPECT_FALSE(planarize(sphere().dual, sphere().reference).report.projection_too_large);
}
