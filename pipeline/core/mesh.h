// Mesh types shared by every stage: a triangle mesh with implicit half-edges and a polygon mesh.
//
// Why compact arrays and not OpenMesh's halfedge kernel: every stage is a sweep over faces or
// half-edges that builds sparse systems; with half-edge h = 3·f + i the face, corner and "next"
// are arithmetic (no pointer chasing, no property handles), the arrays are trivially copied to
// worker threads, and the whole connectivity costs 3 ints per half-edge. OpenMesh meshes come
// and go through the adapters in io/openmesh.h.
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace dupin {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

//! Triangle mesh, consistently oriented (counter-clockwise seen from the outside).
struct TriMesh {
  std::vector<Vec3> V;                //!< #V vertex positions
  std::vector<std::array<int, 3>> F;  //!< #F corner vertex indices
  int num_vertices() const { return static_cast<int>(V.size()); }
  int num_faces() const { return static_cast<int>(F.size()); }
};

//! Polygon mesh with n-gon faces (the PHex output).
struct PolyMesh {
  std::vector<Vec3> V;               //!< #V vertex positions
  std::vector<std::vector<int>> F;   //!< #F faces, vertex indices counter-clockwise
  int num_vertices() const { return static_cast<int>(V.size()); }
  int num_faces() const { return static_cast<int>(F.size()); }
};

//! The same triangles as a polygon mesh (what run_pipeline takes).
PolyMesh to_poly_mesh(const TriMesh& m);
//! The same faces as a TriMesh; throws InvalidInput naming the first face that is not a triangle.
TriMesh to_tri_mesh(const PolyMesh& m);

//! Half-edge connectivity of a manifold TriMesh. Half-edge h = 3·f + i runs from F[f][i] to
//! F[f][(i+1)%3]; its corner "opposite" vertex is F[f][(i+2)%3].
struct TriTopology {
  std::vector<int> opposite;         //!< #3F twin half-edge, -1 on the boundary
  std::vector<int> edge_of;          //!< #3F undirected edge id of each half-edge
  std::vector<std::array<int, 2>> edge_halfedges;  //!< #E (h, twin or -1); h is the lower id
  std::vector<int> vertex_halfedge;  //!< #V an outgoing half-edge; on boundary vertices the
                                     //!< outgoing boundary one (twin -1), so that the CCW sweep
                                     //!< h -> opposite[prev(h)] visits the whole fan; -1 if isolated
  std::vector<uint8_t> is_boundary_vertex;  //!< #V
  std::vector<std::vector<int>> boundary_loops;  //!< boundary half-edges, one list per loop, in order

  int num_edges() const { return static_cast<int>(edge_halfedges.size()); }
};

inline int face_of(int h) { return h / 3; }
inline int corner_of(int h) { return h % 3; }
inline int next_halfedge(int h) { return 3 * (h / 3) + (h % 3 + 1) % 3; }
inline int prev_halfedge(int h) { return 3 * (h / 3) + (h % 3 + 2) % 3; }
inline int tail_vertex(const TriMesh& m, int h) { return m.F[h / 3][h % 3]; }
inline int head_vertex(const TriMesh& m, int h) { return m.F[h / 3][(h % 3 + 1) % 3]; }

//! Builds the connectivity. Throws TopologyError naming the edge or vertex if the mesh is
//! not an oriented 2-manifold (with boundary).
TriTopology build_topology(const TriMesh& m);

//! Outgoing half-edges of vertex v in counter-clockwise order (starting at vertex_halfedge[v]).
std::vector<int> outgoing_halfedges(const TriMesh& m, const TriTopology& t, int v);

//! Euler characteristic V - E + F.
int euler_characteristic(const TriMesh& m, const TriTopology& t);

//! Connected components: component id per face, and their count.
std::vector<int> face_components(const TriMesh& m, const TriTopology& t, int* count = nullptr);

// Small geometry helpers used everywhere.
Vec3 face_normal(const TriMesh& m, int f);  //!< unit normal (zero vector if degenerate)
double face_area(const TriMesh& m, int f);
double bbox_diagonal(const std::vector<Vec3>& V);
double mean_edge_length(const TriMesh& m);
double mean_edge_length(const PolyMesh& m);  //!< mean over face sides (0 without faces)

//! Similarity that maps a mesh to unit bounding-box diagonal centred at the origin; every
//! stage works in these units and the driver maps results back with `to_model`.
struct Normalization {
  Vec3 center = Vec3::Zero();
  double scale = 1.0;  //!< model units per normalised unit (= input bbox diagonal)
  Vec3 to_unit(const Vec3& p) const { return (p - center) / scale; }
  Vec3 to_model(const Vec3& p) const { return p * scale + center; }
};
Normalization compute_normalization(const std::vector<Vec3>& V);

}  // namespace dupin
