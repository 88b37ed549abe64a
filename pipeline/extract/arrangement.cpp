// Stage 6: one triangle's (a, b) image overlaid with the hexagonal tiling as a CGAL
// Arrangement_2 over an exact kernel (paper §6 "Hex-Mesh Generation"). The only translation
// unit that instantiates the arrangement (heavy templates).
//
// Inserted curves: the three triangle edges and every hex edge (between lattice-triangle
// centroids, exact thirds) that meets the closed triangle. The bounded faces inside the triangle
// are exactly the (triangle ∩ cell) pieces; each is identified, and its vertices and sides are
// classified, by exact predicates only.
#include "extract/overlay.h"

#include <CGAL/Arr_curve_data_traits_2.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/centroid.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/errors.h"

namespace dupin::extract_detail {
namespace {

// Which input lines an arrangement edge lies on: a triangle edge (0..2) and/or a hex edge (index
// into the inserted list). Only a hex edge along a triangle edge carries both.
struct Lines {
  int tri = -1, hex = -1;
};
struct MergeLines {
  Lines operator()(const Lines& a, const Lines& b) const { return {std::max(a.tri, b.tri), std::max(a.hex, b.hex)}; }
};

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using FT = Kernel::FT;
using Point = Kernel::Point_2;
using Segment = Kernel::Segment_2;
// Segment traits that answer "where do two segments sharing an endpoint meet" with the stored
// endpoint (when they are not collinear) instead of intersecting their lines: the sweep then
// compares exact input points, which the filter decides, instead of freshly built lazy copies,
// each of which would need an exact rational evaluation to be found equal.
struct SegmentTraits : CGAL::Arr_segment_traits_2<Kernel> {
  using Base = CGAL::Arr_segment_traits_2<Kernel>;
  class Intersect_2 {
   public:
    explicit Intersect_2(const SegmentTraits& traits) : traits_(traits) {}
    template <class OutputIterator>
    OutputIterator operator()(const X_monotone_curve_2& a, const X_monotone_curve_2& b, OutputIterator oi) const {
      using Result = boost::variant<std::pair<Point_2, Multiplicity>, X_monotone_curve_2>;
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) {
          const Point_2& p = i ? a.right() : a.left();
          if (CGAL::compare_xy(p, j ? b.right() : b.left()) != CGAL::EQUAL) continue;
          if (CGAL::orientation(p, i ? a.left() : a.right(), j ? b.left() : b.right()) == CGAL::COLLINEAR)
            return traits_.Base::intersect_2_object()(a, b, oi);
          *oi++ = Result(std::make_pair(p, Multiplicity(1)));
          return oi;
        }
      return traits_.Base::intersect_2_object()(a, b, oi);
    }

   private:
    const SegmentTraits& traits_;
  };
  Intersect_2 intersect_2_object() const { return Intersect_2(*this); }
};
using Traits = CGAL::Arr_curve_data_traits_2<SegmentTraits, Lines, MergeLines>;
using Arrangement = CGAL::Arrangement_2<Traits>;

// A hex edge: bisector l ∈ {0, 1, 5} of cell c, from hex vertex A to B (3× coordinates), CCW
// around c, so c lies to its left and c + d_l to its right.
struct HexEdge {
  Eigen::Vector2i c;
  int l;
  std::array<int64_t, 2> A, B;
};

// The arrangement is built in 3× coordinates, where hex vertices are integers; 3·x is exact in
// double for the parametrization's dyadic output, and an exact lazy product otherwise.
FT times3(double x) {
  const double y = 3 * x;
  return std::fma(3.0, x, -y) == 0 ? FT(y) : FT(x) * 3;
}

[[noreturn]] void inconsistent(const std::string& what) {
  throw SolverError("extract: arrangement overlay is inconsistent (" + what + ")");
}

}  // namespace

void arrangement_overlay(const std::array<Vec2, 3>& P, const std::vector<Eigen::Vector2i>& cells,
                         std::vector<OverlayFace>& faces, const CancelToken* cancel) {
  faces.clear();
  std::array<Point, 3> T;
  for (int i = 0; i < 3; ++i) T[i] = Point(times3(P[i][0]), times3(P[i][1]));
  const Kernel::Triangle_2 triangle(T[0], T[1], T[2]);

  std::vector<Traits::Curve_2> curves;
  for (int i = 0; i < 3; ++i) curves.emplace_back(Segment(T[i], T[(i + 1) % 3]), Lines{i, -1});
  // Each hex edge once, owned by the cell from which it is bisector 0, 1 or 5; inserted when it
  // meets the closed triangle.
  std::vector<std::pair<Eigen::Vector2i, int>> seen;
  std::vector<HexEdge> hexes;
  for (const auto& c0 : cells) {
    check_cancel(cancel, "extract");
    for (int l0 = 0; l0 < 6; ++l0) {
      Eigen::Vector2i c = c0;
      int l = l0;
      if (l >= 2 && l <= 4) c += Eigen::Vector2i(kD[l][0], kD[l][1]), l = (l + 3) % 6;
      if (std::find(seen.begin(), seen.end(), std::pair{c, l}) != seen.end()) continue;
      seen.push_back({c, l});
      const int lp = (l + 5) % 6, ln = (l + 1) % 6;
      HexEdge h{c, l, {3 * int64_t(c[0]) + kD[lp][0] + kD[l][0], 3 * int64_t(c[1]) + kD[lp][1] + kD[l][1]},
                {3 * int64_t(c[0]) + kD[l][0] + kD[ln][0], 3 * int64_t(c[1]) + kD[l][1] + kD[ln][1]}};
      const Segment s(Point(double(h.A[0]), double(h.A[1])), Point(double(h.B[0]), double(h.B[1])));
      if (!CGAL::do_intersect(s, triangle)) continue;
      curves.emplace_back(s, Lines{-1, static_cast<int>(hexes.size())});
      hexes.push_back(h);
    }
  }

  // The cell containing a point strictly inside it (3ℓ_l > 0 for all six bisectors).
  auto cell_containing = [&](const Point& g) {
    check_cancel(cancel, "extract");
    for (const auto& c : cells) {
      bool in = true;
      for (int l = 0; l < 6 && in; ++l)
        in = CGAL::is_positive(FT(3 + 3 * (int64_t(kW[l][0]) * c[0] + int64_t(kW[l][1]) * c[1])) -
                               kW[l][0] * g.x() - kW[l][1] * g.y());
      if (in) return c;
    }
    inconsistent("the triangle lies in no candidate cell");
  };
  if (hexes.empty()) {
    // No hex edge meets the triangle: the arrangement is the triangle, inside one cell.
    OverlayFace face;
    face.cell = cell_containing(CGAL::centroid(T[0], T[1], T[2]));
    face.vertex = {PVert{0, 0, 0}, PVert{0, 1, 0}, PVert{0, 2, 0}};
    face.support = {0, 1, 2};
    faces.push_back(std::move(face));
    return;
  }

  // Bisector index of hex edge k as seen from cell c (−1 if c is on neither side).
  auto bisector_of = [&](int k, const Eigen::Vector2i& c) {
    const HexEdge& h = hexes[k];
    if (c == h.c) return h.l;
    if (c == h.c + Eigen::Vector2i(kD[h.l][0], kD[h.l][1])) return (h.l + 3) % 6;
    return -1;
  };
  auto left_to_right = [](const std::array<int64_t, 2>& a, const std::array<int64_t, 2>& b) { return a < b; };

  Arrangement arr;
  CGAL::insert(arr, curves.begin(), curves.end());
  const std::array<bool, 3> tri_left_to_right{CGAL::compare_xy(T[0], T[1]) == CGAL::SMALLER,
                                              CGAL::compare_xy(T[1], T[2]) == CGAL::SMALLER,
                                              CGAL::compare_xy(T[2], T[0]) == CGAL::SMALLER};

  std::vector<Arrangement::Halfedge_const_handle> sides;
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) {
    check_cancel(cancel, "extract");
    if (f->is_unbounded()) continue;
    sides.clear();
    auto he = f->outer_ccb();
    const auto first = he;
    do sides.push_back(he);
    while (++he != first);
    const int n = static_cast<int>(sides.size());
    // Inside the triangle iff the face lies left of a triangle edge run in the triangle's (CCW)
    // direction; a face with hex sides only is a whole cell, inside iff its corners are.
    int inside = -1;
    for (const auto& s : sides) {
      const Lines& L = s->curve().data();
      if (L.tri < 0) continue;
      const bool ltr = s->direction() == CGAL::ARR_LEFT_TO_RIGHT;
      inside = ltr == tri_left_to_right[L.tri];
      break;
    }
    if (inside < 0) {
      inside = 1;
      for (const auto& s : sides)
        for (int i = 0; i < 3; ++i)
          if (CGAL::orientation(T[i], T[(i + 1) % 3], s->source()->point()) == CGAL::RIGHT_TURN) inside = 0;
    }
    if (!inside) continue;

    OverlayFace face;
    bool found = false;
    for (const auto& s : sides) {
      const Lines& L = s->curve().data();
      if (L.hex < 0) continue;
      const HexEdge& h = hexes[L.hex];
      const bool along = (s->direction() == CGAL::ARR_LEFT_TO_RIGHT) == left_to_right(h.A, h.B);
      face.cell = along ? h.c : Eigen::Vector2i(h.c + Eigen::Vector2i(kD[h.l][0], kD[h.l][1]));
      found = true;
      break;
    }
    if (!found) {
      // Only touched by hex edges from outside: the triangle lies in one cell.
      face.cell = cell_containing(CGAL::centroid(T[0], T[1], T[2]));
    }

    face.vertex.resize(n);
    face.support.resize(n);
    for (int k = 0; k < n; ++k) {
      const auto v = sides[k]->source();
      int tri_bits = 0;
      int crossing = -1;  // a bisector of the face's cell crossing the triangle edge at v
      auto around = v->incident_halfedges();
      const auto around0 = around;
      do {
        const Lines& L = around->curve().data();
        if (L.tri >= 0) tri_bits |= 1 << L.tri;
        else if (L.hex >= 0 && crossing < 0) crossing = bisector_of(L.hex, face.cell);
      } while (++around != around0);
      PVert& pv = face.vertex[k];
      int corner = -1;
      for (int i = 0; i < 3; ++i)
        if ((tri_bits >> i & 1) && (tri_bits >> ((i + 2) % 3) & 1)) corner = i;
      if (corner >= 0) {
        pv = PVert{0, int8_t(corner), 0};
      } else if (tri_bits) {
        if (crossing < 0) inconsistent("an edge point crosses no bisector");
        pv = PVert{1, int8_t(tri_bits == 1 ? 0 : tri_bits == 2 ? 1 : 2), int8_t(crossing)};
      } else {
        // Interior vertices are hex vertices, integers here.
        const Point& p = v->point();
        const int64_t H0 = std::llround(CGAL::to_double(p.x())), H1 = std::llround(CGAL::to_double(p.y()));
        if (!(Point(double(H0), double(H1)) == p)) inconsistent("an interior vertex is not a hex vertex");
        pv = PVert{2, 0, 0, H0, H1};
      }
      const Lines& L = sides[k]->curve().data();
      const int support = L.tri >= 0 ? L.tri : L.hex >= 0 ? bisector_of(L.hex, face.cell) : -1;
      if (support < 0) inconsistent("a face side lies on no line of its cell");
      face.support[k] = int8_t(L.tri >= 0 ? support : 3 + support);
    }
    faces.push_back(std::move(face));
  }
}

}  // namespace dupin::extract_detail
