// Generators: topology, orientation, and vertices on the documented analytic surfaces.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <functional>
#include <numbers>
#include <set>

#include "core/errors.h"
#include "core/mesh.h"
#include "generate/generators.h"

using namespace dupin;

namespace {

double signed_volume(const TriMesh& m) {
  double v = 0;
  for (const auto& f : m.F) v += m.V[f[0]].dot(m.V[f[1]].cross(m.V[f[2]])) / 6.0;
  return v;
}

double min_angle_deg(const TriMesh& m) {
  double best = 180;
  for (const auto& f : m.F)
    for (int i = 0; i < 3; ++i) {
      Vec3 a = m.V[f[(i + 1) % 3]] - m.V[f[i]], b = m.V[f[(i + 2) % 3]] - m.V[f[i]];
      best = std::min(best, std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 / std::numbers::pi);
    }
  return best;
}

struct Expect {
  std::string name;
  int chi, loops;
  bool closed;
  double min_angle;  // degrees; a loose bound (height fields are equilateral in xy, stretched by slope)
  std::function<double(const Vec3&)> residual;  // 0 on the analytic surface (nullptr: none)
  std::function<Vec3(const Vec3&)> normal;      // analytic normal direction (nullptr: none)
};

const GeneratorOptions kOpt{};  // defaults: r = 1, R = 3, height = 2, scale = 1

std::vector<Expect> expectations() {
  const double r = kOpt.radius, R = kOpt.major_radius, w = kOpt.scale, pi = std::numbers::pi;
  auto height = [](std::function<double(double, double)> z, std::function<Vec3(double, double)> n) {
    return std::make_pair([z = std::move(z)](const Vec3& p) { return p.z() - z(p.x(), p.y()); },
                          [n = std::move(n)](const Vec3& p) { return n(p.x(), p.y()); });
  };
  auto hp = height([](double x, double y) { return x * y; }, [](double x, double y) { return Vec3(-y, -x, 1); });
  auto ms = height([](double x, double y) { return x * x * x - 3 * x * y * y; },
                   [](double x, double y) { return Vec3(-(3 * x * x - 3 * y * y), 6 * x * y, 1); });
  auto roof = height([=](double x, double y) { return 0.25 * w * (std::cos(pi * x / w) + std::cos(pi * y / w)); },
                     [=](double x, double y) {
                       return Vec3(0.25 * pi * std::sin(pi * x / w), 0.25 * pi * std::sin(pi * y / w), 1);
                     });
  auto canopy_z = [=](double x, double y) {
    double s = std::hypot(x, y) / w, a = std::atan2(y, x);
    return w * (0.3 * (1 - s * s) + 0.1 * std::pow(s, 5) * std::cos(5 * a));
  };
  const double a = r, b = 0.8 * r, c = 0.6 * r;
  return {
      {"sphere", 2, 0, true, 45, [=](const Vec3& p) { return p.norm() - r; }, [](const Vec3& p) { return p; }},
      {"ellipsoid", 2, 0, true, 30,
       [=](const Vec3& p) { return std::pow(p.x() / a, 2) + std::pow(p.y() / b, 2) + std::pow(p.z() / c, 2) - 1; },
       [=](const Vec3& p) { return Vec3(p.x() / (a * a), p.y() / (b * b), p.z() / (c * c)); }},
      {"torus", 0, 0, true, 35,
       [=](const Vec3& p) { return std::hypot(std::hypot(p.x(), p.y()) - R, p.z()) - r; },
       [=](const Vec3& p) {
         Vec3 q(p.x(), p.y(), 0);
         return Vec3(p - R * q.normalized());
       }},
      {"cylinder", 0, 2, false, 45, [=](const Vec3& p) { return std::hypot(p.x(), p.y()) - r; },
       [](const Vec3& p) { return Vec3(p.x(), p.y(), 0); }},
      {"capped_cylinder", 2, 0, true, 30,
       [=](const Vec3& p) {
         const double rho = std::hypot(p.x(), p.y()), h = kOpt.height / 2;
         return std::min(std::abs(rho - r) + std::max(0.0, std::abs(p.z()) - h),
                         std::abs(std::abs(p.z()) - h) + std::max(0.0, rho - r));
       },
       [=](const Vec3& p) {  // a face centroid lies on a cap exactly, or strictly between them
         return std::abs(std::abs(p.z()) - kOpt.height / 2) < 1e-12 ? Vec3(0, 0, p.z()) : Vec3(p.x(), p.y(), 0);
       }},
      {"hyperbolic_paraboloid", 1, 1, false, 10, hp.first, hp.second},
      {"monkey_saddle", 1, 1, false, 4, ms.first, ms.second},
      {"roof", 1, 1, false, 15, roof.first, roof.second},
      {"schwarz_p", -4, 6, false, 15,
       [](const Vec3& p) { return std::cos(p.x()) + std::cos(p.y()) + std::cos(p.z()); },
       [](const Vec3& p) { return Vec3(std::sin(p.x()), std::sin(p.y()), std::sin(p.z())); }},
      {"canopy", 1, 1, false, 25, [=](const Vec3& p) { return p.z() - canopy_z(p.x(), p.y()); },
       [=](const Vec3& p) {
         const double e = 1e-6;
         return Vec3(-(canopy_z(p.x() + e, p.y()) - canopy_z(p.x() - e, p.y())) / (2 * e),
                     -(canopy_z(p.x(), p.y() + e) - canopy_z(p.x(), p.y() - e)) / (2 * e), 1);
       }},
      {"genus2", -2, 0, true, 15, nullptr, nullptr},
      // Creased shapes (default angle 60°, scale 1): right triangles on square grids.
      {"folded_plate", 1, 1, false, 30,
       [=](const Vec3& p) { return p.z() - (std::tan(pi / 6) * std::abs(p.x()) + 0.15 * p.y() * p.y() / w); },
       [=](const Vec3& p) { return Vec3(-std::tan(pi / 6) * (p.x() > 0 ? 1 : -1), -0.3 * p.y() / w, 1); }},
      {"box", 1, 1, false, 40,
       [=](const Vec3& p) {
         return std::min({std::abs(p.x()), std::abs(p.x() - 2 * w), std::abs(p.y()), std::abs(p.y() - w), std::abs(p.z())});
       },
       nullptr},
      {"cube", 2, 0, true, 40,
       [=](const Vec3& p) {
         return std::min({std::abs(p.x()), std::abs(p.x() - w), std::abs(p.y()), std::abs(p.y() - w), std::abs(p.z()),
                          std::abs(p.z() - w)});
       },
       nullptr},
      {"disk", 1, 1, false, 25, [](const Vec3& p) { return p.z(); }, [](const Vec3&) { return Vec3(0, 0, 1); }},
      {"plate", 1, 1, false, 30,
       [=](const Vec3& p) { return std::abs(p.z()) + std::max({0.0, std::abs(p.x()) - w, std::abs(p.y()) - w / 2}); },
       [](const Vec3&) { return Vec3(0, 0, 1); }},
      {"annulus", 0, 2, false, 25,
       [=](const Vec3& p) { return std::abs(p.z()) + std::max(0.0, 0.5 * r - 1e-9 - std::hypot(p.x(), p.y())); },
       [](const Vec3&) { return Vec3(0, 0, 1); }},
      {"dome", 1, 1, false, 25,  // default angle 60°: the rim at z = 0, the centre r cos 60° below
       [=](const Vec3& p) { return (p - Vec3(0, 0, -0.5 * r)).norm() - r; },
       [=](const Vec3& p) { return Vec3(p - Vec3(0, 0, -0.5 * r)); }},
      {"l_roof", 1, 1, false, 30,
       [=](const Vec3& p) {
         const double za = 0.5 * (w / 2 - std::abs(p.y() - w / 2)), zb = 0.5 * (w / 2 - std::abs(p.x() - w / 2));
         const double z = p.x() <= w && p.y() <= w ? std::max(za, zb) : p.x() <= w ? zb : za;
         return p.z() - z;
       },
       nullptr},
  };
}

}  // namespace

TEST(Generators, NamesMatchExpectations) {
  std::set<std::string> names;
  for (const auto& n : generator_names()) names.insert(n);
  std::set<std::string> expected;
  for (const auto& e : expectations()) expected.insert(e.name);
  EXPECT_EQ(names, expected);
  EXPECT_THROW(generate_shape("teapot"), InvalidInput);
  EXPECT_THROW(generate_shape("sphere", {.resolution = 0}), InvalidInput);
  EXPECT_THROW(generate_shape("sphere", {.radius = -1}), InvalidInput);
  EXPECT_THROW(generate_shape("torus", {.radius = 3, .major_radius = 2}), InvalidInput);
}

TEST(Generators, TopologyOrientationAndSurface) {
  for (const auto& e : expectations()) {
    SCOPED_TRACE(e.name);
    const TriMesh m = generate_shape(e.name, kOpt);
    ASSERT_GT(m.num_faces(), 100);
    TriTopology t;
    ASSERT_NO_THROW(t = build_topology(m));
    EXPECT_EQ(euler_characteristic(m, t), e.chi);
    EXPECT_EQ(static_cast<int>(t.boundary_loops.size()), e.loops);
    int components = 0;
    face_components(m, t, &components);
    EXPECT_EQ(components, 1);
    // Every vertex used, none duplicated (seams welded).
    std::vector<int> used(m.num_vertices(), 0);
    for (const auto& f : m.F)
      for (int v : f) used[v] = 1;
    EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0);
    const double diag = bbox_diagonal(m.V);
    std::set<std::array<long long, 3>> keys;
    for (const auto& p : m.V)
      keys.insert({std::llround(p.x() / diag * 1e7), std::llround(p.y() / diag * 1e7), std::llround(p.z() / diag * 1e7)});
    EXPECT_EQ(static_cast<int>(keys.size()), m.num_vertices());
    if (e.closed) { EXPECT_GT(signed_volume(m), 0); }
    EXPECT_GT(min_angle_deg(m), e.min_angle);
    if (e.residual) {
      double worst = 0;
      for (const auto& p : m.V) worst = std::max(worst, std::abs(e.residual(p)));
      EXPECT_LT(worst, 1e-9);
    }
    if (e.normal) {
      int wrong = 0;
      for (int f = 0; f < m.num_faces(); ++f) {
        Vec3 c = (m.V[m.F[f][0]] + m.V[m.F[f][1]] + m.V[m.F[f][2]]) / 3;
        if (face_normal(m, f).dot(e.normal(c).normalized()) < 0.5) ++wrong;
      }
      EXPECT_EQ(wrong, 0);
    }
  }
}

TEST(Generators, SchwarzPInsideCellAndSymmetric) {
  const TriMesh m = make_schwarz_p(24);
  const double pi = std::numbers::pi;
  for (const auto& p : m.V) EXPECT_LE(p.cwiseAbs().maxCoeff(), pi + 1e-12);
  // Six boundary loops, each on one face of the cube |x_i| = π.
  const auto t = build_topology(m);
  for (const auto& loop : t.boundary_loops) {
    int axis = -1;
    for (int c = 0; c < 3; ++c)
      if (std::abs(std::abs(m.V[tail_vertex(m, loop[0])][c]) - pi) < 1e-12) axis = c;
    ASSERT_GE(axis, 0);
    for (int h : loop) EXPECT_NEAR(std::abs(m.V[tail_vertex(m, h)][axis]), pi, 1e-12);
  }
}

TEST(Generators, SphereResolutionMapping) {
  for (int res : {4, 16, 40}) {
    const int k = std::max(1, res / 4);
    const TriMesh m = make_sphere(2.0, res);
    EXPECT_EQ(m.num_faces(), 20 * k * k);
    EXPECT_EQ(m.num_vertices(), 10 * k * k + 2);
  }
}

TEST(Generators, ValenceMostlySixOnGrids) {
  for (const char* name : {"torus", "hyperbolic_paraboloid", "sphere", "canopy"}) {
    SCOPED_TRACE(name);
    const TriMesh m = generate_shape(name, {.resolution = 40});
    const auto t = build_topology(m);
    int interior = 0, six = 0;
    for (int v = 0; v < m.num_vertices(); ++v) {
      if (t.is_boundary_vertex[v]) continue;
      ++interior;
      six += outgoing_halfedges(m, t, v).size() == 6;
    }
    EXPECT_GT(six, 0.8 * interior);
  }
}
