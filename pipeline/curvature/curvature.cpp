// Stage 1: normal-cycle shape operator (Cohen-Steiner & Morvan 2003), principal curvatures and
// directions per face, curvature classes (paper §6 "Curvature computation and classification").
#include "curvature/curvature.h"

#include "core/algorithms.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "core/errors.h"
#include "core/parallel.h"
#include "curvature/metric.h"
#include "curvature/sym2.h"

namespace dupin {

const char* to_string(CurvatureClass c) {
  switch (c) {
    case CurvatureClass::Planar: return "planar";
    case CurvatureClass::Elliptic: return "elliptic";
    case CurvatureClass::Parabolic: return "parabolic";
    case CurvatureClass::Hyperbolic: return "hyperbolic";
  }
  return "unknown";
}

namespace {

// Per undirected edge, everything the ball sweep needs, precomputed once: the sweep visits
// every edge ~30 times, so it must only clip, transport and accumulate.
struct EdgeData {
  double dual_area;  // (A_f1 + A_f2) / 3 (A_f / 3 on the boundary): Σ over edges = mesh area
  double s;          // β |e|, β the signed dihedral angle; 0 on boundary edges (no crease)
  Vec3 u;            // unit edge direction
  Vec3 n;            // edge normal, unit mean of the two face normals (u ⟂ n exactly)
};

// Length fraction of segment a→b inside the ball |x − c| ≤ R (exact sphere clip).
inline double inside_fraction(const Vec3& a, const Vec3& b, const Vec3& c, double R2) {
  const Vec3 d = b - a, o = a - c;
  const double A = d.squaredNorm(), B = o.dot(d), C = o.squaredNorm() - R2;
  if (A <= 0) return C <= 0 ? 1.0 : 0.0;
  const double disc = B * B - A * C;
  if (disc <= 0) return 0.0;
  const double s = std::sqrt(disc);
  const double t0 = std::max(0.0, (-B - s) / A), t1 = std::min(1.0, (-B + s) / A);
  return std::max(0.0, t1 - t0);
}

inline Eigen::Matrix3d cross_matrix(const Vec3& n) {
  Eigen::Matrix3d K;
  K << 0, -n.z(), n.y(), n.z(), 0, -n.x(), -n.y(), n.x(), 0;
  return K;
}

// Angle-weighted vertex normals (insensitive to how the fan is triangulated).
void angle_weighted_normals(const TriMesh& m, const std::vector<Vec3>& fn, std::vector<Vec3>& normal) {
  const int nv = m.num_vertices(), nf = m.num_faces();
  for (int f = 0; f < nf; ++f) {
    for (int i = 0; i < 3; ++i) {
      const Vec3 &p = m.V[m.F[f][i]], &q = m.V[m.F[f][(i + 1) % 3]], &r = m.V[m.F[f][(i + 2) % 3]];
      const Vec3 u = q - p, w = r - p;
      const double ang = std::atan2(u.cross(w).norm(), u.dot(w));
      normal[m.F[f][i]] += ang * fn[f];
    }
  }
  for (int v = 0; v < nv; ++v) {
    const double l = normal[v].norm();
    if (l > 0) normal[v] /= l;
  }
}

// One adjacency entry of the sweep graph: neighbour and edge (new ids) and the edge's data.
struct Adj {
  int w, e;
  EdgeData d;
};

// The mesh as the ball sweep reads it: vertices renumbered in BFS order, positions, normals and
// CSR adjacency with the edge data inline (each edge twice).
struct SweepGraph {
  std::vector<int> order;  // new id → input vertex
  std::vector<int> off;    // #V + 1 CSR offsets into adj
  std::vector<Adj> adj;
  std::vector<Vec3> P, N;  // positions and unit normals, new ids
};

// Edge data and the vertex → (neighbour, edge) adjacency, then the renumbered sweep graph.
SweepGraph build_sweep_graph(const TriMesh& m, const TriTopology& t, const std::vector<Vec3>& fn,
                             const std::vector<double>& fa, const std::vector<Vec3>& vertex_normal) {
  const int nv = m.num_vertices(), ne = t.num_edges();
  std::vector<EdgeData> E(ne);
  std::vector<std::array<int, 2>> ends(ne);
  std::vector<int> deg(nv + 1, 0);
  for (int e = 0; e < ne; ++e) {
    const int h = t.edge_halfedges[e][0], g = t.edge_halfedges[e][1];
    EdgeData& d = E[e];
    const int a = tail_vertex(m, h), b = head_vertex(m, h);
    ends[e] = {a, b};
    const Vec3 ev = m.V[b] - m.V[a];
    const double len = ev.norm();
    d.u = len > 0 ? Vec3(ev / len) : Vec3::Zero();
    d.n = fn[face_of(h)];
    d.s = 0;
    d.dual_area = fa[face_of(h)] / 3.0;  // boundary edge: its one face's share
    if (g >= 0 && len > 0) {
      const int f1 = face_of(h), f2 = face_of(g);
      d.dual_area = (fa[f1] + fa[f2]) / 3.0;
      // Signed dihedral angle: positive where the edge is convex w.r.t. the outward normals,
      // i.e. f2's far corner lies below f1's plane.
      const Vec3& n1 = fn[f1];
      const Vec3& n2 = fn[f2];
      double beta = std::atan2(n1.cross(n2).norm(), n1.dot(n2));
      const Vec3 far2 = m.V[m.F[f2][(corner_of(g) + 2) % 3]];
      if ((far2 - m.V[a]).dot(n1) > 0) beta = -beta;
      d.s = beta * len;
      const Vec3 ns = n1 + n2;
      if (ns.norm() > 1e-12) d.n = ns.normalized();
    }
    deg[a + 1]++;
    deg[b + 1]++;
  }
  for (int v = 0; v < nv; ++v) deg[v + 1] += deg[v];
  std::vector<int> adj_tmp(deg[nv]), adj_tmp_e(deg[nv]);
  {
    std::vector<int> fill(deg.begin(), deg.end() - 1);
    for (int e = 0; e < ne; ++e) {
      const auto [a, b] = ends[e];
      adj_tmp[fill[a]] = b;
      adj_tmp_e[fill[a]++] = e;
      adj_tmp[fill[b]] = a;
      adj_tmp_e[fill[b]++] = e;
    }
  }

  // The sweep is memory-bound, and file vertex orders are often scattered: renumber vertices
  // and edges in BFS order and store positions, normals and the edge data inline in CSR
  // adjacency (each edge twice), so consecutive balls read mostly the same, contiguous memory
  // (≈1.4× faster than the input order on scanned meshes such as eight.off, fertility.off).
  SweepGraph G;
  std::vector<int>& order = G.order;
  std::vector<int> newid(nv, -1);
  order.reserve(nv);
  for (int s0 = 0; s0 < nv; ++s0) {
    if (newid[s0] >= 0) continue;
    newid[s0] = static_cast<int>(order.size());
    order.push_back(s0);
    for (size_t i = order.size() - 1; i < order.size(); ++i)
      for (int k = deg[order[i]]; k < deg[order[i] + 1]; ++k)
        if (newid[adj_tmp[k]] < 0) {
          newid[adj_tmp[k]] = static_cast<int>(order.size());
          order.push_back(adj_tmp[k]);
        }
  }
  G.off.assign(nv + 1, 0);
  G.adj.resize(deg[nv]);
  G.P.resize(nv);
  G.N.resize(nv);
  {
    std::vector<int> enew(ne, -1);
    int ecount = 0;
    for (int i = 0; i < nv; ++i) {
      const int v = order[i];
      G.P[i] = m.V[v];
      G.N[i] = vertex_normal[v];
      G.off[i + 1] = G.off[i] + (deg[v + 1] - deg[v]);
      for (int k = deg[v], j = G.off[i]; k < deg[v + 1]; ++k, ++j) {
        const int e = adj_tmp_e[k];
        if (enew[e] < 0) enew[e] = ecount++;
        G.adj[j] = Adj{newid[adj_tmp[k]], enew[e], E[e]};
      }
    }
  }
  return G;
}

// Ball sweep per vertex: BFS through vertices inside the ball (so the ball stays connected
// on the surface: "geodesic-ish"), every edge incident to such a vertex clipped to the ball.
// The curvature measure of a polyhedral surface lives on its interior edges; boundary edges
// are not creases and add only area. The denominator is the area of the ball's part of the
// surface (edge-dual areas clipped like the edges), so a half-ball at an open edge is
// normalised by the area it really covers. (Dropping the boundary faces' share instead
// doubles the error at open edges: measured on z = xy and the open cylinder.)
void sweep_shape_operators(const SweepGraph& G, int ne, double R2, const CancelToken* cancel,
                           std::vector<Eigen::Matrix3d>& shape_operator) {
  const int nv = static_cast<int>(G.P.size());
  const std::vector<int>& off = G.off;
  const std::vector<Adj>& adj = G.adj;
  const std::vector<Vec3>& P = G.P;
  // Vertices in parallel chunks; each vertex's result is its own, so the chunks (eight at most,
  // each with its own marks: the vertex whose ball saw the item) do not change it.
  parallel_for(nv, std::max(1024, (nv + 7) / 8), [&](int, int first, int end) {
    std::vector<int> vstamp(size_t(nv), -1), estamp(size_t(ne), -1), queue;
    queue.reserve(256);
    for (int v = first; v < end; ++v) {
      if (((v - first) & 1023) == 0) check_cancel(cancel, "curvature");
      if (off[v + 1] == off[v]) continue;  // isolated vertex: no neighbourhood, zero curvature
      const Vec3 c = P[v];
      const Vec3 nv_v = G.N[v];
      double acc[6] = {0, 0, 0, 0, 0, 0}, area = 0;
      queue.clear();
      queue.push_back(v);
      vstamp[v] = v;
      for (size_t qi = 0; qi < queue.size(); ++qi) {
        const int u = queue[qi];
        for (int k = off[u]; k < off[u + 1]; ++k) {
          const Adj& a = adj[k];
          const int w = a.w;
          const bool w_in = (P[w] - c).squaredNorm() <= R2;
          if (w_in && vstamp[w] != v) {
            vstamp[w] = v;
            queue.push_back(w);
          }
          if (estamp[a.e] == v) continue;
          estamp[a.e] = v;
          const EdgeData& d = a.d;
          // u is inside; the edge is whole when w is inside too (ball is convex).
          const double frac = w_in ? 1.0 : inside_fraction(P[u], P[w], c, R2);
          if (frac <= 0) continue;
          // Transport the edge direction into the tangent plane at v by the minimal rotation
          // n_e → n_v instead of projecting it: projection loses the tilted edges' weight
          // (a whole-sphere ball would keep only 2/3 of the trace), rotation keeps |ē| = 1.
          const double cth = d.n.dot(nv_v);
          if (cth <= -0.5) continue;  // the ball wrapped around to a back side: not this sheet
          // Rodrigues with axis·sin = n_e × n_v: R u = cos·u + (ax × u) + ax (ax·u) / (1 + cos).
          const Vec3 ax = d.n.cross(nv_v);
          const Vec3 ut = cth * d.u + ax.cross(d.u) + (ax.dot(d.u) / (1.0 + cth)) * ax;
          const double s = frac * d.s;
          acc[0] += s * ut.x() * ut.x();
          acc[1] += s * ut.x() * ut.y();
          acc[2] += s * ut.x() * ut.z();
          acc[3] += s * ut.y() * ut.y();
          acc[4] += s * ut.y() * ut.z();
          acc[5] += s * ut.z() * ut.z();
          area += frac * d.dual_area;
        }
      }
      if (area <= 0) continue;
      Eigen::Matrix3d T;
      T << acc[0], acc[1], acc[2], acc[1], acc[3], acc[4], acc[2], acc[4], acc[5];
      T /= area;
      // The normal-cycle tensor has the principal curvatures on swapped axes (an edge along the
      // min-curvature direction carries the bending across it); the quarter turn n× swaps them
      // back and also removes the normal component: S = [n]× T [n]×ᵀ.
      const Eigen::Matrix3d K = cross_matrix(nv_v);
      Eigen::Matrix3d S = K * T * K.transpose();
      shape_operator[G.order[v]] = 0.5 * (S + S.transpose());
    }
  });
}

// Faces: mean of the corners' shape operators, restricted to the face plane.
void face_curvatures(const TriMesh& m, CurvatureResult& res) {
  for (int f = 0; f < m.num_faces(); ++f) {
    const FaceFrame fr = face_frame(m, f);
    const Eigen::Matrix3d S = (res.vertex_shape_operator[m.F[f][0]] +
                               res.vertex_shape_operator[m.F[f][1]] +
                               res.vertex_shape_operator[m.F[f][2]]) / 3.0;
    Eigen::Matrix<double, 3, 2> B;
    B.col(0) = fr.e1;
    B.col(1) = fr.e2;
    const Eigen::Matrix2d S2 = B.transpose() * S * B;
    const sym2::Eig eg = sym2::eig(S2);
    res.k_min[f] = eg.l0;
    res.k_max[f] = eg.l1;
    res.d_min[f] = B * eg.u0;
    res.d_max[f] = B * eg.u1;
    res.rho[f] = std::hypot(eg.l0, eg.l1);
  }
}

// Classification (see CurvatureOptions for the guarded quantile rule).
void classify_faces(const CurvatureOptions& opt, CurvatureResult& res) {
  const double rho_ref = quantile(res.rho, opt.rho_ref_quantile);
  const double rho_med = quantile(res.rho, 0.5);
  res.rho_planar_threshold =
      opt.delta_min > 0 ? std::min(quantile(res.rho, opt.delta_min), opt.planar_relative * rho_ref)
                        : -1.0;
  // Strict "<" for the absolute floor: planar_absolute = 0 disables it.
  const bool abs_floor_wins = opt.planar_absolute > 0 && opt.planar_absolute > res.rho_planar_threshold;
  if (abs_floor_wins) res.rho_planar_threshold = std::nextafter(opt.planar_absolute, 0.0);
  res.rho_curved_threshold =
      opt.delta_max > 0
          ? std::max(quantile(res.rho, 1.0 - opt.delta_max), opt.curved_relative * rho_med)
          : std::numeric_limits<double>::infinity();
  for (size_t f = 0; f < res.rho.size(); ++f) {
    const double rho = res.rho[f];
    if (rho <= res.rho_planar_threshold) {
      res.face_class[f] = CurvatureClass::Planar;
      continue;
    }
    const double a = std::abs(res.k_min[f]), b = std::abs(res.k_max[f]);
    if (std::min(a, b) < opt.tau * std::max(a, b))
      res.face_class[f] = CurvatureClass::Parabolic;
    else
      res.face_class[f] = res.k_min[f] * res.k_max[f] > 0 ? CurvatureClass::Elliptic
                                                          : CurvatureClass::Hyperbolic;
    res.highly_curved[f] = rho >= res.rho_curved_threshold && rho > opt.curved_relative * rho_med;
  }
}


// The mesh cut open along the feature edges: a crease vertex gets one copy per side (per fan of
// faces between two creases), so that the ball sweep never reaches across a crease and each side
// has its own normal there; a crease that ends inside the surface stays joined at its end, where
// the ball may go round it. Corners of a vertex joined by a smooth edge share a copy.
struct CutMesh {
  TriMesh mesh;
  std::vector<int> source;  // cut vertex → input vertex (the first copy keeps the input's id)
};

CutMesh cut_along_features(const TriMesh& m, const TriTopology& t, const std::vector<uint8_t>& feature_edge) {
  const int nh = 3 * m.num_faces();
  std::vector<int> parent(nh);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int h) {
    while (parent[h] != h) h = parent[h] = parent[parent[h]];
    return h;
  };
  auto unite = [&](int a, int b) { parent[find(a)] = find(b); };
  for (int e = 0; e < t.num_edges(); ++e) {
    const auto [h, g] = t.edge_halfedges[e];
    if (g < 0 || feature_edge[e]) continue;
    unite(h, next_halfedge(g));  // the tail of h, in both faces
    unite(next_halfedge(h), g);  // the head of h, in both faces
  }
  CutMesh cut;
  cut.mesh = m;
  cut.source.resize(m.num_vertices());
  std::iota(cut.source.begin(), cut.source.end(), 0);
  std::vector<int> copy_of(nh, -1);
  std::vector<uint8_t> taken(m.num_vertices(), 0);
  for (int h = 0; h < nh; ++h) {
    const int root = find(h), v = m.F[face_of(h)][corner_of(h)];
    if (copy_of[root] < 0) {
      if (!taken[v]) {
        taken[v] = 1;
        copy_of[root] = v;
      } else {
        copy_of[root] = cut.mesh.num_vertices();
        cut.mesh.V.push_back(m.V[v]);
        cut.source.push_back(v);
      }
    }
    cut.mesh.F[face_of(h)][corner_of(h)] = copy_of[root];
  }
  return cut;
}

// Every stage of the analysis on one (possibly cut) mesh; `R` is the ball radius.
CurvatureResult curvature_of(const TriMesh& m, const TriTopology& t, const CurvatureOptions& opt, double R,
                             const CancelToken* cancel) {
  const int nv = m.num_vertices(), nf = m.num_faces();
  CurvatureResult res;
  res.vertex_shape_operator.assign(nv, Eigen::Matrix3d::Zero());
  res.vertex_normal.assign(nv, Vec3::Zero());
  res.k_min.assign(nf, 0.0);
  res.k_max.assign(nf, 0.0);
  res.d_min.assign(nf, Vec3::Zero());
  res.d_max.assign(nf, Vec3::Zero());
  res.face_class.assign(nf, CurvatureClass::Planar);
  res.highly_curved.assign(nf, 0);
  res.rho.assign(nf, 0.0);
  res.ball_radius = R;
  if (nf == 0) return res;
  std::vector<Vec3> fn(nf);
  std::vector<double> fa(nf);
  for (int f = 0; f < nf; ++f) {
    fn[f] = face_normal(m, f);
    fa[f] = face_area(m, f);
  }
  angle_weighted_normals(m, fn, res.vertex_normal);
  const SweepGraph G = build_sweep_graph(m, t, fn, fa, res.vertex_normal);
  sweep_shape_operators(G, t.num_edges(), R * R, cancel, res.vertex_shape_operator);
  face_curvatures(m, res);
  classify_faces(opt, res);
  return res;
}

}  // namespace

CurvatureResult compute_curvature(const TriMesh& m, const TriTopology& t,
                                  const CurvatureOptions& opt, const CancelToken* cancel,
                                  const std::vector<uint8_t>* feature_edge) {
  check_options(opt);
  if (m.num_faces() == 0) return curvature_of(m, t, opt, 0, cancel);
  const double mel = mean_edge_length(m);
  if (!(mel > 0)) throw InvalidInput("curvature: mesh has zero mean edge length");
  const double R = opt.radius * mel;
  if (!feature_edge || std::find(feature_edge->begin(), feature_edge->end(), 1) == feature_edge->end())
    return curvature_of(m, t, opt, R, cancel);
  const CutMesh cut = cut_along_features(m, t, *feature_edge);
  CurvatureResult res = curvature_of(cut.mesh, build_topology(cut.mesh), opt, R, cancel);
  // Faces keep their ids; a crease vertex reports the side of its first copy.
  res.vertex_shape_operator.resize(m.num_vertices());
  res.vertex_normal.resize(m.num_vertices());
  return res;
}

std::vector<std::array<uint8_t, 3>> class_colors(const CurvatureResult& c) {
  std::vector<std::array<uint8_t, 3>> out(c.face_class.size());
  for (size_t f = 0; f < out.size(); ++f) {
    std::array<uint8_t, 3> col;
    switch (c.face_class[f]) {
      case CurvatureClass::Planar: col = {190, 190, 190}; break;
      case CurvatureClass::Elliptic: col = {220, 60, 50}; break;
      case CurvatureClass::Parabolic: col = {60, 180, 75}; break;
      case CurvatureClass::Hyperbolic: col = {50, 90, 220}; break;
    }
    if (f < c.highly_curved.size() && c.highly_curved[f])
      for (auto& x : col) x = static_cast<uint8_t>(x * 0.55);
    out[f] = col;
  }
  return out;
}

std::vector<std::pair<Vec3, Vec3>> direction_segments(const TriMesh& m, const CurvatureResult& c,
                                                      double length) {
  if (length <= 0) length = 0.4 * mean_edge_length(m);
  std::vector<std::pair<Vec3, Vec3>> out;
  out.reserve(2 * m.F.size());
  for (int f = 0; f < m.num_faces(); ++f) {
    const Vec3 ctr = (m.V[m.F[f][0]] + m.V[m.F[f][1]] + m.V[m.F[f][2]]) / 3.0;
    const Vec3 a = 0.5 * length * c.d_max[f], b = 0.5 * length * c.d_min[f];
    out.emplace_back(ctr - a, ctr + a);
    out.emplace_back(ctr - b, ctr + b);
  }
  return out;
}

}  // namespace dupin
