// What a parsed remesh request asks of the pipeline, measured on the raw mesh before it runs, so
// the server can size the request's memory. HTTP-agnostic.
#pragma once
#include "request.h"

namespace dupin::api {

struct RequestSize {
  double triangles = 0;  //!< after fan triangulation (faces with fewer than 3 corners skipped)
  //! Faces the dupin method would output: planar area over one hexagon of hex_size (the
  //! parametrization's own check uses the metric's area), else target_faces, else 0.4 × triangles;
  //! at most options.max_output_faces; times the layout alternatives asked for (each is a run, and
  //! the answer holds them all).
  double output_faces = 0;
};

//! Fan triangles with an out-of-range corner and non-finite areas count as no area.
RequestSize estimate_request_size(const RemeshRequest& r);

}  // namespace dupin::api
