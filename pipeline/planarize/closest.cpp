// CGAL AABB trees for the closeness and boundary terms of planarization (stage 8, design notes
// "Planarization"). Simple_cartesian<double> is enough: only distances are computed, no predicates
// whose sign matters.
#include "planarize/closest.h"

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <map>
#include <vector>

#include "core/errors.h"

namespace dupin::planarize_detail {
namespace {
using K = CGAL::Simple_cartesian<double>;
using Point = K::Point_3;
using Triangle = K::Triangle_3;
using Segment = K::Segment_3;
using TriIt = std::vector<Triangle>::const_iterator;
using SegIt = std::vector<Segment>::const_iterator;
using TriTree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_triangle_primitive<K, TriIt>>>;
using SegTree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_segment_primitive<K, SegIt>>>;

Point to_point(const Vec3& v) { return Point(v.x(), v.y(), v.z()); }
Vec3 to_vec(const Point& p) { return Vec3(p.x(), p.y(), p.z()); }
}  // namespace

struct SurfaceProjector::Impl {
  std::vector<Triangle> triangles;
  std::vector<Segment> segments;
  TriTree tri_tree;
  SegTree seg_tree;
};

SurfaceProjector::SurfaceProjector(const TriMesh& m) : impl_(std::make_unique<Impl>()) {
  auto& I = *impl_;
  I.triangles.reserve(m.F.size());
  for (int f = 0; f < m.num_faces(); ++f) {
    const auto& t = m.F[f];
    for (int i = 0; i < 3; ++i)
      if (t[i] < 0 || t[i] >= m.num_vertices())
        throw InvalidInput("planarize: reference face " + std::to_string(f) +
                               " has a vertex index out of range",
                           "reference.faces[" + std::to_string(f) + "]");
    // Degenerate triangles break CGAL's projection and carry no surface anyway.
    if (face_area(m, f) <= 0) continue;
    I.triangles.emplace_back(to_point(m.V[t[0]]), to_point(m.V[t[1]]), to_point(m.V[t[2]]));
  }
  if (I.triangles.empty())
    throw InvalidInput("planarize: the reference surface has no non-degenerate triangle", "reference");
  I.tri_tree.rebuild(I.triangles.cbegin(), I.triangles.cend());
  I.tri_tree.accelerate_distance_queries();

  // Boundary = undirected edges used by one triangle. Counting directed edges keeps this
  // independent of build_topology's manifold checks (a slightly non-manifold reference still
  // has a meaningful boundary polyline).
  std::map<std::pair<int, int>, int> count;
  for (const auto& t : m.F)
    for (int i = 0; i < 3; ++i) {
      int a = t[i], b = t[(i + 1) % 3];
      ++count[{std::min(a, b), std::max(a, b)}];
    }
  for (const auto& [e, c] : count)
    if (c == 1 && (m.V[e.first] - m.V[e.second]).squaredNorm() > 0)
      I.segments.emplace_back(to_point(m.V[e.first]), to_point(m.V[e.second]));
  if (!I.segments.empty()) {
    I.seg_tree.rebuild(I.segments.cbegin(), I.segments.cend());
    I.seg_tree.accelerate_distance_queries();
  }
}

SurfaceProjector::~SurfaceProjector() = default;

bool SurfaceProjector::has_boundary() const { return !impl_->segments.empty(); }

Vec3 SurfaceProjector::closest_on_surface(const Vec3& p, ClosestHint& hint) const {
  const auto& I = *impl_;
  TriTree::Point_and_primitive_id r;
  if (hint.primitive >= 0)
    r = I.tri_tree.closest_point_and_primitive(
        to_point(p), {to_point(hint.point), I.triangles.cbegin() + hint.primitive});
  else
    r = I.tri_tree.closest_point_and_primitive(to_point(p));
  hint.point = to_vec(r.first);
  hint.primitive = int(r.second - I.triangles.cbegin());
  return hint.point;
}

Vec3 SurfaceProjector::closest_on_boundary(const Vec3& p, ClosestHint& hint) const {
  const auto& I = *impl_;
  SegTree::Point_and_primitive_id r;
  if (hint.primitive >= 0)
    r = I.seg_tree.closest_point_and_primitive(
        to_point(p), {to_point(hint.point), I.segments.cbegin() + hint.primitive});
  else
    r = I.seg_tree.closest_point_and_primitive(to_point(p));
  hint.point = to_vec(r.first);
  hint.primitive = int(r.second - I.segments.cbegin());
  return hint.point;
}

}  // namespace dupin::planarize_detail
