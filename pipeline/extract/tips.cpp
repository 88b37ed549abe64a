// Tips: where a feature curve (or, with boundary alignment, the boundary) runs between two rows
// of cells, it cuts each cell's outermost corner off as a small triangle — the cell's "tip" on the
// far side of the curve (or a sliver of a cell beyond the boundary). Moving the tip's apex onto
// the curve and dropping the triangle turns the row on either side into bricks: hexagons with
// three collinear vertices on the curve, every vertex of degree 3, the curve a chain of edges.
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "extract/phases.h"
#include "core/geometry.h"

namespace dupin::extract_detail {

namespace {

// A tip's apex is at most this far from its base, relative to the base's length (a lattice tip
// is 0.29 whatever the height at which the curve cuts it; larger ones are cells cut in half).
constexpr double kMaxTipAspect = 0.6;

struct EdgeFaces {
  int count = 0;
  int face[2] = {-1, -1};
};

using EdgeMap = std::unordered_map<uint64_t, EdgeFaces>;

uint64_t edge_key(int a, int b) { return pair_key(std::min(a, b), std::max(a, b)); }

EdgeMap edge_faces(const PolyMesh& pm) {
  EdgeMap edges;
  for (int f = 0; f < pm.num_faces(); ++f) {
    const auto& F = pm.F[f];
    for (size_t i = 0; i < F.size(); ++i) {
      EdgeFaces& e = edges[edge_key(F[i], F[(i + 1) % F.size()])];
      if (e.count < 2) e.face[e.count] = f;
      ++e.count;
    }
  }
  return edges;
}

struct Tip {
  int face = -1, apex = -1, owner = -1;  // owner: the cell across a feature base (-1 at the boundary)
  int base_first = -1, base_last = -1;   // base ends, in the tip's order (apex → first ... last → apex)
};

double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b, double* t) {
  *t = segment_parameter(p, a, b);
  return (p - (a + *t * (b - a))).norm();
}

// Face f is a tip when all its vertices but one lie on the line (feature or boundary, one kind),
// its base edges all lie on it, and its apex is a free degree-3 hex vertex close to the base.
bool find_tip(const HexMesh& out, const EdgeMap& edges, const std::vector<int>& degree, int f,
              bool feature_tips, bool boundary_tips, Tip* tip) {
  const auto& F = out.mesh.F[f];
  const int n = static_cast<int>(F.size());
  if (n < 3) return false;
  int apex_pos = -1;
  for (int i = 0; i < n; ++i) {
    const HexVertex& hv = out.vertex_info[F[i]];
    if (!hv.feature && !hv.boundary) {
      if (apex_pos >= 0) return false;
      apex_pos = i;
    }
  }
  if (apex_pos < 0) return false;
  const int apex = F[apex_pos];
  if (!out.vertex_info[apex].hex || degree[apex] != 3) return false;
  int owner = -2;
  bool on_boundary = false, on_feature = false;
  for (int k = 1; k + 1 < n; ++k) {  // base edges: consecutive vertices after the apex
    const int a = F[(apex_pos + k) % n], b = F[(apex_pos + k + 1) % n];
    const EdgeFaces& e = edges.at(edge_key(a, b));
    if (e.count == 1) {
      on_boundary = true;
    } else if (e.count == 2 && out.vertex_info[a].feature && out.vertex_info[b].feature) {
      on_feature = true;
      const int other = e.face[0] == f ? e.face[1] : e.face[0];
      if (owner != -2 && owner != other) return false;
      owner = other;
    } else {
      return false;
    }
  }
  if (on_boundary == on_feature || (on_boundary && !boundary_tips) || (on_feature && !feature_tips)) return false;
  const int first = F[(apex_pos + 1) % n], last = F[(apex_pos + n - 1) % n];
  const Vec3& p = out.mesh.V[apex];
  double t;
  const double height = point_segment_distance(p, out.mesh.V[first], out.mesh.V[last], &t);
  const double base = (out.mesh.V[last] - out.mesh.V[first]).norm();
  if (!(base > 0) || height > kMaxTipAspect * base) return false;
  // A base that turns (a corner of the boundary) stays: the apex on the chord would cut the
  // corner off. (Bent creases are left by keep_curved_creases.)
  if (on_boundary)
    for (int k = 2; k + 1 < n; ++k) {
      double u;
      if (point_segment_distance(out.mesh.V[F[(apex_pos + k) % n]], out.mesh.V[first], out.mesh.V[last], &u) > 1e-6 * base)
        return false;
    }
  *tip = {f, apex, on_feature ? owner : -1, first, last};
  return true;
}

// The base as the owner cell walks it (reversed), and the apex put on the base segment nearest
// to it; returns false (nothing changed) when the owner does not contain the base in one run.
bool insert_apex(HexMesh& out, const Tip& tip) {
  const auto& T = out.mesh.F[tip.face];
  std::vector<int>& A = out.mesh.F[tip.owner];
  const int na = static_cast<int>(A.size());
  const int start = static_cast<int>(std::find(A.begin(), A.end(), tip.base_last) - A.begin());
  if (start == na) return false;
  // In the owner the base runs last → ... → first (opposite orientation to the tip).
  std::vector<int> run;
  const int nt = static_cast<int>(T.size());
  const int apex_pos = static_cast<int>(std::find(T.begin(), T.end(), tip.apex) - T.begin());
  for (int k = nt - 1; k >= 1; --k) run.push_back(T[(apex_pos + k) % nt]);
  for (size_t k = 0; k < run.size(); ++k)
    if (A[(start + k) % na] != run[k]) return false;
  const Vec3 p = out.mesh.V[tip.apex];
  double best = 1e300, best_t = 0;
  size_t best_k = 0;
  for (size_t k = 0; k + 1 < run.size(); ++k) {
    double t;
    const double d = point_segment_distance(p, out.mesh.V[run[k]], out.mesh.V[run[k + 1]], &t);
    if (d < best) best = d, best_t = t, best_k = k;
  }
  const Vec3& a = out.mesh.V[run[best_k]];
  const Vec3& b = out.mesh.V[run[best_k + 1]];
  out.mesh.V[tip.apex] = a + best_t * (b - a);
  A.insert(A.begin() + (start + best_k + 1) % na, tip.apex);  // at 0: between the last and the first
  return true;
}

// The apex on the boundary between its base ends (the triangle beyond it is dropped).
void move_apex_to_boundary(HexMesh& out, const Tip& tip) {
  const Vec3& a = out.mesh.V[tip.base_first];
  const Vec3& b = out.mesh.V[tip.base_last];
  double t;
  point_segment_distance(out.mesh.V[tip.apex], a, b, &t);
  out.mesh.V[tip.apex] = a + t * (b - a);
}

// Where two tips on either side of a crease share a base vertex, collapsing both joins their
// corners by one straight edge and the two faces beside it share three crease points: a fold is
// only possible if those are collinear. Where the crease bends there (its base vertex farther
// than kStraight × the new edge from it) both tips stay as they are.
void keep_curved_creases(const HexMesh& out, const std::vector<Tip>& tips, std::vector<uint8_t>& is_tip) {
  constexpr double kStraight = 1e-5;
  std::unordered_map<int, std::vector<int>> tips_at;  // crease base vertex → tips (indices)
  std::vector<Vec3> apex_at(tips.size());
  for (size_t k = 0; k < tips.size(); ++k) {
    const Tip& tip = tips[k];
    if (tip.owner < 0) continue;
    const Vec3& a = out.mesh.V[tip.base_first];
    const Vec3& b = out.mesh.V[tip.base_last];
    double t;
    point_segment_distance(out.mesh.V[tip.apex], a, b, &t);
    apex_at[k] = a + t * (b - a);
    for (int v : out.mesh.F[tip.face])
      if (v != tip.apex) tips_at[v].push_back(int(k));
  }
  for (const auto& [v, ks] : tips_at) {
    if (ks.size() != 2) continue;
    double t;
    const Vec3 &p = apex_at[ks[0]], &q = apex_at[ks[1]];
    if (point_segment_distance(out.mesh.V[v], p, q, &t) > kStraight * (p - q).norm())
      is_tip[tips[ks[0]].face] = is_tip[tips[ks[1]].face] = 0;
  }
}

// Drops the vertices no face uses any more and renumbers the rest (and the lines of motion).
void compact_vertices(HexMesh& out) {
  PolyMesh& pm = out.mesh;
  std::vector<int> new_id(pm.num_vertices(), -1);
  for (const auto& F : pm.F)
    for (int v : F) new_id[v] = 0;
  int n = 0;
  for (int& id : new_id)
    if (id == 0) id = n++;
  std::vector<Vec3> V(n);
  std::vector<HexVertex> info(n);
  for (int v = 0; v < pm.num_vertices(); ++v) {
    if (new_id[v] < 0) continue;
    V[new_id[v]] = pm.V[v];
    info[new_id[v]] = out.vertex_info[v];
    for (int& w : info[new_id[v]].neighbor)
      if (w >= 0) w = new_id[w];
  }
  for (auto& F : pm.F)
    for (int& v : F) v = new_id[v];
  pm.V = std::move(V);
  out.vertex_info = std::move(info);
}

}  // namespace

void collapse_tips(HexMesh& out, bool feature_tips, bool boundary_tips) {
  PolyMesh& pm = out.mesh;
  const int nv = pm.num_vertices(), nf = pm.num_faces();
  EdgeMap edges = edge_faces(pm);
  std::vector<int> degree(nv, 0);
  for (const auto& [key, e] : edges) ++degree[key >> 32], ++degree[key & 0xffffffffu];
  std::vector<Tip> tips;
  std::vector<uint8_t> is_tip(nf, 0);
  for (int f = 0; f < nf; ++f) {
    Tip tip;
    if (find_tip(out, edges, degree, f, feature_tips, boundary_tips, &tip)) tips.push_back(tip), is_tip[f] = 1;
  }
  keep_curved_creases(out, tips, is_tip);
  std::vector<uint8_t> removed(nf, 0);
  std::vector<uint8_t> base_vertex(nv, 0);
  for (const Tip& tip : tips) {
    if (!is_tip[tip.face]) continue;
    if (tip.owner >= 0 && is_tip[tip.owner]) continue;  // two tips facing each other: leave both
    if (tip.owner >= 0) {
      if (!insert_apex(out, tip)) continue;
    } else {
      move_apex_to_boundary(out, tip);
    }
    removed[tip.face] = 1;
    for (int v : pm.F[tip.face])
      if (v != tip.apex) base_vertex[v] = 1;
    HexVertex& hv = out.vertex_info[tip.apex];
    const HexVertex& ref = out.vertex_info[tip.base_first];
    hv.feature = tip.owner >= 0;
    hv.boundary = tip.owner < 0;
    hv.hex = false;
    hv.face = ref.face;
    hv.bary = ref.bary;
    ++out.report.collapsed_tips;
  }
  if (out.report.collapsed_tips == 0) return;
  // Base vertices left between exactly two neighbours on a straight run disappear.
  std::vector<std::vector<int>> kept;
  std::vector<HexFace> kept_info;
  for (int f = 0; f < nf; ++f)
    if (!removed[f]) kept.push_back(std::move(pm.F[f])), kept_info.push_back(out.face_info[f]);
  pm.F = std::move(kept);
  out.face_info = std::move(kept_info);
  edges = edge_faces(pm);
  degree.assign(nv, 0);
  for (const auto& [key, e] : edges) ++degree[key >> 32], ++degree[key & 0xffffffffu];
  for (auto& F : pm.F) {
    std::vector<int> g;
    for (int v : F)
      if (!(base_vertex[v] && degree[v] == 2 && !out.vertex_info[v].feature_corner)) g.push_back(v);
    if (g.size() >= 3) F = std::move(g);
  }
  compact_vertices(out);
}

}  // namespace dupin::extract_detail
