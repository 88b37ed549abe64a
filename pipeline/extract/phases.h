// Stage 6 internals: the overlay of the hex tiling on the whole mesh, the one struct the
// extraction phases hand to each other, and the phases in the order extract_core runs them
// (paper §6 "Hex-Mesh Generation"). No CGAL here: only arrangement.cpp and clip.cpp need it.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "core/algorithms.h"
#include "extract/extract.h"
#include "extract/overlay.h"

namespace dupin::extract_detail {

//! What defines an overlay point.
enum PointKind : uint8_t {
  kCorner = 0,     //!< a mesh vertex
  kEdgeCross = 1,  //!< a mesh edge crossing a hex edge
  kEdgeHex = 2,    //!< a hex vertex on a mesh edge
  kFaceHex = 3,    //!< a hex vertex inside a triangle
};

//! Symbolic, chart-independent name of a point, so one point seen from several triangles (also
//! across cuts) is found again exactly: t = kind, a = mesh vertex / edge / face, then
//! kEdgeCross: the hex edge as (cell, direction) in the edge's owner chart; kEdgeHex: 3·(a, b)
//! of the hex vertex in that chart; kFaceHex: 3·(a, b) in the face's chart.
struct PointKey {
  int32_t t, a, b, c, d;
  bool operator==(const PointKey& o) const {
    return t == o.t && a == o.a && b == o.b && c == o.c && d == o.d;
  }
};

//! One distinct point of the overlay (a vertex of some piece).
struct OverlayPoint {
  uint8_t kind = kCorner;    //!< a PointKind
  bool boundary = false;     //!< on the input boundary
  bool feature = false;      //!< on a feature curve (a feature edge or vertex of the input)
  int face = -1;             //!< home face: the first triangle that produced it
  int vertex = -1;           //!< kCorner: the mesh vertex
  int edge = -1;             //!< kEdgeCross, kEdgeHex: the mesh edge
  Vec3 bary = Vec3::Zero();  //!< barycentric coordinates in the home face
  Vec2 uv = Vec2::Zero();    //!< (a, b) in the home face's chart, lattice units
  Vec2i H{0, 0};             //!< hex vertices: 3·(a, b) in the home chart (integers)
  Vec3 pos = Vec3::Zero();   //!< lifted 3D position, model (normalised) units
};

//! One polygon of the overlay: (triangle ∩ cell), or one per fill region (begin = end = −1;
//! its sides are appended after all others and found through seg_piece).
struct Piece {
  int face;    //!< the triangle (for a fill piece: the region's first triangle)
  Vec2i cell;  //!< lattice cell in the triangle's chart
  int begin, end;  //!< its sides: segments [begin, end), CCW
  double area;     //!< lattice area (a full cell has area 1; 0 for fill pieces)
};

//! seg_support of a reversed region-boundary segment of a fill face.
inline constexpr int8_t kFillSupport = 9;
//! seg_support of an input-boundary edge of an unusable triangle.
inline constexpr int8_t kFillBoundarySupport = 10;

//! The hex tiling overlaid on the whole mesh, filled in phase by phase. Ids: "point" indexes
//! `points`, "segment" the seg_* arrays (one entry per piece side, from seg_point to seg_to),
//! "piece" `pieces`, "cell" `cell_piece` (one cell per output face).
struct Overlay {
  // Feature curves of the input (empty when there are none): cells are not united across them.
  std::vector<uint8_t> feature_edge;    //!< #E of the input: 1 on a feature edge
  std::vector<uint8_t> feature_vertex;  //!< #V: 1 on a feature curve
  std::vector<uint8_t> feature_corner;  //!< #V: 1 at a chain's end or sharp turn

  // Points (overlay_pieces, add_fill_faces).
  std::vector<OverlayPoint> points;  //!< #points
  std::vector<int> corner_point;     //!< #V of the input: point of each mesh vertex, −1 if none yet
  //! #E of the input: (key, point) of the points on each mesh edge (a handful each: a linear
  //! scan beats a global hash table, whose cache misses dominated)
  std::vector<std::vector<std::pair<PointKey, int>>> edge_points;
  //! (key, point) of the current triangle's inner hex vertices; they come from that face only
  std::vector<std::pair<PointKey, int>> face_points;

  // Pieces and their sides (overlay_pieces, add_fill_faces).
  std::vector<Piece> pieces;        //!< #pieces: the clipped ones, then one per fill region
  std::vector<uint8_t> is_fill;     //!< #pieces: 1 for a fill-region piece
  std::vector<int> seg_point;       //!< #segments: start point
  std::vector<int> seg_to;          //!< #segments: end point
  //! #segments: the line it lies on: 0..2 triangle edge i (from corner i), 3 + l bisector l,
  //! kFillSupport or kFillBoundarySupport
  std::vector<int8_t> seg_support;
  //! #segments: (a, b) of the start point in the piece's chart, lattice units (0 on fill sides)
  std::vector<Vec2> seg_uv;
  std::vector<int> seg_piece;       //!< #segments: the piece it bounds

  // Stitching (stitch_pieces, then absorb_fill_regions, merge_slivers, build_cells unite).
  std::vector<int> out_begin;       //!< #points + 1: offsets into out_seg (CSR by start point)
  std::vector<int> out_seg;         //!< #segments: segment ids grouped by start point
  std::vector<int> reverse;         //!< #segments: the segment from seg_to back to seg_point, −1 if none
  UnionFind uf{0};                  //!< over pieces: the pieces of one output face share a root
  //! #segments: 1 where the segment bounds its union (its reverse is missing or in another one)
  std::vector<uint8_t> remain;

  // Cells (build_cells).
  std::vector<int> cell_of_root;    //!< #pieces: cell of a union root, −1 for other pieces
  std::vector<int> cell_piece;      //!< #cells: representative (largest) piece
  std::vector<std::vector<int>> loops;    //!< #cells: the remaining segments around it, in order
  std::vector<uint8_t> keep;        //!< #points: survives as an output vertex
  std::vector<std::vector<int>> corners;  //!< #cells: positions in loops[c] whose start point is kept

  // Output (build_output_mesh).
  std::vector<int> vid;             //!< #points: output vertex, −1 where dropped
  std::vector<int> point_of_vid;    //!< #V of the output: its point
};

inline Vec2i rot(int k, const Vec2i& v) { return lattice_rotation(k) * v; }

inline Vec3 barycentric(const std::array<Vec2, 3>& P, const Vec2& x) {
  const Vec2 e1 = P[1] - P[0], e2 = P[2] - P[0], d = x - P[0];
  const double det = e1[0] * e2[1] - e1[1] * e2[0];
  const double b1 = (d[0] * e2[1] - d[1] * e2[0]) / det;
  const double b2 = (e1[0] * d[1] - e1[1] * d[0]) / det;
  return Vec3(1 - b1 - b2, b1, b2);
}

inline Vec3 lift(const TriMesh& m, int f, const Vec3& b) {
  return b[0] * m.V[m.F[f][0]] + b[1] * m.V[m.F[f][1]] + b[2] * m.V[m.F[f][2]];
}

//! An ordered pair of ids as one hash key.
inline uint64_t pair_key(int p, int q) { return (uint64_t(uint32_t(p)) << 32) | uint32_t(q); }

//! The next side of segment s's piece.
inline int seg_next(const Overlay& ov, int s) {
  const Piece& pc = ov.pieces[ov.seg_piece[s]];
  return s + 1 == pc.end ? pc.begin : s + 1;
}

inline double segment_length(const Overlay& ov, int s) {
  return (ov.points[ov.seg_to[s]].pos - ov.points[ov.seg_point[s]].pos).norm();
}

inline int cell_of_segment(Overlay& ov, int s) { return ov.cell_of_root[ov.uf.find(ov.seg_piece[s])]; }

//! Segment s lies on a feature edge of the input.
inline bool on_feature(const Overlay& ov, const TriTopology& t, int s) {
  if (ov.feature_edge.empty() || ov.seg_support[s] >= 3) return false;
  return ov.feature_edge[t.edge_of[3 * ov.pieces[ov.seg_piece[s]].face + ov.seg_support[s]]] != 0;
}

//! Segment s lies on the input boundary.
inline bool on_input_boundary(const Overlay& ov, const TriTopology& t, int s) {
  if (ov.seg_support[s] == kFillBoundarySupport) return true;
  return ov.seg_support[s] < 3 && t.opposite[3 * ov.pieces[ov.seg_piece[s]].face + ov.seg_support[s]] < 0;
}

//! `remain` for the current union.
void update_remaining(Overlay& ov);

// ---- The phases, in the order extract_core runs them (pieces.cpp, stitch.cpp, output.cpp).

//! Pieces: every (triangle ∩ cell) with interior, with symbolic points, by the overlay `opt`
//! chooses; `unusable` triangles produce none. Counts pieces and exact fallbacks in `report`.
void overlay_pieces(const TriMesh& m, const TriTopology& t, const ParamResult& param,
                    const ExtractOptions& opt, const std::vector<uint8_t>& unusable,
                    const CancelToken* cancel, Overlay& ov, ExtractReport& report,
                    const std::function<void(double)>& done_fraction = {});
//! One fill piece per connected region of unusable triangles, bounded by the reversed sides of
//! the pieces around it and by the region's input-boundary edges.
void add_fill_faces(const TriMesh& m, const TriTopology& t, const ParamResult& param,
                    const std::vector<uint8_t>& unusable, Overlay& ov, ExtractReport& report);
//! Cells whose outermost corner a feature curve (`feature_tips`) or the boundary (`boundary_tips`)
//! cuts off as a small triangle: the corner goes onto the curve and the triangle away (tips.cpp).
void collapse_tips(HexMesh& out, bool feature_tips, bool boundary_tips);

//! Marks the points on feature curves (OverlayPoint::feature).
void mark_feature_points(Overlay& ov);
//! Stitching: indexes segments by start point, finds their reverses, and unites the pieces of
//! one lattice cell across triangle edges (and cuts), never across a feature edge.
void stitch_pieces(const TriTopology& t, const ParamResult& param, Overlay& ov);
//! A fill piece touching fewer than three cells joins the one it shares the longest border with.
void absorb_fill_regions(Overlay& ov, ExtractReport& report);
//! Slivers: boundary cells under opt.sliver_fraction of a full cell join a neighbour.
void merge_slivers(const TriTopology& t, const ExtractOptions& opt, Overlay& ov, ExtractReport& report);
//! Cells: compact ids, one boundary loop each, and the points that survive; cells left with
//! fewer than three corners join a neighbour and the cells are rebuilt.
void build_cells(const TriMesh& m, const TriTopology& t, const ExtractOptions& opt, Overlay& ov,
                 ExtractReport& report);
//! Output: one polygon per cell over its kept points, in cell order.
void build_output_mesh(Overlay& ov, HexMesh& out);
//! Per face: cell, source triangle, curvature class, boundary and singular flags, and counts.
void set_face_info(const TriMesh& m, const TriTopology& t, const CurvatureResult& curvature,
                   const ParamResult& param, Overlay& ov, HexMesh& out);
//! Vertex info: home face, barycentric and lattice coordinates, flags.
void set_vertex_info(const Overlay& ov, HexMesh& out);
//! Lines of motion: each hex vertex's output neighbour along each of its three hex edges.
void find_lines_of_motion(const TriTopology& t, const ParamResult& param, const Overlay& ov, HexMesh& out);
//! Alternative positions along the lines of motion (paper §6 "Reshaping", Fig. 3).
void compute_alternatives(const TriMesh& m, const TriTopology& t, const ParamResult& param,
                          const Overlay& ov, HexMesh& out);
//! Face, vertex and Euler counts of the output.
void count_output(HexMesh& out);

}  // namespace dupin::extract_detail
