// Stage 1: discrete shape operator (Cohen-Steiner & Morvan 2003 normal cycle), principal
// curvatures and directions per vertex and face, curvature classes (paper §6, Nieser 2012 ch. 4).
#pragma once
#include <cstdint>
#include <vector>

#include "core/cancel.h"
#include "core/mesh.h"

namespace dupin {

enum class CurvatureClass : uint8_t { Planar = 0, Elliptic = 1, Parabolic = 2, Hyperbolic = 3 };
const char* to_string(CurvatureClass c);

struct CurvatureOptions {
  double radius = 3.0;      //!< neighbourhood radius of the normal-cycle estimator, in mean edge lengths
  double delta_min = 0.2;   //!< δ_min: bottom fraction of faces by ρ = sqrt(k_min²+k_max²) → planar
  double delta_max = 0.1;   //!< δ_max: top fraction of faces by ρ → highly curved (hard alignment)
  double tau = 0.2;         //!< τ: parabolic when min(|k1|,|k2|) < τ·max(|k1|,|k2|)
};

struct CurvatureResult {
  // Per vertex (#V): 3×3 symmetric shape operator restricted to the tangent plane.
  std::vector<Eigen::Matrix3d> vertex_shape_operator;
  std::vector<Vec3> vertex_normal;          //!< #V unit normals
  // Per face (#F), k_min ≤ k_max, directions unit and tangent to the face, d_min ⟂ d_max.
  std::vector<double> k_min, k_max;
  std::vector<Vec3> d_min, d_max;
  std::vector<CurvatureClass> face_class;   //!< #F
  std::vector<uint8_t> highly_curved;       //!< #F 1 if in the top δ_max by ρ
  double rho_planar_threshold = 0;          //!< ρ below which a face is planar
  double rho_curved_threshold = 0;          //!< ρ above which a face is highly curved
};

//! Curvature of a manifold, normalised (unit bbox diagonal) triangle mesh.
CurvatureResult compute_curvature(const TriMesh& m, const TriTopology& t,
                                  const CurvatureOptions& opt = {},
                                  const CancelToken* cancel = nullptr);

}  // namespace dupin
