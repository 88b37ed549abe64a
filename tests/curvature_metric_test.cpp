// Stages 2–3 (paper §5.1, §6; docs/method.md "Anisotropy metric"): II+ is SPD with the documented
// spectrum, planar faces are harmonically filled, the guide vote, alignment weights, and the
// curvature shape's q-triangles, connection holonomy and discrete Gauss–Bonnet.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "core/errors.h"
#include "curvature/curvature.h"
#include "curvature/metric.h"
#include "generate/generators.h"

namespace dupin {
namespace {

struct Analysed {
  TriMesh m;
  TriTopology t;
  CurvatureResult c;
  MetricResult g;
  CurvatureShape s;
};

Analysed analyse(TriMesh m, const MetricOptions& mo = {}) {
  Analysed a;
  a.m = std::move(m);
  a.t = build_topology(a.m);
  a.c = compute_curvature(a.m, a.t);
  a.g = compute_metric(a.m, a.t, a.c, mo);
  a.s = compute_curvature_shape(a.m, a.t, a.g);
  return a;
}

TriMesh shape(const std::string& name, int res) {
  GeneratorOptions go;
  go.resolution = res;
  return generate_shape(name, go);
}

TEST(CurvatureMetric, TensorIsSpdWithDocumentedSpectrumOnEveryShape) {
  const MetricOptions mo;
  for (const auto& name : generator_names()) {
    const Analysed a = analyse(shape(name, 24), mo);
    const int nf = a.m.num_faces();
    ASSERT_EQ(static_cast<int>(a.g.tensor.size()), nf) << name;
    if (name == "disk" || name == "annulus" || name == "plate")
      EXPECT_EQ(a.g.kappa, 0) << name;  // flat: no curvature to scale by
    else
      EXPECT_GT(a.g.kappa, 0) << name;
    const double fmax = 1 + mo.a;  // f saturates at κ; interpolation stays inside the data range
    for (int f = 0; f < nf; ++f) {
      const Eigen::Matrix2d& T = a.g.tensor[f];
      EXPECT_NEAR(T(0, 1), T(1, 0), 1e-12) << name << " face " << f;
      const Eigen::Vector2d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(T).eigenvalues();
      // f maps [0, ∞) into [1, ∞); log-interpolation keeps planar faces inside the data range.
      EXPECT_GE(ev[0], 1.0 - 1e-9) << name << " face " << f;
      if (a.c.face_class[f] != CurvatureClass::Planar) {
        const double kmax = std::max(std::abs(a.c.k_min[f]), std::abs(a.c.k_max[f]));
        EXPECT_NEAR(ev[1], 1.0 + mo.a * std::min(kmax, a.g.kappa) / a.g.kappa, 1e-9) << name << " face " << f;
      } else {
        EXPECT_LE(ev[1], fmax + 1e-9) << name << " face " << f;
      }
      EXPECT_LT((a.g.sqrt_tensor[f] * a.g.sqrt_tensor[f] - T).norm(), 1e-9 * T.norm());
      const FaceFrame& fr = a.g.frame[f];
      EXPECT_NEAR(fr.e1.dot(fr.e2), 0.0, 1e-12);
      EXPECT_NEAR(fr.n.dot(face_normal(a.m, f)), 1.0, 1e-9);
      EXPECT_NEAR(fr.e1.dot(a.m.V[a.m.F[f][1]] - a.m.V[a.m.F[f][0]]),
                  (a.m.V[a.m.F[f][1]] - a.m.V[a.m.F[f][0]]).norm(), 1e-12);
    }
  }
}

TEST(CurvatureMetric, PrincipalAxesOfTheTensorFollowCurvature) {
  // On the cylinder II+ stretches the curved direction d_max by f(1/r) ≈ 1 + a and leaves the
  // axis at f(0) ≈ 1.
  GeneratorOptions go;
  go.radius = 1.0;
  go.resolution = 32;
  const Analysed a = analyse(generate_shape("cylinder", go));
  for (int f = 0; f < a.m.num_faces(); ++f) {
    const FaceFrame& fr = a.g.frame[f];
    const Eigen::Vector2d dmax(a.c.d_max[f].dot(fr.e1), a.c.d_max[f].dot(fr.e2));
    const Eigen::Vector2d dmin(a.c.d_min[f].dot(fr.e1), a.c.d_min[f].dot(fr.e2));
    const double k = a.g.kappa;
    EXPECT_NEAR(dmax.dot(a.g.tensor[f] * dmax), 1 + 5.0 * std::min(a.c.k_max[f], k) / k, 1e-9);
    EXPECT_NEAR(dmin.dot(a.g.tensor[f] * dmin), 1 + 5.0 * std::min(std::abs(a.c.k_min[f]), k) / k, 1e-9);
    EXPECT_NEAR(dmin.dot(a.g.tensor[f] * dmax), 0.0, 1e-9);
  }
}

TEST(CurvatureMetric, PlanarFacesAreHarmonicallyInterpolated) {
  // Roof: planar faces between domes and saddles. Each planar face's ambient log-tensor must be
  // the mean of its neighbours' (discrete harmonic) up to the projection onto its plane.
  const Analysed a = analyse(shape("roof", 48));
  const int nf = a.m.num_faces();
  auto ambient_log = [&](int f) {
    const FaceFrame& fr = a.g.frame[f];
    Eigen::Matrix<double, 3, 2> B;
    B << fr.e1, fr.e2;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(a.g.tensor[f]);
    const Eigen::Matrix2d L = es.eigenvectors() * es.eigenvalues().array().log().matrix().asDiagonal() *
                              es.eigenvectors().transpose();
    return Eigen::Matrix3d(B * L * B.transpose());
  };
  int planar = 0;
  double worst = 0, scale = 0;
  for (int f = 0; f < nf; ++f) {
    if (a.c.face_class[f] != CurvatureClass::Planar) continue;
    ++planar;
    Eigen::Matrix3d mean = Eigen::Matrix3d::Zero();
    int k = 0;
    for (int i = 0; i < 3; ++i) {
      const int o = a.t.opposite[3 * f + i];
      if (o < 0) continue;
      mean += ambient_log(face_of(o));
      ++k;
    }
    mean /= k;
    const FaceFrame& fr = a.g.frame[f];
    Eigen::Matrix<double, 3, 2> B;
    B << fr.e1, fr.e2;
    const Eigen::Matrix2d mine = B.transpose() * ambient_log(f) * B;
    const Eigen::Matrix2d theirs = B.transpose() * mean * B;
    worst = std::max(worst, (mine - theirs).norm());
    scale = std::max(scale, theirs.norm());
  }
  ASSERT_GT(planar, 0);
  // Neighbour tensors are re-projected here, so the identity holds up to the small tilt
  // between neighbouring faces.
  EXPECT_LT(worst, 0.05 * scale);
}

TEST(CurvatureMetric, KappaComesFromTheCurvedPartOfAMostlyFlatMesh) {
  // A flat sheet with one small bump: most faces are planar; κ must be the bump's curvature
  // (not the planar noise), so the bump gets the full anisotropy range [1, 1 + a].
  TriMesh m = make_hyperbolic_paraboloid(1.0, 64);
  for (auto& p : m.V) p.z() = 0.02 * std::exp(-(p.x() * p.x() + p.y() * p.y()) / 0.02);
  const MetricOptions mo;
  const Analysed a = analyse(m, mo);
  int planar = 0;
  double top = 0;
  std::vector<double> kabs;
  for (int f = 0; f < a.m.num_faces(); ++f) {
    planar += a.c.face_class[f] == CurvatureClass::Planar;
    top = std::max(top, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(a.g.tensor[f]).eigenvalues()[1]);
    if (a.c.face_class[f] != CurvatureClass::Planar)
      kabs.push_back(std::max(std::abs(a.c.k_min[f]), std::abs(a.c.k_max[f])));
  }
  EXPECT_GT(planar, a.m.num_faces() / 2);
  std::sort(kabs.begin(), kabs.end());
  const size_t k = static_cast<size_t>(mo.kappa_quantile * (kabs.size() - 1) + 0.5);
  EXPECT_EQ(a.g.kappa, kabs[k]);
  EXPECT_NEAR(top, 1 + mo.a, 1e-9);
}

TEST(CurvatureMetric, AllPlanarMeshGetsIdentity) {
  TriMesh m = make_hyperbolic_paraboloid(1.0, 16);
  for (auto& p : m.V) p.z() = 0;
  const Analysed a = analyse(m);
  for (int f = 0; f < a.m.num_faces(); ++f) {
    EXPECT_LT((a.g.tensor[f] - Eigen::Matrix2d::Identity()).norm(), 1e-12);
    EXPECT_EQ(a.g.alignment_weight[f], 0.0);
    EXPECT_EQ(a.g.hard[f], 0);
    EXPECT_NEAR(a.g.guide[f].norm(), 1.0, 1e-9);
  }
}

TEST(CurvatureMetric, GuideVoteFollowsTheCurvedDirection) {
  GeneratorOptions go;
  go.radius = 1.0;
  go.resolution = 32;
  TriMesh m = generate_shape("cylinder", go);
  // Outward normals: the curved direction is d_max (k_max = 1/r, k_min = 0).
  const Analysed out = analyse(m);
  EXPECT_TRUE(out.g.guide_is_dmax);
  EXPECT_GT(out.g.vote_dmax, 0);
  EXPECT_EQ(out.g.vote_dmin, 0);
  // Inward normals: k_min = −1/r, k_max = 0, so the curved direction is d_min.
  for (auto& f : m.F) std::swap(f[1], f[2]);
  const Analysed in = analyse(m);
  EXPECT_FALSE(in.g.guide_is_dmax);
  EXPECT_GT(in.g.vote_dmin, 0);
  EXPECT_EQ(in.g.vote_dmax, 0);
  for (const Analysed* a : {&out, &in}) {
    for (int f = 0; f < a->m.num_faces(); ++f) {
      const Vec3& d = a->g.guide_is_dmax ? a->c.d_max[f] : a->c.d_min[f];
      EXPECT_NEAR(std::abs(a->g.guide[f].dot(d)), 1.0, 1e-9);
      // Curved direction = around the axis (z).
      EXPECT_LT(std::abs(a->g.guide[f].z()), 0.05);
      const FaceFrame& fr = a->g.frame[f];
      const Vec2 dq = (a->g.sqrt_tensor[f] * Vec2(d.dot(fr.e1), d.dot(fr.e2))).normalized();
      EXPECT_NEAR(std::abs(a->g.guide_q[f].dot(dq)), 1.0, 1e-9);
      EXPECT_NEAR(a->g.guide_q[f].norm(), 1.0, 1e-12);
    }
  }
}

TEST(CurvatureMetric, AlignmentWeightsByClass) {
  // The paper's rule (umbilic_anisotropy = 0); the near-umbilic guard is pinned below.
  const MetricOptions mo{.lambda = 0.3, .hard_weight = 1e5, .umbilic_anisotropy = 0};
  for (const char* name : {"roof", "torus", "canopy"}) {
    const Analysed a = analyse(shape(name, 32), mo);
    int hard = 0;
    for (int f = 0; f < a.m.num_faces(); ++f) {
      double expect = 0;
      switch (a.c.face_class[f]) {
        case CurvatureClass::Planar: expect = 0; break;
        case CurvatureClass::Parabolic: expect = 4 * mo.lambda; break;
        case CurvatureClass::Hyperbolic: expect = 2 * mo.lambda; break;
        case CurvatureClass::Elliptic: expect = mo.lambda; break;
      }
      if (a.c.highly_curved[f]) {
        EXPECT_NE(a.c.face_class[f], CurvatureClass::Planar);
        expect = mo.hard_weight;
        ++hard;
      }
      EXPECT_EQ(a.g.alignment_weight[f], expect) << name << " face " << f;
      EXPECT_EQ(a.g.hard[f], a.c.highly_curved[f]) << name << " face " << f;
    }
    if (std::string(name) != "torus") { EXPECT_GT(hard, 0) << name; }
  }
}

TEST(CurvatureMetric, NearUmbilicEllipticFacesAreDamped) {
  const MetricOptions mo{.lambda = 0.3, .hard_weight = 1e5, .umbilic_anisotropy = 0.2};
  for (const char* name : {"sphere", "ellipsoid", "roof"}) {
    const Analysed a = analyse(shape(name, 32), mo);
    int damped = 0;
    for (int f = 0; f < a.m.num_faces(); ++f) {
      if (a.c.face_class[f] != CurvatureClass::Elliptic) continue;
      const double lo = std::min(std::abs(a.c.k_min[f]), std::abs(a.c.k_max[f]));
      const double hi = std::max(std::abs(a.c.k_min[f]), std::abs(a.c.k_max[f]));
      const double alpha = (hi - lo) / (hi + lo);
      if (alpha < 0.2) {
        EXPECT_NEAR(a.g.alignment_weight[f], mo.lambda * std::clamp(2 * alpha / 0.2 - 1, 0.0, 1.0), 1e-12)
            << name << " face " << f;
        EXPECT_EQ(a.g.hard[f], 0) << name << " face " << f;
        ++damped;
      } else {
        EXPECT_EQ(a.g.alignment_weight[f], a.c.highly_curved[f] ? mo.hard_weight : mo.lambda) << name << " face " << f;
      }
    }
    if (std::string(name) == "sphere") { EXPECT_GT(damped, a.m.num_faces() / 2) << "a sphere is umbilic everywhere"; }
  }
}

// The stage checks its options against their table (curvature/metric.h): u is a fraction.
TEST(CurvatureMetric, UmbilicAnisotropyOutsideItsRangeIsRefused) {
  const TriMesh m = shape("sphere", 8);
  const TriTopology t = build_topology(m);
  const CurvatureResult c = compute_curvature(m, t);
  for (double u : {-0.1, 1.5}) {
    try {
      compute_metric(m, t, c, {.umbilic_anisotropy = u});
      ADD_FAILURE() << u << " accepted";
    } catch (const InvalidInput& e) {
      EXPECT_EQ(e.field(), "metric.umbilic_anisotropy");
      EXPECT_EQ(std::string(e.what()).rfind("metric: umbilic_anisotropy must be in [0, 1]", 0), 0u) << e.what();
    }
  }
  EXPECT_NO_THROW(compute_metric(m, t, c, {.umbilic_anisotropy = 1}));
}

TEST(CurvatureShape, QTrianglesPositiveWithConsistentAnglesAndCotans) {
  for (const auto& name : generator_names()) {
    const Analysed a = analyse(shape(name, 24));
    for (int f = 0; f < a.m.num_faces(); ++f) {
      EXPECT_GT(a.s.area[f], 0) << name << " face " << f;
      const auto& q = a.s.q[f];
      EXPECT_EQ(q[0], Vec2::Zero());
      double sum = 0;
      for (int i = 0; i < 3; ++i) {
        const Vec2 u = q[(i + 1) % 3] - q[i], w = q[(i + 2) % 3] - q[i];
        const double ang = std::atan2(u.x() * w.y() - u.y() * w.x(), u.dot(w));
        EXPECT_GT(ang, 0) << name << " face " << f;
        EXPECT_NEAR(a.s.cot[f][i], 1 / std::tan(ang), 1e-9 * (1 + std::abs(a.s.cot[f][i])));
        sum += ang;
      }
      EXPECT_NEAR(sum, M_PI, 1e-12);
      // q-lengths are the metric lengths of the surface edges: |q_j − q_i|² = pᵀ II+ p.
      const Vec3 e = a.m.V[a.m.F[f][1]] - a.m.V[a.m.F[f][0]];
      const Vec2 p(e.dot(a.g.frame[f].e1), e.dot(a.g.frame[f].e2));
      EXPECT_NEAR((q[1] - q[0]).squaredNorm(), p.dot(a.g.tensor[f] * p), 1e-9 * p.squaredNorm());
    }
  }
}

TEST(CurvatureShape, HolonomyEqualsAngleDefectAndGaussBonnet) {
  for (const auto& name : generator_names()) {
    const Analysed a = analyse(shape(name, 24));
    const int chi = euler_characteristic(a.m, a.t);
    // Connection is antisymmetric and takes f's edge direction to g's.
    for (int h = 0; h < 3 * a.m.num_faces(); ++h) {
      const int o = a.t.opposite[h];
      if (o < 0) {
        EXPECT_EQ(a.s.connection[h], 0.0);
        continue;
      }
      EXPECT_EQ(a.s.connection[h], -a.s.connection[o]);
      const int f = face_of(h), i = corner_of(h), g = face_of(o), j = corner_of(o);
      const Vec2 ef = a.s.q[f][(i + 1) % 3] - a.s.q[f][i];
      const Vec2 eg = a.s.q[g][j] - a.s.q[g][(j + 1) % 3];
      const double r = a.s.connection[h];
      const Vec2 rot(std::cos(r) * ef.x() - std::sin(r) * ef.y(), std::sin(r) * ef.x() + std::cos(r) * ef.y());
      EXPECT_NEAR(rot.normalized().dot(eg.normalized()), 1.0, 1e-12);
    }
    double total = 0;
    for (int v = 0; v < a.m.num_vertices(); ++v) {
      total += a.s.angle_defect[v];
      if (a.t.is_boundary_vertex[v]) continue;
      // Transport once around the fan, face to next face across the shared edge prev(h).
      double hol = 0;
      for (int h : outgoing_halfedges(a.m, a.t, v)) hol += a.s.connection[prev_halfedge(h)];
      EXPECT_NEAR(std::remainder(hol - a.s.angle_defect[v], 2 * M_PI), 0.0, 1e-9)
          << name << " vertex " << v;
    }
    if (a.t.boundary_loops.empty()) { EXPECT_NEAR(total, 2 * M_PI * chi, 1e-9) << name; }
  }
}

TEST(CurvatureShape, EmbeddingOfAnIsotropicMetricIsAScaledSphere) {
  // Sphere: II+ ≈ f(1/r)·I with f ≈ 1 + a, so the embedded curvature shape is (close to) a
  // sphere √(1 + a) times larger.
  const double r = 1.0;
  const Analysed a = analyse(make_sphere(r, 24));
  const std::vector<Vec3> X = embed_curvature_shape(a.m, a.t, a.s);
  ASSERT_EQ(X.size(), a.m.V.size());
  Vec3 c = Vec3::Zero();
  for (const auto& p : X) c += p / X.size();
  double mean_r = 0;
  for (const auto& p : X) mean_r += (p - c).norm() / X.size();
  double dev = 0;
  for (const auto& p : X) dev = std::max(dev, std::abs((p - c).norm() - mean_r));
  // κ is a quantile of noisy |k| values, so f(1/r) is within a percent of 1 + a.
  EXPECT_NEAR(mean_r, r * std::sqrt(6.0), 0.05 * r * std::sqrt(6.0));
  EXPECT_LT(dev, 0.01 * mean_r);
}

TEST(CurvatureShape, EmbeddingFitsQLengthsBetterThanTheInput) {
  const Analysed a = analyse(shape("torus", 32));
  const std::vector<Vec3> X = embed_curvature_shape(a.m, a.t, a.s);
  auto mismatch = [&](const std::vector<Vec3>& P) {
    double e = 0;
    for (int f = 0; f < a.m.num_faces(); ++f)
      for (int i = 0; i < 3; ++i) {
        const double l = (P[a.m.F[f][(i + 1) % 3]] - P[a.m.F[f][i]]).norm();
        const double lq = (a.s.q[f][(i + 1) % 3] - a.s.q[f][i]).norm();
        e += std::abs(l - lq) / lq;
      }
    return e / (3 * a.m.num_faces());
  };
  EXPECT_LT(mismatch(X), 0.5 * mismatch(a.m.V));
}

}  // namespace
}  // namespace dupin
