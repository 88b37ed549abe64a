// Panel types: outlines congruent within a tolerance, rotations and mirror images included
// (docs/fabrication.md "Panel types").
#include <algorithm>
#include <cmath>
#include <map>

#include "fabricate/fabricate.h"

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

std::vector<double> sorted_sides(const std::vector<Vec2>& q) {
  std::vector<double> s;
  for (size_t i = 0; i < q.size(); ++i) s.push_back((q[(i + 1) % q.size()] - q[i]).norm());
  std::sort(s.begin(), s.end());
  return s;
}

}  // namespace

bool congruent(const std::vector<Vec2>& a, const std::vector<Vec2>& b, double tolerance) {
  const size_t n = a.size();
  if (n != b.size()) return false;
  if (n == 0) return true;
  // Moving each corner by at most tol changes a side by at most 2 tol: a cheap necessary test.
  const auto sa = sorted_sides(a), sb = sorted_sides(b);
  for (size_t i = 0; i < n; ++i)
    if (std::abs(sa[i] - sb[i]) > 2 * tolerance) return false;
  // The mirror image (y → −y) reversed stays counter-clockwise.
  std::vector<Vec2> mirrored(b.rbegin(), b.rend());
  for (auto& p : mirrored) p.y() = -p.y();
  const std::vector<Vec2>* candidates[] = {&b, &mirrored};
  for (const auto* c : candidates)
    for (size_t shift = 0; shift < n; ++shift)
      if (aligned_distance(a, *c, shift, tolerance) <= tolerance) return true;
  return false;
}

std::vector<PanelType> cluster_panels(std::vector<Panel>& panels, double tolerance, const CancelToken* cancel) {
  std::vector<PanelType> types;
  // Representatives by (corner count, perimeter): a congruent panel's perimeter is within 2 n tol.
  std::map<std::pair<size_t, double>, std::vector<int>> by_perimeter;
  for (size_t k = 0; k < panels.size(); ++k) {
    if (k % 256 == 0) check_cancel(cancel, "fabricate");
    Panel& p = panels[k];
    const size_t n = p.outline.size();
    const double window = 2.0 * double(n) * tolerance;
    int found = -1;
    for (auto it = by_perimeter.lower_bound({n, p.perimeter - window});
         it != by_perimeter.end() && it->first.first == n && it->first.second <= p.perimeter + window; ++it)
      for (int t : it->second)
        if ((found < 0 || t < found) && congruent(panels[types[t].representative].outline, p.outline, tolerance))
          found = t;
    if (found < 0) {
      found = int(types.size());
      types.push_back({found, p.id, {}});
      by_perimeter[{n, p.perimeter}].push_back(found);
    }
    types[found].panels.push_back(p.id);
    p.type = found;
  }
  return types;
}

int count_distinct(std::vector<double> lengths, double tolerance) {
  std::sort(lengths.begin(), lengths.end());
  int groups = 0;
  double first = 0;
  for (double x : lengths)
    if (groups == 0 || x - first > tolerance) {
      ++groups;
      first = x;
    }
  return groups;
}

}  // namespace dupin
