// Connectivity and small geometric helpers for TriMesh.
#include "core/mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <numeric>
#include <string>
#include <unordered_map>

#include "core/errors.h"

namespace dupin {

PolyMesh to_poly_mesh(const TriMesh& m) {
  PolyMesh p;
  p.V = m.V;
  p.F.reserve(m.F.size());
  for (const auto& f : m.F) p.F.push_back({f[0], f[1], f[2]});
  return p;
}

TriMesh to_tri_mesh(const PolyMesh& m) {
  TriMesh t;
  t.V = m.V;
  t.F.reserve(m.F.size());
  for (int f = 0; f < m.num_faces(); ++f) {
    const auto& face = m.F[f];
    if (face.size() != 3)
      throw InvalidInput("to_tri_mesh: face " + std::to_string(f) + " has " + std::to_string(face.size()) +
                             " corners, a TriMesh takes triangles only",
                         "faces[" + std::to_string(f) + "]");
    t.F.push_back({face[0], face[1], face[2]});
  }
  return t;
}

TriTopology build_topology(const TriMesh& m) {
  const int nf = m.num_faces(), nv = m.num_vertices();
  TriTopology t;
  t.opposite.assign(3 * nf, -1);
  t.edge_of.assign(3 * nf, -1);
  t.vertex_halfedge.assign(nv, -1);
  t.is_boundary_vertex.assign(nv, 0);

  // Directed half-edge (tail, head) -> id; a repeat means two faces with the same orientation
  // on one edge (flipped patch or non-manifold fin).
  std::unordered_map<uint64_t, int> directed;
  directed.reserve(3 * nf);
  auto key = [](int a, int b) { return (uint64_t(uint32_t(a)) << 32) | uint32_t(b); };
  for (int h = 0; h < 3 * nf; ++h) {
    int a = tail_vertex(m, h), b = head_vertex(m, h);
    auto [it, inserted] = directed.emplace(key(a, b), h);
    if (!inserted)
      throw TopologyError("topology: edge (" + std::to_string(a) + ", " + std::to_string(b) +
                              ") is used twice in the same direction (faces " +
                              std::to_string(it->second / 3) + " and " + std::to_string(h / 3) +
                              "): non-manifold edge or inconsistent orientation",
                          "faces[" + std::to_string(h / 3) + "]");
  }
  for (int h = 0; h < 3 * nf; ++h) {
    auto it = directed.find(key(head_vertex(m, h), tail_vertex(m, h)));
    if (it != directed.end()) t.opposite[h] = it->second;
  }
  for (int h = 0; h < 3 * nf; ++h) {
    if (t.edge_of[h] >= 0) continue;
    int id = t.num_edges();
    t.edge_of[h] = id;
    if (t.opposite[h] >= 0) t.edge_of[t.opposite[h]] = id;
    t.edge_halfedges.push_back({h, t.opposite[h]});
  }
  // Outgoing half-edge per vertex, preferring the boundary one.
  std::vector<int> boundary_out(nv, -1);
  for (int h = 0; h < 3 * nf; ++h) {
    int v = tail_vertex(m, h);
    if (t.vertex_halfedge[v] < 0) t.vertex_halfedge[v] = h;
    if (t.opposite[h] < 0) {
      if (boundary_out[v] >= 0)
        throw TopologyError("topology: vertex " + std::to_string(v) +
                                " is non-manifold (two boundary fans meet there)",
                            "vertices[" + std::to_string(v) + "]");
      boundary_out[v] = h;
      t.is_boundary_vertex[v] = 1;
    }
  }
  for (int v = 0; v < nv; ++v)
    if (boundary_out[v] >= 0) t.vertex_halfedge[v] = boundary_out[v];
  // A manifold vertex has one fan: the sweep must visit every incident corner.
  std::vector<int> valence(nv, 0);
  for (int h = 0; h < 3 * nf; ++h) valence[tail_vertex(m, h)]++;
  for (int v = 0; v < nv; ++v) {
    if (t.vertex_halfedge[v] < 0) continue;
    int count = 0, h = t.vertex_halfedge[v];
    do {
      ++count;
      h = t.opposite[prev_halfedge(h)];
    } while (h >= 0 && h != t.vertex_halfedge[v] && count <= valence[v]);
    if (count != valence[v])
      throw TopologyError("topology: vertex " + std::to_string(v) +
                              " is non-manifold (its faces form several fans)",
                          "vertices[" + std::to_string(v) + "]");
  }
  // Boundary loops: follow boundary half-edges head to tail.
  std::vector<uint8_t> seen(3 * nf, 0);
  for (int h0 = 0; h0 < 3 * nf; ++h0) {
    if (t.opposite[h0] >= 0 || seen[h0]) continue;
    std::vector<int> loop;
    int h = h0;
    while (!seen[h]) {
      seen[h] = 1;
      loop.push_back(h);
      h = boundary_out[head_vertex(m, h)];
      if (h < 0) break;
    }
    t.boundary_loops.push_back(std::move(loop));
  }
  return t;
}

std::vector<int> outgoing_halfedges(const TriMesh&, const TriTopology& t, int v) {
  std::vector<int> out;
  int h0 = t.vertex_halfedge[v];
  if (h0 < 0) return out;
  int h = h0;
  do {
    out.push_back(h);
    h = t.opposite[prev_halfedge(h)];
  } while (h >= 0 && h != h0);
  return out;
}

int euler_characteristic(const TriMesh& m, const TriTopology& t) {
  int used = 0;
  for (int v : t.vertex_halfedge) used += v >= 0;
  return used - t.num_edges() + m.num_faces();
}

std::vector<int> face_components(const TriMesh& m, const TriTopology& t, int* count) {
  std::vector<int> comp(m.num_faces(), -1);
  int c = 0;
  std::vector<int> stack;
  for (int f0 = 0; f0 < m.num_faces(); ++f0) {
    if (comp[f0] >= 0) continue;
    comp[f0] = c;
    stack.push_back(f0);
    while (!stack.empty()) {
      int f = stack.back();
      stack.pop_back();
      for (int i = 0; i < 3; ++i) {
        int o = t.opposite[3 * f + i];
        if (o >= 0 && comp[o / 3] < 0) {
          comp[o / 3] = c;
          stack.push_back(o / 3);
        }
      }
    }
    ++c;
  }
  if (count) *count = c;
  return comp;
}

Vec3 face_normal(const TriMesh& m, int f) {
  const auto& F = m.F[f];
  Vec3 n = (m.V[F[1]] - m.V[F[0]]).cross(m.V[F[2]] - m.V[F[0]]);
  double l = n.norm();
  return l > 0 ? Vec3(n / l) : Vec3::Zero();
}

double face_area(const TriMesh& m, int f) {
  const auto& F = m.F[f];
  return 0.5 * (m.V[F[1]] - m.V[F[0]]).cross(m.V[F[2]] - m.V[F[0]]).norm();
}

double bbox_diagonal(const std::vector<Vec3>& V) {
  if (V.empty()) return 0.0;
  Vec3 lo = V[0], hi = V[0];
  for (const auto& p : V) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

double mean_edge_length(const TriMesh& m) {
  double sum = 0;
  for (const auto& f : m.F)
    for (int i = 0; i < 3; ++i) sum += (m.V[f[(i + 1) % 3]] - m.V[f[i]]).norm();
  return m.F.empty() ? 0.0 : sum / (3.0 * m.F.size());
}

double mean_edge_length(const PolyMesh& m) {
  double sum = 0;
  long sides = 0;
  for (const auto& f : m.F)
    for (size_t i = 0; i < f.size(); ++i, ++sides) sum += (m.V[f[(i + 1) % f.size()]] - m.V[f[i]]).norm();
  return sides > 0 ? sum / double(sides) : 0.0;
}

Normalization compute_normalization(const std::vector<Vec3>& V) {
  Normalization n;
  if (V.empty()) return n;
  Vec3 lo = V[0], hi = V[0];
  for (const auto& p : V) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  n.center = 0.5 * (lo + hi);
  double d = (hi - lo).norm();
  n.scale = d > 0 ? d : 1.0;
  return n;
}

}  // namespace dupin
