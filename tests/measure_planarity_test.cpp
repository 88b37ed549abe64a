// Measures: paper planarity on hand-computed faces, structure counts on a hand-built hex patch.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <numbers>

#include "core/mesh.h"
#include "generate/generators.h"
#include "measure/measure.h"

using namespace dupin;

namespace {

PolyMesh one_face(std::vector<Vec3> V) {
  PolyMesh m;
  m.V = std::move(V);
  m.F.emplace_back();
  for (int i = 0; i < m.num_vertices(); ++i) m.F[0].push_back(i);
  return m;
}

std::vector<Vec3> regular_hexagon(const Eigen::Matrix3d& R, const Vec3& t) {
  std::vector<Vec3> V;
  for (int k = 0; k < 6; ++k) {
    const double a = k * std::numbers::pi / 3;
    V.push_back(R * Vec3(std::cos(a), std::sin(a), 0) + t);
  }
  return V;
}

// Seven pointy-top unit hexagons (a centre and its ring), welded by position.
PolyMesh hex_flower() {
  PolyMesh m;
  std::map<std::pair<long, long>, int> id;
  auto vertex = [&](const Vec2& p) {
    auto key = std::make_pair(std::lround(p.x() * 1e6), std::lround(p.y() * 1e6));
    auto [it, inserted] = id.emplace(key, m.num_vertices());
    if (inserted) m.V.emplace_back(p.x(), p.y(), 0);
    return it->second;
  };
  std::vector<Vec2> centers = {Vec2(0, 0)};
  for (int k = 0; k < 6; ++k)
    centers.push_back(std::sqrt(3.0) * Vec2(std::cos(k * std::numbers::pi / 3), std::sin(k * std::numbers::pi / 3)));
  for (const auto& c : centers) {
    std::vector<int> f;
    for (int k = 0; k < 6; ++k) {
      const double a = std::numbers::pi / 6 + k * std::numbers::pi / 3;
      f.push_back(vertex(c + Vec2(std::cos(a), std::sin(a))));
    }
    m.F.push_back(f);
  }
  return m;
}

}  // namespace

TEST(Planarity, PlanarRegularHexagonIsZero) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const auto m = one_face(regular_hexagon(R, Vec3(5, -2, 1)));
  const auto p = measure_face_planarity(m, 0);
  EXPECT_NEAR(p.mean_percent, 0, 1e-12);
  EXPECT_NEAR(p.rms_percent, 0, 1e-12);
  EXPECT_NEAR(p.max_percent, 0, 1e-12);
  EXPECT_NEAR(p.plane_distance, 0, 1e-12);
}

TEST(Planarity, TrianglesAreZero) {
  const auto m = one_face({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 1)});
  EXPECT_EQ(measure_face_planarity(m, 0).mean_percent, 0);
}

// Unit square with vertex (1,1) lifted by z: diagonals a + s·u, u = (1,1,z) from (0,0,0), and
// b + t·w, w = (−1,1,0) from b = (1,0,0). u × w = (−z, −z, 2), (b − a)·(u × w) = −z, so the
// distance is z / √(2z² + 4); diagonal lengths √(2 + z²) and √2. All four runs of the quad use
// the same two diagonals, so mean = RMS = max = 100 · (z / √(2z² + 4)) / ((√(2 + z²) + √2) / 2).
TEST(Planarity, LiftedCornerQuadClosedForm) {
  for (double z : {0.01, 0.1, 0.5}) {
    const auto m = one_face({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, z), Vec3(0, 1, 0)});
    const auto p = measure_face_planarity(m, 0);
    const double expected = 100 * (z / std::sqrt(2 * z * z + 4)) / ((std::sqrt(2 + z * z) + std::sqrt(2.0)) / 2);
    EXPECT_NEAR(p.mean_percent, expected, 1e-12);
    EXPECT_NEAR(p.rms_percent, expected, 1e-12);
    EXPECT_NEAR(p.max_percent, expected, 1e-12);
  }
  // z = 0.1 worked by hand: 0.1/√4.02 = 0.0498755; (1.4177447 + 1.4142136)/2 = 1.4159792.
  const auto m = one_face({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0.1), Vec3(0, 1, 0)});
  EXPECT_NEAR(measure_face_planarity(m, 0).mean_percent, 3.52234, 1e-4);
}

// Symmetric twist: corners at heights +h, −h, +h, −h. The diagonals lie in the planes z = ±h and
// cross in projection, so their distance is 2h; both have length √2: planarity = 100·√2·h. The
// covariance is diag(1, 1, 4h²)/4-ish with no coupling, so the best-fit plane is z = 0, every
// vertex is h away, and every edge is √(1 + 4h²) long.
TEST(Planarity, SymmetricTwistedQuadClosedForm) {
  const double h = 0.05;
  const auto m = one_face({Vec3(0, 0, h), Vec3(1, 0, -h), Vec3(1, 1, h), Vec3(0, 1, -h)});
  const auto p = measure_face_planarity(m, 0);
  EXPECT_NEAR(p.mean_percent, 100 * std::sqrt(2.0) * h, 1e-12);
  EXPECT_NEAR(p.plane_distance, h / std::sqrt(1 + 4 * h * h), 1e-12);
}

// A concave hexagon whose run (0,0) (2,0) (3,1) (5,1) turns left then right: its diagonals
// (3,1) and (3,1) are parallel. Planar, it scores 0 on every run (the parallel-line fallback gave
// the in-plane offset, 20 %). Lifting a vertex by ε keeps the score proportional to ε, where the
// unguarded line distance divides by sin θ of the diagonals and blows up as they align.
TEST(Planarity, NearlyParallelDiagonalsAreNotAmplified) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.4, Vec3(3, -1, 2).normalized()).toRotationMatrix();
  std::vector<Vec3> V = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(3, 1, 0), Vec3(5, 1, 0), Vec3(5, 3, 0), Vec3(0, 3, 0)};
  for (auto& v : V) v = R * v;
  EXPECT_NEAR(measure_face_planarity(one_face(V), 0).max_percent, 0, 1e-12);
  for (double tilt : {1e-2, 1e-3, 1e-4}) {  // diagonals nearly parallel, not exactly
    for (double eps : {1e-4, 1e-3}) {
      auto W = V;
      W[3] = R * Vec3(5, 1 + tilt, eps);  // (5,1) nudged in plane (tilt) and out of it (ε)
      const auto p = measure_face_planarity(one_face(W), 0);
      // ε out of plane on runs with diagonals ~3 long: a well-conditioned run would score
      // about 100·ε/3; the guard allows at most 1/sin 15° ≈ 4 times more, never 1/sin θ.
      EXPECT_LT(p.max_percent, 4 * 100 * eps * 1.1) << "tilt " << tilt << " eps " << eps;
      EXPECT_GT(p.max_percent, 0);
      EXPECT_LT(p.plane_distance, eps);
    }
  }
}

// A hexagon with runs of different planarity: mean, RMS and max differ and are consistent.
TEST(Planarity, RunsAggregate) {
  auto V = regular_hexagon(Eigen::Matrix3d::Identity(), Vec3::Zero());
  V[0].z() = 0.2;
  const auto p = measure_face_planarity(one_face(V), 0);
  EXPECT_GT(p.max_percent, p.rms_percent);
  EXPECT_GT(p.rms_percent, p.mean_percent);
  EXPECT_GT(p.mean_percent, 0);
  // Runs not containing vertex 0 (there are 6 − 4 = 2 of them) are planar.
  const int n = 6;
  int zero = 0;
  PolyMesh m = one_face(V);
  for (int i = 0; i < n; ++i) {
    bool has0 = false;
    for (int k = 0; k < 4; ++k) has0 |= (i + k) % n == 0;
    zero += !has0;
  }
  EXPECT_EQ(zero, 2);
  EXPECT_LE(p.mean_percent * n / (n - zero), p.max_percent + 1e-12);
}

TEST(Structure, HexFlower) {
  const PolyMesh m = hex_flower();
  ASSERT_EQ(m.num_vertices(), 24);
  const auto s = measure_structure(m);
  EXPECT_TRUE(s.manifold);
  EXPECT_EQ(s.num_faces, 7);
  EXPECT_EQ(s.num_vertices, 24);
  EXPECT_EQ(s.faces_by_degree, (std::map<int, int>{{6, 7}}));
  EXPECT_EQ(s.interior_vertices_by_degree, (std::map<int, int>{{3, 6}}));
  EXPECT_EQ(s.num_non_hex, 0);
  EXPECT_EQ(s.num_interior_faces, 1);  // the centre: each of the ring has two boundary edges
  EXPECT_EQ(s.num_interior_non_hex, 0);
  // The ring's faces have boundary edges: boundary cells, whatever their shape.
  EXPECT_EQ(s.count(FaceType::HexConvex), 1);
  EXPECT_EQ(s.count(FaceType::BoundaryCell), 6);
  std::vector<FaceType> types;
  measure_structure(m, &types);
  EXPECT_EQ(types, classify_faces(m));
  EXPECT_EQ(types[0], FaceType::HexConvex);
  EXPECT_EQ(s.euler_characteristic, 24 - 30 + 7);
  EXPECT_EQ(s.boundary_loops, 1);
}

TEST(Structure, MixedDegreesAndFlip) {
  PolyMesh m = hex_flower();
  // Split the central hexagon into a quad and a quad along its long diagonal 0–3.
  std::vector<int> c = m.F[0];
  m.F[0] = {c[0], c[1], c[2], c[3]};
  m.F.push_back({c[3], c[4], c[5], c[0]});
  auto s = measure_structure(m);
  EXPECT_TRUE(s.manifold);
  EXPECT_EQ(s.faces_by_degree, (std::map<int, int>{{4, 2}, {6, 6}}));
  EXPECT_EQ(s.num_non_hex, 2);
  EXPECT_EQ(s.num_interior_faces, 2);  // the two halves of the centre
  EXPECT_EQ(s.num_interior_non_hex, 2);
  EXPECT_EQ(s.euler_characteristic, 1);
  EXPECT_EQ(s.interior_vertices_by_degree, (std::map<int, int>{{3, 4}, {4, 2}}));
  // Flipping one outer hexagon makes its shared edges run the same way twice.
  std::reverse(m.F[1].begin(), m.F[1].end());
  EXPECT_FALSE(measure_structure(m).manifold);
}

TEST(Structure, HexagonShapes) {
  auto shape = [](std::vector<Vec2> q) {
    std::vector<Vec3> V;
    for (const auto& p : q) V.emplace_back(p.x(), p.y(), 0.01 * p.x() * p.y());  // slightly bent
    return classify_hex_shape(one_face(V), 0);
  };
  EXPECT_EQ(shape({{0, 0}, {2, 0}, {3, 1}, {2, 2}, {0, 2}, {-1, 1}}), HexShape::Convex);
  EXPECT_EQ(shape({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {1, 1}, {0, 1}}), HexShape::Rectangular);
  EXPECT_EQ(shape({{0, 0}, {2, 0}, {3, 1}, {2, 2}, {1, 1}, {0, 2}}), HexShape::Concave);
  // A brick whose straight angles bend a little past 180° (5°) is still a brick; at 15° reflex
  // it is concave.
  for (double deg : {5.0, 15.0}) {
    const double h = std::tan(0.5 * deg * M_PI / 180.0);  // middle angles become 180° + deg
    auto bent = shape({{0, 0}, {1, h}, {2, 0}, {2, 1}, {1, 1 - h}, {0, 1}});
    EXPECT_EQ(bent, deg < 10 ? HexShape::Rectangular : HexShape::Concave) << deg;
  }
}

TEST(Structure, ClosedTriangleMeshEuler) {
  const TriMesh t = make_torus(3, 1, 24, 10);
  PolyMesh m;
  m.V = t.V;
  for (const auto& f : t.F) m.F.push_back({f[0], f[1], f[2]});
  const auto s = measure_structure(m);
  EXPECT_TRUE(s.manifold);
  EXPECT_EQ(s.euler_characteristic, 0);
  EXPECT_EQ(s.boundary_loops, 0);
  EXPECT_EQ(s.interior_vertices_by_degree, (std::map<int, int>{{6, t.num_vertices()}}));
}

TEST(MeasureAll, SummarisesTheFaces) {
  const TriMesh ref = make_hyperbolic_paraboloid(1, 12);
  PolyMesh m = hex_flower();
  for (auto& p : m.V) p = Vec3(p.x() / 4, p.y() / 4, p.x() * p.y() / 16);
  const auto s = measure_all(ref, m);
  EXPECT_EQ(s.structure.faces_by_degree.at(6), 7);
  EXPECT_EQ(s.structure.boundary_loops, 1);
  EXPECT_EQ(s.face_planarity.size(), 7u);
  EXPECT_GT(s.planarity_max, 0);  // the lifted flower is not planar
  EXPECT_GE(s.planarity_max, s.planarity_mean);
  EXPECT_GT(s.distance.max, 0);
  EXPECT_EQ(s.distance.face_max.size(), 7u);
}

// The summary does not depend on whether the distance is sampled: the same sum over faces in
// face order, divided once (the driver used to re-add p / n by hand without the distance).
TEST(MeasureAll, SummaryIsTheSameWithoutDistance) {
  const TriMesh ref = make_hyperbolic_paraboloid(1, 12);
  PolyMesh m = hex_flower();
  for (size_t i = 0; i < m.V.size(); ++i) {
    const Vec3 p = m.V[i];
    m.V[i] = Vec3(p.x() / 4, p.y() / 4, p.x() * p.y() / 16 + 0.013 * std::sin(double(i)));
  }
  const auto with = measure_all(ref, m);
  const auto without = measure_all(ref, m, {.distance = false});
  double sum = 0;
  for (const auto& p : with.face_planarity) sum += p.mean_percent;
  EXPECT_EQ(with.planarity_mean, sum / double(with.face_planarity.size()));
  EXPECT_EQ(without.planarity_mean, with.planarity_mean);
  EXPECT_EQ(without.planarity_max, with.planarity_max);
  EXPECT_EQ(without.fraction_planar, with.fraction_planar);
  EXPECT_EQ(without.plane_distance_max, with.plane_distance_max);
  EXPECT_EQ(without.structure.num_faces, with.structure.num_faces);
  EXPECT_GT(with.distance.max, 0);
  EXPECT_EQ(without.distance.max, 0);
  EXPECT_TRUE(without.distance.face_max.empty());
}
