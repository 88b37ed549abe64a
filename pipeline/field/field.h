// Stage 4: globally optimal 6-RoSy field on the abstract curvature shape (Knöppel et al. 2013),
// aligned to the guiding field (paper §5.2, §6 "Alignment").
#pragma once
#include <complex>
#include <vector>

#include "curvature/metric.h"

namespace dupin {

struct FieldOptions {
  bool hard_in_curved = true;  //!< highly curved faces are hard constraints (metric.hard)
};

struct Singularity {
  int vertex = -1;
  int index_sixths = 0;  //!< index in units of 1/6 (+1 → pentagon, −1 → heptagon)
};

struct FieldReport {
  double smoothness_energy = 0, alignment_energy = 0;
  int num_positive = 0, num_negative = 0;  //!< singularities with positive / negative index
  int index_sum_sixths = 0;                //!< Σ indices in sixths (= 6χ on closed meshes)
  // Angle between the field's closest branch and the field target, degrees, per class
  // (indexed by CurvatureClass).
  std::array<double, 4> mean_alignment_error_deg{}, max_alignment_error_deg{};
};

struct FieldResult {
  std::vector<std::complex<double>> power;  //!< #F z = u⁶ in the face's q-frame (unit modulus)
  //! #F representative direction u (angle in the q-frame) of the 6 directions. The lattice a-axis
  //! (center-to-center) follows u; the field target is G_u rotated by 90°, so hex *edges*
  //! (30°, 90°, 150° in the lattice) run along G_u (design notes "Reshaping").
  std::vector<double> angle;
  std::vector<int> period_jump;             //!< #3F per half-edge: matching in ℤ₆ (0 at boundary)
  std::vector<Singularity> singularities;
  FieldReport report;
};

FieldResult compute_rosy_field(const TriMesh& m, const TriTopology& t, const MetricResult& metric,
                               const CurvatureShape& shape, const FieldOptions& opt = {},
                               const CancelToken* cancel = nullptr);

}  // namespace dupin
