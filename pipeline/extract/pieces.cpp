// Stage 6, phase 1: every triangle's (a, b) image overlaid with the hex tiling, as pieces
// (triangle ∩ cell) with symbolic points (paper §6 "Hex-Mesh Generation"); and the fill faces
// over regions of unusable triangles.
//
// Every piece vertex gets a chart-independent key (mesh vertex; mesh edge + hex edge or hex
// vertex in the edge's owner chart; face + hex vertex), so crossings seen from the two sides of
// an edge (also across cuts, through R^k·+t in integers) are one point.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>

#include "core/errors.h"
#include "extract/clip.h"
#include "extract/phases.h"

namespace dupin::extract_detail {
namespace {

int dir_index(int x, int y) {
  for (int l = 0; l < 6; ++l)
    if (kD[l][0] == x && kD[l][1] == y) return l;
  return -1;
}

// Rotates a piece to start at its least vertex (symbolic order), so the output numbering does
// not depend on where an overlay happened to start the polygon.
void canonical_start(std::vector<PVert>& poly, std::vector<int8_t>& sup) {
  auto key = [](const PVert& v) { return std::tuple(v.kind, v.i, v.l, v.H0, v.H1); };
  size_t best = 0;
  for (size_t k = 1; k < poly.size(); ++k)
    if (key(poly[k]) < key(poly[best])) best = k;
  std::rotate(poly.begin(), poly.begin() + best, poly.end());
  std::rotate(sup.begin(), sup.begin() + best, sup.end());
}

// The point named `key`, added (as gp, lifted in face f) on first sight.
int find_or_add_point(const TriMesh& m, const PointKey& key, OverlayPoint& gp, int f, Overlay& ov) {
  int* slot = nullptr;
  std::vector<std::pair<PointKey, int>>* list = nullptr;
  if (key.t == kCorner) {
    slot = &ov.corner_point[key.a];
    if (*slot >= 0) return *slot;
  } else {
    list = key.t == kFaceHex ? &ov.face_points : &ov.edge_points[key.a];
    for (const auto& [k, id] : *list)
      if (k == key) return id;
  }
  const int id = static_cast<int>(ov.points.size());
  gp.pos = lift(m, f, gp.bary);
  ov.points.push_back(gp);
  if (slot) *slot = id;
  else list->push_back({key, id});
  return id;
}

// Cells whose hexagon may meet the triangle P: a superset, the exact overlay decides.
void candidate_cells(const std::array<Vec2, 3>& P, const CancelToken* cancel, std::vector<Vec2i>& cells) {
  double lo[2], hi[2];
  for (int d = 0; d < 2; ++d) {
    lo[d] = std::min({P[0][d], P[1][d], P[2][d]});
    hi[d] = std::max({P[0][d], P[1][d], P[2][d]});
  }
  // A cell reaches at most ⅔ from its center in a and in b.
  const int a0 = static_cast<int>(std::floor(lo[0] - 0.67)), a1 = static_cast<int>(std::ceil(hi[0] + 0.67));
  const int b0 = static_cast<int>(std::floor(lo[1] - 0.67)), b1 = static_cast<int>(std::ceil(hi[1] + 0.67));
  // Separating-axis prefilter on the hexagon's own normals w = (2,1), (1,2), (1,−1): cell c
  // spans w·c ± 1 along each. Conservative (a superset); the exact clip decides.
  double wlo[3], whi[3];
  for (int q = 0; q < 3; ++q) {
    const int l = q == 2 ? 5 : q;
    wlo[q] = std::numeric_limits<double>::infinity(), whi[q] = -wlo[q];
    for (int i = 0; i < 3; ++i) {
      const double x = kW[l][0] * P[i][0] + kW[l][1] * P[i][1];
      wlo[q] = std::min(wlo[q], x), whi[q] = std::max(whi[q], x);
    }
    const double slack = 1 + 1e-9 * (1 + std::abs(wlo[q]) + std::abs(whi[q]));
    wlo[q] -= slack, whi[q] += slack;
  }
  cells.clear();
  for (int ca = a0; ca <= a1; ++ca) {
    check_cancel(cancel, "extract");
    // The b range the three prefilter slabs allow in this column (widened by one: the test below
    // decides), so a long thin triangle costs its cells, not its bounding box.
    const double blo = std::max({wlo[0] - 2.0 * ca, (wlo[1] - ca) / 2, ca - whi[2]});
    const double bhi = std::min({whi[0] - 2.0 * ca, (whi[1] - ca) / 2, ca - wlo[2]});
    const int cb0 = static_cast<int>(std::clamp(std::floor(blo) - 1, double(b0), double(b1) + 1));
    const int cb1 = static_cast<int>(std::clamp(std::ceil(bhi) + 1, double(b0) - 1, double(b1)));
    for (int cb = cb0; cb <= cb1; ++cb) {
      const double w0 = 2.0 * ca + cb, w1 = ca + 2.0 * cb, w2 = double(ca) - cb;
      if (w0 < wlo[0] || w0 > whi[0] || w1 < wlo[1] || w1 > whi[1] || w2 < wlo[2] || w2 > whi[2]) continue;
      cells.push_back(Vec2i(ca, cb));
    }
  }
}

// Key and geometry of a crossing of triangle edge pv.i with bisector pv.l of cell cl.c: a hex
// vertex when it also lies on a neighbouring bisector, else a hex-edge crossing, both named in
// the mesh edge's owner chart.
PointKey edge_point(const TriTopology& t, const ParamResult& param, int f, Clipper& cl, const PVert& pv,
                    OverlayPoint& gp) {
  const int ca = cl.c[0], cb = cl.c[1];
  const int i = pv.i, j = (i + 1) % 3, h = 3 * f + i, e = t.edge_of[h];
  const int own = t.edge_halfedges[e][0];
  const int k_own = own == h ? 0 : param.rotation[h];
  const Vec2i t_own = own == h ? Vec2i(0, 0) : param.translation[h];
  int lh = -1;
  for (int dl : {1, 5})
    if (cl.crossing_sign(i, pv.l, (pv.l + dl) % 6) == 0) lh = (pv.l + dl) % 6;
  const double tt = cl.v[pv.l][i] / (cl.v[pv.l][i] - cl.v[pv.l][j]);
  gp.bary = Vec3::Zero();
  gp.bary[i] = 1 - tt;
  gp.bary[j] = tt;
  gp.edge = e;
  gp.boundary = t.opposite[h] < 0;
  if (lh >= 0) {
    Vec2i H(3 * ca + kD[pv.l][0] + kD[lh][0], 3 * cb + kD[pv.l][1] + kD[lh][1]);
    gp.kind = kEdgeHex;
    gp.H = H;
    gp.uv = H.cast<double>() / 3.0;
    const Vec2i Ho = rot(k_own, H) + 3 * t_own;
    return {kEdgeHex, e, Ho[0], Ho[1], 0};
  }
  gp.kind = kEdgeCross;
  const Vec2i co = rot(k_own, Vec2i(ca, cb)) + t_own;
  const Vec2i dd = rot(k_own, Vec2i(kD[pv.l][0], kD[pv.l][1]));
  int di = dir_index(dd[0], dd[1]);
  Vec2i base = co;
  // Each hex edge once: named from the cell for which it is bisector 0, 1 or 5.
  if (di == 2 || di == 3 || di == 4) {
    base = co + dd;
    di = dir_index(-dd[0], -dd[1]);
  }
  return {kEdgeCross, e, base[0], base[1], di};
}

// The point of piece vertex pv (at uv in face f's chart), added on first sight.
int add_point(const TriMesh& m, const TriTopology& t, const ParamResult& param, int f, Clipper& cl,
              const PVert& pv, const Vec2& uv, Overlay& ov) {
  PointKey key{};
  OverlayPoint gp;
  gp.face = f;
  gp.uv = uv;
  if (pv.kind == 0) {
    const int v = m.F[f][pv.i];
    key = {kCorner, v, 0, 0, 0};
    gp.kind = kCorner;
    gp.vertex = v;
    gp.bary = Vec3::Zero();
    gp.bary[pv.i] = 1;
    gp.boundary = t.is_boundary_vertex[v];
  } else if (pv.kind == 1) {
    key = edge_point(t, param, f, cl, pv, gp);
  } else {
    gp.kind = kFaceHex;
    gp.H = Vec2i(int(pv.H0), int(pv.H1));
    gp.uv = gp.H.cast<double>() / 3.0;
    gp.bary = barycentric(cl.P, gp.uv);
    key = {kFaceHex, f, gp.H[0], gp.H[1], 0};
  }
  return find_or_add_point(m, key, gp, f, ov);
}

// Appends the piece (poly, sup) of triangle f in cell cl.c, unless it collapses to fewer than
// three distinct points.
void add_piece(const TriMesh& m, const TriTopology& t, const ParamResult& param, int f, Clipper& cl,
               const std::vector<PVert>& poly, const std::vector<int8_t>& sup, Overlay& ov) {
  Piece pc{f, Vec2i(cl.c[0], cl.c[1]), static_cast<int>(ov.seg_point.size()), 0, 0.0};
  const int n = static_cast<int>(poly.size());
  std::vector<Vec2> loc(n);
  for (int k = 0; k < n; ++k) loc[k] = cl.position(poly[k]);
  for (int k = 0; k < n; ++k) {
    const int id = add_point(m, t, param, f, cl, poly[k], loc[k], ov);
    // Symbolic keys are exact, so a repeated key is a true zero-length side: skip it.
    if (static_cast<int>(ov.seg_point.size()) > pc.begin && ov.seg_point.back() == id) {
      ov.seg_support.back() = sup[k];
      continue;
    }
    ov.seg_point.push_back(id);
    ov.seg_support.push_back(sup[k]);
    ov.seg_uv.push_back(loc[k]);
    ov.seg_piece.push_back(static_cast<int>(ov.pieces.size()));
  }
  while (static_cast<int>(ov.seg_point.size()) > pc.begin + 1 && ov.seg_point.back() == ov.seg_point[pc.begin]) {
    ov.seg_point.pop_back(), ov.seg_support.pop_back(), ov.seg_uv.pop_back(), ov.seg_piece.pop_back();
  }
  if (static_cast<int>(ov.seg_point.size()) - pc.begin < 3) {
    ov.seg_point.resize(pc.begin), ov.seg_support.resize(pc.begin), ov.seg_uv.resize(pc.begin),
        ov.seg_piece.resize(pc.begin);
    return;
  }
  double area = 0;
  for (int k = 0; k < n; ++k) {
    const Vec2& p = loc[k];
    const Vec2& q = loc[(k + 1) % n];
    area += p[0] * q[1] - p[1] * q[0];
  }
  pc.end = static_cast<int>(ov.seg_point.size());
  pc.area = 0.5 * area;
  ov.pieces.push_back(pc);
}

// Labels the connected regions of unusable triangles (across interior edges) and adds one fill
// piece per region; returns the region of each face (−1 if usable), region_piece its piece.
std::vector<int> add_fill_pieces(const TriTopology& t, const std::vector<uint8_t>& unusable, Overlay& ov,
                                 std::vector<int>& region_piece) {
  const int nf = static_cast<int>(unusable.size());
  std::vector<int> region(nf, -1);
  for (int f0 = 0; f0 < nf; ++f0) {
    if (!unusable[f0] || region[f0] >= 0) continue;
    const int r = static_cast<int>(region_piece.size());
    region_piece.push_back(static_cast<int>(ov.pieces.size()));
    ov.pieces.push_back(Piece{f0, Vec2i(0, 0), -1, -1, 0.0});
    ov.is_fill.push_back(1);
    std::vector<int> stack{f0};
    region[f0] = r;
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      for (int i = 0; i < 3; ++i) {
        const int o = t.opposite[3 * f + i];
        if (o >= 0 && unusable[o / 3] && region[o / 3] < 0) region[o / 3] = r, stack.push_back(o / 3);
      }
    }
  }
  return region;
}

}  // namespace

void overlay_pieces(const TriMesh& m, const TriTopology& t, const ParamResult& param,
                    const ExtractOptions& opt, const std::vector<uint8_t>& unusable,
                    const CancelToken* cancel, Overlay& ov, ExtractReport& report,
                    const std::function<void(double)>& done_fraction) {
  const int nf = m.num_faces();
  ov.corner_point.assign(m.num_vertices(), -1);
  ov.edge_points.assign(t.num_edges(), {});
  ov.pieces.reserve(3 * nf);

  Clipper cl;
  cl.fallbacks = &report.exact_fallbacks;
  std::vector<PVert> poly, spare;
  std::vector<int8_t> sup, spare_sup;
  std::vector<Vec2i> cells;  // candidate cells of the current triangle
  std::vector<OverlayFace> overlay_faces;
  const bool use_arrangement = opt.overlay == ExtractOverlay::Arrangement;

  for (int f = 0; f < nf; ++f) {
    // Every triangle: one triangle can hold thousands of cells when the hex size is small.
    check_cancel(cancel, "extract");
    if (done_fraction) done_fraction(double(f) / nf);
    cl.P = param.uv[f];
    ov.face_points.clear();
    for (int i = 0; i < 3; ++i)
      if (!std::isfinite(cl.P[i][0]) || !std::isfinite(cl.P[i][1]))
        throw InvalidInput("extract: face " + std::to_string(f) + " has non-finite lattice coordinates",
                           "faces[" + std::to_string(f) + "]");
    if (unusable[f]) continue;
    const int orient = exact_orientation(cl.P, cl.fallbacks);
    if (orient <= 0)
      throw SolverError("extract: face " + std::to_string(f) +
                            (orient == 0 ? " is degenerate" : " is flipped") +
                            " in the parametrization; extraction needs a locally injective map",
                        "faces[" + std::to_string(f) + "]");
    candidate_cells(cl.P, cancel, cells);
    if (use_arrangement) {
      arrangement_overlay(cl.P, cells, overlay_faces, cancel);
      // In the clipper's order (cells as enumerated), so both overlays number the output alike.
      std::sort(overlay_faces.begin(), overlay_faces.end(), [](const auto& x, const auto& y) {
        return std::pair(x.cell[0], x.cell[1]) < std::pair(y.cell[0], y.cell[1]);
      });
    }
    const int num_candidates = static_cast<int>(use_arrangement ? overlay_faces.size() : cells.size());
    for (int q = 0; q < num_candidates; ++q) {
      if ((q & 63) == 63) check_cancel(cancel, "extract");
      if (use_arrangement) {
        const auto& of = overlay_faces[q];
        cl.set_cell(of.cell);
        for (int l = 0; l < 6; ++l) cl.prepare(l);
        poly = of.vertex;
        sup = of.support;
      } else {
        cl.set_cell(cells[q]);
        if (!cl.clip(poly, sup, spare, spare_sup)) continue;
      }
      canonical_start(poly, sup);
      add_piece(m, t, param, f, cl, poly, sup, ov);
    }
  }
  report.num_pieces = static_cast<int>(ov.pieces.size());
  const int ns = static_cast<int>(ov.seg_point.size());
  ov.seg_to.resize(ns);
  for (int s = 0; s < ns; ++s) ov.seg_to[s] = ov.seg_point[seg_next(ov, s)];
}

void add_fill_faces(const TriMesh& m, const TriTopology& t, const ParamResult& param,
                    const std::vector<uint8_t>& unusable, Overlay& ov, ExtractReport& report) {
  const int nf = m.num_faces();
  const int ns_clipped = static_cast<int>(ov.seg_point.size());
  ov.is_fill.assign(ov.pieces.size(), 0);
  std::vector<int> region_piece;
  const std::vector<int> region = add_fill_pieces(t, unusable, ov, region_piece);
  auto add_segment = [&](int p, int q, int8_t sup, int piece) {
    ov.seg_point.push_back(p);
    ov.seg_to.push_back(q);
    ov.seg_support.push_back(sup);
    ov.seg_uv.push_back(Vec2::Zero());
    ov.seg_piece.push_back(piece);
  };
  for (int s = 0; s < ns_clipped; ++s) {
    if (ov.seg_support[s] >= 3) continue;
    const int o = t.opposite[3 * ov.pieces[ov.seg_piece[s]].face + ov.seg_support[s]];
    if (o >= 0 && unusable[o / 3])
      add_segment(ov.seg_to[s], ov.seg_point[s], kFillSupport, region_piece[region[o / 3]]);
  }
  for (int f = 0; f < nf; ++f) {
    if (!unusable[f]) continue;
    for (int i = 0; i < 3; ++i) {
      if (t.opposite[3 * f + i] >= 0) continue;
      int ids[2];
      for (int e = 0; e < 2; ++e) {
        const int c = (i + e) % 3;
        OverlayPoint gp;
        gp.kind = kCorner;
        gp.face = f;
        gp.vertex = m.F[f][c];
        gp.bary = Vec3::Zero();
        gp.bary[c] = 1;
        gp.uv = param.uv[f][c];
        gp.boundary = true;
        ids[e] = find_or_add_point(m, PointKey{kCorner, gp.vertex, 0, 0, 0}, gp, f, ov);
      }
      add_segment(ids[0], ids[1], kFillBoundarySupport, region_piece[region[f]]);
    }
  }
  report.filled_regions = static_cast<int>(region_piece.size());
}

}  // namespace dupin::extract_detail
