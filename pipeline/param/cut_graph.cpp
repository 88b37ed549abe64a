// Cut graph through the singularities (dual spanning tree, dangling branches pruned), combing of
// the 6-field along the tree, cut chains and per-vertex wedges (Nieser et al. 2012 §5,
// Bommes et al. 2009 MIQ §3; docs/method.md "Seamless parametrization").
#include "param/cut_graph.h"

#include <algorithm>
#include <string>

#include "core/errors.h"

namespace dupin::param_detail {

namespace {
int mod6(long k) { return static_cast<int>(((k % 6) + 6) % 6); }

void add_term(std::vector<std::pair<int, Mat2i>>& terms, int chain, const Mat2i& M) {
  for (auto& [c, A] : terms)
    if (c == chain) {
      A += M;
      return;
    }
  terms.emplace_back(chain, M);
  std::sort(terms.begin(), terms.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
}

[[noreturn]] void internal(const std::string& what) {
  throw SolverError("param: inconsistent cut layout: " + what);
}
}  // namespace

void halfedge_transition(const CutLayout& c, int h, int* k, Mat2i* S) {
  *k = 0;
  *S = Mat2i::Zero();
  if (h < 0 || h >= static_cast<int>(c.is_left.size())) return;
  const int ch = c.edge_chain_of_halfedge.empty() ? -1 : c.edge_chain_of_halfedge[h];
  if (ch < 0) return;
  const int kc = c.chains[ch].k;
  if (c.is_left[h]) {
    *k = kc;
    *S = Mat2i::Identity();
  } else {  // inverse of (R^kc, t): uv_left = R^{-kc} uv_right − R^{-kc} t
    *k = mod6(-kc);
    *S = -lattice_rotation(-kc);
  }
}

namespace {

constexpr double kPi = 3.14159265358979323846;

// Singular vertices and their indices from the field; boundary vertices must not be singular.
void mark_singular(const TriTopology& t, const FieldResult& field, int nv, CutLayout& L) {
  L.singular.assign(nv, 0);
  L.index_sixths.assign(nv, 0);
  if (field.vertex_index_sixths.size() == size_t(nv)) L.index_sixths = field.vertex_index_sixths;
  else
    for (const auto& s : field.singularities) L.index_sixths[s.vertex] = s.index_sixths;
  for (int v = 0; v < nv; ++v) {
    if (L.index_sixths[v] != 0 && t.is_boundary_vertex[v])
      throw InvalidInput("param: boundary vertex " + std::to_string(v) + " is marked singular");
    L.singular[v] = L.index_sixths[v] != 0;
  }
}

// Dual spanning tree by BFS from the lowest face of each component; combing along it. Returns
// the tree's edges (#E).
std::vector<uint8_t> comb_along_dual_tree(const TriTopology& t, const FieldResult& field, int nf,
                                          CutLayout& L) {
  L.face_component.assign(nf, -1);
  L.branch.assign(nf, 0);
  std::vector<uint8_t> in_tree(t.num_edges(), 0);
  std::vector<int> queue;
  queue.reserve(nf);
  for (int f0 = 0; f0 < nf; ++f0) {
    if (L.face_component[f0] >= 0) continue;
    const int comp = L.num_components++;
    L.root_face.push_back(f0);
    L.face_component[f0] = comp;
    queue.clear();
    queue.push_back(f0);
    for (size_t qi = 0; qi < queue.size(); ++qi) {
      const int f = queue[qi];
      for (int i = 0; i < 3; ++i) {
        const int h = 3 * f + i, o = t.opposite[h];
        if (o < 0) continue;
        const int g = face_of(o);
        if (L.face_component[g] >= 0) continue;
        L.face_component[g] = comp;
        L.branch[g] = mod6(L.branch[f] - field.period_jump[h]);
        in_tree[t.edge_of[h]] = 1;
        queue.push_back(g);
      }
    }
  }
  L.combed_angle.resize(nf);
  for (int f = 0; f < nf; ++f) L.combed_angle[f] = field.angle[f] + L.branch[f] * (kPi / 3);
  L.jump.assign(3 * nf, 0);
  for (int h = 0; h < 3 * nf; ++h) {
    const int o = t.opposite[h];
    if (o < 0) continue;
    L.jump[h] = field.period_jump[h] + L.branch[face_of(o)] - L.branch[face_of(h)];
  }
  return in_tree;
}

// Cut candidates: interior edges off the tree; prune dangling branches (boundary edges count
// in the degree, so the boundary acts as the root).
void prune_cut_graph(const TriMesh& m, const TriTopology& t, const std::vector<uint8_t>& in_tree,
                     CutLayout& L) {
  const int nv = m.num_vertices(), nf = m.num_faces(), ne = t.num_edges();
  std::vector<std::vector<int>> adj(nv);
  std::vector<int> deg(nv, 0);
  L.is_cut.assign(ne, 0);
  for (int e = 0; e < ne; ++e) {
    const int h = t.edge_halfedges[e][0];
    const int a = tail_vertex(m, h), b = head_vertex(m, h);
    const bool boundary = t.edge_halfedges[e][1] < 0;
    if (!boundary && in_tree[e]) continue;
    if (!boundary) L.is_cut[e] = 1;
    adj[a].push_back(e);
    adj[b].push_back(e);
    deg[a]++, deg[b]++;
  }
  std::vector<int> stack;
  for (int v = nv - 1; v >= 0; --v)
    if (deg[v] == 1 && !L.singular[v]) stack.push_back(v);
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    if (deg[v] != 1 || L.singular[v]) continue;
    int edge = -1;
    for (int e : adj[v])
      if (L.is_cut[e]) edge = e;
    if (edge < 0) continue;  // only a boundary edge left (cannot happen: boundary degree ≥ 2)
    L.is_cut[edge] = 0;
    const int h = t.edge_halfedges[edge][0];
    const int w = tail_vertex(m, h) == v ? head_vertex(m, h) : tail_vertex(m, h);
    deg[v]--, deg[w]--;
    if (deg[w] == 1 && !L.singular[w]) stack.push_back(w);
  }
  for (int h = 0; h < 3 * nf; ++h)
    if (t.opposite[h] >= 0 && !L.is_cut[t.edge_of[h]] && mod6(L.jump[h]) != 0)
      internal("uncut edge " + std::to_string(t.edge_of[h]) + " has rotation " +
               std::to_string(mod6(-L.jump[h])));
}

// Chains between nodes (singular, boundary or branching vertices of the cut graph); closed
// loops of degree-2 vertices start anywhere.
void trace_chains(const TriMesh& m, const TriTopology& t, const std::vector<std::vector<int>>& fan,
                  CutLayout& L) {
  const int nv = m.num_vertices(), nf = m.num_faces(), ne = t.num_edges();
  std::vector<int> cut_deg(nv, 0);
  for (int e = 0; e < ne; ++e)
    if (L.is_cut[e]) {
      const int h = t.edge_halfedges[e][0];
      cut_deg[tail_vertex(m, h)]++, cut_deg[head_vertex(m, h)]++;
    }
  std::vector<uint8_t> node(nv, 0);
  for (int v = 0; v < nv; ++v)
    node[v] = cut_deg[v] > 0 && (L.singular[v] || t.is_boundary_vertex[v] || cut_deg[v] != 2);
  L.chain_of_edge.assign(ne, -1);
  L.is_left.assign(3 * nf, 0);
  L.edge_chain_of_halfedge.assign(3 * nf, -1);
  auto walk = [&](int v, int h) {
    Chain c;
    c.v0 = v;
    c.k = mod6(-L.jump[h]);
    const int id = static_cast<int>(L.chains.size());
    while (true) {
      const int e = t.edge_of[h];
      L.chain_of_edge[e] = id;
      L.is_left[h] = 1;
      L.edge_chain_of_halfedge[h] = id;
      L.edge_chain_of_halfedge[t.opposite[h]] = id;
      c.left.push_back(h);
      if (mod6(-L.jump[h]) != c.k)
        internal("rotation changes along the cut at edge " + std::to_string(e));
      const int w = head_vertex(m, h);
      if (node[w]) {
        c.v1 = w;
        break;
      }
      int next = -1;
      for (int h2 : fan[w])
        if (L.is_cut[t.edge_of[h2]] && t.edge_of[h2] != e) next = h2;
      if (next < 0) internal("cut ends at vertex " + std::to_string(w));
      h = next;
    }
    L.chains.push_back(std::move(c));
  };
  for (int pass = 0; pass < 2; ++pass)
    for (int v = 0; v < nv; ++v) {
      if (pass == 1 && !node[v]) {  // closed loops of degree-2 vertices: start anywhere
        bool open = false;
        for (int h : fan[v]) open |= L.is_cut[t.edge_of[h]] && L.chain_of_edge[t.edge_of[h]] < 0;
        if (!open) continue;
        node[v] = 1;
      }
      if (!node[v]) continue;
      for (int h : fan[v])
        if (L.is_cut[t.edge_of[h]] && L.chain_of_edge[t.edge_of[h]] < 0) walk(v, h);
    }
}

// Wedges: walk each fan counter-clockwise, a new wedge after every cut crossing; the last
// crossing around an interior vertex closes it (a Closure) instead.
void build_wedges(const TriTopology& t, const std::vector<std::vector<int>>& fan, CutLayout& L) {
  const int nv = static_cast<int>(fan.size());
  L.corner_wedge.assign(t.opposite.size(), -1);
  for (int v = 0; v < nv; ++v) {
    const std::vector<int>& hs = fan[v];
    const int n = static_cast<int>(hs.size());
    if (n == 0) continue;
    const bool interior = !t.is_boundary_vertex[v];
    int start = 0;
    if (interior) {
      for (int j = 0; j < n; ++j)
        if (L.is_cut[t.edge_of[prev_halfedge(hs[j])]]) {
          start = (j + 1) % n;
          break;
        }
    }
    WedgeForm cur;
    cur.vertex = v;
    int wid = static_cast<int>(L.wedges.size());
    L.wedges.push_back(cur);
    bool any_cut = false;
    for (int s = 0; s < n; ++s) {
      const int j = (start + s) % n;
      L.corner_wedge[hs[j]] = wid;
      const int c = prev_halfedge(hs[j]);
      if (t.opposite[c] < 0 || !L.is_cut[t.edge_of[c]]) continue;
      any_cut = true;
      int k;
      Mat2i S;
      halfedge_transition(L, c, &k, &S);
      const Mat2i Rk = lattice_rotation(k);
      WedgeForm next;
      next.vertex = v;
      next.K = mod6(cur.K + k);
      for (const auto& [ch, M] : cur.terms) next.terms.emplace_back(ch, Rk * M);
      add_term(next.terms, L.chain_of_edge[t.edge_of[c]], S);
      if (interior && s == n - 1) {
        Closure cl;
        cl.vertex = v;
        cl.K = next.K;
        for (const auto& [ch, M] : next.terms)
          if (M != Mat2i::Zero()) cl.terms.emplace_back(ch, M);
        if (cl.K != mod6(L.index_sixths[v]))
          internal("vertex " + std::to_string(v) + " closes with rotation " +
                   std::to_string(cl.K) + " but has index " + std::to_string(L.index_sixths[v]));
        L.closures.push_back(std::move(cl));
      } else {
        cur = std::move(next);
        wid = static_cast<int>(L.wedges.size());
        L.wedges.push_back(cur);
      }
    }
    if (interior && !any_cut && L.singular[v] && mod6(L.index_sixths[v]) != 0)
      internal("singular vertex " + std::to_string(v) + " is not on the cut");
  }
}

}  // namespace

CutLayout compute_cut_layout(const TriMesh& m, const TriTopology& t, const FieldResult& field) {
  const int nf = m.num_faces(), nv = m.num_vertices();
  if (field.angle.size() != size_t(nf) || field.period_jump.size() != 3 * size_t(nf))
    throw InvalidInput("param: field has " + std::to_string(field.angle.size()) +
                       " faces, mesh has " + std::to_string(nf));
  CutLayout L;
  mark_singular(t, field, nv, L);
  const std::vector<uint8_t> in_tree = comb_along_dual_tree(t, field, nf, L);
  prune_cut_graph(m, t, in_tree, L);
  std::vector<std::vector<int>> fan(nv);
  for (int v = 0; v < nv; ++v) fan[v] = outgoing_halfedges(m, t, v);
  trace_chains(m, t, fan, L);
  build_wedges(t, fan, L);
  return L;
}

}  // namespace dupin::param_detail
