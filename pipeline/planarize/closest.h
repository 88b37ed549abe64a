// Closest points on the input surface and on its boundary polyline for planarization (stage 8,
// docs/planarization.md); the CGAL AABB trees live only in closest.cpp.
#pragma once
#include <array>
#include <memory>
#include <vector>

#include "core/mesh.h"

namespace dupin::planarize_detail {

//! Per-query warm start: the previous answer of the same vertex. CGAL uses it as an initial
//! distance bound, which prunes almost the whole tree when the vertex moved a little.
struct ClosestHint {
  Vec3 point = Vec3::Zero();
  int primitive = -1;  //!< triangle (or boundary segment) index, -1: no hint yet
};

class SurfaceProjector {
 public:
  //! Builds an AABB tree over the non-degenerate triangles of `reference` and one over its
  //! boundary edges (half-edges without twin) and `feature_edges` (vertex pairs of `reference`):
  //! the polylines that boundary and feature vertices stay on. Throws InvalidInput if no
  //! triangle is usable.
  explicit SurfaceProjector(const TriMesh& reference, const std::vector<std::array<int, 2>>& feature_edges = {});
  ~SurfaceProjector();
  SurfaceProjector(const SurfaceProjector&) = delete;
  SurfaceProjector& operator=(const SurfaceProjector&) = delete;

  bool has_boundary() const;
  //! Closest point on the surface. With `exact` false and a hint, a local walk over neighbouring
  //! triangles from the hint's triangle (fast, exact unless p jumped far); else the AABB tree.
  Vec3 closest_on_surface(const Vec3& p, ClosestHint& hint, bool exact = false) const;
  //! Closest point on the boundary and feature polylines; with a hint on a feature curve, on
  //! that curve (walking along it up to where it meets another line or turns). Requires
  //! has_boundary().
  Vec3 closest_on_boundary(const Vec3& p, ClosestHint& hint) const;
  //! Largest distance of `points` from the surface, exact; `hints` (one per point) make it cheap:
  //! each hint's point bounds its point's distance from above, and only the points whose bound
  //! exceeds the largest exact distance found so far ask the tree (their hints move to the
  //! answer; a missing hint is filled from the tree).
  double max_distance_to_surface(const std::vector<Vec3>& points, std::vector<ClosestHint>& hints) const;
  //! Unit normal of the triangle a surface hint points at (its tangent plane there).
  Vec3 surface_normal(const ClosestHint& hint) const;
  //! Unit direction of the boundary segment a boundary hint points at.
  Vec3 boundary_direction(const ClosestHint& hint) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dupin::planarize_detail
