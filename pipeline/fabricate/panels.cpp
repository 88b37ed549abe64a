// The panel schedule: each face's best-fit plane, its flat outline in the panel's own frame, and
// the outline's measures (docs/fabrication.md "Panels").
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "fabricate/fabricate.h"
#include "measure/measure.h"

namespace dupin {
namespace {

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double signed_area(const std::vector<Vec2>& q) {
  double a = 0;
  for (size_t i = 0; i < q.size(); ++i) a += cross(q[i], q[(i + 1) % q.size()]);
  return 0.5 * a;
}

// Area centroid of a simple polygon; the corner mean when it has no area.
Vec2 area_centroid(const std::vector<Vec2>& q) {
  Vec2 mean = Vec2::Zero();
  for (const auto& p : q) mean += p / double(q.size());
  double a = 0;
  Vec2 c = Vec2::Zero();
  for (size_t i = 0; i < q.size(); ++i) {
    // relative to the mean, so a panel far from the origin keeps its digits
    const Vec2 p = q[i] - mean, r = q[(i + 1) % q.size()] - mean;
    const double w = cross(p, r);
    a += w;
    c += w * (p + r);
  }
  if (!(std::abs(a) > 1e-300)) return mean;
  return mean + c / (3.0 * a);
}

// x axis: the longest side projected on the plane; any in-plane direction if that vanishes.
Vec3 longest_side_axis(const PolyMesh& m, const std::vector<int>& F, const Vec3& n) {
  Vec3 best = Vec3::Zero();
  for (size_t i = 0; i < F.size(); ++i) {
    Vec3 e = m.V[F[(i + 1) % F.size()]] - m.V[F[i]];
    e -= e.dot(n) * n;
    if (e.squaredNorm() > best.squaredNorm()) best = e;
  }
  if (best.norm() > 0) return best.normalized();
  const Vec3 any = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return (any - any.dot(n) * n).normalized();
}

void outline_measures(Panel& p) {
  const auto& q = p.outline;
  const size_t n = q.size();
  p.area = signed_area(q);
  for (size_t i = 0; i < n; ++i) {
    p.perimeter += (q[(i + 1) % n] - q[i]).norm();
    for (size_t j = i + 1; j < n; ++j) p.diameter = std::max(p.diameter, (q[i] - q[j]).norm());
    // interior angle of a counter-clockwise polygon: from the next side round to the previous one
    const Vec2 to_next = q[(i + 1) % n] - q[i], to_prev = q[(i + n - 1) % n] - q[i];
    double a = std::atan2(cross(to_next, to_prev), to_next.dot(to_prev)) * 180.0 / std::numbers::pi;
    if (a < 0) a += 360.0;
    p.inner_angles.push_back(a);
    p.outer_angles.push_back(360.0 - a);
  }
}

Panel make_panel(const PolyMesh& m, int f) {
  Panel p;
  p.id = f;
  p.vertices = m.F[f];
  if (p.vertices.size() < 3) return p;
  const FacePlaneFit fit = fit_face_plane(m, f);
  p.normal = fit.normal;
  p.max_plane_distance = fit.max_distance;
  p.planarity = measure_face_planarity(m, f).mean_percent;
  p.x_axis = longest_side_axis(m, p.vertices, p.normal);
  p.y_axis = p.normal.cross(p.x_axis);
  for (int v : p.vertices) {
    const Vec3 d = m.V[v] - fit.centroid;
    p.outline.emplace_back(d.dot(p.x_axis), d.dot(p.y_axis));
  }
  const Vec2 g = area_centroid(p.outline);
  for (auto& q : p.outline) q -= g;
  p.origin = fit.centroid + g.x() * p.x_axis + g.y() * p.y_axis;
  p.offset = p.normal.dot(p.origin);
  outline_measures(p);
  return p;
}

}  // namespace

std::vector<Panel> compute_panels(const PolyMesh& m) {
  std::vector<Panel> panels;
  panels.reserve(m.F.size());
  for (int f = 0; f < m.num_faces(); ++f) panels.push_back(make_panel(m, f));
  return panels;
}

}  // namespace dupin
