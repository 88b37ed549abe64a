// Polygon meshes with known fabrication answers, built face by face: a flat regular hexagon grid
// (in a tilted plane) and a cylinder of rectangular panels in rings of different heights.
#pragma once
#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <numbers>
#include <vector>

#include "core/mesh.h"

namespace dupin::test {

//! Regular hexagons of side `side` (corners counter-clockwise about +z, then rotated and moved)
//! with axial coordinates |q|, |r|, |q + r| ≤ rings: 1 + 3 rings (rings + 1) faces, shared
//! corners welded.
inline PolyMesh hexagon_grid(double side, int rings, const Eigen::Matrix3d& rotation, const Vec3& shift) {
  PolyMesh m;
  std::map<std::pair<long long, long long>, int> index;
  auto vertex = [&](double x, double y) {
    const std::pair<long long, long long> key{std::llround(x * 1e6 / side), std::llround(y * 1e6 / side)};
    auto [it, added] = index.try_emplace(key, m.num_vertices());
    if (added) m.V.push_back(rotation * Vec3(x, y, 0) + shift);
    return it->second;
  };
  for (int q = -rings; q <= rings; ++q)
    for (int r = -rings; r <= rings; ++r) {
      if (std::abs(q + r) > rings) continue;
      const double cx = 1.5 * side * q, cy = std::sqrt(3.0) * side * (r + 0.5 * q);
      std::vector<int> f;
      for (int k = 0; k < 6; ++k) {
        const double a = k * std::numbers::pi / 3;
        f.push_back(vertex(cx + side * std::cos(a), cy + side * std::sin(a)));
      }
      m.F.push_back(f);
    }
  return m;
}

//! Open cylinder of radius `radius` about z: `around` rectangles per ring, ring k between
//! z_k and z_{k+1} (`z` increasing), outward normals.
inline PolyMesh cylinder_rings(double radius, int around, const std::vector<double>& z) {
  PolyMesh m;
  for (double h : z)
    for (int i = 0; i < around; ++i) {
      const double a = 2 * std::numbers::pi * i / around;
      m.V.emplace_back(radius * std::cos(a), radius * std::sin(a), h);
    }
  auto id = [&](int i, int k) { return k * around + (i % around); };
  for (int k = 0; k + 1 < int(z.size()); ++k)
    for (int i = 0; i < around; ++i) m.F.push_back({id(i, k), id(i + 1, k), id(i + 1, k + 1), id(i, k + 1)});
  return m;
}

}  // namespace dupin::test
