// Stage 6, phases 6–7: the output polygon mesh over the stitched cells, per-face and per-vertex
// information, and each hex vertex's lines of motion with the alternative positions reshaping
// chooses from (paper §6 "Hex-Mesh Generation", "Reshaping"; Fig. 3).
#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <unordered_map>

#include "extract/phases.h"

namespace dupin::extract_detail {
namespace {

// Hex edges at an "up" vertex (a+⅓, b+⅓), times 3; a "down" vertex has the negatives.
constexpr int kE[3][2] = {{1, -2}, {-2, 1}, {1, 1}};

// +1 at an "up" hex vertex, −1 at a "down" one.
int up_sign(const OverlayPoint& g) { return ((g.H[0] % 3) + 3) % 3 == 1 ? 1 : -1; }

struct Located {
  int face;
  Vec3 bary;
};

// Straight walk in the parametrization from s toward p (both in f's chart, s inside f), across
// triangle edges through their transitions; stops on the input boundary.
Located walk(const TriTopology& t, const ParamResult& param, int f, Vec2 s, Vec2 p) {
  Located last{f, barycentric(param.uv[f], s)};
  for (int step = 0; step < 256; ++step) {
    const auto& P = param.uv[f];
    const Vec2 e1 = P[1] - P[0], e2 = P[2] - P[0];
    if (!(e1[0] * e2[1] - e1[1] * e2[0] > 0)) return last;  // flipped/degenerate: stop before it
    const Vec3 bp = barycentric(P, p);
    if (bp.minCoeff() >= -1e-12) return {f, bp};
    const Vec3 bs = barycentric(P, s);
    // Exit edge: the first barycentric coordinate to hit zero along s → p.
    int exit = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int c = 0; c < 3; ++c) {
      if (bp[c] >= 0) continue;
      const double lam = std::max(0.0, bs[c]) / (std::max(0.0, bs[c]) - bp[c]);
      if (lam < best) best = lam, exit = c;
    }
    const Vec2 x = s + best * (p - s);
    // Corner c is opposite half-edge (c+1)%3 (from corner c+1 to c+2).
    const int h = 3 * f + (exit + 1) % 3;
    const int o = t.opposite[h];
    if (o < 0) {
      Vec3 b = barycentric(P, x).cwiseMax(0.0);
      return {f, b / b.sum()};
    }
    const Eigen::Matrix2d R = lattice_rotation(param.rotation[h]).cast<double>();
    const Vec2 tr = param.translation[h].cast<double>();
    {
      Vec3 b = barycentric(P, x).cwiseMax(0.0);
      last = {f, b / b.sum()};
    }
    s = R * x + tr;
    p = R * p + tr;
    f = o / 3;
  }
  const Vec3 b = barycentric(param.uv[f], s).cwiseMax(0.0);
  return {f, b / b.sum()};
}

// Direction, in the home chart of point u, from u along segment s, which leaves u (forward) or
// ends at u (backward); zero on fill sides and where no chart change is known.
Vec2 home_direction(const TriTopology& t, const ParamResult& param, const Overlay& ov, int u_point, int s,
                    bool forward) {
  if (ov.seg_support[s] >= kFillSupport) return Vec2::Zero();
  const int sn = seg_next(ov, s);
  Vec2 d = forward ? Vec2(ov.seg_uv[sn] - ov.seg_uv[s]) : Vec2(ov.seg_uv[s] - ov.seg_uv[sn]);
  const OverlayPoint& g = ov.points[u_point];
  const int pf = ov.pieces[ov.seg_piece[s]].face;
  if (pf != g.face) {
    // Only edge points have pieces in another face: the other side of their edge.
    int h = -1;
    for (int i = 0; i < 3; ++i)
      if (t.edge_of[3 * pf + i] == g.edge) h = 3 * pf + i;
    if (h < 0) return Vec2::Zero();
    d = lattice_rotation(param.rotation[h]).cast<double>() * d;
  }
  return d;
}

}  // namespace

void build_output_mesh(Overlay& ov, HexMesh& out) {
  const int npt = static_cast<int>(ov.points.size());
  ov.vid.assign(npt, -1);
  PolyMesh& pm = out.mesh;
  for (int c = 0; c < static_cast<int>(ov.cell_piece.size()); ++c) {
    std::vector<int> fv;
    for (int k : ov.corners[c]) {
      const int p = ov.seg_point[ov.loops[c][k]];
      if (ov.vid[p] < 0) {
        ov.vid[p] = pm.num_vertices();
        pm.V.push_back(ov.points[p].pos);
      }
      fv.push_back(ov.vid[p]);
    }
    pm.F.push_back(std::move(fv));
  }
  ov.point_of_vid.assign(pm.num_vertices(), 0);
  for (int p = 0; p < npt; ++p)
    if (ov.vid[p] >= 0) ov.point_of_vid[ov.vid[p]] = p;
}

void set_face_info(const TriMesh& m, const TriTopology& t, const CurvatureResult& curvature,
                   const ParamResult& param, Overlay& ov, HexMesh& out) {
  const int nc = static_cast<int>(ov.cell_piece.size()), np = static_cast<int>(ov.pieces.size());
  std::vector<uint8_t> singular_vertex(m.num_vertices(), 0);
  for (const auto& s : param.singularities)
    if (s.vertex >= 0 && s.vertex < m.num_vertices() && s.index_sixths != 0) singular_vertex[s.vertex] = 1;
  out.face_info.resize(nc);
  for (int c = 0; c < nc; ++c) {
    HexFace& hf = out.face_info[c];
    const Piece& rep = ov.pieces[ov.cell_piece[c]];
    hf.cell = rep.cell;
    hf.source_face = rep.face;
    if (rep.face < static_cast<int>(curvature.face_class.size())) hf.curvature = curvature.face_class[rep.face];
    for (int s : ov.loops[c]) {
      hf.boundary |= on_input_boundary(ov, t, s);
      hf.feature |= on_feature(ov, t, s);
    }
  }
  // A cell containing a singular vertex is a singular (non-hex) cell.
  for (int p = 0; p < np; ++p)
    for (int s = ov.pieces[p].begin; s < ov.pieces[p].end; ++s) {
      const OverlayPoint& g = ov.points[ov.seg_point[s]];
      if (g.kind == kCorner && singular_vertex[g.vertex])
        out.face_info[ov.cell_of_root[ov.uf.find(p)]].singular = true;
    }
  for (int c = 0; c < nc; ++c) {
    HexFace& hf = out.face_info[c];
    if (ov.is_fill[ov.cell_piece[c]] || (!hf.boundary && !hf.feature && out.mesh.F[c].size() != 6)) hf.singular = true;
    out.report.num_singular_faces += hf.singular;
    out.report.num_boundary_faces += hf.boundary;
  }
}

void set_vertex_info(const Overlay& ov, HexMesh& out) {
  const int nv = out.mesh.num_vertices();
  out.vertex_info.resize(nv);
  for (int v = 0; v < nv; ++v) {
    const OverlayPoint& g = ov.points[ov.point_of_vid[v]];
    HexVertex& hv = out.vertex_info[v];
    hv.face = g.face;
    hv.bary = g.bary;
    hv.lattice = g.uv;
    hv.boundary = g.boundary;
    hv.feature = g.feature;
    hv.feature_corner = g.feature && g.kind == kCorner && ov.feature_corner[g.vertex];
    hv.hex = (g.kind == kEdgeHex || g.kind == kFaceHex) && !g.boundary && !g.feature;
  }
}

// Each output side u → w of a cell makes w u's neighbour along the hex edge the side's first
// segment follows, and u w's along its last; segments off the hex edges (cos ≤ 0.99) give none.
void find_lines_of_motion(const TriTopology& t, const ParamResult& param, const Overlay& ov, HexMesh& out) {
  for (int c = 0; c < static_cast<int>(ov.cell_piece.size()); ++c) {
    const auto& L = ov.loops[c];
    const auto& R = ov.corners[c];
    const int nk = static_cast<int>(R.size());
    for (int q = 0; q < nk; ++q) {
      const int ka = R[q], kb = R[(q + 1) % nk];
      const int sa = L[ka];                                                  // first segment from u
      const int sb = L[(kb + static_cast<int>(L.size()) - 1) % L.size()];   // last segment into w
      const int pu = ov.seg_point[sa], pw = ov.seg_point[L[kb]];
      const int u = ov.vid[pu], w = ov.vid[pw];
      for (auto [x, px, y, s, fwd] : {std::tuple{u, pu, w, sa, true}, std::tuple{w, pw, u, sb, false}}) {
        HexVertex& hv = out.vertex_info[x];
        if (!hv.hex) continue;
        const Vec2 d = home_direction(t, param, ov, px, s, fwd);
        if (d.squaredNorm() == 0) continue;
        const int up = up_sign(ov.points[px]);
        int best = -1;
        double best_cos = -2;
        for (int j = 0; j < 3; ++j) {
          const Vec2 e = up * Vec2(kE[j][0], kE[j][1]);
          const double cj = d.dot(e) / (d.norm() * e.norm());
          if (cj > best_cos) best_cos = cj, best = j;
        }
        if (best_cos > 0.99 && hv.neighbor[best] < 0) hv.neighbor[best] = y;
      }
    }
  }
}

void compute_alternatives(const TriMesh& m, const TriTopology& t, const ParamResult& param,
                          const Overlay& ov, HexMesh& out) {
  const int nv = out.mesh.num_vertices();
  for (int v = 0; v < nv; ++v) {
    HexVertex& hv = out.vertex_info[v];
    const Vec3 pos = out.mesh.V[v];
    for (int j = 0; j < 3; ++j) {
      hv.alternative[j] = {pos, pos};
      hv.alternative_face[j] = {hv.face, hv.face};
    }
    if (!hv.hex) continue;
    const OverlayPoint& g = ov.points[ov.point_of_vid[v]];
    const int up = up_sign(g);
    const Vec2 h = g.H.cast<double>() / 3.0;
    for (int j = 0; j < 3; ++j) {
      if (hv.neighbor[j] < 0) continue;
      const Vec2 e = up * Vec2(kE[j][0], kE[j][1]) / 3.0;  // toward neighbour j; |e| = R
      for (int a = 0; a < 2; ++a) {
        const double delta = a == 0 ? 0.25 : 0.5;
        const Located loc = walk(t, param, g.face, h, h - delta * e);
        const Vec3 x = lift(m, loc.face, loc.bary);
        hv.alternative[j][a] = x.allFinite() ? x : pos;
        hv.alternative_face[j][a] = loc.face;
      }
      const Vec3 d = hv.alternative[j][1] - pos;
      hv.direction[j] = d.norm() > 0 ? Vec3(d.normalized()) : Vec3::Zero();
    }
  }
}

void count_output(HexMesh& out) {
  const PolyMesh& pm = out.mesh;
  out.report.num_faces = pm.num_faces();
  out.report.num_vertices = pm.num_vertices();
  std::unordered_map<uint64_t, int> edges;
  for (const auto& f : pm.F)
    for (size_t i = 0; i < f.size(); ++i) {
      const int a = f[i], b = f[(i + 1) % f.size()];
      edges.emplace(pair_key(std::min(a, b), std::max(a, b)), 0);
    }
  out.report.euler_characteristic = pm.num_vertices() - static_cast<int>(edges.size()) + pm.num_faces();
}

}  // namespace dupin::extract_detail
