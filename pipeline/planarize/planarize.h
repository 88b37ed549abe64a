// Stage 8: fast planarization (design notes "Planarization"): local/global solver with a constant
// system matrix factorised once (ShapeUp, Bouaziz 2012), closeness to the input surface via a
// CGAL AABB tree, fairness, boundary vertices kept on the input boundary. Also Liu 2006's
// quad-run planarity variant.
#pragma once
#include <vector>

#include "core/cancel.h"
#include "core/mesh.h"

namespace dupin {

enum class PlanarizeMethod : uint8_t { Plane = 0, QuadRuns = 1 };

struct PlanarizeOptions {
  PlanarizeMethod method = PlanarizeMethod::Plane;  //!< per-face best-fit plane (default) or Liu 2006 4-runs
  double target_planarity = 1.0;  //!< stop when every face's paper planarity (%) is below this
  int max_iterations = 200;       //!< hard cap on local/global iterations
  double stagnation = 1e-4;       //!< stop when the max planarity improves by less than this fraction
  double w_planarity = 1.0;       //!< weight of the planarity projection
  double w_closeness = 0.1;       //!< weight of attraction to the closest point on the input surface
  double w_fairness = 0.01;       //!< weight of the Laplacian fairness term
  double w_boundary = 1.0;        //!< weight keeping boundary vertices on the input boundary polyline
  std::vector<int> fixed_vertices;  //!< vertices that must not move
};

struct PlanarizeReport {
  int iterations = 0;
  double energy = 0;
  double max_planarity_before = 0, max_planarity_after = 0;    //!< paper planarity, percent
  double mean_planarity_before = 0, mean_planarity_after = 0;
  bool reached_target = false;
};

struct PlanarizeResult {
  PolyMesh mesh;
  std::vector<double> planarity_before, planarity_after;  //!< #F paper planarity, percent
  PlanarizeReport report;
};

//! `reference` is the (normalised) input surface; boundary vertices of `mesh` (on edges used by
//! one face) are kept on reference's boundary.
PlanarizeResult planarize(const PolyMesh& mesh, const TriMesh& reference,
                          const PlanarizeOptions& opt = {}, const CancelToken* cancel = nullptr);

}  // namespace dupin
