// Field constraints along feature curves and the boundary: the faces beside such an edge hold the
// lattice a-axis on it, so a row of cells runs along the curve (extraction then cuts the cells
// there in a regular pattern instead of at random heights).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "field/field.h"
#include "core/geometry.h"

namespace dupin {

namespace {
constexpr double kPi = 3.14159265358979323846;

// Two directions agree as rows of a hexagonal lattice when they differ by a multiple of 60°.
bool same_lattice_row(const Vec3& a, const Vec3& b, const Vec3& normal) {
  const double angle = std::atan2(normal.dot(a.cross(b)), a.dot(b));
  const double step = kPi / 3;
  return std::abs(angle - step * std::round(angle / step)) < 5 * kPi / 180;
}

// e turned by 30° about n (either way: the two differ by 60°, the same lattice rows).
Vec3 turned_30(const Vec3& e, const Vec3& n) {
  return std::cos(kPi / 6) * e + std::sin(kPi / 6) * n.normalized().cross(e);
}
}  // namespace

std::vector<uint8_t> boundary_rows_across(const TriMesh& m, const TriTopology& t) {
  std::vector<uint8_t> across(t.num_edges(), 0);
  const double cos_corner = std::cos(kPi / 6);
  for (const auto& loop : t.boundary_loops) {
    const int n = static_cast<int>(loop.size());
    if (n < 3) continue;
    auto edge = [&](int k) { return loop[((k % n) + n) % n]; };
    auto dir = [&](int k) {
      const int h = edge(k);
      return Vec3((m.V[head_vertex(m, h)] - m.V[tail_vertex(m, h)]).normalized());
    };
    std::vector<int> starts;  // first edge of each run
    for (int k = 0; k < n; ++k)
      if (dir(k - 1).dot(dir(k)) < cos_corner) starts.push_back(k);
    const int runs = static_cast<int>(starts.size());
    if (runs < 2) continue;
    auto run_end = [&](int r) { return r + 1 < runs ? starts[r + 1] : starts[0] + n; };  // one past
    int longest = 0;
    double longest_length = -1;
    for (int r = 0; r < runs; ++r) {
      double length = 0;
      for (int k = starts[r]; k < run_end(r); ++k) {
        const int h = edge(k);
        length += (m.V[head_vertex(m, h)] - m.V[tail_vertex(m, h)]).norm();
      }
      if (length > longest_length) longest_length = length, longest = r;
    }
    // Rows leave run p at its edge's direction turned by offset[p] (0 or 30°); through the corner
    // they go on unchanged, so run r's offset is offset[p] minus the corner's turn, modulo 60°.
    std::vector<double> offset(runs, 0);
    for (int s = 1; s < runs; ++s) {
      const int r = (longest + s) % runs, p = (longest + s - 1) % runs;
      const int last = run_end(p) - 1, first = starts[r];
      const Vec3 normal = (face_normal(m, face_of(edge(last))) + face_normal(m, face_of(edge(first)))).normalized();
      const Vec3 a = dir(last), b = dir(first);
      const double turn = std::atan2(normal.dot(a.cross(b)), a.dot(b));
      const double step = kPi / 3;
      double x = std::fmod(offset[p] - turn, step);
      if (x < 0) x += step;
      offset[r] = (x > step / 4 && x < 3 * step / 4) ? kPi / 6 : 0.0;
      if (offset[r] > 0)
        for (int k = starts[r]; k < run_end(r); ++k) across[t.edge_of[edge(k)]] = 1;
    }
  }
  return across;
}

FieldConstraints edge_constraints(const TriMesh& m, const TriTopology& t,
                                  const std::vector<uint8_t>& is_feature_edge,
                                  const std::vector<uint8_t>& is_corner, const FieldOptions& opt,
                                  const std::vector<uint8_t>& rows_across) {
  FieldConstraints c;
  const int nf = m.num_faces();
  const bool features = opt.align_features && is_feature_edge.size() == size_t(t.num_edges());
  if (!features && !opt.align_boundary) return c;
  c.direction.assign(nf, Vec3::Zero());
  c.weight.assign(nf, 0.0);
  c.hard.assign(nf, 0);
  int count = 0;
  for (int f = 0; f < nf; ++f) {
    Vec3 best = Vec3::Zero();
    bool conflict = false;
    for (int i = 0; i < 3; ++i) {
      const int h = 3 * f + i;
      const bool on_feature = features && is_feature_edge[t.edge_of[h]];
      const bool on_boundary = opt.align_boundary && t.opposite[h] < 0;
      if (!on_feature && !on_boundary) continue;
      Vec3 e = m.V[head_vertex(m, h)] - m.V[tail_vertex(m, h)];
      if (on_boundary && !on_feature && !rows_across.empty() && rows_across[t.edge_of[h]])
        e = turned_30(e, face_normal(m, f));
      if (best.squaredNorm() > 0 && !same_lattice_row(best, e, face_normal(m, f))) conflict = true;
      if (e.squaredNorm() > best.squaredNorm()) best = e;
    }
    if (best.squaredNorm() == 0) continue;
    c.direction[f] = best;
    c.weight[f] = 1;
    // A face at a corner of two edges that no lattice row can follow both is left soft: the
    // field turns between them over the faces around the corner.
    c.hard[f] = !conflict;
    ++count;
  }
  // Around a corner the rows of its curves meet at an angle a lattice seldom has: the faces there
  // are soft, so the field turns (and a singularity settles) without flipping the map.
  if (is_corner.size() == size_t(m.num_vertices()))
    for (int f = 0; f < nf; ++f)
      for (int v : m.F[f])
        if (is_corner[v]) c.hard[f] = 0;
  if (count == 0) return {};
  return c;
}

void add_guide_constraints(const TriMesh& m, const MetricResult& metric, const FieldOptions& opt, double cell,
                           FieldConstraints& c) {
  const int nf = m.num_faces();
  const bool orient = opt.orientation.squaredNorm() > 0;
  if (opt.guide_curves.empty() && !orient) return;
  if (c.empty()) c = {std::vector<Vec3>(nf, Vec3::Zero()), std::vector<double>(nf, 0.0), std::vector<uint8_t>(nf, 0)};
  const double radius = opt.guide_radius > 0 ? opt.guide_radius : 1.5 * cell;
  double mean_weight = 0;
  for (int f = 0; f < nf; ++f) mean_weight += metric.alignment_weight[f];
  mean_weight /= std::max(1, nf);
  for (int f = 0; f < nf; ++f) {
    if (c.weight[f] > 0 || c.hard[f]) continue;  // features and the boundary come first
    const Vec3 centre = (m.V[m.F[f][0]] + m.V[m.F[f][1]] + m.V[m.F[f][2]]) / 3;
    double best = radius;
    Vec3 along = Vec3::Zero();
    for (const auto& line : opt.guide_curves)
      for (size_t i = 0; i + 1 < line.size(); ++i) {
        const double dist = (centre - closest_on_segment(centre, line[i], line[i + 1])).norm();
        if (dist <= best) best = dist, along = line[i + 1] - line[i];
      }
    if (along.squaredNorm() > 0) {
      c.direction[f] = along;
      c.weight[f] = opt.guide_weight;
      c.hard[f] = opt.guide_hard;
    } else if (orient && metric.alignment_weight[f] <= 0.25 * mean_weight) {
      c.direction[f] = opt.orientation;
      c.weight[f] = 1;
    }
  }
}

}  // namespace dupin
