// Stage 6 internals: the hex tiling in lattice coordinates and the overlay of one triangle's
// (a, b) image with it (paper §6 "Hex-Mesh Generation"; the CGAL Arrangement_2 of both).
// Shared by the clipper (clip.h), the pieces phase (pieces.cpp) and arrangement.cpp (the one
// heavy CGAL translation unit).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "core/cancel.h"
#include "core/mesh.h"

namespace dupin::extract_detail {

// Cell neighbour directions in CCW order and the integer normals w = 2·M·d of their bisectors,
// M = [[1, ½], [½, 1]] the lattice metric. Cell c is {p : ℓ_l(p) = 1 + w_l·c − w_l·p ≥ 0, l < 6}.
// Bisector l is the hex edge between c and c + d_l; its ends are the hex vertices
// (3c + d_{l−1} + d_l)/3 and (3c + d_l + d_{l+1})/3.
inline constexpr int kD[6][2] = {{1, 0}, {0, 1}, {-1, 1}, {-1, 0}, {0, -1}, {1, -1}};
inline constexpr int kW[6][2] = {{2, 1}, {1, 2}, {-1, 1}, {-2, -1}, {-1, -2}, {1, -1}};

//! A vertex of one overlay face (triangle ∩ cell), symbolically.
struct PVert {
  uint8_t kind;  //!< 0 corner i, 1 crossing of triangle edge i with bisector l, 2 hex vertex H/3
  int8_t i = 0, l = 0;
  int64_t H0 = 0, H1 = 0;
};

//! One bounded face of the overlay inside the triangle: CCW vertices, and per side k (from
//! vertex k to k+1) the line it lies on: 0..2 triangle edge i (from corner i), 3 + l bisector l.
struct OverlayFace {
  Eigen::Vector2i cell{0, 0};
  std::vector<PVert> vertex;
  std::vector<int8_t> support;
};

//! The faces of the CGAL Arrangement_2 (exact rational kernel) of triangle P's edges and the
//! hex edges of `cells` that meet it, each tagged with the cell it lies in. P must be CCW.
//! Every decision (incidence, order, which cell, which line) is exact. Checks `cancel` per cell
//! and per face (a small hex size puts many cells in one triangle).
void arrangement_overlay(const std::array<Vec2, 3>& P, const std::vector<Eigen::Vector2i>& cells,
                         std::vector<OverlayFace>& faces, const CancelToken* cancel = nullptr);

}  // namespace dupin::extract_detail
