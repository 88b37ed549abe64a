// CGAL AABB trees for the closeness and boundary terms of planarization (stage 8, docs/planarization.md
// ). Simple_cartesian<double> is enough: only distances are computed, no predicates
// whose sign matters.
#include "core/geometry.h"
#include "planarize/closest.h"

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <vector>

#include "core/errors.h"

namespace dupin::planarize_detail {
namespace {
// A polyline turning by more than this at a vertex has a corner there (the features stage's
// corner angle).
constexpr double kMaxTurnDegrees = 30;

using K = CGAL::Simple_cartesian<double>;
using Point = K::Point_3;
using Triangle = K::Triangle_3;
using Segment = K::Segment_3;

Point to_point(const Vec3& v) { return Point(v.x(), v.y(), v.z()); }
Vec3 to_vec(const Point& p) { return Vec3(p.x(), p.y(), p.z()); }

//! Geometric primitives (triangles or segments) and the AABB tree over them, queried with a
//! per-vertex hint. AabbPrimitive: CGAL's primitive template for Primitive.
template <class Primitive, template <class, class, class...> class AabbPrimitive>
struct ClosestTree {
  using It = typename std::vector<Primitive>::const_iterator;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, AabbPrimitive<K, It>>>;
  std::vector<Primitive> primitives;
  Tree tree;

  void build() {
    tree.rebuild(primitives.cbegin(), primitives.cend());
    tree.accelerate_distance_queries();
  }
  //! The hint's point bounds the search from above, so a vertex that moved a little prunes
  //! almost the whole tree.
  Vec3 closest(const Vec3& p, ClosestHint& hint) const {
    typename Tree::Point_and_primitive_id r;
    if (hint.primitive >= 0)
      r = tree.closest_point_and_primitive(to_point(p),
                                           {to_point(hint.point), primitives.cbegin() + hint.primitive});
    else
      r = tree.closest_point_and_primitive(to_point(p));
    hint.point = to_vec(r.first);
    hint.primitive = int(r.second - primitives.cbegin());
    return hint.point;
  }
};

}  // namespace

struct SurfaceProjector::Impl {
  std::vector<std::array<Vec3, 3>> corners;       // per usable triangle
  //! Per usable triangle its plane (unit normal, offset) and a slack for the normal's rounding:
  //! no point of the triangle is nearer to p than |normal·p − offset| − slack.
  struct Plane {
    Vec3 normal;
    double offset, slack;
  };
  std::vector<Plane> planes;
  std::vector<int> ring_begin, ring;              // CSR: triangles sharing a vertex with each one
  ClosestTree<Triangle, CGAL::AABB_triangle_primitive> triangles;
  ClosestTree<Segment, CGAL::AABB_segment_primitive> segments;
  //! Per feature segment, the segment continuing it across each end: -1 where the curve ends,
  //! meets another line (a crease reaching the boundary) or turns by more than kMaxTurnDegrees.
  std::vector<std::array<int, 2>> continues;
  int boundary_segments = 0;  //!< segments [0, this) are the boundary's, the rest feature curves'

  void link_segments(const std::vector<Vec3>& points, const std::vector<std::array<int, 2>>& ends);
  Vec3 walk_segments(const Vec3& p, ClosestHint& hint) const;
};

void SurfaceProjector::Impl::link_segments(const std::vector<Vec3>& points, const std::vector<std::array<int, 2>>& ends) {
  const double cos_max_turn = std::cos(kMaxTurnDegrees * std::numbers::pi / 180.0);
  std::map<int, std::vector<int>> at;  // polyline vertex → segments ending there
  for (int i = 0; i < int(ends.size()); ++i)
    for (int v : ends[i]) at[v].push_back(i);
  std::vector<std::array<int, 2>> next(ends.size(), {-1, -1});  // across each end, where the line goes on
  for (int i = 0; i < int(ends.size()); ++i)
    for (int k = 0; k < 2; ++k)
      if (const auto& s = at[ends[i][k]]; s.size() == 2) next[i][k] = s[0] == i ? s[1] : s[0];
  auto far_end = [&](int seg, int from) { return ends[seg][0] == from ? ends[seg][1] : ends[seg][0]; };
  continues.assign(ends.size(), {-1, -1});
  // Only feature segments are walked (boundary vertices take the nearest point of all lines). A
  // feature curve is cut where it turns, even at a zigzag of a curve mapped onto mesh edges: a
  // vertex there would fold the row of cells along it.
  for (int i = boundary_segments; i < int(ends.size()); ++i)
    for (int k = 0; k < 2; ++k) {
      const int j = next[i][k];
      if (j < 0) continue;
      const int v = ends[i][k];
      const Vec3 in = (points[v] - points[ends[i][1 - k]]).normalized(), out = (points[far_end(j, v)] - points[v]).normalized();
      if (in.dot(out) >= cos_max_turn) continues[i][k] = j;
    }
}

// From the hint's segment along its own polyline while a neighbour is closer: a vertex near a
// crease meeting the boundary stays on its own line instead of jumping to the other one
// whenever that is a little closer, and one beside a corner of a feature curve does not slide
// round it (past the output vertex there, folding the row of cells along the curve).
Vec3 SurfaceProjector::Impl::walk_segments(const Vec3& p, ClosestHint& hint) const {
  auto closest_on = [&](int i) {
    return closest_on_segment(p, to_vec(segments.primitives[i].source()), to_vec(segments.primitives[i].target()));
  };
  int s = hint.primitive;
  Vec3 best = closest_on(s);
  double best_d = (p - best).squaredNorm();
  for (int step = 0; step < 1000; ++step) {
    int next = -1;
    for (int n : continues[s]) {
      if (n < 0) continue;
      const Vec3 q = closest_on(n);
      if (const double d = (p - q).squaredNorm(); d < best_d) best_d = d, best = q, next = n;
    }
    if (next < 0) break;
    s = next;
  }
  hint.point = best;
  hint.primitive = s;
  return best;
}

SurfaceProjector::SurfaceProjector(const TriMesh& m, const std::vector<std::array<int, 2>>& feature_edges)
    : impl_(std::make_unique<Impl>()) {
  auto& I = *impl_;
  I.triangles.primitives.reserve(m.F.size());
  std::vector<std::vector<int>> vertex_triangles(m.V.size());
  for (int f = 0; f < m.num_faces(); ++f) {
    const auto& t = m.F[f];
    for (int i = 0; i < 3; ++i)
      if (t[i] < 0 || t[i] >= m.num_vertices())
        throw InvalidInput("planarize: reference face " + std::to_string(f) +
                               " has a vertex index out of range",
                           "reference.faces[" + std::to_string(f) + "]");
    // Degenerate triangles break CGAL's projection and carry no surface anyway.
    if (face_area(m, f) <= 0) continue;
    for (int i = 0; i < 3; ++i) vertex_triangles[t[i]].push_back(int(I.triangles.primitives.size()));
    const Vec3 &a = m.V[t[0]], &b = m.V[t[1]], &c = m.V[t[2]];
    I.corners.push_back({a, b, c});
    const Vec3 normal = (b - a).cross(c - a).normalized();
    I.planes.push_back({normal, normal.dot(a), 1e-9 * (std::max({(b - a).norm(), (c - a).norm(), (c - b).norm()}) + a.norm())});
    I.triangles.primitives.emplace_back(to_point(a), to_point(b), to_point(c));
  }
  I.ring_begin.push_back(0);
  for (int f = 0, k = 0; f < m.num_faces(); ++f) {
    if (face_area(m, f) <= 0) continue;
    std::vector<int> r;
    for (int i = 0; i < 3; ++i)
      for (int g : vertex_triangles[m.F[f][i]])
        if (g != k) r.push_back(g);
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
    I.ring.insert(I.ring.end(), r.begin(), r.end());
    I.ring_begin.push_back(int(I.ring.size()));
    ++k;
  }
  if (I.triangles.primitives.empty())
    throw InvalidInput("planarize: the reference surface has no non-degenerate triangle", "reference");
  I.triangles.build();

  // Boundary = undirected edges used by one triangle. Counting directed edges keeps this
  // independent of build_topology's manifold checks (a slightly non-manifold reference still
  // has a meaningful boundary polyline).
  std::map<std::pair<int, int>, int> count;
  for (const auto& t : m.F)
    for (int i = 0; i < 3; ++i) {
      int a = t[i], b = t[(i + 1) % 3];
      ++count[{std::min(a, b), std::max(a, b)}];
    }
  std::vector<std::array<int, 2>> ends;
  for (const auto& [e, c] : count)
    if (c == 1 && (m.V[e.first] - m.V[e.second]).squaredNorm() > 0) {
      I.segments.primitives.emplace_back(to_point(m.V[e.first]), to_point(m.V[e.second]));
      ends.push_back({e.first, e.second});
      ++I.boundary_segments;
    }
  for (const auto& [a, b] : feature_edges)
    if (a >= 0 && b >= 0 && a < m.num_vertices() && b < m.num_vertices() && (m.V[a] - m.V[b]).squaredNorm() > 0) {
      I.segments.primitives.emplace_back(to_point(m.V[a]), to_point(m.V[b]));
      ends.push_back({a, b});
    }
  if (!I.segments.primitives.empty()) I.segments.build();
  I.link_segments(m.V, ends);
}

SurfaceProjector::~SurfaceProjector() = default;

bool SurfaceProjector::has_boundary() const { return !impl_->segments.primitives.empty(); }

Vec3 SurfaceProjector::closest_on_surface(const Vec3& p, ClosestHint& hint, bool exact) const {
  const auto& I = *impl_;
  if (!exact && hint.primitive >= 0) {
    // Warm start: walk from the previous triangle to the best one among the triangles sharing a
    // vertex with it until none is better. Between iterations a vertex moves by a fraction of an
    // edge, so this is the exact answer except near the medial axis, far from where planar
    // faces sit; exact queries (the AABB tree) run at the start and for the reported distances.
    int t = hint.primitive;
    const auto& c0 = I.corners[t];
    Vec3 best = closest_on_triangle(p, c0[0], c0[1], c0[2]);
    double best_d = (p - best).squaredNorm(), best_norm = std::sqrt(best_d);
    for (int step = 0; step < 8; ++step) {
      int next = -1;
      for (int k = I.ring_begin[t]; k < I.ring_begin[t + 1]; ++k) {
        // A triangle whose plane is farther than the best point cannot be nearer (most of a
        // ring, where the surface bends away from p): no projection needed.
        const auto& plane = I.planes[I.ring[k]];
        if (std::abs(plane.normal.dot(p) - plane.offset) > best_norm + plane.slack) continue;
        const auto& c = I.corners[I.ring[k]];
        Vec3 q = closest_on_triangle(p, c[0], c[1], c[2]);
        double d = (p - q).squaredNorm();
        if (d < best_d) best_d = d, best_norm = std::sqrt(d), best = q, next = I.ring[k];
      }
      if (next < 0) {
        hint.point = best;
        hint.primitive = t;
        return best;
      }
      t = next;
    }
    // Still moving after several rings: the vertex jumped, ask the tree.
  }
  return I.triangles.closest(p, hint);
}

double SurfaceProjector::max_distance_to_surface(const std::vector<Vec3>& points,
                                                std::vector<ClosestHint>& hints) const {
  hints.resize(points.size());
  std::vector<std::pair<double, int>> bound(points.size());
  // A hint's point lies on the surface, so its distance bounds the point's from above without a
  // walk (and is exact where the hint was found for this very point); without a hint, the tree.
  for (size_t i = 0; i < points.size(); ++i) {
    if (hints[i].primitive < 0) closest_on_surface(points[i], hints[i], true);
    bound[i] = {(points[i] - hints[i].point).norm(), int(i)};
  }
  std::sort(bound.begin(), bound.end(), std::greater<>());
  double worst = 0;
  for (const auto& [upper, i] : bound) {
    if (upper <= worst) break;  // no later point can be farther
    worst = std::max(worst, (points[i] - closest_on_surface(points[i], hints[i], true)).norm());
  }
  return worst;
}

Vec3 SurfaceProjector::closest_on_boundary(const Vec3& p, ClosestHint& hint) const {
  // A feature vertex walks along its own curve; a boundary vertex takes the nearest point of all
  // the lines (the boundary is smooth or cornered, it has no turns to be kept from).
  if (hint.primitive >= impl_->boundary_segments) return impl_->walk_segments(p, hint);
  return impl_->segments.closest(p, hint);
}

Vec3 SurfaceProjector::surface_normal(const ClosestHint& hint) const {
  return impl_->planes.at(size_t(hint.primitive)).normal;
}

Vec3 SurfaceProjector::boundary_direction(const ClosestHint& hint) const {
  const auto& s = impl_->segments.primitives.at(size_t(hint.primitive));
  return (to_vec(s.target()) - to_vec(s.source())).normalized();
}

}  // namespace dupin::planarize_detail
