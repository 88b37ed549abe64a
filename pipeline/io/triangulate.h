// Stage 0 helper: triangulation of one polygon (quad, n-gon, possibly concave or slightly
// non-planar) by ear clipping in its best-fit plane; used by validation and the Draco/STL writers.
#pragma once
#include <array>
#include <vector>

#include "core/mesh.h"

namespace dupin {

//! Triangulates the polygon `poly` (vertex indices into V, in order, n >= 3) and appends
//! n - 2 triangles to `out`, each oriented like the polygon (Newell normal). Ears are clipped in
//! the plane of the Newell normal; among the valid ears the one with the best shape is taken
//! (for n <= 64), so concave hexagons and T-junction vertices never yield overlapping or
//! zero-area triangles. Self-intersecting polygons still give n - 2 triangles (forced ears).
//! Polygons with more corners than this are fanned (ear clipping is quadratic or worse);
//! validation accepts them only when convex (polygon_is_convex).
constexpr int kMaxEarClipCorners = 1000;

void triangulate_polygon(const std::vector<Vec3>& V, const int* poly, int n,
                         std::vector<std::array<int, 3>>& out);

//! True when every corner turns the same way (or is straight) about the Newell normal.
bool polygon_is_convex(const std::vector<Vec3>& V, const int* poly, int n);

}  // namespace dupin
