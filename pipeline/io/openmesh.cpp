// The checks behind the OpenMesh adapters, and the default-traits instantiations (io/openmesh.h).
#include "io/openmesh.h"

#include <string>

#include "core/errors.h"

namespace dupin {
namespace openmesh_detail {

void check_face(std::span<const int> face, int f, int num_vertices, bool triangles_only) {
  const std::string name = "faces[" + std::to_string(f) + "]";
  const std::string prefix = "to_openmesh: face " + std::to_string(f);
  if (face.size() < 3 || (triangles_only && face.size() != 3))
    throw InvalidInput(prefix + " has " + std::to_string(face.size()) + " corners, " +
                           (triangles_only ? "an OpenMesh TriMesh takes triangles only"
                                           : "a face needs at least 3"),
                       name);
  for (size_t i = 0; i < face.size(); ++i) {
    if (face[i] < 0 || face[i] >= num_vertices)
      throw InvalidInput(prefix + ": corner " + std::to_string(i) + " is vertex " + std::to_string(face[i]) +
                             ", there are " + std::to_string(num_vertices),
                         name);
    for (size_t j = 0; j < i; ++j)
      if (face[j] == face[i])
        throw InvalidInput(prefix + " repeats vertex " + std::to_string(face[i]), name);
  }
}

void throw_refused(int f) {
  // OpenMesh's add_face has already printed its reason ("complex edge", "complex vertex").
  throw TopologyError("to_openmesh: OpenMesh's half-edge structure refuses face " + std::to_string(f) +
                          " (a non-manifold edge or vertex, or an orientation that contradicts a "
                          "neighbour's)",
                      "faces[" + std::to_string(f) + "]");
}

}  // namespace openmesh_detail

template PolyMesh from_openmesh(const OpenMesh::PolyMesh_ArrayKernelT<>&);
template PolyMesh from_openmesh(const OpenMesh::TriMesh_ArrayKernelT<>&);
template TriMesh tri_mesh_from_openmesh(const OpenMesh::PolyMesh_ArrayKernelT<>&);
template TriMesh tri_mesh_from_openmesh(const OpenMesh::TriMesh_ArrayKernelT<>&);
template OpenMesh::PolyMesh_ArrayKernelT<> to_openmesh<OpenMesh::PolyMesh_ArrayKernelT<>>(const PolyMesh&);
template OpenMesh::TriMesh_ArrayKernelT<> to_openmesh<OpenMesh::TriMesh_ArrayKernelT<>>(const TriMesh&);

}  // namespace dupin
