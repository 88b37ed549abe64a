// Stage 0 helper: ear-clipping triangulation of a polygon in its best-fit (Newell) plane.
#include "io/triangulate.h"

#include <Eigen/Geometry>
#include <cmath>

namespace dupin {

namespace {

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Shape quality of a 2D triangle: 4√3·area / Σ edge² (1 for equilateral, 0 for degenerate).
double quality(const Vec2& a, const Vec2& b, const Vec2& c) {
  double area2 = cross2(b - a, c - a);
  double s = (b - a).squaredNorm() + (c - b).squaredNorm() + (a - c).squaredNorm();
  return s > 0 ? 2.0 * std::sqrt(3.0) * area2 / s : 0.0;
}

bool inside_or_on(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
  return cross2(b - a, p - a) >= 0 && cross2(c - b, p - b) >= 0 && cross2(a - c, p - c) >= 0;
}

}  // namespace

void triangulate_polygon(const std::vector<Vec3>& V, const int* poly, int n,
                         std::vector<std::array<int, 3>>& out) {
  if (n < 3) return;
  if (n == 3) {
    out.push_back({poly[0], poly[1], poly[2]});
    return;
  }
  if (n > kMaxEarClipCorners) {
    for (int i = 1; i + 1 < n; ++i) out.push_back({poly[0], poly[i], poly[i + 1]});
    return;
  }
  // Newell normal: robust plane normal of a non-planar polygon, its sign gives the orientation.
  Vec3 nrm = Vec3::Zero(), centroid = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const Vec3& p = V[poly[i]];
    const Vec3& q = V[poly[(i + 1) % n]];
    nrm += Vec3((p.y() - q.y()) * (p.z() + q.z()), (p.z() - q.z()) * (p.x() + q.x()),
                (p.x() - q.x()) * (p.y() + q.y()));
    centroid += p;
  }
  centroid /= n;
  double len = nrm.norm();
  if (!(len > 0) || !std::isfinite(len)) {  // fully degenerate: any fan, validation drops it
    for (int i = 1; i + 1 < n; ++i) out.push_back({poly[0], poly[i], poly[i + 1]});
    return;
  }
  nrm /= len;
  Vec3 e1 = nrm.unitOrthogonal(), e2 = nrm.cross(e1);
  std::vector<Vec2> P(n);
  for (int i = 0; i < n; ++i) {
    Vec3 d = V[poly[i]] - centroid;
    P[i] = Vec2(d.dot(e1), d.dot(e2));
  }
  // Doubly linked ring of remaining corners.
  std::vector<int> prv(n), nxt(n);
  for (int i = 0; i < n; ++i) {
    prv[i] = (i + n - 1) % n;
    nxt[i] = (i + 1) % n;
  }
  const bool best_ear = n <= 64;  // best-shape search is O(n³); large polygons take the first ear
  int remaining = n, start = 0;
  while (remaining > 3) {
    int chosen = -1;
    double chosen_q = -1;
    int i = start;
    for (int k = 0; k < remaining; ++k, i = nxt[i]) {
      const Vec2 &a = P[prv[i]], &b = P[i], &c = P[nxt[i]];
      if (cross2(b - a, c - b) <= 0) continue;  // reflex or collinear corner: not an ear
      bool blocked = false;
      for (int j = nxt[nxt[i]]; j != prv[i]; j = nxt[j]) {
        if (P[j] == a || P[j] == b || P[j] == c) continue;
        if (inside_or_on(P[j], a, b, c)) {
          blocked = true;
          break;
        }
      }
      if (blocked) continue;
      double q = quality(a, b, c);
      if (q > chosen_q) {
        chosen_q = q;
        chosen = i;
      }
      if (!best_ear) break;
    }
    if (chosen < 0) {
      // No valid ear (self-intersecting or numerically degenerate polygon): clip the most
      // convex corner so the result still has n - 2 triangles.
      double best = -1e300;
      i = start;
      for (int k = 0; k < remaining; ++k, i = nxt[i]) {
        double c = cross2(P[i] - P[prv[i]], P[nxt[i]] - P[i]);
        if (c > best) {
          best = c;
          chosen = i;
        }
      }
    }
    out.push_back({poly[prv[chosen]], poly[chosen], poly[nxt[chosen]]});
    nxt[prv[chosen]] = nxt[chosen];
    prv[nxt[chosen]] = prv[chosen];
    start = nxt[chosen];
    --remaining;
  }
  out.push_back({poly[prv[start]], poly[start], poly[nxt[start]]});
}

bool polygon_is_convex(const std::vector<Vec3>& V, const int* poly, int n) {
  Vec3 nrm = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const Vec3& p = V[poly[i]];
    const Vec3& q = V[poly[(i + 1) % n]];
    nrm += Vec3((p.y() - q.y()) * (p.z() + q.z()), (p.z() - q.z()) * (p.x() + q.x()),
                (p.x() - q.x()) * (p.y() + q.y()));
  }
  for (int i = 0; i < n; ++i) {
    const Vec3& a = V[poly[(i + n - 1) % n]];
    const Vec3& b = V[poly[i]];
    const Vec3& c = V[poly[(i + 1) % n]];
    if ((b - a).cross(c - b).dot(nrm) < 0) return false;
  }
  return true;
}

}  // namespace dupin
