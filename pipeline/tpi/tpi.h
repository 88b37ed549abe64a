// Baseline: tangent-plane intersection (Troche 2008; Zimmer 2013 without the variational part).
// The dual of the triangle mesh; each dual face lies on its vertex's tangent plane, each dual
// vertex is the regularised least-squares intersection of its triangle's three planes.
#pragma once
#include <vector>

#include "core/mesh.h"

namespace dupin {

struct TpiOptions {
  double regularization = 1e-3;     //!< pull toward the triangle centroid (× mean edge length²)
  double degenerate_condition = 1e-6;  //!< smallest/largest eigenvalue of the 3-plane system below
                                       //!< this marks a near-parallel (degenerate) dual vertex
};

struct TpiResult {
  PolyMesh mesh;                   //!< one face per interior input vertex, one vertex per triangle
  std::vector<int> face_vertex;    //!< #F input vertex each dual face belongs to
  std::vector<int> degenerate;     //!< input triangles whose planes were near-parallel
};

TpiResult compute_tpi(const TriMesh& m, const TriTopology& t, const TpiOptions& opt = {});

}  // namespace dupin
