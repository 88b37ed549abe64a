// The soft local/global planarization solver (ShapeUp-style, constant matrix): stage 8's warm
// start for guided projection, and the whole stage with solver = local_global.
#pragma once
#include <functional>

#include "planarize/closest.h"
#include "planarize/planarize.h"

namespace dupin::planarize_detail {

//! At most `max_iterations` global steps with `opt`'s weights and targets; fills the report's
//! local/global fields (iterations, strict phase, energies, histories, distance limit).
//! `done_fraction` (may be empty) hears iterations / max_iterations after each global step.
//! `surface_hints` (may be null): the vertices' closest-point hints, used when there is one per
//! vertex and left at the result's closest points. `final_measures` false (a warm start): the
//! result's largest surface distance and per-face planarity, which the caller measures again
//! after its own steps, are left out.
PlanarizeResult planarize_local_global(const PolyMesh& mesh, const SurfaceProjector& projector,
                                       const PlanarizeOptions& opt, int max_iterations,
                                       const CancelToken* cancel,
                                       const std::function<void(double)>& done_fraction = {},
                                       std::vector<ClosestHint>* surface_hints = nullptr,
                                       bool final_measures = true);

}  // namespace dupin::planarize_detail
