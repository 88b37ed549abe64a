// Stage 6, phases 2–5: the pieces of one lattice cell united across triangle edges (and cuts),
// small boundary cells merged, and each union's boundary traced as one loop (paper §6
// "Hex-Mesh Generation"). Segments whose reverse lies in the same cell cancel; points where
// fewer than three cells meet (two on the input boundary) are dropped, which removes the
// triangle vertices and edges.
#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

#include "core/errors.h"
#include "core/geometry.h"
#include "extract/phases.h"

namespace dupin::extract_detail {
namespace {

using Neighbours = std::vector<std::vector<std::pair<int, double>>>;

// Per piece A, the (B, border length) of every entry (A, B) of `shared`.
Neighbours neighbour_lists(const std::unordered_map<uint64_t, double>& shared, int np) {
  Neighbours nbrs(np);
  for (const auto& [k, len] : shared) nbrs[int(k >> 32)].push_back({int(k & 0xffffffffu), len});
  return nbrs;
}

// Segments by start point (CSR), so reverse and successor lookups scan a handful of entries;
// and every segment's reverse. The same segment twice in one direction is an overlap.
void index_segments(Overlay& ov) {
  const int ns = static_cast<int>(ov.seg_point.size());
  const int npt = static_cast<int>(ov.points.size());
  ov.out_begin.assign(npt + 1, 0);
  ov.out_seg.assign(ns, 0);
  for (int s = 0; s < ns; ++s) ov.out_begin[ov.seg_point[s] + 1]++;
  for (int p = 0; p < npt; ++p) ov.out_begin[p + 1] += ov.out_begin[p];
  {
    std::vector<int> fill(ov.out_begin.begin(), ov.out_begin.end() - 1);
    for (int s = 0; s < ns; ++s) ov.out_seg[fill[ov.seg_point[s]]++] = s;
  }
  ov.reverse.assign(ns, -1);
  for (int s = 0; s < ns; ++s) {
    const int p = ov.seg_point[s], q = ov.seg_to[s];
    for (int k = ov.out_begin[p]; k < ov.out_begin[p + 1]; ++k) {
      const int o = ov.out_seg[k];
      if (o != s && ov.seg_to[o] == q)
        throw SolverError("extract: segment between points " + std::to_string(p) + " and " +
                          std::to_string(q) + " is used twice in one direction (faces " +
                          std::to_string(ov.pieces[ov.seg_piece[o]].face) + ", " +
                          std::to_string(ov.pieces[ov.seg_piece[s]].face) + "): the parametrization overlaps itself");
    }
    for (int k = ov.out_begin[q]; k < ov.out_begin[q + 1]; ++k)
      if (ov.seg_to[ov.out_seg[k]] == p) ov.reverse[s] = ov.out_seg[k];
  }
}

// Compact cell ids over the union roots, in piece order, and each cell's largest piece.
void number_cells(Overlay& ov) {
  const int np = static_cast<int>(ov.pieces.size());
  ov.cell_of_root.assign(np, -1);
  ov.cell_piece.clear();
  int nc = 0;
  for (int p = 0; p < np; ++p) {
    const int r = ov.uf.find(p);
    if (ov.cell_of_root[r] < 0) {
      ov.cell_of_root[r] = nc++;
      ov.cell_piece.push_back(p);
    }
    int& rep = ov.cell_piece[ov.cell_of_root[r]];
    if (ov.pieces[p].area > ov.pieces[rep].area) rep = p;
  }
}

// Throws SolverError about cell c: "extract: lattice cell (a, b) of face f <what>".
[[noreturn]] void cell_error(const Overlay& ov, int c, const std::string& what) {
  const Piece& rep = ov.pieces[ov.cell_piece[c]];
  throw SolverError("extract: lattice cell (" + std::to_string(rep.cell[0]) + ", " + std::to_string(rep.cell[1]) +
                        ") of face " + std::to_string(rep.face) + " " + what,
                    "faces[" + std::to_string(rep.face) + "]");
}

// The remaining segments of every cell as one closed loop; a cell that is pinched, open, or
// has several loops is not a disk and cannot be an output face.
void trace_loops(Overlay& ov) {
  const int ns = static_cast<int>(ov.seg_point.size());
  // Successor of every remaining segment inside its cell: the remaining segment of the same
  // cell leaving its end point (exactly one, or the cell is pinched there).
  std::vector<int> succ(ns, -1);
  for (int s = 0; s < ns; ++s) {
    if (!ov.remain[s]) continue;
    const int c = cell_of_segment(ov, s), q = ov.seg_to[s];
    for (int k = ov.out_begin[q]; k < ov.out_begin[q + 1]; ++k) {
      const int o = ov.out_seg[k];
      if (!ov.remain[o] || cell_of_segment(ov, o) != c) continue;
      if (succ[s] >= 0)
        throw SolverError("extract: lattice cell of face " + std::to_string(ov.pieces[ov.seg_piece[s]].face) +
                          " touches itself at a point (pinched cell); the hex size is too coarse for this mesh");
      succ[s] = o;
    }
  }
  ov.loops.assign(ov.cell_piece.size(), {});
  std::vector<uint8_t> used(ns, 0);
  for (int s0 = 0; s0 < ns; ++s0) {
    if (!ov.remain[s0] || used[s0]) continue;
    const int c = cell_of_segment(ov, s0);
    if (!ov.loops[c].empty())
      cell_error(ov, c, "is not a disk (several boundary loops); the hex size is too coarse for this mesh");
    int s = s0;
    while (!used[s]) {
      used[s] = 1;
      ov.loops[c].push_back(s);
      if (succ[s] < 0)
        throw SolverError("extract: boundary of a lattice cell of face " +
                          std::to_string(ov.pieces[ov.seg_piece[s]].face) + " is open");
      s = succ[s];
    }
  }
}

// A chord is allowed to cut a bending rim short by this fraction of its length (the sagitta of
// a 54° arc): beyond it the rim's farthest vertex stays. At 0.05 it kept nearly straight rim
// vertices that the paper's planarity measure scores badly (gitter: max 0.0061 → 0.13 %).
constexpr double kRimSagitta = 0.12;

// Douglas–Peucker along each cell's stretch of the input boundary: where the output edge between
// two kept points would pass farther than kRimSagitta of its length from an input boundary vertex
// between them, the farthest such vertex is kept too, until none is. A rim that bends within a
// cell by less than the corner angle at every vertex can still bend a lot over the cell.
void keep_rim_bends(Overlay& ov) {
  auto point_at = [&](const std::vector<int>& loop, int k) { return ov.seg_point[loop[k]]; };
  std::vector<int> kept;
  for (const std::vector<int>& loop : ov.loops) {
    const int n = static_cast<int>(loop.size());
    for (bool changed = true; changed;) {
      changed = false;
      kept.clear();
      for (int k = 0; k < n; ++k)
        if (ov.keep[point_at(loop, k)]) kept.push_back(k);
      if (kept.size() < 2) break;  // such cells keep their boundary points (collect_all_corners)
      for (size_t i = 0; i < kept.size(); ++i) {
        const int k0 = kept[i], k1 = kept[(i + 1) % kept.size()];
        const Vec3& a = ov.points[point_at(loop, k0)].pos;
        const Vec3& b = ov.points[point_at(loop, k1)].pos;
        double farthest = kRimSagitta * (b - a).norm();
        int far_point = -1;
        for (int k = (k0 + 1) % n; k != k1; k = (k + 1) % n) {
          const OverlayPoint& g = ov.points[point_at(loop, k)];
          if (!g.boundary || g.kind != kCorner) continue;
          const double d = (g.pos - closest_on_segment(g.pos, a, b)).norm();
          if (d > farthest) farthest = d, far_point = point_at(loop, k);
        }
        if (far_point >= 0) ov.keep[far_point] = 1, changed = true;
      }
    }
  }
}

// Which points survive: ≥ 3 cells meet (≥ 2 on the input boundary), a boundary corner turning
// by more than the corner angle (bnext / bprev: the boundary neighbours of a vertex), or the
// farthest point of a rim stretch that a chord would cut short (keep_rim_bends).
void choose_kept_points(const TriMesh& m, double cos_corner, const std::vector<int>& bnext,
                        const std::vector<int>& bprev, Overlay& ov) {
  const int npt = static_cast<int>(ov.points.size());
  std::vector<int> ncells(npt, 0);
  {
    std::vector<std::pair<int, int>> pc;
    pc.reserve(ov.seg_point.size());
    for (int c = 0; c < static_cast<int>(ov.loops.size()); ++c)
      for (int s : ov.loops[c]) pc.push_back({ov.seg_point[s], c});
    std::sort(pc.begin(), pc.end());
    pc.erase(std::unique(pc.begin(), pc.end()), pc.end());
    for (auto [p, c] : pc) ncells[p]++;
  }
  ov.keep.assign(npt, 0);
  for (int p = 0; p < npt; ++p) {
    const OverlayPoint& g = ov.points[p];
    // A feature corner stays, as a boundary corner does; along a feature, ≥ 3 cells as inside.
    const bool feature_corner = g.feature && g.kind == kCorner && ov.feature_corner[g.vertex];
    if (!g.boundary) {
      ov.keep[p] = ncells[p] >= 3 || feature_corner;
      continue;
    }
    if (feature_corner) {
      ov.keep[p] = 1;
      continue;
    }
    ov.keep[p] = ncells[p] >= 2;
    if (!ov.keep[p] && g.kind == kCorner && bnext[g.vertex] >= 0 && bprev[g.vertex] >= 0) {
      const Vec3 a = (m.V[g.vertex] - m.V[bprev[g.vertex]]).normalized();
      const Vec3 b = (m.V[bnext[g.vertex]] - m.V[g.vertex]).normalized();
      ov.keep[p] = a.dot(b) < cos_corner;
    }
  }
  keep_rim_bends(ov);
}

// corners[c]: the positions in loops[c] of kept points.
void collect_corners(const Overlay& ov, int c, std::vector<int>& corners) {
  corners.clear();
  for (int k = 0; k < static_cast<int>(ov.loops[c].size()); ++k)
    if (ov.keep[ov.seg_point[ov.loops[c][k]]]) corners.push_back(k);
}

// Each cell's corners; a boundary cell left with fewer than three keeps its boundary points.
// Returns the cells that still have fewer than three.
std::vector<int> collect_all_corners(Overlay& ov) {
  const int nc = static_cast<int>(ov.cell_piece.size());
  ov.corners.assign(nc, {});
  std::vector<int> thin;
  for (int c = 0; c < nc; ++c) {
    collect_corners(ov, c, ov.corners[c]);
    if (ov.corners[c].size() < 3) {
      for (int s : ov.loops[c])
        if (ov.points[ov.seg_point[s]].boundary) ov.keep[ov.seg_point[s]] = 1;
      collect_corners(ov, c, ov.corners[c]);
    }
    if (ov.corners[c].size() < 3) thin.push_back(c);
  }
  return thin;
}

// Unites every thin cell with the neighbour it shares the longest border with (ties: the lower
// cell id). Throws when that has been tried too often or nothing could merge.
void merge_thin_cells(const TriTopology& t, const std::vector<int>& thin, int round, Overlay& ov,
                      ExtractReport& report) {
  const int c = thin.front();
  if (round >= 8)
    cell_error(ov, c, "has only " + std::to_string(ov.corners[c].size()) +
                          " corners; the parametrization is too distorted there");
  const int np = static_cast<int>(ov.pieces.size()), nc = static_cast<int>(ov.cell_piece.size());
  const int ns = static_cast<int>(ov.seg_point.size());
  std::vector<int> root_of_cell(nc);
  for (int p = 0; p < np; ++p) root_of_cell[ov.cell_of_root[ov.uf.find(p)]] = ov.uf.find(p);
  std::vector<uint8_t> is_thin(nc, 0);
  for (int x : thin) is_thin[x] = 1;
  std::unordered_map<uint64_t, double> shared;  // (thin cell, neighbour cell) → border length
  for (int s = 0; s < ns; ++s) {
    const int r = ov.reverse[s];
    if (!ov.remain[s] || r < 0 || !is_thin[cell_of_segment(ov, s)] || on_feature(ov, t, s)) continue;
    shared[pair_key(cell_of_segment(ov, s), cell_of_segment(ov, r))] += segment_length(ov, s);
  }
  std::vector<std::pair<double, int>> best(nc, {-1.0, -1});
  for (const auto& [k, len] : shared) {
    const int A = int(k >> 32), B = int(k & 0xffffffffu);
    if (A != B && (len > best[A].first || (len == best[A].first && B < best[A].second))) best[A] = {len, B};
  }
  int merged = 0;
  for (int x : thin)
    if (best[x].second >= 0 && ov.uf.find(root_of_cell[x]) != ov.uf.find(root_of_cell[best[x].second])) {
      ov.uf.unite(root_of_cell[x], root_of_cell[best[x].second]);
      ++merged;
    }
  report.merged_thin_cells += merged;
  update_remaining(ov);
  if (merged == 0) cell_error(ov, c, "has fewer than three corners and no neighbour to merge with");
}

}  // namespace

void mark_feature_points(Overlay& ov) {
  if (ov.feature_edge.empty()) return;
  for (auto& g : ov.points) {
    if (g.kind == kCorner) g.feature = g.vertex >= 0 && ov.feature_vertex[g.vertex];
    else if (g.kind == kEdgeCross || g.kind == kEdgeHex) g.feature = g.edge >= 0 && ov.feature_edge[g.edge];
  }
}

void update_remaining(Overlay& ov) {
  const int ns = static_cast<int>(ov.seg_point.size());
  ov.remain.resize(ns);
  for (int s = 0; s < ns; ++s) {
    const int r = ov.reverse[s];
    ov.remain[s] = !(r >= 0 && ov.uf.find(ov.seg_piece[r]) == ov.uf.find(ov.seg_piece[s]));
  }
}

void stitch_pieces(const TriTopology& t, const ParamResult& param, Overlay& ov) {
  index_segments(ov);
  const int ns = static_cast<int>(ov.seg_point.size());
  ov.uf = UnionFind(static_cast<int>(ov.pieces.size()));
  for (int s = 0; s < ns; ++s) {
    const int r = ov.reverse[s];
    if (ov.seg_support[s] >= 3 || r < 0 || ov.seg_support[r] >= 3) continue;
    const Piece& a = ov.pieces[ov.seg_piece[s]];
    const Piece& b = ov.pieces[ov.seg_piece[r]];
    if (a.face == b.face) continue;
    const int h = 3 * a.face + ov.seg_support[s];
    if (t.opposite[h] < 0 || t.opposite[h] / 3 != b.face) continue;
    if (on_feature(ov, t, s)) continue;  // cells are split along feature curves
    // Same lattice cell on both sides? (Not when a hex edge runs exactly along the triangle edge.)
    const Vec2i mapped = rot(param.rotation[h], a.cell) + param.translation[h];
    if (mapped == b.cell) ov.uf.unite(ov.seg_piece[s], ov.seg_piece[r]);
  }
  update_remaining(ov);
}

// A fill face touching fewer than three cells would have fewer than three corners (or leave a
// cell with a hole).
void absorb_fill_regions(Overlay& ov, ExtractReport& report) {
  if (report.filled_regions == 0) return;
  const int ns = static_cast<int>(ov.seg_point.size()), np = static_cast<int>(ov.pieces.size());
  std::unordered_map<uint64_t, double> shared;
  for (int s = 0; s < ns; ++s) {
    const int r = ov.reverse[s];
    if (!ov.remain[s] || r < 0 || !ov.is_fill[ov.seg_piece[s]]) continue;
    shared[pair_key(ov.seg_piece[s], ov.uf.find(ov.seg_piece[r]))] += segment_length(ov, s);
  }
  Neighbours nbrs = neighbour_lists(shared, np);
  for (int p = 0; p < np; ++p) {
    if (!ov.is_fill[p] || nbrs[p].empty() || nbrs[p].size() >= 3) continue;
    std::sort(nbrs[p].begin(), nbrs[p].end());
    int best = -1;
    double best_len = -1;
    for (auto [B, len] : nbrs[p])
      if (len > best_len) best = B, best_len = len;
    ov.uf.unite(p, best);
    ++report.absorbed_regions;
  }
  update_remaining(ov);
}

// Into the neighbour sharing the longest border; repeated with fresh areas, so two slivers that
// only touch each other end up in a real cell.
void merge_slivers(const TriTopology& t, const ExtractOptions& opt, Overlay& ov, ExtractReport& report) {
  const int ns = static_cast<int>(ov.seg_point.size()), np = static_cast<int>(ov.pieces.size());
  for (int pass = 0; pass < 8; ++pass) {
    std::vector<double> area(np, 0.0);
    std::vector<uint8_t> bnd(np, 0), touched(np, 0);
    for (int p = 0; p < np; ++p) area[ov.uf.find(p)] += ov.pieces[p].area;
    // Slivers along a feature (and along the boundary with boundary_tips) are the cells' tips:
    // collapse_tips puts their corners onto the line instead, which keeps the rows regular. What
    // a line through cell centres leaves of the cells beyond it (a cell whose side lies on the
    // line) has no area at all: that always joins its neighbour.
    constexpr double kEmptyFraction = 1e-3;
    std::vector<uint8_t> tip_line(np, 0);
    for (int s = 0; s < ns; ++s) {
      if (!ov.remain[s]) continue;
      const bool boundary = on_input_boundary(ov, t, s), feature = on_feature(ov, t, s);
      if (!boundary && !feature) continue;
      const int root = ov.uf.find(ov.seg_piece[s]);
      bnd[root] = 1;
      if ((boundary && opt.boundary_tips) || (feature && opt.feature_tips)) tip_line[root] = 1;
    }
    std::vector<int> slivers;
    for (int p = 0; p < np; ++p)
      if (ov.uf.find(p) == p && bnd[p] && area[p] < (tip_line[p] ? kEmptyFraction * opt.sliver_fraction : opt.sliver_fraction) &&
          !ov.is_fill[p])
        slivers.push_back(p);
    if (slivers.empty()) break;
    std::stable_sort(slivers.begin(), slivers.end(), [&](int a, int b) { return area[a] < area[b]; });
    // Borders of the slivers only: a map over every cell's borders was most of this phase and
    // grew faster than the mesh (0.86 s on a 200k-triangle mesh, 10× the 50k one's).
    std::vector<uint8_t> is_sliver(np, 0);
    for (int p : slivers) is_sliver[p] = 1;
    std::unordered_map<uint64_t, double> shared;
    for (int s = 0; s < ns; ++s) {
      const int r = ov.reverse[s];
      if (!ov.remain[s] || r < 0 || on_feature(ov, t, s)) continue;  // never merged across a feature
      const int A = ov.uf.find(ov.seg_piece[s]);
      if (!is_sliver[A]) continue;
      shared[pair_key(A, ov.uf.find(ov.seg_piece[r]))] += segment_length(ov, s);
    }
    const Neighbours nbrs = neighbour_lists(shared, np);
    int merged = 0;
    for (int A : slivers) {
      if (touched[A]) continue;
      auto cand = nbrs[A];
      std::sort(cand.begin(), cand.end());
      int best = -1;
      double best_len = -1;
      for (auto [B, len] : cand)
        if (B != A && !touched[B] && !ov.is_fill[B] && len > best_len) best = B, best_len = len;
      if (best < 0) continue;
      touched[A] = touched[best] = 1;
      ov.uf.unite(A, best);
      ++merged;
    }
    report.merged_slivers += merged;
    update_remaining(ov);
    if (merged == 0) break;
  }
}

// A cell left with fewer than three corners (a digon between two cells, typically at a fill
// region) is merged into the neighbour it shares the longest border with, and the cells are
// rebuilt; a few rounds settle it.
void build_cells(const TriMesh& m, const TriTopology& t, const ExtractOptions& opt, Overlay& ov,
                 ExtractReport& report) {
  const double cos_corner = std::cos(opt.boundary_corner_angle_deg * M_PI / 180.0);
  std::vector<int> bnext(m.num_vertices(), -1), bprev(m.num_vertices(), -1);
  for (const auto& loop : t.boundary_loops)
    for (int h : loop) {
      bnext[tail_vertex(m, h)] = head_vertex(m, h);
      bprev[head_vertex(m, h)] = tail_vertex(m, h);
    }
  for (int round = 0;; ++round) {
    number_cells(ov);
    trace_loops(ov);
    choose_kept_points(m, cos_corner, bnext, bprev, ov);
    const std::vector<int> thin = collect_all_corners(ov);
    if (thin.empty()) break;
    merge_thin_cells(t, thin, round, ov, report);
  }
  // A point kept late (above) may sit on a neighbour's loop: recollect everything once.
  for (int c = 0; c < static_cast<int>(ov.cell_piece.size()); ++c) collect_corners(ov, c, ov.corners[c]);
}

}  // namespace dupin::extract_detail
