// Stages 2–3: anisotropy metric II+ (paper §5.1, §6), guiding direction and alignment weights
// (§6 "Choosing the guiding direction", "Alignment"), and the abstract curvature shape: every
// face's triangle in its metric frame (docs/method.md "Anisotropy metric", "Curvature shape").
#pragma once
#include <Eigen/Core>
#include <array>
#include <vector>

#include "curvature/curvature.h"

namespace dupin {

struct MetricOptions {
  double a = 5.0;               //!< a in f(x) = 1 + a·x/κ (paper: 0.1 isotropic … 50 strongly anisotropic)
  //! κ = this quantile of max(|k_min|, |k_max|) over the non-planar faces (a robust maximum:
  //! a few crease or noise faces do not flatten everyone's anisotropy); |k| beyond κ saturates,
  //! so f maps [0, κ] onto [1, 1 + a] as in the paper and never exceeds 1 + a.
  double kappa_quantile = 0.98;
  double lambda = 0.1;          //!< λ: alignment weight; parabolic 4λ, hyperbolic 2λ, elliptic λ
  double hard_weight = 1e4;     //!< weight standing in for a hard constraint in highly curved faces
  //! Near umbilics principal directions are noise: an elliptic face with anisotropy
  //! α = (max|k| − min|k|) / (max|k| + min|k|) below this (u) is never hard and gets weight
  //! λ·clamp(2α/u − 1, 0, 1): none below u/2, full at u (beyond the paper, which aligns every
  //! elliptic face; 0 = the paper's rule).
  double umbilic_anisotropy = 0.2;
};

//! Valid values of MetricOptions (core/option_range.h), by request-parameter name.
inline constexpr OptionRange<MetricOptions> kMetricOptionRanges[] = {
    {"a", &MetricOptions::a, Range::closed(0.01, 100)},
    {"kappa_quantile", &MetricOptions::kappa_quantile, Range::closed(0, 1), OptionUse::Internal},
    {"lambda", &MetricOptions::lambda, Range::closed(0, 100)},
    {"hard_weight", &MetricOptions::hard_weight, Range::above(0), OptionUse::Internal},
    {"umbilic_anisotropy", &MetricOptions::umbilic_anisotropy, Range::closed(0, 1)},
};
template <>
constexpr std::span<const OptionRange<MetricOptions>> option_ranges<MetricOptions>() {
  return kMetricOptionRanges;
}
//! Throws InvalidInput for an option outside its range.
inline void check_options(const MetricOptions& opt, const OptionScope& scope = {"metric"}) {
  check_ranges(opt, scope);
}

//! Per-face orthonormal frame: e1, e2 span the face plane, n = e1 × e2 the face normal.
struct FaceFrame {
  Vec3 e1, e2, n;
};

//! Frame of face f: e1 = unit first edge F[f][0] → F[f][1], n the unit face normal, e2 = n × e1.
//! Degenerate faces get some orthonormal frame (never NaN).
FaceFrame face_frame(const TriMesh& m, int f);

struct MetricResult {
  std::vector<FaceFrame> frame;        //!< #F; e1 along the face's first edge
  //! #F II+ in (e1, e2) coordinates, SPD, eigenvalues in [1, 1 + a]. Non-planar faces:
  //! U diag(f(|k_min|), f(|k_max|)) Uᵀ. Planar faces: exp of the harmonic interpolation (dual
  //! graph, uniform weights) of the neighbours' log-tensors, taken as ambient 3×3 tensors so
  //! that no frame transport is needed, projected back to the face plane; identity where a
  //! planar region touches no non-planar face (e.g. an all-planar mesh).
  std::vector<Eigen::Matrix2d> tensor;
  std::vector<Eigen::Matrix2d> sqrt_tensor;  //!< #F II+^{1/2}
  double kappa = 0;                    //!< κ used in f
  bool guide_is_dmax = true;           //!< the parabolic vote: G_u follows d_max (else d_min)
  double vote_dmax = 0, vote_dmin = 0; //!< Σ|H| of parabolic faces whose curved direction is d_max / d_min
  //! #F G_u on the surface (unit, tangent; sign arbitrary): d_max or d_min by the vote; on planar
  //! faces the harmonically interpolated line field d dᵀ of the neighbours (weight 0 there).
  std::vector<Vec3> guide;
  std::vector<Vec2> guide_q;           //!< #F G_u pulled back to the q-frame: normalise(II+^{1/2} d)
  std::vector<double> alignment_weight;//!< #F λ_f (4λ/2λ/λ by class, 0 planar, hard_weight if highly
                                       //!< curved; elliptic near-umbilic faces scaled, see options)
  std::vector<uint8_t> hard;           //!< #F 1 where alignment is a hard constraint
};

//! Abstract curvature shape: each face's triangle mapped by II+^{1/2} into the plane.
struct CurvatureShape {
  std::vector<std::array<Vec2, 3>> q;      //!< #F corner positions q_i = II+^{1/2} p_i (p_i in the face frame)
  std::vector<std::array<double, 3>> cot;  //!< #F cotangent of the q-angle at corner i
  std::vector<double> area;                //!< #F q-area (> 0)
  //! #3F per half-edge h (face f) with twin h' (face g): angle r such that a direction at angle φ
  //! in f's q-frame is the direction φ + r in g's q-frame (edge direction to edge direction).
  //! 0 on boundary half-edges. r[h'] = -r[h].
  std::vector<double> connection;
  std::vector<double> angle_defect;        //!< #V 2π − Σ q-angles (π − Σ at boundary vertices)
};

//! `feature_edge` (#E, may be null): crease edges, across which planar faces take no metric
//! or direction from their neighbours.
MetricResult compute_metric(const TriMesh& m, const TriTopology& t, const CurvatureResult& c,
                            const MetricOptions& opt = {}, const std::vector<uint8_t>* feature_edge = nullptr);

CurvatureShape compute_curvature_shape(const TriMesh& m, const TriTopology& t,
                                       const MetricResult& metric);

//! Optional embedded curvature shape for display, #V positions: a local/global (ARAP-style) fit
//! of 3D triangles to the q-triangles starting from the input (8 iterations, uniform edge
//! weights). Not used by later stages: they work on the abstract q-triangles.
std::vector<Vec3> embed_curvature_shape(const TriMesh& m, const TriTopology& t,
                                        const CurvatureShape& shape);

}  // namespace dupin
