// Stage 5: seamless hexagonal parametrization in lattice coordinates (Nieser et al. 2012,
// Bommes et al. 2009 MIQ), on the abstract curvature shape. Design notes "Hexagonal lattice".
//
// Lattice coordinates (a, b): plane point B·(a, b), B = [[1, ½], [0, √3/2]]·h. A 60° rotation
// is R = [[0, −1], [1, 1]]. Hex centers are integer points; hex vertices are (a+⅓, b+⅓) and
// (a+⅔, b+⅔) (+ integers).
#pragma once
#include <Eigen/Core>
#include <array>
#include <vector>

#include "field/field.h"

namespace dupin {

using Mat2i = Eigen::Matrix2i;
using Vec2i = Eigen::Vector2i;

//! R^k for k in ℤ (taken mod 6).
Mat2i lattice_rotation(int k);

struct ParamOptions {
  double hex_size = 0;      //!< hex diameter (vertex to vertex) where the surface is flat, in
                            //!< normalised units; 0 → use target_faces
  int target_faces = 0;     //!< wanted number of hexagons; used when hex_size = 0
  int max_rounding_steps = -1;  //!< cap on greedy rounding iterations (-1 = all integer unknowns)
  bool stiffening = true;   //!< re-solve with stiffened weights to remove flipped triangles
  int stiffening_iterations = 5;
};

struct ParamReport {
  double h = 0;                   //!< lattice spacing in q-units (center to center)
  int rounding_iterations = 0;
  int num_integer_unknowns = 0;
  int flipped_triangles = 0;      //!< negative Jacobian after rounding
  double max_distortion = 0, mean_distortion = 0;  //!< metric distortion of the map per face
  double seam_residual = 0;       //!< max over cut edges of |uv_g − (R^k uv_f + t)|; exactly 0
};

struct ParamResult {
  //! #F per corner lattice coordinates (a, b); values are dyadic rationals (exactly seamless).
  std::vector<std::array<Vec2, 3>> uv;
  //! #3F per half-edge h (face f) with twin h' (face g): for the two shared vertices
  //! uv_g = R^k · uv_f + t with k = rotation[h] ∈ [0,6), t = translation[h] ∈ ℤ².
  //! Identity (0, (0,0)) on uncut interior edges and on boundary half-edges.
  std::vector<int> rotation;
  std::vector<Vec2i> translation;
  std::vector<uint8_t> is_cut;        //!< #E 1 on cut-graph edges
  std::vector<Singularity> singularities;  //!< each lands on an integer lattice point
  ParamReport report;
};

ParamResult compute_seamless_param(const TriMesh& m, const TriTopology& t,
                                   const MetricResult& metric, const CurvatureShape& shape,
                                   const FieldResult& field, const ParamOptions& opt = {},
                                   const CancelToken* cancel = nullptr);

}  // namespace dupin
