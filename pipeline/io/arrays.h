// Adapters between dupin's meshes and flat arrays, the shape a C API, numpy or a render buffer
// hands over: interleaved vertex coordinates, and faces as concatenated corner indices with
// offsets (compressed rows).
#pragma once
#include <span>
#include <vector>

#include "core/mesh.h"

namespace dupin {

//! A mesh as flat arrays.
struct MeshArrays {
  std::vector<double> xyz;    //!< 3·#V coordinates: x0 y0 z0 x1 y1 z1 …
  std::vector<int> corners;   //!< the faces' vertex indices, one face after another
  std::vector<int> offsets;   //!< #F + 1: face f is corners[offsets[f], offsets[f + 1]); offsets[0] = 0
};

//! Polygon mesh from flat arrays (layout as in MeshArrays; empty `offsets` with empty `corners`
//! is a mesh without faces). Throws InvalidInput naming the array element ("offsets[3]",
//! "corners[17]") when xyz.size() is not a multiple of 3, offsets do not start at 0, decrease or
//! do not end at corners.size(), a face has fewer than 3 corners, or an index is outside [0, #V).
PolyMesh poly_mesh_from_arrays(std::span<const double> xyz, std::span<const int> corners,
                               std::span<const int> offsets);
PolyMesh poly_mesh_from_arrays(const MeshArrays& a);

//! Triangle mesh from 3·#V coordinates and 3·#F corner indices; same checks ("triangles[i]").
TriMesh tri_mesh_from_arrays(std::span<const double> xyz, std::span<const int> triangles);

//! The inverse conversions: vertex and face order kept, offsets 0, 3, 6, … for a TriMesh.
MeshArrays to_arrays(const PolyMesh& m);
MeshArrays to_arrays(const TriMesh& m);

}  // namespace dupin
