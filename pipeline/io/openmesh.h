// Adapters between dupin's meshes and OpenMesh's array-kernel meshes (PolyMesh_ArrayKernelT,
// TriMesh_ArrayKernelT, any traits), for callers whose meshes already live in OpenMesh.
// Templates, because OpenMesh's mesh type depends on its traits (float points by default,
// double with OpenMesh::DefaultTraitsDouble); the default-traits versions are compiled once in
// openmesh.cpp.
#pragma once
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <span>
#include <vector>

#include "core/mesh.h"

namespace dupin {

//! OpenMesh → dupin. Vertices and faces keep their handle order (elements marked deleted and not
//! yet garbage-collected are skipped, the rest renumbered), each face's corners in OpenMesh's
//! face-vertex order, which starts at the first vertex the face was added with. Points are
//! converted to double. OM: any OpenMesh mesh type.
template <class OM>
PolyMesh from_openmesh(const OM& om);
//! The same into a TriMesh; throws InvalidInput naming the first face that is not a triangle.
template <class OM>
TriMesh tri_mesh_from_openmesh(const OM& om);

//! dupin → OpenMesh: vertex i becomes vertex handle i, face f face handle f, corners in order.
//! Points are converted to OM's point type: rounded to float with the default traits (use
//! OpenMesh::DefaultTraitsDouble to keep them exact). Throws InvalidInput naming the face
//! ("faces[f]") for fewer than 3 corners, an index out of range, a repeated corner, or a
//! non-triangle when OM is a TriMesh type (OpenMesh would split it silently); TopologyError for
//! the first face OpenMesh's half-edge structure refuses (a non-manifold edge or vertex, or an
//! orientation that contradicts its neighbours'): validate_mesh repairs a raw soup first.
template <class OM = OpenMesh::PolyMesh_ArrayKernelT<>>
OM to_openmesh(const PolyMesh& m);
template <class OM = OpenMesh::TriMesh_ArrayKernelT<>>
OM to_openmesh(const TriMesh& m);

// ---------------------------------------------------------------------------------------------
// Implementation.

namespace openmesh_detail {
//! Throws InvalidInput unless `face` (face f) has ≥ 3 distinct corners in [0, num_vertices),
//! and exactly 3 when `triangles_only`.
void check_face(std::span<const int> face, int f, int num_vertices, bool triangles_only);
[[noreturn]] void throw_refused(int f);

template <class OM, class Faces>
OM build(const std::vector<Vec3>& V, const Faces& F) {
  using Scalar = typename OM::Point::value_type;
  OM om;
  om.reserve(V.size(), V.size() + F.size(), F.size());  // edges: about V + F (Euler)
  for (const Vec3& p : V)
    om.add_vertex(typename OM::Point(Scalar(p.x()), Scalar(p.y()), Scalar(p.z())));
  std::vector<typename OM::VertexHandle> corners;
  for (int f = 0; f < int(F.size()); ++f) {
    check_face(F[f], f, int(V.size()), OM::is_trimesh());
    corners.clear();
    for (int v : F[f]) corners.push_back(om.vertex_handle(unsigned(v)));
    if (!om.add_face(corners).is_valid()) throw_refused(f);
  }
  return om;
}
}  // namespace openmesh_detail

template <class OM>
PolyMesh from_openmesh(const OM& om) {
  PolyMesh m;
  std::vector<int> index(om.n_vertices(), -1);
  m.V.reserve(om.n_vertices());
  for (auto vh : om.vertices()) {
    index[vh.idx()] = m.num_vertices();
    const auto& p = om.point(vh);
    m.V.emplace_back(double(p[0]), double(p[1]), double(p[2]));
  }
  m.F.reserve(om.n_faces());
  for (auto fh : om.faces()) {
    auto& face = m.F.emplace_back();
    for (auto vh : om.fv_range(fh)) face.push_back(index[vh.idx()]);
  }
  return m;
}

template <class OM>
TriMesh tri_mesh_from_openmesh(const OM& om) {
  return to_tri_mesh(from_openmesh(om));
}

template <class OM>
OM to_openmesh(const PolyMesh& m) {
  return openmesh_detail::build<OM>(m.V, m.F);
}

template <class OM>
OM to_openmesh(const TriMesh& m) {
  return openmesh_detail::build<OM>(m.V, m.F);
}

extern template PolyMesh from_openmesh(const OpenMesh::PolyMesh_ArrayKernelT<>&);
extern template PolyMesh from_openmesh(const OpenMesh::TriMesh_ArrayKernelT<>&);
extern template TriMesh tri_mesh_from_openmesh(const OpenMesh::PolyMesh_ArrayKernelT<>&);
extern template TriMesh tri_mesh_from_openmesh(const OpenMesh::TriMesh_ArrayKernelT<>&);
extern template OpenMesh::PolyMesh_ArrayKernelT<> to_openmesh<OpenMesh::PolyMesh_ArrayKernelT<>>(const PolyMesh&);
extern template OpenMesh::TriMesh_ArrayKernelT<> to_openmesh<OpenMesh::TriMesh_ArrayKernelT<>>(const TriMesh&);

}  // namespace dupin
