// Stage 0 repair passes, in the order validate_mesh runs them (validate.h); each is callable and
// testable alone, like geometry-central's mergeIdenticalVertices / consistentlyOrientFaces.
// Passes that change the mesh append what they did to a ValidationReport (nothing when they did
// nothing) and name elements by input index: "faces[7]" is raw.F[7], "vertices[3]" raw.V[3].
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "io/validate.h"

namespace dupin {

//! Triangles between the passes, with the input element each one comes from.
struct TriangleSoup {
  std::vector<Vec3> V;                //!< #V positions: the input's, then copies made by splits
  std::vector<int> source_vertex;     //!< #V input vertex each vertex is (or copies)
  std::vector<std::array<int, 3>> T;  //!< #T corner indices into V
  std::vector<int> source_face;       //!< #T input face each triangle comes from
};

//! Rejects what no repair can fix: an empty mesh, more than opt.max_faces faces or triangles
//! after triangulation, a non-finite coordinate, an index out of range, a face with < 3 vertices
//! or one repeated with others in between, a non-convex polygon over kMaxEarClipCorners corners.
//! Consecutive repeated corners only count as "collapse_repeated_corner" (triangulate_faces drops
//! them). Returns the number of triangles the faces triangulate into.
long long check_raw_mesh(const PolyMesh& raw, const ValidateOptions& opt, ValidationReport& rep);

struct WeldResult {
  std::vector<int> representative;  //!< #V input vertex each vertex is welded onto (itself if kept)
  double diagonal = 0;              //!< bounding box diagonal of the input, model units
  std::vector<int> far_outliers;    //!< vertices far from the rest (looked for only when most merged)
  std::string outlier_hint;         //!< "; vertices[i] at (...) lie ..." or empty: appended to errors
};

//! Welds vertices closer than `tolerance` × bbox diagonal (greedy, in index order: a vertex joins
//! the first earlier kept vertex in reach). Report "weld". Throws InvalidInput when the diagonal
//! overflows.
WeldResult weld_vertices(const std::vector<Vec3>& V, double tolerance, ValidationReport& rep);

//! Maps corners through `representative`, collapses the repeats that makes, drops faces left with
//! < 3 distinct vertices ("drop_degenerate"), splits faces that visit a vertex twice into simple
//! loops ("split_pinched_face") and ear-clips polygons in their best-fit planes ("triangulate").
//! The soup's V is raw.V, unchanged. `expected_triangles` only reserves memory.
TriangleSoup triangulate_faces(const PolyMesh& raw, const std::vector<int>& representative,
                               ValidationReport& rep, long long expected_triangles = 0);

//! Drops triangles of area <= min_face_area × diagonal² ("drop_zero_area", counted per input face).
void drop_zero_area_triangles(TriangleSoup& s, double min_face_area, double diagonal, ValidationReport& rep);

//! Drops triangles with the vertex set of an earlier one, either orientation ("drop_duplicate_face").
void drop_duplicate_triangles(TriangleSoup& s, ValidationReport& rep);

//! Throws TopologyError when the drops left no triangle, naming a far outlier when the weld found one.
void check_triangles_left(const TriangleSoup& s, const WeldResult& weld);

//! Half-edge h = 3t + i runs from T[t][i] to T[t][(i + 1) % 3].
struct HalfEdgeTwins {
  std::vector<int> opposite;      //!< #3T the other half-edge of the same edge, -1 on the boundary
  std::vector<uint8_t> same_dir;  //!< #3T 1 when the twin runs the same way (inconsistent orientation)
};

//! Pairs the half-edges of each edge (counting sort by lower vertex, linear). Throws TopologyError
//! for an edge shared by more than two triangles.
HalfEdgeTwins pair_half_edges(const TriangleSoup& s);

//! Flips triangles so that twins run opposite ways: per component (BFS) the majority orientation
//! is kept ("flip"); with fix_orientation, closed components are turned to face outward
//! ("orient_outward"). Updates `twins` to the flipped triangles (same_dir then all 0). Throws
//! TopologyError for a non-orientable surface, or any inconsistency when fix_orientation is off.
void orient_consistently(TriangleSoup& s, HalfEdgeTwins& twins, bool fix_orientation, ValidationReport& rep);

//! Finds vertices whose triangles form several fans (bow-ties). With `split`, each extra fan gets
//! a copy of the vertex appended to V ("split_nonmanifold_vertex"); otherwise throws TopologyError.
//! Needs consistently oriented triangles and their twins (orient_consistently).
void split_nonmanifold_vertices(TriangleSoup& s, const HalfEdgeTwins& twins, bool split, ValidationReport& rep);

//! Moves the soup into out.mesh / out.source_vertex / out.source_face, renumbering vertices:
//! welded-away ones always go, unreferenced ones with `drop_unreferenced` ("drop_unreferenced").
void compact_vertices(TriangleSoup&& s, const std::vector<int>& representative, bool drop_unreferenced,
                      ValidatedMesh& out);

//! Fills out.topology, out.component and the report's counts (components, boundary loops, Euler
//! characteristic, output vertices and faces) from out.mesh.
void label_components(ValidatedMesh& out);

}  // namespace dupin
