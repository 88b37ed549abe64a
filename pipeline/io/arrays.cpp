// Flat arrays ↔ TriMesh / PolyMesh; every index is checked here, so a stage never sees one out
// of range from this path.
#include "io/arrays.h"

#include <string>

#include "core/errors.h"

namespace dupin {
namespace {

std::string at(const char* array, size_t i) { return std::string(array) + "[" + std::to_string(i) + "]"; }

std::vector<Vec3> vertices_from(std::span<const double> xyz) {
  if (xyz.size() % 3 != 0)
    throw InvalidInput("arrays: xyz has " + std::to_string(xyz.size()) +
                           " values, not a multiple of 3 (x, y, z per vertex)",
                       "xyz");
  std::vector<Vec3> V(xyz.size() / 3);
  for (size_t v = 0; v < V.size(); ++v) V[v] = Vec3(xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]);
  return V;
}

void check_index(const char* array, std::span<const int> indices, size_t i, size_t num_vertices) {
  const int v = indices[i];
  if (v < 0 || size_t(v) >= num_vertices)
    throw InvalidInput("arrays: " + at(array, i) + " = " + std::to_string(v) +
                           " is not a vertex index (there are " + std::to_string(num_vertices) + ")",
                       at(array, i));
}

void check_offsets(std::span<const int> offsets, size_t num_corners) {
  if (offsets.empty()) {
    if (num_corners > 0)
      throw InvalidInput("arrays: offsets is empty but corners has " + std::to_string(num_corners) +
                             " indices (offsets needs #F + 1 entries)",
                         "offsets");
    return;
  }
  if (offsets[0] != 0)
    throw InvalidInput("arrays: offsets[0] = " + std::to_string(offsets[0]) + ", must be 0", "offsets[0]");
  for (size_t f = 0; f + 1 < offsets.size(); ++f)
    if (offsets[f + 1] - offsets[f] < 3)
      throw InvalidInput("arrays: face " + std::to_string(f) + " has " +
                             std::to_string(offsets[f + 1] - offsets[f]) + " corners (offsets[" +
                             std::to_string(f) + "] = " + std::to_string(offsets[f]) + ", offsets[" +
                             std::to_string(f + 1) + "] = " + std::to_string(offsets[f + 1]) +
                             "), a face needs at least 3",
                         at("offsets", f + 1));
  if (size_t(offsets.back()) != num_corners)
    throw InvalidInput("arrays: the last offset is " + std::to_string(offsets.back()) + " but corners has " +
                           std::to_string(num_corners) + " indices",
                       at("offsets", offsets.size() - 1));
}

template <class Faces>  // std::vector<std::vector<int>> or std::vector<std::array<int, 3>>
MeshArrays arrays_of(const std::vector<Vec3>& V, const Faces& F) {
  MeshArrays a;
  a.xyz.reserve(3 * V.size());
  for (const Vec3& p : V) a.xyz.insert(a.xyz.end(), {p.x(), p.y(), p.z()});
  a.offsets.reserve(F.size() + 1);
  a.offsets.push_back(0);
  for (const auto& f : F) {
    a.corners.insert(a.corners.end(), f.begin(), f.end());
    a.offsets.push_back(int(a.corners.size()));
  }
  return a;
}

}  // namespace

PolyMesh poly_mesh_from_arrays(std::span<const double> xyz, std::span<const int> corners,
                               std::span<const int> offsets) {
  PolyMesh m;
  m.V = vertices_from(xyz);
  check_offsets(offsets, corners.size());
  for (size_t i = 0; i < corners.size(); ++i) check_index("corners", corners, i, m.V.size());
  const size_t nf = offsets.empty() ? 0 : offsets.size() - 1;
  m.F.resize(nf);
  for (size_t f = 0; f < nf; ++f) m.F[f].assign(corners.begin() + offsets[f], corners.begin() + offsets[f + 1]);
  return m;
}

PolyMesh poly_mesh_from_arrays(const MeshArrays& a) { return poly_mesh_from_arrays(a.xyz, a.corners, a.offsets); }

TriMesh tri_mesh_from_arrays(std::span<const double> xyz, std::span<const int> triangles) {
  TriMesh m;
  m.V = vertices_from(xyz);
  if (triangles.size() % 3 != 0)
    throw InvalidInput("arrays: triangles has " + std::to_string(triangles.size()) +
                           " indices, not a multiple of 3",
                       "triangles");
  for (size_t i = 0; i < triangles.size(); ++i) check_index("triangles", triangles, i, m.V.size());
  m.F.resize(triangles.size() / 3);
  for (size_t f = 0; f < m.F.size(); ++f) m.F[f] = {triangles[3 * f], triangles[3 * f + 1], triangles[3 * f + 2]};
  return m;
}

MeshArrays to_arrays(const PolyMesh& m) { return arrays_of(m.V, m.F); }

MeshArrays to_arrays(const TriMesh& m) { return arrays_of(m.V, m.F); }

}  // namespace dupin
