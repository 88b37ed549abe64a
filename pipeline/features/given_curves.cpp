// User feature curves → mesh edges (given_curves.h): input vertex pairs through the validation's
// vertex maps, polylines by snapping to the closest triangle and A* along the edges.
#include "core/geometry.h"
#include "features/given_curves.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <sstream>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "core/errors.h"

namespace dupin {
namespace {

uint64_t pair_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(uint32_t(a)) << 32) | uint32_t(b);
}

std::unordered_set<uint64_t> edge_set(const TriMesh& m, const TriTopology& t) {
  std::unordered_set<uint64_t> s;
  s.reserve(t.edge_halfedges.size());
  for (const auto& eh : t.edge_halfedges) s.insert(pair_key(tail_vertex(m, eh[0]), head_vertex(m, eh[0])));
  return s;
}


double segment_distance(const Vec3& x, const Vec3& p, const Vec3& q) {
  const Vec3 pq = q - p;
  const double l2 = pq.squaredNorm();
  const double s = l2 > 0 ? std::clamp((x - p).dot(pq) / l2, 0.0, 1.0) : 0.0;
  return (x - (p + s * pq)).norm();
}

// Triangles bucketed by the grid cells their bounding boxes touch; the closest one to a point is
// found ring by ring around the point's cell, stopping once no farther ring can hold a closer one.
class TriangleGrid {
 public:
  TriangleGrid(const TriMesh& m, double cell) : m_(m), h_(cell) {
    for (int f = 0; f < m.num_faces(); ++f) {
      Vec3 lo = m.V[m.F[f][0]], hi = lo;
      for (int v : m.F[f]) lo = lo.cwiseMin(m.V[v]), hi = hi.cwiseMax(m.V[v]);
      const auto a = cell_of(lo), b = cell_of(hi);
      for (long long x = a[0]; x <= b[0]; ++x)
        for (long long y = a[1]; y <= b[1]; ++y)
          for (long long z = a[2]; z <= b[2]; ++z) cells_[key({x, y, z})].push_back(f);
    }
  }

  struct Hit {
    int face = -1;
    Vec3 point = Vec3::Zero();
    double distance = std::numeric_limits<double>::infinity();
  };

  Hit closest(const Vec3& p, double max_distance) const {
    Hit best;
    const auto c = cell_of(p);
    for (long long r = 0;; ++r) {
      for (long long x = c[0] - r; x <= c[0] + r; ++x)
        for (long long y = c[1] - r; y <= c[1] + r; ++y)
          for (long long z = c[2] - r; z <= c[2] + r; ++z) {
            if (std::max({std::abs(x - c[0]), std::abs(y - c[1]), std::abs(z - c[2])}) != r) continue;
            auto it = cells_.find(key({x, y, z}));
            if (it == cells_.end()) continue;
            for (int f : it->second) {
              const auto& F = m_.F[f];
              const Vec3 q = closest_on_triangle(p, m_.V[F[0]], m_.V[F[1]], m_.V[F[2]]);
              const double d = (q - p).norm();
              if (d < best.distance) best = {f, q, d};
            }
          }
      // Every cell of ring r + 1 is at least r·h from p.
      if (best.distance <= double(r) * h_ || double(r) * h_ > max_distance) return best;
    }
  }

 private:
  std::array<long long, 3> cell_of(const Vec3& p) const {
    return {(long long)std::floor(p.x() / h_), (long long)std::floor(p.y() / h_), (long long)std::floor(p.z() / h_)};
  }
  static uint64_t key(const std::array<long long, 3>& c) {
    return (uint64_t(c[0] & 0x1fffff) << 42) | (uint64_t(c[1] & 0x1fffff) << 21) | uint64_t(c[2] & 0x1fffff);
  }
  const TriMesh& m_;
  double h_;
  std::unordered_map<uint64_t, std::vector<int>> cells_;
};

// Vertex neighbours, compressed: the neighbours of v are adj[start[v] .. start[v + 1]).
struct Adjacency {
  std::vector<int> start, adj;
};
Adjacency adjacency(const TriMesh& m, const TriTopology& t) {
  Adjacency a;
  a.start.assign(m.num_vertices() + 1, 0);
  for (const auto& eh : t.edge_halfedges) ++a.start[tail_vertex(m, eh[0]) + 1], ++a.start[head_vertex(m, eh[0]) + 1];
  for (int v = 0; v < m.num_vertices(); ++v) a.start[v + 1] += a.start[v];
  a.adj.resize(a.start.back());
  std::vector<int> fill(a.start.begin(), a.start.end() - 1);
  for (const auto& eh : t.edge_halfedges) {
    const int u = tail_vertex(m, eh[0]), v = head_vertex(m, eh[0]);
    a.adj[fill[u]++] = v;
    a.adj[fill[v]++] = u;
  }
  return a;
}

// The cheapest edge path from `from` to `to` (cost in given_curves.h), as vertices from `from`
// on; empty when `to` cannot be reached. `dist` and `prev` are #V scratch, left as found.
std::vector<int> cheapest_path(const TriMesh& m, const Adjacency& a, int from, int to, const Vec3& p, const Vec3& q,
                               double per_length, std::vector<double>& dist, std::vector<int>& prev) {
  using Item = std::pair<double, int>;  // (cost so far + straight-line estimate, vertex)
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  std::vector<int> touched{from};
  dist[from] = 0;
  open.push({(m.V[to] - m.V[from]).norm(), from});
  while (!open.empty()) {
    const auto [estimate, u] = open.top();
    open.pop();
    if (u == to) break;
    if (estimate > dist[u] + (m.V[to] - m.V[u]).norm()) continue;  // a stale entry
    for (int k = a.start[u]; k < a.start[u + 1]; ++k) {
      const int v = a.adj[k];
      const double len = (m.V[v] - m.V[u]).norm();
      const double d = dist[u] + len * (1 + per_length * segment_distance(0.5 * (m.V[u] + m.V[v]), p, q));
      if (!(d < dist[v])) continue;
      if (dist[v] == std::numeric_limits<double>::infinity()) touched.push_back(v);
      dist[v] = d;
      prev[v] = u;
      open.push({d + (m.V[to] - m.V[v]).norm(), v});
    }
  }
  std::vector<int> path;
  if (dist[to] < std::numeric_limits<double>::infinity())
    for (int v = to; v != -1; v = prev[v]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  for (int v : touched) dist[v] = std::numeric_limits<double>::infinity(), prev[v] = -1;
  return path;
}

// "name[k]" or "name[k][i]", appended piece by piece: GCC 12 flags a literal prepended to a
// std::string with a false -Wrestrict.
std::string indexed(std::string name, long long k, long long i = -1) {
  name += '[';
  name += std::to_string(k);
  name += ']';
  if (i >= 0) {
    name += '[';
    name += std::to_string(i);
    name += ']';
  }
  return name;
}

std::string format_percent(double fraction) {
  std::ostringstream s;
  s << fraction * 100 << " %";
  return s.str();
}

}  // namespace

std::vector<std::array<int, 2>> map_input_edges(const TriMesh& m, const TriTopology& t,
                                                const std::vector<int>& source_vertex,
                                                const std::vector<int>& welded_onto,
                                                const std::vector<std::array<int, 2>>& pairs) {
  std::vector<std::array<int, 2>> out;
  if (pairs.empty()) return out;
  const auto edges = edge_set(m, t);
  std::unordered_multimap<int, int> copies;  // input vertex → the vertices of m it became
  for (int v = 0; v < int(source_vertex.size()); ++v) copies.emplace(source_vertex[v], v);
  const int n = int(welded_onto.size());
  for (size_t k = 0; k < pairs.size(); ++k) {
    const auto [i, j] = pairs[k];
    const std::string name = indexed("feature_edges", (long long)k);
    std::string item = "[";
    item += std::to_string(i);
    item += ", ";
    item += std::to_string(j);
    item += ']';
    if (i < 0 || j < 0 || i >= n || j >= n)
      throw InvalidInput("features: " + name + " = " + item + " names a vertex the mesh does not have (it has " +
                             std::to_string(n) + ")",
                         "params." + name);
    bool found = false;
    const auto [a0, a1] = copies.equal_range(welded_onto[i]);
    const auto [b0, b1] = copies.equal_range(welded_onto[j]);
    for (auto a = a0; a != a1 && !found; ++a)
      for (auto b = b0; b != b1 && !found; ++b)
        if (a->second != b->second && edges.count(pair_key(a->second, b->second))) {
          out.push_back({a->second, b->second});
          found = true;
        }
    if (!found)
      throw InvalidInput("features: " + name + " = " + item + " is not an edge of the mesh (after its vertices are welded)",
                         "params." + name);
  }
  return out;
}

MappedPolylines map_feature_polylines(const TriMesh& m, const TriTopology& t,
                                      const std::vector<std::vector<Vec3>>& polylines, const PolylineOptions& opt) {
  MappedPolylines out;
  if (polylines.empty()) return out;
  const double diagonal = bbox_diagonal(m.V), ell = mean_edge_length(m);
  const double max_distance = opt.max_distance * diagonal;
  const TriangleGrid grid(m, std::max(2 * ell, 1e-6 * diagonal));
  const Adjacency adj = adjacency(m, t);
  std::vector<double> dist(m.num_vertices(), std::numeric_limits<double>::infinity());
  std::vector<int> prev(m.num_vertices(), -1);
  std::unordered_set<uint64_t> seen;
  for (size_t k = 0; k < polylines.size(); ++k) {
    const auto& line = polylines[k];
    if (line.size() < 2)
      throw InvalidInput("features: " + indexed("feature_polylines", (long long)k) + " needs at least two points",
                         "params." + indexed("feature_polylines", (long long)k));
    std::vector<int> chain;
    Vec3 last_point = Vec3::Zero();
    for (size_t i = 0; i < line.size(); ++i) {
      const std::string point = indexed("feature_polylines", (long long)k, (long long)i);
      const TriangleGrid::Hit hit = line[i].allFinite() ? grid.closest(line[i], max_distance) : TriangleGrid::Hit{};
      if (hit.face < 0 || !(hit.distance <= max_distance))
        throw InvalidInput("features: " + point + " is farther than " + format_percent(opt.max_distance) +
                               " of the bounding-box diagonal from the surface",
                           "params." + point);
      int snapped = m.F[hit.face][0];
      for (int v : m.F[hit.face])
        if ((m.V[v] - hit.point).norm() < (m.V[snapped] - hit.point).norm()) snapped = v;
      if (chain.empty()) {
        chain.push_back(snapped);
      } else if (snapped != chain.back()) {
        const std::vector<int> path = cheapest_path(m, adj, chain.back(), snapped, last_point, hit.point,
                                                    opt.off_segment_weight / std::max(ell, 1e-300), dist, prev);
        if (path.empty())
          throw InvalidInput("features: " + point + " is on a part of the surface not connected to the point before it",
                             "params." + point);
        chain.insert(chain.end(), path.begin() + 1, path.end());
      }
      last_point = hit.point;
    }
    for (size_t i = 0; i + 1 < chain.size(); ++i)
      if (seen.insert(pair_key(chain[i], chain[i + 1])).second)
        out.edges.push_back({std::min(chain[i], chain[i + 1]), std::max(chain[i], chain[i + 1])});
    out.chains.push_back(std::move(chain));
  }
  return out;
}

}  // namespace dupin
