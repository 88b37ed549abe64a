// Stage 6 internals: one triangle's (a, b) image clipped against the six bisector half-planes
// of a lattice cell with exact signs (paper §6 "Hex-Mesh Generation"; ExtractOverlay::Clipping,
// Sutherland–Hodgman). The same faces as the arrangement overlay, without an arrangement.
//
// The bisectors have small integer coefficients, so every sign needed is of (i) an affine form
// at a corner (doubles), (ii) a 2×2 determinant of such forms at an edge crossing, (iii) an
// integer at a hex vertex. A floating-point filter with a proven error bound decides almost all
// of them inline; ties fall back to exact rationals in clip.cpp (the only place they are built).
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "extract/overlay.h"

namespace dupin::extract_detail {

//! The triangle being clipped: its corners and, for the current cell, the six bisector forms at
//! the corners with error bounds and lazily computed exact signs.
struct Clipper {
  static constexpr double kEps = std::numeric_limits<double>::epsilon();

  std::array<Vec2, 3> P;   //!< the triangle's corners in its chart (lattice units), CCW
  Eigen::Vector2i c{0, 0};  //!< current cell (integer hex center)
  int64_t K[6];            //!< ℓ_l(p) = K_l − w_l·p for bisector l of cell c
  double v[6][3], e[6][3];  //!< ℓ_l at corner i, and its rounding-error bound
  int8_t s[6][3];          //!< exact sign of ℓ_l at corner i; 2 = not yet known
  int* fallbacks = nullptr;  //!< counts the signs the filter could not decide
  uint8_t ready = 0;       //!< bit l: forms of bisector l evaluated at the corners

  void set_cell(const Eigen::Vector2i& cell) {
    c = cell;
    ready = 0;
  }
  // Evaluated on first use: most candidate cells are rejected by their first bisector.
  void prepare(int l) {
    if (ready >> l & 1) return;
    ready |= uint8_t(1u << l);
    K[l] = 1 + int64_t(kW[l][0]) * c[0] + int64_t(kW[l][1]) * c[1];
    for (int i = 0; i < 3; ++i) {
      const double t0 = kW[l][0] * P[i][0], t1 = kW[l][1] * P[i][1];  // exact (×1, ×2)
      v[l][i] = (double(K[l]) - t0) - t1;
      e[l][i] = 2 * kEps * (std::abs(double(K[l])) + std::abs(t0) + std::abs(t1));
      s[l][i] = 2;
    }
  }
  int corner_sign(int l, int i) {
    prepare(l);
    if (s[l][i] != 2) return s[l][i];
    const double r = v[l][i];
    if (std::abs(r) > e[l][i]) return s[l][i] = r > 0 ? 1 : -1;
    return s[l][i] = exact_corner_sign(l, i);
  }
  // Sign of bisector l at the crossing of triangle edge i (P_i → P_j) with bisector lp, where
  // ℓ_lp has strictly opposite signs at the two ends: sign(ℓ'0 ℓ1 − ℓ0 ℓ'1) · sign(ℓ'0).
  int crossing_sign(int i, int lp, int l) {
    const int j = (i + 1) % 3;
    if (l == lp) return 0;
    prepare(l);
    prepare(lp);
    const double a = v[lp][i], ea = e[lp][i], b = v[l][j], eb = e[l][j];
    const double cc = v[l][i], ec = e[l][i], d = v[lp][j], ed = e[lp][j];
    const double det = a * b - cc * d;
    const double bound = 2 * (std::abs(a) * eb + std::abs(b) * ea + ea * eb + std::abs(cc) * ed +
                              std::abs(d) * ec + ec * ed +
                              4 * kEps * (std::abs(a * b) + std::abs(cc * d)));
    const int sd = std::abs(det) > bound ? (det > 0 ? 1 : -1) : exact_crossing_determinant_sign(i, lp, l);
    return sd * corner_sign(lp, i);
  }
  int sign(const PVert& p, int l) {
    switch (p.kind) {
      case 0: return corner_sign(l, p.i);
      case 1: return crossing_sign(p.i, p.l, l);
      default: {
        prepare(l);
        const int64_t r = 3 * K[l] - kW[l][0] * p.H0 - kW[l][1] * p.H1;
        return (r > 0) - (r < 0);
      }
    }
  }
  //! 3× the intersection of bisectors la and lb of the current cell (always integral: det = ±3).
  void bisector_intersection(int la, int lb, int64_t& H0, int64_t& H1) const {
    const int64_t a0 = kW[la][0], a1 = kW[la][1], b0 = kW[lb][0], b1 = kW[lb][1];
    const int64_t det = a0 * b1 - a1 * b0;  // ±3
    const int64_t x = K[la] * b1 - K[lb] * a1, y = a0 * K[lb] - b0 * K[la];
    H0 = 3 * x / det;
    H1 = 3 * y / det;
  }
  //! Approximate local (a, b) of a polygon vertex (geometry only, never topology).
  Vec2 position(const PVert& p) const {
    switch (p.kind) {
      case 0: return P[p.i];
      case 1: {
        const int j = (p.i + 1) % 3;
        const double t = v[p.l][p.i] / (v[p.l][p.i] - v[p.l][j]);
        return (1 - t) * P[p.i] + t * P[j];
      }
      default: return Vec2(double(p.H0) / 3.0, double(p.H1) / 3.0);
    }
  }

  //! Clips the triangle against cell c into `poly` (CCW vertices) and `sup` (per side k, from
  //! vertex k to k + 1: 0..2 triangle edge i from corner i, 3 + l bisector l); `out` and `osup`
  //! are scratch. Returns false if the intersection has no interior.
  bool clip(std::vector<PVert>& poly, std::vector<int8_t>& sup, std::vector<PVert>& out,
            std::vector<int8_t>& osup);

 private:
  int8_t exact_corner_sign(int l, int i);
  int exact_crossing_determinant_sign(int i, int lp, int l);
  //! The vertex where side S of the polygon crosses bisector l.
  PVert cross(int8_t S, int l) const;
};

//! Orientation of a uv triangle, exactly: 1 CCW, −1 CW, 0 degenerate. Counts undecided
//! filter calls in `fallbacks`.
int exact_orientation(const std::array<Vec2, 3>& P, int* fallbacks);

}  // namespace dupin::extract_detail
