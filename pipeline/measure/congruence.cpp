// Congruence of flat outlines (congruence.h): cheap necessary conditions on sides and area, then
// the least-squares rigid motion of every cyclic correspondence that passes, mirrored or not.
#include "measure/congruence.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace dupin {
namespace {

// Largest corner distance after the least-squares rigid motion taking b[(i + shift) % n] to a[i].
double aligned_distance(const std::vector<Vec2>& a, const std::vector<Vec2>& b, size_t shift, double stop) {
  const size_t n = a.size();
  Vec2 ca = Vec2::Zero(), cb = Vec2::Zero();
  for (size_t i = 0; i < n; ++i) {
    ca += a[i];
    cb += b[i];
  }
  ca /= double(n);
  cb /= double(n);
  double s = 0, c = 0;  // 2D Kabsch: the rotation angle is atan2(Σ q × p, Σ q · p)
  for (size_t i = 0; i < n; ++i) {
    const Vec2 p = a[i] - ca, q = b[(i + shift) % n] - cb;
    s += q.x() * p.y() - q.y() * p.x();
    c += q.dot(p);
  }
  const double r = std::hypot(s, c);
  const double cs = r > 0 ? c / r : 1.0, sn = r > 0 ? s / r : 0.0;
  double worst = 0;
  for (size_t i = 0; i < n; ++i) {
    const Vec2 q = b[(i + shift) % n] - cb;
    const Vec2 moved(cs * q.x() - sn * q.y() + ca.x(), sn * q.x() + cs * q.y() + ca.y());
    worst = std::max(worst, (moved - a[i]).norm());
    if (worst > stop) break;
  }
  return worst;
}

// What the congruence test compares, computed once per outline.
struct Shape {
  const std::vector<Vec2>* outline = nullptr;
  std::vector<Vec2> mirrored;       // y → −y, reversed: counter-clockwise again
  std::vector<double> sides;        // side i runs from corner i to i + 1
  std::vector<double> sorted_sides;
  double area = 0, perimeter = 0;
};

Shape make_shape(const std::vector<Vec2>& q) {
  Shape s;
  s.outline = &q;
  const size_t n = q.size();
  s.mirrored.assign(q.rbegin(), q.rend());
  for (auto& p : s.mirrored) p.y() = -p.y();
  for (size_t i = 0; i < n; ++i) {
    const Vec2 &a = q[i], &b = q[(i + 1) % n];
    s.sides.push_back((b - a).norm());
    s.perimeter += s.sides.back();
    s.area += 0.5 * (a.x() * b.y() - a.y() * b.x());
  }
  s.sorted_sides = s.sides;
  std::sort(s.sorted_sides.begin(), s.sorted_sides.end());
  return s;
}

// Moving each corner by at most tol changes a side by at most 2 tol and the area by at most
// tol × perimeter + n tol²: cheap necessary conditions before any alignment.
bool may_be_congruent(const Shape& a, const Shape& b, double tol) {
  const size_t n = a.sides.size();
  if (n != b.sides.size()) return false;
  if (std::abs(a.area - b.area) > tol * std::max(a.perimeter, b.perimeter) + double(n) * tol * tol) return false;
  for (size_t i = 0; i < n; ++i)
    if (std::abs(a.sorted_sides[i] - b.sorted_sides[i]) > 2 * tol) return false;
  return true;
}

bool congruent_shapes(const Shape& a, const Shape& b, double tol) {
  if (!may_be_congruent(a, b, tol)) return false;
  const size_t n = a.sides.size();
  if (n == 0) return true;
  // The side lengths in order first; only the matchings that pass are aligned.
  for (int mirror = 0; mirror < 2; ++mirror) {
    const std::vector<Vec2>& c = mirror ? b.mirrored : *b.outline;
    for (size_t shift = 0; shift < n; ++shift) {
      bool sides_match = true;
      for (size_t i = 0; i < n && sides_match; ++i) {
        // mirrored corner k is b's corner n − 1 − k, so its side k is b's side n − 2 − k (cyclic)
        const size_t k = (i + shift) % n;
        const double side = mirror ? b.sides[(2 * n - 2 - k) % n] : b.sides[k];
        sides_match = std::abs(a.sides[i] - side) <= 2 * tol;
      }
      if (sides_match && aligned_distance(*a.outline, c, shift, tol) <= tol) return true;
    }
  }
  return false;
}

}  // namespace

bool congruent(const std::vector<Vec2>& a, const std::vector<Vec2>& b, double tolerance) {
  return congruent_shapes(make_shape(a), make_shape(b), tolerance);
}

std::vector<int> group_congruent(const std::vector<std::vector<Vec2>>& outlines, double tolerance,
                                 const CancelToken* cancel, const char* stage) {
  std::vector<int> cls(outlines.size(), -1);
  std::vector<Shape> reps;  // by class id
  // Representatives by (corner count, perimeter): a congruent outline's perimeter is within 2 n tol.
  std::map<std::pair<size_t, double>, std::vector<int>> by_perimeter;
  std::vector<int> candidates;
  for (size_t k = 0; k < outlines.size(); ++k) {
    if (k % 256 == 0) check_cancel(cancel, stage);
    Shape shape = make_shape(outlines[k]);
    const size_t n = outlines[k].size();
    const double window = 2.0 * double(n) * tolerance;
    candidates.clear();
    for (auto it = by_perimeter.lower_bound({n, shape.perimeter - window});
         it != by_perimeter.end() && it->first.first == n && it->first.second <= shape.perimeter + window; ++it)
      candidates.insert(candidates.end(), it->second.begin(), it->second.end());
    std::sort(candidates.begin(), candidates.end());  // the lowest-id match wins
    int found = -1;
    for (int t : candidates)
      if (congruent_shapes(reps[t], shape, tolerance)) {
        found = t;
        break;
      }
    if (found < 0) {
      found = int(reps.size());
      by_perimeter[{n, shape.perimeter}].push_back(found);
      reps.push_back(std::move(shape));
    }
    cls[k] = found;
  }
  return cls;
}

}  // namespace dupin
