// Baseline: tangent-plane intersection (Troche 2008; Zimmer 2013 without the variational part).
// The dual of the triangle mesh; each dual face lies on its vertex's tangent plane, each dual
// vertex is the intersection of its triangle's three planes (regularised where near-parallel).
#pragma once
#include <vector>

#include "core/mesh.h"
#include "core/option_range.h"

namespace dupin {

struct TpiOptions {
  //! μ in min_x Σ_i (n_i·x − n_i·p_i)² + μ·|x − c|² (c the triangle centroid), used only for
  //! degenerate triangles. Both terms are squared lengths, so μ is dimensionless (scale-free).
  double regularization = 1e-3;
  double degenerate_condition = 1e-6;  //!< smallest/largest eigenvalue of Σ n_i n_iᵀ below
                                       //!< this marks a near-parallel (degenerate) dual vertex
};

//! Valid values of TpiOptions (core/option_range.h), all set by code.
inline constexpr OptionRange<TpiOptions> kTpiOptionRanges[] = {
    {"regularization", &TpiOptions::regularization, Range::above(0), OptionUse::Internal},
    {"degenerate_condition", &TpiOptions::degenerate_condition, Range::at_least(0), OptionUse::Internal},
};
template <>
constexpr std::span<const OptionRange<TpiOptions>> option_ranges<TpiOptions>() {
  return kTpiOptionRanges;
}
//! Throws InvalidInput for an option outside its range.
inline void check_options(const TpiOptions& opt, const OptionScope& scope = {"tpi"}) {
  check_ranges(opt, scope);
}

//! Tangent plane of vertex v: through V[v], normal = area-weighted mean of the incident face
//! normals. Dual vertex of a well-conditioned triangle: the exact intersection of its three
//! planes, so every dual face whose triangles are all well-conditioned is planar to rounding.
//! Degenerate triangles get the regularised least-squares point (pulled toward the centroid in
//! the weak directions) and are listed in `degenerate`; their faces are no longer exactly planar.
struct TpiResult {
  PolyMesh mesh;                   //!< one face per interior input vertex, CCW seen from outside;
                                   //!< one vertex per input triangle that some face uses
  std::vector<int> face_vertex;    //!< #F input vertex each dual face belongs to
  std::vector<int> vertex_triangle;  //!< #V input triangle each dual vertex belongs to
  std::vector<int> degenerate;     //!< input triangles whose planes were near-parallel (ascending)
  std::vector<Vec3> vertex_normals;  //!< #V(input) unit tangent-plane normals
  double max_offset = 0;  //!< max |dual vertex − its triangle's centroid| / mean edge length over
                          //!< used dual vertices: TPI's instability (≈ 0.08 on a sphere, several edge
                          //!< lengths near parabolic lines and on hyperbolic patches)
};

//! Throws TopologyError if the mesh has no interior vertex (the dual would be empty).
TpiResult compute_tpi(const TriMesh& m, const TriTopology& t, const TpiOptions& opt = {});

}  // namespace dupin
