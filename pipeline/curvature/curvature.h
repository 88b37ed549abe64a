// Stage 1: discrete shape operator (Cohen-Steiner & Morvan 2003 normal cycle), principal
// curvatures and directions per vertex and face, curvature classes (paper §6, Nieser 2012 ch. 4).
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/cancel.h"
#include "core/mesh.h"
#include "core/option_range.h"

namespace dupin {

enum class CurvatureClass : uint8_t { Planar = 0, Elliptic = 1, Parabolic = 2, Hyperbolic = 3 };
const char* to_string(CurvatureClass c);

//! Classification rule (paper §6 with guards for shapes of near-constant curvature): with ρ_ref
//! the `rho_ref_quantile` quantile of ρ (a robust maximum),
//!  - planar         ⇔ (ρ ≤ quantile_{δ_min}(ρ) and ρ < planar_relative · ρ_ref)
//!                     or ρ < planar_absolute,
//!  - highly curved  ⇔ ρ ≥ quantile_{1−δ_max}(ρ) and ρ > curved_relative · median(ρ), not planar.
//! The relative guards keep a sphere, cylinder or torus (ρ nearly constant) free of spurious
//! planar / highly-curved faces that the pure quantile rule would create; on shapes whose
//! curvature really varies they are inactive and the paper's quantile rule decides. The
//! absolute floor makes a flat mesh (ρ ~ 1e-5 of numerical noise) planar everywhere instead of
//! 80 % noise-classified faces with random directions and a noise-driven κ.
struct CurvatureOptions {
  double radius = 3.0;      //!< neighbourhood radius of the normal-cycle estimator, in mean edge lengths
  double delta_min = 0.2;   //!< δ_min: bottom fraction of faces by ρ = sqrt(k_min²+k_max²) → planar
  double delta_max = 0.1;   //!< δ_max: top fraction of faces by ρ → highly curved (hard alignment)
  double tau = 0.2;         //!< τ: parabolic when min(|k1|,|k2|) < τ·max(|k1|,|k2|)
  double rho_ref_quantile = 0.98;  //!< quantile of ρ used as robust maximum ρ_ref
  double planar_relative = 0.2;    //!< planar only if also ρ < this · ρ_ref
  double curved_relative = 1.5;    //!< highly curved only if also ρ > this · median ρ
  double planar_absolute = 0.01;   //!< planar whenever ρ < this (normalised units: 1/bbox diagonal,
                                   //!< i.e. curvature radius > 100 bbox diagonals)
};

//! Valid values of CurvatureOptions (core/option_range.h), by request-parameter name.
inline constexpr OptionRange<CurvatureOptions> kCurvatureOptionRanges[] = {
    {"curvature_radius", &CurvatureOptions::radius, Range::closed(0.5, 20)},
    {"delta_min", &CurvatureOptions::delta_min, Range::half_open(0, 0.9)},
    {"delta_max", &CurvatureOptions::delta_max, Range::half_open(0, 0.9)},
    {"tau", &CurvatureOptions::tau, Range::closed(0, 1)},
    {"rho_ref_quantile", &CurvatureOptions::rho_ref_quantile, Range::closed(0, 1), OptionUse::Internal},
    {"planar_relative", &CurvatureOptions::planar_relative, Range::at_least(0), OptionUse::Internal},
    {"curved_relative", &CurvatureOptions::curved_relative, Range::at_least(0), OptionUse::Internal},
    {"planar_absolute", &CurvatureOptions::planar_absolute, Range::at_least(0), OptionUse::Internal},
};
template <>
constexpr std::span<const OptionRange<CurvatureOptions>> option_ranges<CurvatureOptions>() {
  return kCurvatureOptionRanges;
}
//! Throws InvalidInput for an option outside its range, or delta_min + delta_max >= 1 (no face
//! would be left to classify by its curvature).
void check_options(const CurvatureOptions& opt, const OptionScope& scope = {"curvature"});

struct CurvatureResult {
  //! #V 3×3 symmetric shape operator in ambient coordinates, zero along the vertex normal:
  //! eigenvalues k_min, k_max (and 0), eigenvectors the principal directions. Sign: positive
  //! where the surface bends away from the normal (sphere with outward normals: +1/r).
  std::vector<Eigen::Matrix3d> vertex_shape_operator;
  std::vector<Vec3> vertex_normal;          //!< #V unit, angle-weighted face normals
  // Per face (#F), k_min ≤ k_max, directions unit and tangent to the face, d_min ⟂ d_max.
  std::vector<double> k_min, k_max;
  std::vector<Vec3> d_min, d_max;
  std::vector<CurvatureClass> face_class;   //!< #F
  std::vector<uint8_t> highly_curved;       //!< #F 1 if highly curved (see CurvatureOptions); never planar
  std::vector<double> rho;                  //!< #F ρ = sqrt(k_min² + k_max²)
  double rho_planar_threshold = 0;          //!< planar ⇔ ρ ≤ this (−1: no planar faces)
  double rho_curved_threshold = 0;          //!< highly curved needs ρ ≥ this (and ρ > 0)
  double ball_radius = 0;                   //!< absolute radius of the estimator's ball (mesh units)
};

//! Curvature of a manifold, normalised (unit bbox diagonal) triangle mesh.
//!
//! Per vertex v, over the ball B of radius `radius` × mean edge length around v (vertices
//! gathered by BFS over edges while inside B, edges clipped to B exactly):
//!   T = Σ_e β(e) |e ∩ B| ū ūᵀ / Σ_e A_e |e ∩ B|/|e|,
//! β the signed dihedral angle (0 on boundary edges), A_e the edge's third of its faces' area,
//! ū the edge direction carried into v's tangent plane by the minimal rotation from the edge
//! normal to v's normal (projecting instead would drop the tilted edges' weight). The normal
//! cycle has the principal directions swapped; S = [n]× T [n]×ᵀ swaps them back. Faces average
//! their corners' S, restricted to the face plane. At open edges the ball is cut by the boundary
//! and normalised by the area it covers (boundary edges bring area, no curvature).
//! Edges marked in `feature_edge` (#E, features/features.h) are creases between two surfaces:
//! the mesh is cut open along them, so they are boundary edges to the sweep (area, no curvature),
//! no ball reaches across one and each side has its own vertex normals: each side keeps the
//! curvature of its own shape. A crease vertex's entry in the per-vertex outputs is its first
//! face's side.
//! Throws InvalidInput for radius ≤ 0 or zero mean edge length, Cancelled via `cancel`.
CurvatureResult compute_curvature(const TriMesh& m, const TriTopology& t,
                                  const CurvatureOptions& opt = {},
                                  const CancelToken* cancel = nullptr,
                                  const std::vector<uint8_t>* feature_edge = nullptr);

//! Display colour (RGB) per face for `dupin analyze`: planar grey, elliptic red, parabolic
//! green, hyperbolic blue; highly curved faces are drawn darker. #F.
std::vector<std::array<uint8_t, 3>> class_colors(const CurvatureResult& c);

//! Principal direction line segments for display: per face two segments through the centroid,
//! first d_max then d_min, each of total length `length` (mesh units; ≤ 0 means 0.4 × mean
//! edge length). 2·#F segments, face f's at 2f (d_max) and 2f+1 (d_min).
std::vector<std::pair<Vec3, Vec3>> direction_segments(const TriMesh& m, const CurvatureResult& c,
                                                      double length = 0);

}  // namespace dupin
