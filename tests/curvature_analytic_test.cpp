// Stage 1 (curvature, paper §6): principal curvatures, directions and classes against closed
// forms on generated sphere, cylinder, torus and z = x·y (docs/method.md "Analytic checks").
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>

#include "core/errors.h"
#include "curvature/curvature.h"
#include "generate/generators.h"

namespace dupin {
namespace {

Vec3 centroid(const TriMesh& m, int f) {
  return (m.V[m.F[f][0]] + m.V[m.F[f][1]] + m.V[m.F[f][2]]) / 3.0;
}

bool touches_boundary(const TriMesh& m, const TriTopology& t, int f) {
  for (int i = 0; i < 3; ++i)
    if (t.is_boundary_vertex[m.F[f][i]]) return true;
  return false;
}

// Invariants every result must satisfy: k_min ≤ k_max, directions unit, tangent, orthogonal.
void expect_well_formed(const TriMesh& m, const CurvatureResult& c) {
  ASSERT_EQ(static_cast<int>(c.k_min.size()), m.num_faces());
  for (int f = 0; f < m.num_faces(); ++f) {
    const Vec3 n = face_normal(m, f);
    ASSERT_TRUE(std::isfinite(c.k_min[f]) && std::isfinite(c.k_max[f])) << "face " << f;
    EXPECT_LE(c.k_min[f], c.k_max[f]) << "face " << f;
    EXPECT_NEAR(c.d_min[f].norm(), 1.0, 1e-9) << "face " << f;
    EXPECT_NEAR(c.d_max[f].norm(), 1.0, 1e-9) << "face " << f;
    EXPECT_NEAR(c.d_min[f].dot(c.d_max[f]), 0.0, 1e-9) << "face " << f;
    EXPECT_NEAR(c.d_min[f].dot(n), 0.0, 1e-9) << "face " << f;
    EXPECT_NEAR(c.d_max[f].dot(n), 0.0, 1e-9) << "face " << f;
  }
}

int count_class(const CurvatureResult& c, CurvatureClass k) {
  return static_cast<int>(std::count(c.face_class.begin(), c.face_class.end(), k));
}

// Mean over faces of (|k_min − k| + |k_max − k|)/2 · r, and mean over vertices of |H − k|·r.
struct SphereError {
  double principal, mean_curvature;
};
SphereError sphere_error(double r, int res) {
  const TriMesh m = make_sphere(r, res);
  const TriTopology t = build_topology(m);
  const CurvatureResult c = compute_curvature(m, t);
  SphereError e{0, 0};
  for (int f = 0; f < m.num_faces(); ++f)
    e.principal += 0.5 * (std::abs(c.k_min[f] - 1 / r) + std::abs(c.k_max[f] - 1 / r)) * r;
  e.principal /= m.num_faces();
  for (int v = 0; v < m.num_vertices(); ++v)
    e.mean_curvature += std::abs(0.5 * c.vertex_shape_operator[v].trace() - 1 / r) * r;
  e.mean_curvature /= m.num_vertices();
  return e;
}

TEST(CurvatureSphere, PrincipalCurvaturesAreOneOverR) {
  const double r = 2.0;
  for (int res : {16, 32, 64}) {
    const TriMesh m = make_sphere(r, res);
    const TriTopology t = build_topology(m);
    const CurvatureResult c = compute_curvature(m, t);
    expect_well_formed(m, c);
    const SphereError e = sphere_error(r, res);
    EXPECT_LT(e.principal, 0.02) << "resolution " << res;
    // Constant curvature: the guarded quantile rule marks nothing planar or highly curved.
    EXPECT_EQ(count_class(c, CurvatureClass::Elliptic), m.num_faces()) << "resolution " << res;
    EXPECT_EQ(std::count(c.highly_curved.begin(), c.highly_curved.end(), 1), 0);
  }
}

TEST(CurvatureSphere, ErrorDecreasesUnderRefinement) {
  // The mean curvature (trace) converges steadily; the individual principal curvatures reach
  // a floor of ~0.3 % set by the icosphere's local anisotropy at a fixed ball size in edge
  // lengths, so for them we require a clear drop from coarse to fine.
  const double r = 1.5;
  double prev = 1e9;
  for (int res : {8, 16, 32, 64}) {
    const SphereError e = sphere_error(r, res);
    EXPECT_LT(e.mean_curvature, prev) << "resolution " << res;
    prev = e.mean_curvature;
  }
  EXPECT_LT(sphere_error(r, 64).principal, 0.5 * sphere_error(r, 8).principal);
}

TEST(CurvatureSphere, SignConventionAndScale) {
  // Outward normals give +1/r; flipping the orientation flips the sign; scaling by s divides
  // curvature by s (the radius option is relative to the mean edge length).
  TriMesh m = make_sphere(1.0, 32);
  TriMesh flipped = m, big = m;
  for (auto& f : flipped.F) std::swap(f[1], f[2]);
  for (auto& p : big.V) p *= 10.0;
  const CurvatureResult c = compute_curvature(m, build_topology(m));
  const CurvatureResult cf = compute_curvature(flipped, build_topology(flipped));
  const CurvatureResult cb = compute_curvature(big, build_topology(big));
  for (int f = 0; f < m.num_faces(); ++f) {
    EXPECT_NEAR(c.k_min[f], 1.0, 0.03);
    EXPECT_NEAR(cf.k_max[f], -1.0, 0.03);
    EXPECT_NEAR(cf.k_min[f], -c.k_max[f], 1e-9);
    EXPECT_NEAR(cb.k_min[f], 0.1 * c.k_min[f], 1e-9);
    EXPECT_NEAR(cb.k_max[f], 0.1 * c.k_max[f], 1e-9);
  }
}

// Cylinder of radius r along a tilted axis (so nothing is axis-aligned by construction).
struct TiltedCylinder {
  TriMesh m;
  Vec3 axis;
};
TiltedCylinder tilted_cylinder(double r, int resolution) {
  GeneratorOptions go;
  go.radius = r;
  go.height = 4 * r;
  go.resolution = resolution;
  TiltedCylinder c{generate_shape("cylinder", go), Vec3::Zero()};
  const Eigen::Matrix3d Q =
      (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()) * Eigen::AngleAxisd(0.3, Vec3::UnitX()))
          .toRotationMatrix();
  for (auto& p : c.m.V) p = Q * p + Vec3(0.3, -0.2, 0.1);
  c.axis = Q * Vec3::UnitZ();
  return c;
}

TEST(CurvatureCylinder, PrincipalValuesDirectionsAndClasses) {
  const double r = 1.5;
  const TiltedCylinder cyl = tilted_cylinder(r, 48);
  const TriMesh& m = cyl.m;
  const TriTopology t = build_topology(m);
  const CurvatureResult c = compute_curvature(m, t);
  expect_well_formed(m, c);
  double e_max = 0, e_min = 0, angle = 0;
  int n = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const double dmax_axis = std::abs(c.d_max[f].dot(cyl.axis));
    if (touches_boundary(m, t, f)) {
      // Open edges: a half ball, but no garbage.
      EXPECT_NEAR(c.k_max[f] * r, 1.0, 0.1) << "boundary face " << f;
      EXPECT_NEAR(c.k_min[f] * r, 0.0, 0.1) << "boundary face " << f;
      EXPECT_LT(std::asin(std::min(1.0, dmax_axis)), 5 * M_PI / 180) << "boundary face " << f;
      continue;
    }
    ++n;
    e_max += std::abs(c.k_max[f] * r - 1.0);
    e_min += std::abs(c.k_min[f] * r);
    angle += std::asin(std::min(1.0, dmax_axis));  // d_max goes around the axis
    EXPECT_EQ(c.face_class[f], CurvatureClass::Parabolic) << "interior face " << f;
    EXPECT_FALSE(c.highly_curved[f]) << "interior face " << f;
  }
  ASSERT_GT(n, 0);
  EXPECT_LT(e_max / n, 0.02);
  EXPECT_LT(e_min / n, 0.02);
  EXPECT_LT(angle / n, 2 * M_PI / 180);
}

TEST(CurvatureCylinder, JitteredVerticesStillGiveTheAxisDirections) {
  // Vertices moved along the surface (on the exact cylinder) by up to 20 % of an edge, so
  // the triangulation's symmetry no longer hands out the right directions for free.
  const double r = 1.0;
  GeneratorOptions go;
  go.radius = r;
  go.height = 4 * r;
  go.resolution = 48;
  TriMesh m = generate_shape("cylinder", go);
  const double step = mean_edge_length(m);
  uint32_t seed = 12345;
  auto rnd = [&] {  // deterministic LCG in [−1, 1]
    seed = seed * 1664525u + 1013904223u;
    return (seed >> 8) / double(1 << 23) - 1.0;
  };
  for (auto& p : m.V) {
    const double phi = std::atan2(p.y(), p.x()) + 0.2 * step / r * rnd();
    const double z = std::abs(std::abs(p.z()) - 2 * r) < 1e-9 ? p.z() : p.z() + 0.2 * step * rnd();
    p = Vec3(r * std::cos(phi), r * std::sin(phi), z);
  }
  const TriTopology t = build_topology(m);
  const CurvatureResult c = compute_curvature(m, t);
  expect_well_formed(m, c);
  double angle = 0, e_max = 0, e_min = 0;
  int n = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    if (touches_boundary(m, t, f)) continue;
    ++n;
    angle += std::asin(std::min(1.0, std::abs(c.d_max[f].z())));
    e_max += std::abs(c.k_max[f] * r - 1.0);
    e_min += std::abs(c.k_min[f] * r);
    EXPECT_EQ(c.face_class[f], CurvatureClass::Parabolic) << "interior face " << f;
  }
  EXPECT_GT(angle / n, 1e-4);  // the jitter does perturb the estimate ...
  EXPECT_LT(angle / n, 2 * M_PI / 180);  // ... but not beyond 2° on average
  EXPECT_LT(e_max / n, 0.03);
  EXPECT_LT(e_min / n, 0.03);
}

TEST(CurvatureCylinder, BoundaryFacesAgreeWithNeighbours) {
  const double r = 1.0;
  const TiltedCylinder cyl = tilted_cylinder(r, 32);
  const TriTopology t = build_topology(cyl.m);
  const CurvatureResult c = compute_curvature(cyl.m, t);
  for (const auto& loop : t.boundary_loops)
    for (int h : loop) {
      const int f = face_of(h);
      for (int i = 0; i < 3; ++i) {
        const int o = t.opposite[3 * f + i];
        if (o < 0) continue;
        EXPECT_NEAR(c.k_max[f], c.k_max[face_of(o)], 0.1 / r) << "boundary face " << f;
        EXPECT_NEAR(c.k_min[f], c.k_min[face_of(o)], 0.1 / r) << "boundary face " << f;
      }
    }
}

// Torus (R + r cos θ) around z, θ = 0 on the outer equator: k₁ = 1/r (meridian direction ∂θ),
// k₂ = cos θ / (R + r cos θ) (parallel direction ∂φ).
struct TorusError {
  double mean_min, mean_max, max_err, dir_deg;
};
TorusError torus_error(const TriMesh& m, const CurvatureResult& c, double R, double r) {
  TorusError e{0, 0, 0, 0};
  for (int f = 0; f < m.num_faces(); ++f) {
    const Vec3 p = centroid(m, f);
    const double phi = std::atan2(p.y(), p.x());
    const double th = std::atan2(p.z(), std::hypot(p.x(), p.y()) - R);
    const double k1 = 1 / r, k2 = std::cos(th) / (R + r * std::cos(th));
    const double lo = std::min(k1, k2), hi = std::max(k1, k2);
    e.mean_min += std::abs(c.k_min[f] - lo);
    e.mean_max += std::abs(c.k_max[f] - hi);
    e.max_err = std::max({e.max_err, std::abs(c.k_min[f] - lo), std::abs(c.k_max[f] - hi)});
    // k₁ = 1/r > |k₂| everywhere for R > 2r, so d_max is the meridian direction.
    const Vec3 meridian(-std::sin(th) * std::cos(phi), -std::sin(th) * std::sin(phi), std::cos(th));
    e.dir_deg += std::acos(std::min(1.0, std::abs(c.d_max[f].dot(meridian)))) * 180 / M_PI;
  }
  e.mean_min /= m.num_faces();
  e.mean_max /= m.num_faces();
  e.dir_deg /= m.num_faces();
  return e;
}

TEST(CurvatureTorus, MatchesClosedFormAndConverges) {
  const double R = 3, r = 1;
  GeneratorOptions go;
  go.major_radius = R;
  go.radius = r;
  go.resolution = 64;
  const TriMesh coarse = generate_shape("torus", go);
  go.resolution = 128;
  const TriMesh fine = generate_shape("torus", go);
  const CurvatureResult cc = compute_curvature(coarse, build_topology(coarse));
  const CurvatureResult cf = compute_curvature(fine, build_topology(fine));
  expect_well_formed(fine, cf);
  const TorusError ec = torus_error(coarse, cc, R, r), ef = torus_error(fine, cf, R, r);
  EXPECT_LT(ef.mean_min * r, 0.03);
  EXPECT_LT(ef.mean_max * r, 0.03);
  EXPECT_LT(ef.max_err * r, 0.08);
  EXPECT_LT(ef.dir_deg, 2.0);
  EXPECT_LT(ef.mean_min, ec.mean_min);
  EXPECT_LT(ef.mean_max, ec.mean_max);
}

TEST(CurvatureTorus, OuterEllipticInnerHyperbolicCirclesParabolic) {
  const double R = 3, r = 1;
  GeneratorOptions go;
  go.major_radius = R;
  go.radius = r;
  go.resolution = 128;
  const TriMesh m = generate_shape("torus", go);
  const CurvatureResult c = compute_curvature(m, build_topology(m));
  // True class boundaries with τ = 0.2: elliptic for cos θ > 0.75, hyperbolic for cos θ < −0.5,
  // parabolic in between; test with a margin around the switches.
  int tested[3] = {0, 0, 0};
  for (int f = 0; f < m.num_faces(); ++f) {
    const Vec3 p = centroid(m, f);
    const double ct = std::cos(std::atan2(p.z(), std::hypot(p.x(), p.y()) - R));
    if (ct > 0.85) {
      EXPECT_EQ(c.face_class[f], CurvatureClass::Elliptic) << "outer face " << f;
      ++tested[0];
    } else if (ct < -0.6) {
      EXPECT_EQ(c.face_class[f], CurvatureClass::Hyperbolic) << "inner face " << f;
      ++tested[1];
    } else if (std::abs(ct) < 0.3) {
      EXPECT_EQ(c.face_class[f], CurvatureClass::Parabolic) << "top/bottom face " << f;
      ++tested[2];
    }
  }
  EXPECT_GT(tested[0], 0);
  EXPECT_GT(tested[1], 0);
  EXPECT_GT(tested[2], 0);
  EXPECT_EQ(count_class(c, CurvatureClass::Planar), 0);
}

// z = x·y with upward normal: shape operator −I⁻¹ II in the (x, y) parametrisation.
void saddle_closed_form(double x, double y, double& lo, double& hi) {
  Eigen::Matrix2d I, II;
  I << 1 + y * y, x * y, x * y, 1 + x * x;
  II << 0, 1, 1, 0;
  II /= std::sqrt(1 + x * x + y * y);
  const Eigen::Vector2cd ev = (-(I.inverse() * II)).eigenvalues();
  lo = std::min(ev[0].real(), ev[1].real());
  hi = std::max(ev[0].real(), ev[1].real());
}

TEST(CurvatureSaddle, OriginValuesDirectionsAndClasses) {
  const TriMesh m = make_hyperbolic_paraboloid(1.0, 64);
  const TriTopology t = build_topology(m);
  const CurvatureResult c = compute_curvature(m, t);
  expect_well_formed(m, c);
  int near = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const Vec3 p = centroid(m, f);
    const double d = p.head<2>().norm();
    if (d < 0.3) { EXPECT_EQ(c.face_class[f], CurvatureClass::Hyperbolic) << "face " << f; }
    if (d >= 0.05) continue;
    ++near;
    EXPECT_NEAR(c.k_max[f], 1.0, 0.03) << "face " << f;
    EXPECT_NEAR(c.k_min[f], -1.0, 0.03) << "face " << f;
    // k_max = +1 along (1, −1)/√2, k_min along (1, 1)/√2 (upward normal): compare the angle of
    // the directions seen from above (the faces are tilted by up to 0.05 rad).
    const double a_max = std::atan2(c.d_max[f].y(), c.d_max[f].x()) * 180 / M_PI;
    const double a_min = std::atan2(c.d_min[f].y(), c.d_min[f].x()) * 180 / M_PI;
    EXPECT_NEAR(std::remainder(a_max + 45, 180), 0.0, 1.0) << "face " << f;
    EXPECT_NEAR(std::remainder(a_min - 45, 180), 0.0, 1.0) << "face " << f;
  }
  EXPECT_GT(near, 4);
}

TEST(CurvatureSaddle, WholePatchIncludingOpenEdges) {
  const TriMesh m = make_hyperbolic_paraboloid(1.0, 64);
  const TriTopology t = build_topology(m);
  const CurvatureResult c = compute_curvature(m, t);
  double e_in = 0, e_bd = 0, max_bd = 0;
  int n_in = 0, n_bd = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const Vec3 p = centroid(m, f);
    double lo, hi;
    saddle_closed_form(p.x(), p.y(), lo, hi);
    const double e = std::max(std::abs(c.k_min[f] - lo), std::abs(c.k_max[f] - hi));
    if (touches_boundary(m, t, f)) {
      e_bd += e;
      ++n_bd;
      max_bd = std::max(max_bd, e);
    } else {
      e_in += e;
      ++n_in;
    }
  }
  EXPECT_LT(e_in / n_in, 0.04);
  EXPECT_LT(e_bd / n_bd, 0.06);
  EXPECT_LT(max_bd, 0.15);
}

TEST(CurvatureClasses, FlatMeshIsAllPlanar) {
  TriMesh m = make_hyperbolic_paraboloid(1.0, 16);
  for (auto& p : m.V) p.z() = 0;
  const CurvatureResult c = compute_curvature(m, build_topology(m));
  EXPECT_EQ(count_class(c, CurvatureClass::Planar), m.num_faces());
  for (int f = 0; f < m.num_faces(); ++f) {
    EXPECT_NEAR(c.k_min[f], 0.0, 1e-12);
    EXPECT_NEAR(c.k_max[f], 0.0, 1e-12);
  }
}

TEST(CurvatureClasses, NearlyFlatMeshIsAllPlanar) {
  // Numerical noise on a flat sheet (normalised units): curvature radius ≫ 100 bbox diagonals.
  TriMesh m = make_hyperbolic_paraboloid(0.5, 32);
  for (auto& p : m.V) p.z() = 1e-7 * std::sin(37 * p.x()) * std::cos(23 * p.y());
  const CurvatureResult c = compute_curvature(m, build_topology(m));
  EXPECT_EQ(count_class(c, CurvatureClass::Planar), m.num_faces());
  EXPECT_EQ(std::count(c.highly_curved.begin(), c.highly_curved.end(), 1), 0);
  // Without the absolute floor only the paper's δ_min fraction would be planar.
  const CurvatureResult q = compute_curvature(m, build_topology(m), {.planar_absolute = 0});
  EXPECT_LE(count_class(q, CurvatureClass::Planar), 0.2 * m.num_faces() + 2);
}

TEST(CurvatureClasses, QuantileRuleOnVaryingCurvature) {
  // Where curvature varies (roof: domes, bowls, saddles, flat-ish transitions) the paper's
  // quantile rule decides: at most δ_min planar, at most δ_max highly curved, and every planar
  // face is flatter than every non-planar one.
  GeneratorOptions go;
  go.resolution = 48;
  const TriMesh m = generate_shape("roof", go);
  const CurvatureOptions opt;
  const CurvatureResult c = compute_curvature(m, build_topology(m), opt);
  const int nf = m.num_faces();
  const int planar = count_class(c, CurvatureClass::Planar);
  const int curved = static_cast<int>(std::count(c.highly_curved.begin(), c.highly_curved.end(), 1));
  EXPECT_GT(planar, 0);
  EXPECT_LE(planar, opt.delta_min * nf + 2);
  EXPECT_GT(curved, 0);
  EXPECT_LE(curved, opt.delta_max * nf + 2);
  double max_planar = 0, min_other = 1e9;
  for (int f = 0; f < nf; ++f) {
    if (c.face_class[f] == CurvatureClass::Planar) {
      max_planar = std::max(max_planar, c.rho[f]);
      EXPECT_FALSE(c.highly_curved[f]);
    } else {
      min_other = std::min(min_other, c.rho[f]);
    }
    if (c.highly_curved[f]) { EXPECT_GE(c.rho[f], c.rho_curved_threshold); }
  }
  EXPECT_LT(max_planar, min_other);
  EXPECT_GT(count_class(c, CurvatureClass::Elliptic), 0);
  EXPECT_GT(count_class(c, CurvatureClass::Hyperbolic), 0);
}

TEST(CurvatureDisplay, ColorsAndSegments) {
  const TriMesh m = make_sphere(1.0, 16);
  const CurvatureResult c = compute_curvature(m, build_topology(m));
  const auto colors = class_colors(c);
  ASSERT_EQ(colors.size(), m.F.size());
  const auto segs = direction_segments(m, c, 0.1);
  ASSERT_EQ(segs.size(), 2 * m.F.size());
  for (int f = 0; f < m.num_faces(); ++f) {
    EXPECT_NEAR((segs[2 * f].second - segs[2 * f].first).norm(), 0.1, 1e-12);
    EXPECT_NEAR((segs[2 * f].second - segs[2 * f].first).normalized().dot(c.d_max[f]), 1.0, 1e-12);
    EXPECT_NEAR((0.5 * (segs[2 * f + 1].first + segs[2 * f + 1].second) - centroid(m, f)).norm(), 0,
                1e-12);
  }
}

TEST(CurvatureErrors, CancelAndBadOptions) {
  const TriMesh m = make_sphere(1.0, 16);
  const TriTopology t = build_topology(m);
  CancelToken token;
  token.cancel();
  EXPECT_THROW(compute_curvature(m, t, {}, &token), Cancelled);
  EXPECT_THROW(compute_curvature(m, t, {.radius = 0}), InvalidInput);
}


// A crease between a flat side (z = −x) and a curved one (z = x + x²/2): cut open along the
// crease, each side keeps its own curvature. The flat side has none at all, even next to the
// crease (a ball reaching across would give it the other side's bending), and the curved side
// has the curvature of its own surface up to the crease (a ball reaching across would average
// in the flat side's zero).
TEST(CurvatureFeatures, EachSideOfACreaseKeepsItsOwnCurvature) {
  TriMesh m = make_folded_plate(1, 40, 90);
  for (auto& p : m.V) p.z() = p.x() < 0 ? -p.x() : p.x() + 0.5 * p.x() * p.x();
  const TriTopology t = build_topology(m);
  std::vector<uint8_t> crease(t.num_edges(), 0);
  int creases = 0;
  for (int e = 0; e < t.num_edges(); ++e) {
    const int h = t.edge_halfedges[e][0];
    if (m.V[tail_vertex(m, h)].x() == 0 && m.V[head_vertex(m, h)].x() == 0) crease[e] = 1, ++creases;
  }
  ASSERT_EQ(creases, 40);
  const CurvatureResult c = compute_curvature(m, t, {}, nullptr, &crease);
  expect_well_formed(m, c);
  const double h = 2.0 / 40;
  int near_flat = 0, near_curved = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const Vec3 x = centroid(m, f);
    if (touches_boundary(m, t, f) || std::abs(x.y()) > 0.8) continue;
    if (x.x() < 0) {
      EXPECT_NEAR(c.k_max[f], 0.0, 1e-9) << x.transpose();
      EXPECT_NEAR(c.k_min[f], 0.0, 1e-9) << x.transpose();
      near_flat += x.x() > -3 * h;
    } else if (x.x() < 3 * h) {
      // z'' / (1 + z'²)^{3/2} across the crease direction; none along it. The crease row is
      // 27 % low, as beside any open edge parallel to the bending (that edge carries none); a
      // ball reaching across the crease made it 74 % low.
      const double slope = 1 + x.x(), k = 1 / std::pow(1 + slope * slope, 1.5);
      const double k_across = std::max(std::abs(c.k_min[f]), std::abs(c.k_max[f]));
      EXPECT_GT(k_across, 0.7 * k) << x.transpose();
      EXPECT_LT(k_across, 1.1 * k) << x.transpose();
      EXPECT_LT(std::min(std::abs(c.k_min[f]), std::abs(c.k_max[f])), 0.2 * k) << x.transpose();
      ++near_curved;
    }
  }
  EXPECT_GT(near_flat, 50);
  EXPECT_GT(near_curved, 50);
}

}  // namespace
}  // namespace dupin
