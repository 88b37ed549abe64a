// Shared helpers for the io_* tests: small inline meshes and order-independent mesh comparison.
#pragma once
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/mesh.h"
#include "io/validate.h"

namespace dupin::test {

//! Planar-ish mixed mesh: 2 quads, 2 triangles, a concave hexagon (separate component) and a
//! pentagon; coordinates with long decimal expansions so round trips must keep full precision.
inline PolyMesh mixed_mesh() {
  PolyMesh m;
  const double a = 1.0 / 3.0, b = std::sqrt(2.0) / 7.0;
  m.V = {Vec3(0, 0, 0), Vec3(1 + a, 0, b), Vec3(2, 0, 0),  Vec3(0, 1, a),     Vec3(1, 1 + b, 0),
         Vec3(2, 1, b), Vec3(0, 2, 0),     Vec3(1, 2, a),  Vec3(2 + b, 2, 0),
         // concave "arrow" hexagon at z = 5
         Vec3(10, 0, 5), Vec3(12, 0, 5), Vec3(12, 2, 5), Vec3(11, 1 - a, 5), Vec3(10, 2, 5),
         Vec3(9.5, 1, 5),
         // pentagon
         Vec3(20, 0, -1e-3), Vec3(21, 0, 0), Vec3(21.5, 1, 0), Vec3(20.5, 1.7, 0), Vec3(19.6, 1, 0)};
  m.F = {{0, 1, 4, 3}, {1, 2, 5, 4}, {3, 4, 7}, {3, 7, 6}, {4, 5, 8, 7},
         {9, 10, 11, 12, 13, 14}, {15, 16, 17, 18, 19}};
  return m;
}

//! Same positions and faces, exactly, in the same order.
inline void expect_identical(const PolyMesh& a, const PolyMesh& b) {
  ASSERT_EQ(a.num_vertices(), b.num_vertices());
  ASSERT_EQ(a.num_faces(), b.num_faces());
  for (int v = 0; v < a.num_vertices(); ++v) EXPECT_EQ(a.V[v], b.V[v]) << "vertex " << v;
  for (int f = 0; f < a.num_faces(); ++f) EXPECT_EQ(a.F[f], b.F[f]) << "face " << f;
}

//! Maps every vertex of `got` onto the nearest vertex of `want` (brute force, small meshes) and
//! requires distance <= tol; returns the map and the max distance seen.
inline std::vector<int> match_vertices(const std::vector<Vec3>& got, const std::vector<Vec3>& want,
                                       double tol, double* max_err = nullptr) {
  std::vector<int> map(got.size(), -1);
  double worst = 0;
  for (size_t i = 0; i < got.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < want.size(); ++j) {
      double d = (got[i] - want[j]).norm();
      if (d < best) best = d, map[i] = static_cast<int>(j);
    }
    worst = std::max(worst, best);
    EXPECT_LE(best, tol) << "vertex " << i;
  }
  if (max_err) *max_err = worst;
  return map;
}

//! Faces as cyclic sequences, rotated to start at their smallest index, sorted: compares meshes
//! up to vertex renumbering (via map) and face order, keeping orientation.
inline std::vector<std::vector<int>> canonical_faces(const std::vector<std::vector<int>>& F,
                                                     const std::vector<int>& map = {}) {
  std::vector<std::vector<int>> out;
  for (auto f : F) {
    if (!map.empty())
      for (int& i : f) i = map[i];
    std::rotate(f.begin(), std::min_element(f.begin(), f.end()), f.end());
    out.push_back(f);
  }
  std::sort(out.begin(), out.end());
  return out;
}

inline std::vector<std::vector<int>> canonical_faces(const std::vector<std::array<int, 3>>& F,
                                                     const std::vector<int>& map = {}) {
  std::vector<std::vector<int>> g;
  for (const auto& f : F) g.push_back({f[0], f[1], f[2]});
  return canonical_faces(g, map);
}

//! Runs f and returns the dupin::Error it throws as type E; fails the test if it throws
//! nothing or another type.
template <class E, class Fn>
E expect_error(Fn&& fn) {
  try {
    fn();
  } catch (const E& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
    throw;
  }
  ADD_FAILURE() << "no exception thrown";
  throw std::runtime_error("no exception");
}

inline bool contains(const std::string& s, const std::string& sub) { return s.find(sub) != std::string::npos; }

//! The repair of `kind` in a validation report, or null.
inline const Repair* find_repair(const ValidationReport& r, const std::string& kind) {
  for (const auto& x : r.repairs)
    if (x.kind == kind) return &x;
  return nullptr;
}

}  // namespace dupin::test
