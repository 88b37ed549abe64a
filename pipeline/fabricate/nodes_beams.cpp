// Nodes and beams: the mesh's vertices and edges as a structure's connectors and members, with
// the angles that cut them (docs/fabrication.md "Nodes and beams").
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include "core/errors.h"
#include "fabricate/fabricate.h"

namespace dupin {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

double angle_between(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)) * kDeg; }

// Undirected edges in order of first use; faces[0] runs vertices[0] → [1].
std::vector<Beam> collect_beams(const PolyMesh& m) {
  std::vector<Beam> beams;
  std::unordered_map<uint64_t, int> index;
  auto key = [](int a, int b) { return (uint64_t(uint32_t(std::min(a, b))) << 32) | uint32_t(std::max(a, b)); };
  for (int f = 0; f < m.num_faces(); ++f) {
    const auto& F = m.F[f];
    for (size_t i = 0; i < F.size(); ++i) {
      const int a = F[i], b = F[(i + 1) % F.size()];
      if (a == b) continue;
      auto [it, added] = index.try_emplace(key(a, b), int(beams.size()));
      if (added) {
        Beam e;
        e.id = it->second;
        e.vertices = {a, b};
        e.faces = {f, -1};
        beams.push_back(e);
      } else if (beams[it->second].faces[1] < 0) {
        beams[it->second].faces[1] = f;
      } else {
        throw TopologyError("fabricate: edge " + std::to_string(a) + "-" + std::to_string(b) +
                                " is used by more than two faces", "faces[" + std::to_string(f) + "]");
      }
    }
  }
  return beams;
}

// Area-weighted mean of the incident panels' normals; +z for an isolated vertex.
std::vector<Vec3> node_axes(const PolyMesh& m, const std::vector<Panel>& panels) {
  std::vector<Vec3> n(m.V.size(), Vec3::Zero());
  for (const auto& p : panels)
    for (int v : p.vertices) n[v] += std::abs(p.area) * p.normal;
  for (auto& x : n) x = x.norm() > 0 ? x.normalized() : Vec3::UnitZ();
  return n;
}

// The node's beams sorted counter-clockwise around its axis, and the angles between neighbours.
void order_node(const PolyMesh& m, const std::vector<Beam>& beams, Node& node) {
  auto dir = [&](int e) {
    const Beam& b = beams[e];
    const int other = b.vertices[0] == node.id ? b.vertices[1] : b.vertices[0];
    return Vec3(m.V[other] - m.V[node.id]);
  };
  const Vec3& n = node.normal;
  if (node.beams.empty()) return;
  Vec3 u = dir(node.beams[0]);
  u -= u.dot(n) * n;
  if (!(u.norm() > 0)) u = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  u = (u - u.dot(n) * n).normalized();
  const Vec3 w = n.cross(u);
  auto polar = [&](int e) {
    const Vec3 d = dir(e);
    return std::atan2(d.dot(w), d.dot(u));
  };
  std::stable_sort(node.beams.begin(), node.beams.end(), [&](int a, int b) { return polar(a) < polar(b); });
  const size_t k = node.beams.size();
  if (k < 2) return;
  const size_t count = k == 2 ? 1 : k;
  for (size_t i = 0; i < count; ++i) node.angles.push_back(angle_between(dir(node.beams[i]), dir(node.beams[(i + 1) % k])));
}

void beam_angles(const PolyMesh& m, const std::vector<Panel>& panels, const std::vector<Node>& nodes, Beam& b) {
  const Vec3 e = m.V[b.vertices[1]] - m.V[b.vertices[0]];
  b.length = e.norm();
  const Vec3 t = b.length > 0 ? Vec3(e / b.length) : Vec3::Zero();
  if (b.faces[1] < 0) {
    b.dihedral_angle = std::nan("");
  } else {
    // fold of faces[1] against faces[0] about the edge as faces[0] runs along it: + away from the normals
    const Vec3& n0 = panels[b.faces[0]].normal;
    const Vec3& n1 = panels[b.faces[1]].normal;
    b.dihedral_angle = 180.0 - std::atan2(n0.cross(n1).dot(t), n0.dot(n1)) * kDeg;
  }
  const Vec3 pa = t.cross(nodes[b.vertices[0]].normal), pb = t.cross(nodes[b.vertices[1]].normal);
  b.node_axis_deviation = pa.norm() > 1e-12 && pb.norm() > 1e-12 ? angle_between(pa, pb) : 0.0;
}

}  // namespace

NodesBeams compute_nodes_beams(const PolyMesh& m, const std::vector<Panel>& panels) {
  NodesBeams out;
  out.beams = collect_beams(m);
  const std::vector<Vec3> axes = node_axes(m, panels);
  out.nodes.resize(m.V.size());
  for (int v = 0; v < m.num_vertices(); ++v) {
    out.nodes[v].id = v;
    out.nodes[v].normal = axes[v];
  }
  for (const auto& b : out.beams)
    for (int v : b.vertices) {
      out.nodes[v].beams.push_back(b.id);
      out.nodes[v].boundary = out.nodes[v].boundary || b.faces[1] < 0;
    }
  for (auto& node : out.nodes) {
    node.valence = int(node.beams.size());
    order_node(m, out.beams, node);
  }
  for (auto& b : out.beams) beam_angles(m, panels, out.nodes, b);
  return out;
}

}  // namespace dupin
