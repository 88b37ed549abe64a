// Test helper for the direction controls (guide curves, orientation): how far a result's hexagon
// rows are from a wanted direction in a plane. A row of cells runs along the lattice a-axis, so
// the hexagon's edges lie at 30°, 90° and 150° to it
// (docs/guidance.md "Direction: guide curves and orientation").
#pragma once
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include "core/mesh.h"

namespace dupin::testing {

struct RowError {
  double worst = 0;  //!< degrees: the largest mean edge-angle error of a counted hexagon
  int counted = 0;   //!< hexagons `select` accepted
};

//! Over the hexagons of `out` that `select(face, centre)` accepts: each edge's angle (degrees,
//! modulo 60°) against row + 30° in the plane of unit normal `n`, where `row` (projected into
//! that plane) is the wanted row direction; a hexagon's error is the mean over its six edges.
inline RowError row_error(const PolyMesh& out, const Vec3& n, const Vec3& row,
                          const std::function<bool(const std::vector<int>&, const Vec3&)>& select) {
  constexpr double kDeg = std::numbers::pi / 180;
  const Vec3 u = (row - row.dot(n) * n).normalized(), v = n.cross(u);
  RowError r;
  for (const auto& f : out.F) {
    if (f.size() != 6) continue;
    Vec3 c = Vec3::Zero();
    for (int k : f) c += out.V[k] / 6;
    if (!select(f, c)) continue;
    double sum = 0;
    for (size_t i = 0; i < 6; ++i) {
      const Vec3 e = out.V[f[(i + 1) % 6]] - out.V[f[i]];
      const double a = std::fmod(std::atan2(e.dot(v), e.dot(u)) / kDeg - 30 + 720, 60.0);
      sum += std::min(a, 60 - a);
    }
    r.worst = std::max(r.worst, sum / 6);
    ++r.counted;
  }
  return r;
}

}  // namespace dupin::testing
