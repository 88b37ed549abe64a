// Stage 6: exact hex extraction (paper §6 "Hex-Mesh Generation", docs/design.md "Extraction").
//
// Overlay: every triangle's (a, b) image with the hexagonal tiling. By default the paper's CGAL
// Arrangement_2 over an exact kernel (arrangement.cpp), whose faces inside the triangle are the
// (triangle ∩ cell) pieces. The exact clipper (clip.h) computes the same faces without an
// arrangement (ExtractOverlay::Clipping, ~10x faster; tests check both agree): each triangle is
// clipped against the six bisector half-planes of every cell near it.
//
// Either way every polygon vertex gets a symbolic, chart-independent key (mesh vertex; mesh
// edge + hex edge or hex vertex in the edge's owner chart; face + hex vertex), so crossings seen
// from the two sides of an edge (also across cuts, through R^k·+t in integers) coincide.
//
// Stitching: pieces of one lattice cell are united across triangle edges where they share a
// segment; the union's boundary (segments whose reverse lies in the same cell cancel) is the
// output face. Points where fewer than three cells meet (two on the input boundary) are dropped,
// which removes the triangle vertices and edges.
#include "extract/extract.h"
#include "core/algorithms.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <tuple>
#include <unordered_map>

#include "core/errors.h"
#include "extract/clip.h"
#include "extract/overlay.h"

namespace dupin {
namespace {

using extract_detail::kD;
using extract_detail::kW;
using extract_detail::Clipper;
using extract_detail::exact_orientation;
using extract_detail::PVert;

// Hex edges at an "up" vertex (a+⅓, b+⅓), times 3; a "down" vertex has the negatives.
constexpr int kE[3][2] = {{1, -2}, {-2, 1}, {1, 1}};

int dir_index(int x, int y) {
  for (int l = 0; l < 6; ++l)
    if (kD[l][0] == x && kD[l][1] == y) return l;
  return -1;
}

Vec2i rot(int k, const Vec2i& v) { return lattice_rotation(k) * v; }

struct Key {
  int32_t t, a, b, c, d;
  bool operator==(const Key& o) const {
    return t == o.t && a == o.a && b == o.b && c == o.c && d == o.d;
  }
};

enum PointKind : uint8_t { kCorner = 0, kEdgeCross = 1, kEdgeHex = 2, kFaceHex = 3 };

struct GPoint {
  uint8_t kind = kCorner;
  bool boundary = false;
  int face = -1;         // home face (first one that produced it)
  int vertex = -1;       // corners: mesh vertex
  int edge = -1;         // edge points: mesh edge
  Vec3 bary = Vec3::Zero();
  Vec2 uv = Vec2::Zero();  // in the home chart
  Vec2i H{0, 0};           // hex vertices: 3·(a, b) in the home chart
  Vec3 pos = Vec3::Zero();
};

struct Piece {
  int face;
  Vec2i cell;
  int begin, end;  // range in the flat segment arrays
  double area;     // lattice area (a full cell has area 1)
};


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

Vec3 barycentric(const std::array<Vec2, 3>& P, const Vec2& x) {
  const Vec2 e1 = P[1] - P[0], e2 = P[2] - P[0], d = x - P[0];
  const double det = e1[0] * e2[1] - e1[1] * e2[0];
  const double b1 = (d[0] * e2[1] - d[1] * e2[0]) / det;
  const double b2 = (e1[0] * d[1] - e1[1] * d[0]) / det;
  return Vec3(1 - b1 - b2, b1, b2);
}

Vec3 lift(const TriMesh& m, int f, const Vec3& b) {
  return b[0] * m.V[m.F[f][0]] + b[1] * m.V[m.F[f][1]] + b[2] * m.V[m.F[f][2]];
}

struct Located {
  int face;
  Vec3 bary;
};

// Straight walk in the parametrization from s toward p (both in f's chart, s inside f), across
// triangle edges through their transitions; stops on the input boundary.
Located walk(const TriMesh& m, const TriTopology& t, const ParamResult& param, int f, Vec2 s,
             Vec2 p) {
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

}  // namespace

namespace {

constexpr int8_t kFillSupport = 9;          // reversed region-boundary segment of a fill face
constexpr int8_t kFillBoundarySupport = 10;  // input-boundary edge of an unusable triangle

// The extraction proper. Triangles marked `unusable` (flipped or degenerate in the map, and a
// ring around them) produce no pieces; each connected region of them becomes one "fill" face
// bounded by the clipped cells around it (or is absorbed by its only neighbour cell).
HexMesh extract_core(const TriMesh& m, const TriTopology& t, const CurvatureResult& curvature,
                     const ParamResult& param, const ExtractOptions& opt, const CancelToken* cancel,
                     const std::vector<uint8_t>& unusable) {
  const int nf = m.num_faces();
  HexMesh out;
  int fallbacks = 0;

  // ---- 1. Pieces: every (triangle ∩ cell) with interior, with symbolic vertices.
  std::vector<GPoint> pts;
  // Point lookup by key, without a global hash table (cache misses dominated): corners by
  // vertex, edge points in a short list per edge, face hex vertices only ever come from their
  // own face, so a list per face that is cleared after it.
  std::vector<int> corner_point(m.num_vertices(), -1);
  std::vector<std::vector<std::pair<Key, int>>> edge_points(t.num_edges());
  std::vector<std::pair<Key, int>> face_points;
  auto find_or_add = [&](const Key& key, GPoint& gp, int f) -> int {
    int* slot = nullptr;
    std::vector<std::pair<Key, int>>* list = nullptr;
    if (key.t == kCorner) {
      slot = &corner_point[key.a];
      if (*slot >= 0) return *slot;
    } else {
      list = key.t == kFaceHex ? &face_points : &edge_points[key.a];
      for (const auto& [k, id] : *list)
        if (k == key) return id;
    }
    const int id = static_cast<int>(pts.size());
    gp.pos = lift(m, f, gp.bary);
    pts.push_back(gp);
    if (slot) *slot = id;
    else list->push_back({key, id});
    return id;
  };
  std::vector<Piece> pieces;
  std::vector<int> seg_point;      // flat: start point of each piece segment
  std::vector<int8_t> seg_support;  // 0..2 triangle edge, 3+l bisector l
  std::vector<Vec2> seg_uv;        // local (a, b) of the start point
  std::vector<int> seg_piece;
  pieces.reserve(3 * nf);

  Clipper cl;
  cl.fallbacks = &fallbacks;
  std::vector<PVert> poly, spare;
  std::vector<int8_t> sup, spare_sup;
  std::vector<Vec2i> cells;  // candidate cells of the current triangle
  std::vector<extract_detail::OverlayFace> overlay_faces;
  const bool use_arrangement = opt.overlay == ExtractOverlay::Arrangement;

  for (int f = 0; f < nf; ++f) {
    // Every triangle: one triangle can hold thousands of cells when the hex size is small.
    check_cancel(cancel, "extract");
    cl.P = param.uv[f];
    face_points.clear();
    for (int i = 0; i < 3; ++i)
      if (!std::isfinite(cl.P[i][0]) || !std::isfinite(cl.P[i][1]))
        throw InvalidInput("extract: face " + std::to_string(f) + " has non-finite lattice coordinates",
                           "faces[" + std::to_string(f) + "]");
    if (unusable[f]) continue;
    const int orient = exact_orientation(cl.P, &fallbacks);
    if (orient <= 0)
      throw SolverError("extract: face " + std::to_string(f) +
                            (orient == 0 ? " is degenerate" : " is flipped") +
                            " in the parametrization; extraction needs a locally injective map",
                        "faces[" + std::to_string(f) + "]");
    double lo[2], hi[2];
    for (int d = 0; d < 2; ++d) {
      lo[d] = std::min({cl.P[0][d], cl.P[1][d], cl.P[2][d]});
      hi[d] = std::max({cl.P[0][d], cl.P[1][d], cl.P[2][d]});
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
        const double x = kW[l][0] * cl.P[i][0] + kW[l][1] * cl.P[i][1];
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
    if (use_arrangement) {
      extract_detail::arrangement_overlay(cl.P, cells, overlay_faces, cancel);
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
        const int ca = cl.c[0], cb = cl.c[1];
        Piece pc{f, Vec2i(ca, cb), static_cast<int>(seg_point.size()), 0, 0.0};
        const int n = static_cast<int>(poly.size());
        std::vector<Vec2> loc(n);
        for (int k = 0; k < n; ++k) loc[k] = cl.position(poly[k]);
        for (int k = 0; k < n; ++k) {
          const PVert& pv = poly[k];
          Key key{};
          GPoint gp;
          gp.face = f;
          gp.uv = loc[k];
          if (pv.kind == 0) {
            const int v = m.F[f][pv.i];
            key = {kCorner, v, 0, 0, 0};
            gp.kind = kCorner;
            gp.vertex = v;
            gp.bary = Vec3::Zero();
            gp.bary[pv.i] = 1;
            gp.boundary = t.is_boundary_vertex[v];
          } else if (pv.kind == 1) {
            const int i = pv.i, j = (i + 1) % 3, h = 3 * f + i, e = t.edge_of[h];
            const int own = t.edge_halfedges[e][0];
            const int k_own = own == h ? 0 : param.rotation[h];
            const Vec2i t_own = own == h ? Vec2i(0, 0) : param.translation[h];
            // A hex vertex on the edge: the crossing also lies on a neighbouring bisector.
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
              key = {kEdgeHex, e, Ho[0], Ho[1], 0};
            } else {
              gp.kind = kEdgeCross;
              const Vec2i co = rot(k_own, Vec2i(ca, cb)) + t_own;
              const Vec2i dd = rot(k_own, Vec2i(kD[pv.l][0], kD[pv.l][1]));
              int di = dir_index(dd[0], dd[1]);
              Vec2i base = co;
              if (di == 2 || di == 3 || di == 4) {
                base = co + dd;
                di = dir_index(-dd[0], -dd[1]);
              }
              key = {kEdgeCross, e, base[0], base[1], di};
            }
          } else {
            gp.kind = kFaceHex;
            gp.H = Vec2i(int(pv.H0), int(pv.H1));
            gp.uv = gp.H.cast<double>() / 3.0;
            gp.bary = barycentric(cl.P, gp.uv);
            key = {kFaceHex, f, gp.H[0], gp.H[1], 0};
          }
          const int id = find_or_add(key, gp, f);
          // Symbolic keys are exact, so a repeated key is a true zero-length side: skip it.
          if (static_cast<int>(seg_point.size()) > pc.begin && seg_point.back() == id) {
            seg_support.back() = sup[k];
            continue;
          }
          seg_point.push_back(id);
          seg_support.push_back(sup[k]);
          seg_uv.push_back(loc[k]);
          seg_piece.push_back(static_cast<int>(pieces.size()));
        }
        while (static_cast<int>(seg_point.size()) > pc.begin + 1 && seg_point.back() == seg_point[pc.begin]) {
          seg_point.pop_back(), seg_support.pop_back(), seg_uv.pop_back(), seg_piece.pop_back();
        }
        if (static_cast<int>(seg_point.size()) - pc.begin < 3) {
          seg_point.resize(pc.begin), seg_support.resize(pc.begin), seg_uv.resize(pc.begin),
              seg_piece.resize(pc.begin);
          continue;
        }
        double area = 0;
        for (int k = 0; k < n; ++k) {
          const Vec2& p = loc[k];
          const Vec2& q = loc[(k + 1) % n];
          area += p[0] * q[1] - p[1] * q[0];
        }
        pc.end = static_cast<int>(seg_point.size());
        pc.area = 0.5 * area;
        pieces.push_back(pc);
      }
  }
  const int ns_real = static_cast<int>(seg_point.size());
  out.report.num_pieces = static_cast<int>(pieces.size());
  auto seg_next = [&](int s) {
    const Piece& pc = pieces[seg_piece[s]];
    return s + 1 == pc.end ? pc.begin : s + 1;
  };
  std::vector<int> seg_to(ns_real);
  for (int s = 0; s < ns_real; ++s) seg_to[s] = seg_point[seg_next(s)];
  auto pair_key = [](int p, int q) { return (uint64_t(uint32_t(p)) << 32) | uint32_t(q); };

  // Fill faces over the unusable regions: the reversed borders of the clipped cells around
  // them, plus the input-boundary edges of unusable triangles.
  std::vector<uint8_t> is_fill(pieces.size(), 0);
  {
    std::vector<int> region(nf, -1), region_piece;
    for (int f0 = 0; f0 < nf; ++f0) {
      if (!unusable[f0] || region[f0] >= 0) continue;
      const int r = static_cast<int>(region_piece.size());
      region_piece.push_back(static_cast<int>(pieces.size()));
      pieces.push_back(Piece{f0, Vec2i(0, 0), -1, -1, 0.0});
      is_fill.push_back(1);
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
    auto add_segment = [&](int p, int q, int8_t sup, int piece) {
      seg_point.push_back(p);
      seg_to.push_back(q);
      seg_support.push_back(sup);
      seg_uv.push_back(Vec2::Zero());
      seg_piece.push_back(piece);
    };
    for (int s = 0; s < ns_real; ++s) {
      if (seg_support[s] >= 3) continue;
      const int o = t.opposite[3 * pieces[seg_piece[s]].face + seg_support[s]];
      if (o >= 0 && unusable[o / 3]) add_segment(seg_to[s], seg_point[s], kFillSupport, region_piece[region[o / 3]]);
    }
    for (int f = 0; f < nf; ++f) {
      if (!unusable[f]) continue;
      for (int i = 0; i < 3; ++i) {
        if (t.opposite[3 * f + i] >= 0) continue;
        int ids[2];
        for (int e = 0; e < 2; ++e) {
          const int c = (i + e) % 3;
          GPoint gp;
          gp.kind = kCorner;
          gp.face = f;
          gp.vertex = m.F[f][c];
          gp.bary = Vec3::Zero();
          gp.bary[c] = 1;
          gp.uv = param.uv[f][c];
          gp.boundary = true;
          ids[e] = find_or_add(Key{kCorner, gp.vertex, 0, 0, 0}, gp, f);
        }
        add_segment(ids[0], ids[1], kFillBoundarySupport, region_piece[region[f]]);
      }
    }
    out.report.filled_regions = static_cast<int>(region_piece.size());
  }
  const int ns = static_cast<int>(seg_point.size()), np = static_cast<int>(pieces.size());

  check_cancel(cancel, "extract");  // each phase is one linear pass over the pieces
  // ---- 2. Stitch pieces of one cell across triangle edges (and cuts).
  // Segments by start point (CSR): reverse and successor lookups scan a handful of entries.
  const int npt0 = static_cast<int>(pts.size());
  std::vector<int> out_begin(npt0 + 1, 0), out_seg(ns);
  for (int s = 0; s < ns; ++s) out_begin[seg_point[s] + 1]++;
  for (int p = 0; p < npt0; ++p) out_begin[p + 1] += out_begin[p];
  {
    std::vector<int> fill(out_begin.begin(), out_begin.end() - 1);
    for (int s = 0; s < ns; ++s) out_seg[fill[seg_point[s]]++] = s;
  }
  std::vector<int> reverse(ns, -1);
  for (int s = 0; s < ns; ++s) {
    const int p = seg_point[s], q = seg_to[s];
    for (int k = out_begin[p]; k < out_begin[p + 1]; ++k) {
      const int o = out_seg[k];
      if (o != s && seg_to[o] == q)
        throw SolverError("extract: segment between points " + std::to_string(p) + " and " +
                          std::to_string(q) + " is used twice in one direction (faces " +
                          std::to_string(pieces[seg_piece[o]].face) + ", " +
                          std::to_string(pieces[seg_piece[s]].face) + "): the parametrization overlaps itself");
    }
    for (int k = out_begin[q]; k < out_begin[q + 1]; ++k)
      if (seg_to[out_seg[k]] == p) reverse[s] = out_seg[k];
  }
  UnionFind uf(np);
  for (int s = 0; s < ns; ++s) {
    const int r = reverse[s];
    if (seg_support[s] >= 3 || r < 0 || seg_support[r] >= 3) continue;
    const Piece& a = pieces[seg_piece[s]];
    const Piece& b = pieces[seg_piece[r]];
    if (a.face == b.face) continue;
    const int h = 3 * a.face + seg_support[s];
    if (t.opposite[h] < 0 || t.opposite[h] / 3 != b.face) continue;
    // Same lattice cell on both sides? (Not when a hex edge runs exactly along the triangle edge.)
    const Vec2i mapped = rot(param.rotation[h], a.cell) + param.translation[h];
    if (mapped == b.cell) uf.unite(seg_piece[s], seg_piece[r]);
  }

  // Remaining (boundary-of-cell) segments, given the current union.
  std::vector<uint8_t> remain(ns);
  auto compute_remaining = [&] {
    for (int s = 0; s < ns; ++s) {
      const int r = reverse[s];
      remain[s] = !(r >= 0 && uf.find(seg_piece[r]) == uf.find(seg_piece[s]));
    }
  };
  compute_remaining();
  auto on_input_boundary = [&](int s) {
    if (seg_support[s] == kFillBoundarySupport) return true;
    return seg_support[s] < 3 && t.opposite[3 * pieces[seg_piece[s]].face + seg_support[s]] < 0;
  };

  // A fill face touching fewer than three cells would have fewer than three corners (or leave a
  // cell with a hole): the neighbour with the longest border absorbs it.
  if (out.report.filled_regions > 0) {
    std::unordered_map<uint64_t, double> shared;
    for (int s = 0; s < ns; ++s) {
      const int r = reverse[s];
      if (!remain[s] || r < 0 || !is_fill[seg_piece[s]]) continue;
      shared[pair_key(seg_piece[s], uf.find(seg_piece[r]))] += (pts[seg_to[s]].pos - pts[seg_point[s]].pos).norm();
    }
    std::vector<std::vector<std::pair<int, double>>> nbrs(np);
    for (const auto& [k, len] : shared) nbrs[int(k >> 32)].push_back({int(k & 0xffffffffu), len});
    for (int p = 0; p < np; ++p) {
      if (!is_fill[p] || nbrs[p].empty() || nbrs[p].size() >= 3) continue;
      std::sort(nbrs[p].begin(), nbrs[p].end());
      int best = -1;
      double best_len = -1;
      for (auto [B, len] : nbrs[p])
        if (len > best_len) best = B, best_len = len;
      uf.unite(p, best);
      ++out.report.absorbed_regions;
    }
    compute_remaining();
  }

  check_cancel(cancel, "extract");  // each phase is one linear pass over the pieces
  // ---- 3. Merge boundary slivers into the neighbour sharing the longest border. Repeated with
  // fresh areas, so two slivers that only touch each other end up in a real cell.
  for (int pass = 0; pass < 8; ++pass) {
    std::vector<double> area(np, 0.0);
    std::vector<uint8_t> bnd(np, 0), touched(np, 0);
    for (int p = 0; p < np; ++p) area[uf.find(p)] += pieces[p].area;
    for (int s = 0; s < ns; ++s)
      if (remain[s] && on_input_boundary(s)) bnd[uf.find(seg_piece[s])] = 1;
    std::vector<int> slivers;
    for (int p = 0; p < np; ++p)
      if (uf.find(p) == p && bnd[p] && area[p] < opt.sliver_fraction && !is_fill[p]) slivers.push_back(p);
    if (slivers.empty()) break;
    std::stable_sort(slivers.begin(), slivers.end(), [&](int a, int b) { return area[a] < area[b]; });
    std::unordered_map<uint64_t, double> shared;
    for (int s = 0; s < ns; ++s) {
      const int r = reverse[s];
      if (!remain[s] || r < 0) continue;
      const int A = uf.find(seg_piece[s]), B = uf.find(seg_piece[r]);
      shared[pair_key(A, B)] += (pts[seg_to[s]].pos - pts[seg_point[s]].pos).norm();
    }
    std::vector<std::vector<std::pair<int, double>>> nbrs(np);
    for (const auto& [k, len] : shared) nbrs[int(k >> 32)].push_back({int(k & 0xffffffffu), len});
    int merged = 0;
    for (int A : slivers) {
      if (touched[A]) continue;
      auto cand = nbrs[A];
      std::sort(cand.begin(), cand.end());
      int best = -1;
      double best_len = -1;
      for (auto [B, len] : cand)
        if (B != A && !touched[B] && !is_fill[B] && len > best_len) best = B, best_len = len;
      if (best < 0) continue;
      touched[A] = touched[best] = 1;
      uf.unite(A, best);
      ++merged;
    }
    out.report.merged_slivers += merged;
    compute_remaining();
    if (merged == 0) break;
  }

  check_cancel(cancel, "extract");  // each phase is one linear pass over the pieces
  // ---- 4. Cells: compact ids, loops of remaining segments.
  std::vector<int> cell_of_root;
  std::vector<int> cell_piece;  // representative (largest) piece per cell
  int nc = 0;
  auto cell_of_seg = [&](int s) { return cell_of_root[uf.find(seg_piece[s])]; };
  std::vector<std::vector<int>> loops;  // per cell: segment ids, in order
  const int npt = static_cast<int>(pts.size());
  std::vector<uint8_t> keep;
  std::vector<std::vector<int>> face_raw;  // per cell: indices into loops[c] of kept points
  const double cos_corner = std::cos(opt.boundary_corner_angle_deg * M_PI / 180.0);
  std::vector<int> bnext(m.num_vertices(), -1), bprev(m.num_vertices(), -1);
  for (const auto& loop : t.boundary_loops)
    for (int h : loop) {
      bnext[tail_vertex(m, h)] = head_vertex(m, h);
      bprev[head_vertex(m, h)] = tail_vertex(m, h);
    }
  // A cell left with fewer than three corners (a digon between two cells, typically at a fill
  // region) is merged into the neighbour it shares the longest border with, and the cells are
  // rebuilt; a few rounds settle it.
  for (int round = 0;; ++round) {
    cell_of_root.assign(np, -1);
    cell_piece.clear();
    nc = 0;
    for (int p = 0; p < np; ++p) {
      const int r = uf.find(p);
      if (cell_of_root[r] < 0) {
        cell_of_root[r] = nc++;
        cell_piece.push_back(p);
      }
      int& rep = cell_piece[cell_of_root[r]];
      if (pieces[p].area > pieces[rep].area) rep = p;
    }

    // Successor of every remaining segment inside its cell: the remaining segment of the same
    // cell leaving its end point (exactly one, or the cell is pinched there).
    std::vector<int> succ(ns, -1);
    for (int s = 0; s < ns; ++s) {
      if (!remain[s]) continue;
      const int c = cell_of_seg(s), q = seg_to[s];
      for (int k = out_begin[q]; k < out_begin[q + 1]; ++k) {
        const int o = out_seg[k];
        if (!remain[o] || cell_of_seg(o) != c) continue;
        if (succ[s] >= 0)
          throw SolverError("extract: lattice cell of face " + std::to_string(pieces[seg_piece[s]].face) +
                            " touches itself at a point (pinched cell); the hex size is too coarse for this mesh");
        succ[s] = o;
      }
    }
    loops.assign(nc, {});
    std::vector<uint8_t> used(ns, 0);
    for (int s0 = 0; s0 < ns; ++s0) {
      if (!remain[s0] || used[s0]) continue;
      const int c = cell_of_seg(s0);
      if (!loops[c].empty())
        throw SolverError("extract: lattice cell (" + std::to_string(pieces[cell_piece[c]].cell[0]) + ", " +
                              std::to_string(pieces[cell_piece[c]].cell[1]) + ") of face " +
                              std::to_string(pieces[cell_piece[c]].face) +
                              " is not a disk (several boundary loops); the hex size is too coarse for this mesh",
                          "faces[" + std::to_string(pieces[cell_piece[c]].face) + "]");
      int s = s0;
      while (!used[s]) {
        used[s] = 1;
        loops[c].push_back(s);
        if (succ[s] < 0)
          throw SolverError("extract: boundary of a lattice cell of face " +
                            std::to_string(pieces[seg_piece[s]].face) + " is open");
        s = succ[s];
      }
    }

    // ---- 5. Which points survive: ≥ 3 cells meet (≥ 2 on the input boundary), or a boundary corner.
    std::vector<int> ncells(npt, 0);
    {
      std::vector<std::pair<int, int>> pc;
      pc.reserve(ns);
      for (int c = 0; c < nc; ++c)
        for (int s : loops[c]) pc.push_back({seg_point[s], c});
      std::sort(pc.begin(), pc.end());
      pc.erase(std::unique(pc.begin(), pc.end()), pc.end());
      for (auto [p, c] : pc) ncells[p]++;
    }
    keep.assign(npt, 0);
    for (int p = 0; p < npt; ++p) {
      const GPoint& g = pts[p];
      if (!g.boundary) {
        keep[p] = ncells[p] >= 3;
        continue;
      }
      keep[p] = ncells[p] >= 2;
      if (!keep[p] && g.kind == kCorner && bnext[g.vertex] >= 0 && bprev[g.vertex] >= 0) {
        const Vec3 a = (m.V[g.vertex] - m.V[bprev[g.vertex]]).normalized();
        const Vec3 b = (m.V[bnext[g.vertex]] - m.V[g.vertex]).normalized();
        keep[p] = a.dot(b) < cos_corner;
      }
    }
    // A boundary cell left with fewer than three corners keeps its boundary points.
    face_raw.assign(nc, {});
    std::vector<int> thin;  // cells with fewer than three corners
    for (int c = 0; c < nc; ++c) {
      auto collect = [&] {
        face_raw[c].clear();
        for (int k = 0; k < static_cast<int>(loops[c].size()); ++k)
          if (keep[seg_point[loops[c][k]]]) face_raw[c].push_back(k);
      };
      collect();
      if (face_raw[c].size() < 3) {
        for (int s : loops[c])
          if (pts[seg_point[s]].boundary) keep[seg_point[s]] = 1;
        collect();
      }
      if (face_raw[c].size() < 3) thin.push_back(c);
    }
    if (!thin.empty()) {
      const int c = thin.front();
      if (round >= 8)
        throw SolverError("extract: lattice cell (" + std::to_string(pieces[cell_piece[c]].cell[0]) + ", " +
                              std::to_string(pieces[cell_piece[c]].cell[1]) + ") of face " +
                              std::to_string(pieces[cell_piece[c]].face) + " has only " +
                              std::to_string(face_raw[c].size()) +
                              " corners; the parametrization is too distorted there",
                          "faces[" + std::to_string(pieces[cell_piece[c]].face) + "]");
      std::vector<int> root_of_cell(nc);
      for (int p = 0; p < np; ++p) root_of_cell[cell_of_root[uf.find(p)]] = uf.find(p);
      std::vector<uint8_t> is_thin(nc, 0);
      for (int x : thin) is_thin[x] = 1;
      std::unordered_map<uint64_t, double> shared;  // (thin cell, neighbour cell) → border length
      for (int s = 0; s < ns; ++s) {
        const int r = reverse[s];
        if (!remain[s] || r < 0 || !is_thin[cell_of_seg(s)]) continue;
        shared[pair_key(cell_of_seg(s), cell_of_seg(r))] += (pts[seg_to[s]].pos - pts[seg_point[s]].pos).norm();
      }
      std::vector<std::pair<double, int>> best(nc, {-1.0, -1});
      for (const auto& [k, len] : shared) {
        const int A = int(k >> 32), B = int(k & 0xffffffffu);
        if (A != B && (len > best[A].first || (len == best[A].first && B < best[A].second))) best[A] = {len, B};
      }
      int merged = 0;
      for (int x : thin)
        if (best[x].second >= 0 && uf.find(root_of_cell[x]) != uf.find(root_of_cell[best[x].second])) {
          uf.unite(root_of_cell[x], root_of_cell[best[x].second]);
          ++merged;
        }
      out.report.merged_thin_cells += merged;
      compute_remaining();
      if (merged > 0) continue;
      throw SolverError("extract: lattice cell (" + std::to_string(pieces[cell_piece[c]].cell[0]) + ", " +
                            std::to_string(pieces[cell_piece[c]].cell[1]) + ") of face " +
                            std::to_string(pieces[cell_piece[c]].face) +
                            " has fewer than three corners and no neighbour to merge with",
                        "faces[" + std::to_string(pieces[cell_piece[c]].face) + "]");
    }
    // A point kept late (above) may sit on a neighbour's loop: recollect everything once.
    for (int c = 0; c < nc; ++c) {
      face_raw[c].clear();
      for (int k = 0; k < static_cast<int>(loops[c].size()); ++k)
        if (keep[seg_point[loops[c][k]]]) face_raw[c].push_back(k);
    }
    break;
  }

  check_cancel(cancel, "extract");  // each phase is one linear pass over the pieces
  // ---- 6. Output mesh.
  std::vector<int> vid(npt, -1);
  PolyMesh& pm = out.mesh;
  for (int c = 0; c < nc; ++c) {
    std::vector<int> fv;
    for (int k : face_raw[c]) {
      const int p = seg_point[loops[c][k]];
      if (vid[p] < 0) {
        vid[p] = pm.num_vertices();
        pm.V.push_back(pts[p].pos);
      }
      fv.push_back(vid[p]);
    }
    pm.F.push_back(std::move(fv));
  }
  const int nv = pm.num_vertices();
  std::vector<int> point_of_vid(nv);
  for (int p = 0; p < npt; ++p)
    if (vid[p] >= 0) point_of_vid[vid[p]] = p;

  // Face info.
  std::vector<uint8_t> singular_vertex(m.num_vertices(), 0);
  for (const auto& s : param.singularities)
    if (s.vertex >= 0 && s.vertex < m.num_vertices() && s.index_sixths != 0) singular_vertex[s.vertex] = 1;
  out.face_info.resize(nc);
  for (int c = 0; c < nc; ++c) {
    HexFace& hf = out.face_info[c];
    const Piece& rep = pieces[cell_piece[c]];
    hf.cell = rep.cell;
    hf.source_face = rep.face;
    if (rep.face < static_cast<int>(curvature.face_class.size())) hf.curvature = curvature.face_class[rep.face];
    for (int s : loops[c]) hf.boundary |= on_input_boundary(s);
  }
  for (int p = 0; p < np; ++p)
    for (int s = pieces[p].begin; s < pieces[p].end; ++s) {
      const GPoint& g = pts[seg_point[s]];
      if (g.kind == kCorner && singular_vertex[g.vertex])
        out.face_info[cell_of_root[uf.find(p)]].singular = true;
    }
  for (int c = 0; c < nc; ++c) {
    HexFace& hf = out.face_info[c];
    if (is_fill[cell_piece[c]] || (!hf.boundary && pm.F[c].size() != 6)) hf.singular = true;
    out.report.num_singular_faces += hf.singular;
    out.report.num_boundary_faces += hf.boundary;
  }

  check_cancel(cancel, "extract");  // each phase is one linear pass over the pieces
  // ---- 7. Vertex info: lines of motion and alternative positions (paper §6 "Reshaping").
  out.vertex_info.resize(nv);
  for (int v = 0; v < nv; ++v) {
    const GPoint& g = pts[point_of_vid[v]];
    HexVertex& hv = out.vertex_info[v];
    hv.face = g.face;
    hv.bary = g.bary;
    hv.lattice = g.uv;
    hv.boundary = g.boundary;
    hv.hex = (g.kind == kEdgeHex || g.kind == kFaceHex) && !g.boundary;
  }
  // Direction (in the home chart of u) of the first segment from u toward its output neighbour.
  auto home_direction = [&](int u_point, int s, bool forward) -> Vec2 {
    if (seg_support[s] >= kFillSupport) return Vec2::Zero();
    const int sn = seg_next(s);
    Vec2 d = forward ? Vec2(seg_uv[sn] - seg_uv[s]) : Vec2(seg_uv[s] - seg_uv[sn]);
    const GPoint& g = pts[u_point];
    const int pf = pieces[seg_piece[s]].face;
    if (pf != g.face) {
      // Only edge points have pieces in another face: the other side of their edge.
      int h = -1;
      for (int i = 0; i < 3; ++i)
        if (t.edge_of[3 * pf + i] == g.edge) h = 3 * pf + i;
      if (h < 0) return Vec2::Zero();
      d = lattice_rotation(param.rotation[h]).cast<double>() * d;
    }
    return d;
  };
  for (int c = 0; c < nc; ++c) {
    const auto& L = loops[c];
    const auto& R = face_raw[c];
    const int nk = static_cast<int>(R.size());
    for (int q = 0; q < nk; ++q) {
      const int ka = R[q], kb = R[(q + 1) % nk];
      const int sa = L[ka];                                                  // first segment from u
      const int sb = L[(kb + static_cast<int>(L.size()) - 1) % L.size()];   // last segment into w
      const int pu = seg_point[sa], pw = seg_point[L[kb]];
      const int u = vid[pu], w = vid[pw];
      for (auto [x, px, y, s, fwd] : {std::tuple{u, pu, w, sa, true}, std::tuple{w, pw, u, sb, false}}) {
        HexVertex& hv = out.vertex_info[x];
        if (!hv.hex) continue;
        const Vec2 d = home_direction(px, s, fwd);
        if (d.squaredNorm() == 0) continue;
        const GPoint& g = pts[px];
        const int up = ((g.H[0] % 3) + 3) % 3 == 1 ? 1 : -1;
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
  for (int v = 0; v < nv; ++v) {
    HexVertex& hv = out.vertex_info[v];
    const Vec3 pos = pm.V[v];
    for (int j = 0; j < 3; ++j) {
      hv.alternative[j] = {pos, pos};
      hv.alternative_face[j] = {hv.face, hv.face};
    }
    if (!hv.hex) continue;
    const GPoint& g = pts[point_of_vid[v]];
    const int up = ((g.H[0] % 3) + 3) % 3 == 1 ? 1 : -1;
    const Vec2 h = g.H.cast<double>() / 3.0;
    for (int j = 0; j < 3; ++j) {
      if (hv.neighbor[j] < 0) continue;
      const Vec2 e = up * Vec2(kE[j][0], kE[j][1]) / 3.0;  // toward neighbour j; |e| = R
      for (int a = 0; a < 2; ++a) {
        const double delta = a == 0 ? 0.25 : 0.5;
        const Located loc = walk(m, t, param, g.face, h, h - delta * e);
        const Vec3 x = lift(m, loc.face, loc.bary);
        hv.alternative[j][a] = x.allFinite() ? x : pos;
        hv.alternative_face[j][a] = loc.face;
      }
      const Vec3 d = hv.alternative[j][1] - pos;
      hv.direction[j] = d.norm() > 0 ? Vec3(d.normalized()) : Vec3::Zero();
    }
  }

  out.report.num_faces = pm.num_faces();
  out.report.num_vertices = nv;
  {
    std::unordered_map<uint64_t, int> edges;
    for (const auto& f : pm.F)
      for (size_t i = 0; i < f.size(); ++i) {
        const int a = f[i], b = f[(i + 1) % f.size()];
        edges.emplace(pair_key(std::min(a, b), std::max(a, b)), 0);
      }
    out.report.euler_characteristic = nv - static_cast<int>(edges.size()) + pm.num_faces();
  }
  out.report.exact_fallbacks = fallbacks;
  return out;
}

}  // namespace

HexMesh extract_hex_mesh(const TriMesh& m, const TriTopology& t, const CurvatureResult& curvature,
                         const ParamResult& param, const ExtractOptions& opt,
                         const CancelToken* cancel) {
  const int nf = m.num_faces();
  if (static_cast<int>(param.uv.size()) != nf || static_cast<int>(param.rotation.size()) != 3 * nf ||
      static_cast<int>(param.translation.size()) != 3 * nf)
    throw InvalidInput("extract: parametrization has " + std::to_string(param.uv.size()) +
                       " faces, mesh has " + std::to_string(nf));
  if (!(opt.sliver_fraction >= 0 && opt.sliver_fraction < 1))
    throw InvalidInput("extract: sliver_fraction must be in [0, 1)", "sliver_fraction");
  if (!(opt.boundary_corner_angle_deg >= 0 && opt.boundary_corner_angle_deg <= 180))
    throw InvalidInput("extract: boundary_corner_angle_deg must be in [0, 180]", "boundary_corner_angle_deg");

  // A globally mirrored map (every triangle clockwise) is as good as a direct one: the swap
  // (a, b) ↦ (b, a) preserves the lattice and the hex tiling and conjugates R^k into R^−k.
  {
    int negative = 0, dummy = 0;
    for (int f = 0; f < nf; ++f) negative += exact_orientation(param.uv[f], &dummy) < 0;
    if (nf > 0 && negative == nf) {
      ParamResult sw = param;
      for (auto& P : sw.uv)
        for (auto& p : P) std::swap(p[0], p[1]);
      for (int h = 0; h < 3 * nf; ++h) {
        sw.rotation[h] = (6 - param.rotation[h]) % 6;
        std::swap(sw.translation[h][0], sw.translation[h][1]);
      }
      HexMesh r = extract_hex_mesh(m, t, curvature, sw, opt, cancel);
      for (auto& v : r.vertex_info) std::swap(v.lattice[0], v.lattice[1]);
      for (auto& f : r.face_info) std::swap(f.cell[0], f.cell[1]);
      // Faces come out counter-clockwise in the swapped chart, i.e. as the input triangles.
      return r;
    }
  }

  // Seamlessness is what makes the two sides of an edge agree; check it exactly up front.
  for (int h = 0; h < 3 * nf; ++h) {
    const int o = t.opposite[h];
    if (o < 0) continue;
    const int k = param.rotation[h];
    const Eigen::Matrix2d R = lattice_rotation(k).cast<double>();
    const Vec2 tr = param.translation[h].cast<double>();
    const int f = h / 3, g = o / 3;
    // Tail of h is the head of o.
    const Vec2 a_f = param.uv[f][h % 3], b_f = param.uv[f][(h % 3 + 1) % 3];
    const Vec2 a_g = param.uv[g][(o % 3 + 1) % 3], b_g = param.uv[g][o % 3];
    if (R * a_f + tr != a_g || R * b_f + tr != b_g)
      throw SolverError("extract: the parametrization is not exactly seamless across edge " +
                            std::to_string(t.edge_of[h]) + " (faces " + std::to_string(f) + ", " +
                            std::to_string(g) + ")",
                        "edges[" + std::to_string(t.edge_of[h]) + "]");
  }

  // Flipped or degenerate triangles cannot be overlaid consistently; they and a ring around
  // them become fill faces. If the stitching still fails there, widen the ring and retry.
  std::vector<uint8_t> bad(nf, 0);
  int nbad = 0, dummy = 0;
  for (int f = 0; f < nf; ++f) {
    bad[f] = exact_orientation(param.uv[f], &dummy) <= 0;
    nbad += bad[f];
  }
  if (nbad == 0) return extract_core(m, t, curvature, param, opt, cancel, bad);
  std::vector<uint8_t> mask = bad;
  for (int attempt = 0;; ++attempt) {
    // One more ring of triangles (sharing a vertex) around the current mask.
    std::vector<uint8_t> vmark(m.num_vertices(), 0);
    for (int f = 0; f < nf; ++f)
      if (mask[f])
        for (int v : m.F[f]) vmark[v] = 1;
    for (int f = 0; f < nf; ++f)
      if (vmark[m.F[f][0]] || vmark[m.F[f][1]] || vmark[m.F[f][2]]) mask[f] = 1;
    try {
      HexMesh r = extract_core(m, t, curvature, param, opt, cancel, mask);
      r.report.unusable_triangles = nbad;
      return r;
    } catch (const SolverError& e) {
      if (attempt >= 3)
        throw SolverError(std::string(e.what()) + " (after excluding " + std::to_string(nbad) +
                              " flipped or degenerate triangles and " + std::to_string(attempt + 1) +
                              " rings around them)",
                          e.field());
    }
  }
}

}  // namespace dupin
