// Feature curves: creases by dihedral angle, user edges, chains between corners (features.h).
#include "features/features.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/errors.h"

namespace dupin {
namespace {

// A fold drawn at exactly the feature angle counts: its tessellation rounds the angle either way.
constexpr double kAngleAllowance = 0.5;  // degrees
// Edges that continue a detected crease join it when they bend by this fraction of the feature
// angle and stand out from their neighbours as much (hysteresis, as in Canny's edge detector).
constexpr double kContinuationFraction = 0.75;

int edge_between(const TriMesh& m, const TriTopology& t, int a, int b) {
  if (a < 0 || a >= m.num_vertices() || b < 0 || b >= m.num_vertices() || t.vertex_halfedge[a] < 0) return -1;
  for (int h : outgoing_halfedges(m, t, a)) {
    if (head_vertex(m, h) == b) return t.edge_of[h];
    // The boundary fan's last edge is only seen as an incoming half-edge.
    const int p = prev_halfedge(h);
    if (tail_vertex(m, p) == b) return t.edge_of[p];
  }
  return -1;
}

// The other end of edge e from v.
int other_end(const TriMesh& m, const TriTopology& t, int e, int v) {
  const int h = t.edge_halfedges[e][0];
  return tail_vertex(m, h) == v ? head_vertex(m, h) : tail_vertex(m, h);
}

// Valence, corners and chains of the marked edges (fc.is_feature_edge).
void build_chains(const TriMesh& m, const TriTopology& t, double corner_angle_deg, FeatureCurves& fc) {
  const int ne = t.num_edges(), nv = m.num_vertices();
  fc.num_feature_edges = int(std::count(fc.is_feature_edge.begin(), fc.is_feature_edge.end(), 1));
  std::vector<std::vector<int>> edges_at(nv);
  fc.valence.assign(nv, 0);
  for (int e = 0; e < ne; ++e) {
    if (!fc.is_feature_edge[e]) continue;
    const int h = t.edge_halfedges[e][0];
    for (int v : {tail_vertex(m, h), head_vertex(m, h)}) {
      edges_at[v].push_back(e);
      fc.valence[v] = uint8_t(std::min<size_t>(255, edges_at[v].size()));
    }
  }
  const double cos_corner = std::cos(corner_angle_deg * std::numbers::pi / 180.0);
  fc.is_corner.assign(nv, 0);
  fc.num_corners = 0;
  for (int v = 0; v < nv; ++v) {
    if (fc.valence[v] == 0) continue;
    bool corner = fc.valence[v] != 2 || t.is_boundary_vertex[v];
    if (!corner) {
      const Vec3 a = (m.V[v] - m.V[other_end(m, t, edges_at[v][0], v)]).normalized();
      const Vec3 b = (m.V[other_end(m, t, edges_at[v][1], v)] - m.V[v]).normalized();
      corner = a.dot(b) < cos_corner;
    }
    fc.is_corner[v] = corner;
    fc.num_corners += corner;
  }
  // From every corner along each unvisited edge to the next corner; then the closed loops.
  fc.chains.clear();
  std::vector<uint8_t> used(ne, 0);
  auto walk = [&](int start, int e) {
    std::vector<int> chain{start};
    int v = start;
    while (true) {
      used[e] = 1;
      v = other_end(m, t, e, v);
      chain.push_back(v);
      if (fc.is_corner[v] || v == start) break;
      int next = -1;
      for (int f : edges_at[v])
        if (!used[f]) next = f;
      if (next < 0) break;
      e = next;
    }
    fc.chains.push_back(std::move(chain));
  };
  for (int v = 0; v < nv; ++v)
    if (fc.is_corner[v])
      for (int e : edges_at[v])
        if (!used[e]) walk(v, e);
  for (int e = 0; e < ne; ++e)
    if (fc.is_feature_edge[e] && !used[e]) walk(tail_vertex(m, t.edge_halfedges[e][0]), e);
}

}  // namespace

std::vector<std::array<int, 2>> FeatureCurves::edge_list(const TriMesh& m, const TriTopology& t) const {
  std::vector<std::array<int, 2>> out;
  for (int e = 0; e < int(is_feature_edge.size()); ++e)
    if (is_feature_edge[e]) {
      const int h = t.edge_halfedges[e][0];
      out.push_back({tail_vertex(m, h), head_vertex(m, h)});
    }
  return out;
}

FeatureCurves detect_feature_curves(const TriMesh& m, const TriTopology& t, const FeatureOptions& opt) {
  check_options(opt);
  const int ne = t.num_edges();
  FeatureCurves fc;
  fc.is_feature_edge.assign(ne, 0);
  if (opt.detect) {
    // Angle between the face normals of every interior edge (0 on the boundary, degenerate faces).
    std::vector<double> angle(ne, 0.0);
    for (int e = 0; e < ne; ++e) {
      const auto [h, g] = t.edge_halfedges[e];
      if (g < 0) continue;
      const Vec3 n1 = face_normal(m, face_of(h)), n2 = face_normal(m, face_of(g));
      if (n1.squaredNorm() == 0 || n2.squaredNorm() == 0) continue;
      angle[e] = std::atan2(n1.cross(n2).norm(), n1.dot(n2)) * 180.0 / std::numbers::pi;
    }
    // A crease stands out from the surface next to it: from the smooth edges of its two triangles,
    // and from the edges beside it (parallel, one triangle over), which on a coarse smooth surface
    // or a scan bend almost as much. Edges continuing it (sharing a vertex) are the crease itself.
    auto stands_out = [&](int e) {
      const int h0 = t.edge_halfedges[e][0];
      const int a = tail_vertex(m, h0), b = head_vertex(m, h0);
      const Vec3 dir = (m.V[b] - m.V[a]).normalized();
      double neighbours = 0;
      for (int h : t.edge_halfedges[e]) {
        if (h < 0) continue;
        for (int k : {next_halfedge(h), prev_halfedge(h)}) {
          const double ak = angle[t.edge_of[k]];
          if (ak <= opt.angle_deg) neighbours = std::max(neighbours, ak);
          const int across = t.opposite[k];
          if (across < 0) continue;
          for (int j : {across, next_halfedge(across), prev_halfedge(across)}) {
            const int u = tail_vertex(m, j), w = head_vertex(m, j);
            if (u == a || u == b || w == a || w == b) continue;
            const Vec3 d = m.V[w] - m.V[u];
            if (std::abs(d.normalized().dot(dir)) >= 0.8) neighbours = std::max(neighbours, angle[t.edge_of[j]]);
          }
        }
      }
      return angle[e] >= opt.min_contrast * neighbours;
    };
    std::vector<int> frontier;
    auto mark = [&](int e) {
      fc.is_feature_edge[e] = 1, ++fc.num_detected;
      const int h = t.edge_halfedges[e][0];
      frontier.push_back(tail_vertex(m, h)), frontier.push_back(head_vertex(m, h));
    };
    for (int e = 0; e < ne; ++e)
      if (angle[e] >= opt.angle_deg - kAngleAllowance && stands_out(e)) mark(e);
    // Hysteresis: a fold across a curved plate is sharpest at one point and a little less sharp
    // along the rest; the edges continuing a crease need only a fraction of the angle.
    const double continuation = kContinuationFraction * opt.angle_deg;
    while (!frontier.empty()) {
      const int v = frontier.back();
      frontier.pop_back();
      if (t.vertex_halfedge[v] < 0) continue;
      for (int h : outgoing_halfedges(m, t, v))
        for (int e : {t.edge_of[h], t.edge_of[prev_halfedge(h)]})
          if (!fc.is_feature_edge[e] && angle[e] >= continuation && stands_out(e)) mark(e);
    }
  }
  for (size_t i = 0; i < opt.edges.size(); ++i) {
    const int e = edge_between(m, t, opt.edges[i][0], opt.edges[i][1]);
    if (e < 0)
      throw InvalidInput("features: feature_edges[" + std::to_string(i) + "] = [" + std::to_string(opt.edges[i][0]) +
                             ", " + std::to_string(opt.edges[i][1]) + "] is not an edge of the mesh",
                         "feature_edges[" + std::to_string(i) + "]");
    if (t.edge_halfedges[e][1] < 0) continue;  // a boundary edge already is one
    if (!fc.is_feature_edge[e]) fc.is_feature_edge[e] = 1, ++fc.num_given;
  }
  build_chains(m, t, opt.corner_angle_deg, fc);
  // Short detected chains are noise (a scan's bumps); creases closer together than the cells
  // (a faceted model) cannot be followed by them. User edges always stay.
  std::vector<uint8_t> given(ne, 0);
  for (const auto& [a, b] : opt.edges) {
    const int e = edge_between(m, t, a, b);
    if (e >= 0) given[e] = 1;
  }
  const double min_length = opt.min_chain_length * bbox_diagonal(m.V);
  bool dropped = false;
  for (const auto& chain : fc.chains) {
    double length = 0;
    for (size_t i = 0; i + 1 < chain.size(); ++i) length += (m.V[chain[i + 1]] - m.V[chain[i]]).norm();
    if (length >= min_length) continue;
    for (size_t i = 0; i + 1 < chain.size(); ++i) {
      const int e = edge_between(m, t, chain[i], chain[i + 1]);
      if (e >= 0 && !given[e] && fc.is_feature_edge[e]) fc.is_feature_edge[e] = 0, dropped = true, ++fc.num_dropped;
    }
  }
  if (opt.cell_size > 0) {
    double length = 0;
    for (int e = 0; e < ne; ++e)
      if (fc.is_feature_edge[e] && !given[e]) {
        const int h = t.edge_halfedges[e][0];
        length += (m.V[head_vertex(m, h)] - m.V[tail_vertex(m, h)]).norm();
      }
    double area = 0;
    for (int f = 0; f < m.num_faces(); ++f) area += face_area(m, f);
    fc.cut_fraction = area > 0 ? length * opt.cell_size / area : 0;
    if (fc.cut_fraction > opt.max_cut_fraction) {
      for (int e = 0; e < ne; ++e)
        if (fc.is_feature_edge[e] && !given[e]) fc.is_feature_edge[e] = 0, ++fc.num_dropped;
      fc.too_dense = true;
      dropped = true;
    }
  }
  if (dropped) build_chains(m, t, opt.corner_angle_deg, fc);
  return fc;
}

}  // namespace dupin
