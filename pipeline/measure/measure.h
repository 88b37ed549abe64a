// Stage 9: measures every result is judged by (paper §7; docs/method.md "Measures").
#pragma once
#include <array>
#include <cstdint>
#include <map>
#include <vector>

#include "core/cancel.h"
#include "core/mesh.h"

namespace dupin {

//! Paper planarity of one face: mean over its runs of four consecutive vertices (i..i+3 for every
//! i, cyclically) of distance between the diagonals (i,i+2) and (i+1,i+3) / mean diagonal length,
//! in percent. Triangles are 0. Where a run's diagonals are within 15° of parallel (runs through a
//! reflex vertex) the line distance is ill-conditioned: it is divided by sin 15°·|u||w| instead of
//! |u × w|, which is continuous, conservative, and zero for coplanar points (measure.cpp).
struct FacePlanarity {
  double mean_percent = 0;       //!< the paper's figure
  double rms_percent = 0;        //!< RMS over runs
  double max_percent = 0;        //!< max over runs
  double plane_distance = 0;     //!< max vertex distance to the best-fit plane / mean edge length
  //! Max vertex distance to the best-fit (least-squares) plane in the mesh's units: what Rhino's
  //! IsPlanar(tol) compares with tol (conservative: the minimax plane is never farther).
  double plane_distance_abs = 0;
  double plane_distance_relative = 0;  //!< plane_distance_abs / the face's diameter
  double diameter = 0;                 //!< largest distance between two of the face's vertices
};

//! Best-fit plane of a polygon: centroid, unit normal (oriented like the face), the largest
//! vertex distance to it and the polygon's diameter. Triangles get distance 0.
struct FacePlaneFit {
  Vec3 centroid = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
  double max_distance = 0;
  double diameter = 0;
};
FacePlaneFit fit_face_plane(const PolyMesh& m, int face);
FacePlanarity measure_face_planarity(const PolyMesh& m, int face);
//! The paper's figure alone (FacePlanarity::mean_percent), without the plane fit: what the
//! solvers evaluate at every step. Indices are not checked.
double paper_planarity_percent(const PolyMesh& m, int face);
std::vector<FacePlanarity> measure_planarity(const PolyMesh& m);

//! Distance of a polygon mesh to a triangle surface, sampled both ways (CGAL AABB tree),
//! in percent of the reference's bbox diagonal. Polygons are fanned around their vertex centroid.
//! Each side samples its surface at deterministic barycentric points (R2 low-discrepancy
//! sequence; `samples_per_face` per reference triangle, about as many per output polygon spread
//! over its fan, ≥ 1 per fan triangle; area-weighted for mean and RMS) plus every vertex (max
//! only), and measures the distance to the other surface.
struct DistanceStats {
  double mean = 0;  //!< average of the two one-sided means
  double rms = 0;   //!< sqrt of the average of the two one-sided mean squares
  double max = 0;   //!< max of both sides: the (sampled) Hausdorff distance
  double mean_out_to_in = 0, max_out_to_in = 0, mean_in_to_out = 0, max_in_to_out = 0;
  //! #F of the output: each face's farthest sample or corner from the reference (a panel's
  //! stand-off from the design surface); 0 for faces with fewer than 3 vertices.
  std::vector<double> face_max;
};
//! Throws Cancelled when `cancel` fires (checked every few hundred sampled triangles);
//! `done_fraction` (may be empty) hears the fraction of the samples taken, as often.
DistanceStats measure_distance(const TriMesh& reference, const PolyMesh& output, int samples_per_face = 8,
                               const CancelToken* cancel = nullptr,
                               const std::function<void(double)>& done_fraction = {});

//! Combinatorics of a polygon mesh. Hexagons are classified in their best-fit plane: concave if
//! an interior angle exceeds 190°, else rectangular ("brick") if at least two angles are within
//! 10° of 180°, else convex. `manifold`: no face with < 3 vertices or a repeated consecutive
//! vertex, and no directed edge used twice (so every edge is in ≤ 2 faces, oppositely oriented).
//! Vertex degree = number of incident edges; "interior" = not on a boundary edge.
enum class HexShape : uint8_t { Convex = 0, Rectangular = 1, Concave = 2, NonHex = 3 };
const char* to_string(HexShape s);
//! The shape rule above for one face (NonHex unless it has six vertices); reshaping reports and
//! classify_faces use it too, so every count of shapes agrees.
HexShape classify_hex_shape(const PolyMesh& m, int face);

//! Type of one face of a result, one rule for every count of types: a face with a boundary edge
//! (a directed edge whose reverse no face uses) is a boundary cell, whatever its degree; any other
//! face is typed by its degree, a hexagon by its shape (classify_hex_shape).
enum class FaceType : uint8_t { HexConvex, HexRectangular, HexConcave, Pentagon, Heptagon, OtherPolygon, BoundaryCell };
inline constexpr int kNumFaceTypes = 7;
//! "hex_convex", "hex_rectangular", "hex_concave", "pentagon", "heptagon", "polygon", "boundary_cell".
const char* to_string(FaceType t);
//! #F the type of every face, by the rule above.
std::vector<FaceType> classify_faces(const PolyMesh& m);

struct StructureStats {
  std::map<int, int> faces_by_degree;            //!< degree → count
  std::map<int, int> interior_vertices_by_degree;
  int num_faces = 0, num_vertices = 0, num_non_hex = 0;
  //! Faces with no boundary edge, and how many of them are not hexagons: away from the boundary
  //! (where cells are clipped) every non-hex face should be a singularity.
  int num_interior_faces = 0, num_interior_non_hex = 0;
  //! Faces of each FaceType (indexed by it), counted from classify_faces: they sum to num_faces,
  //! and the boundary cells are the faces that are not interior.
  std::array<int, kNumFaceTypes> faces_by_type{};
  int count(FaceType t) const { return faces_by_type[static_cast<int>(t)]; }
  int euler_characteristic = 0, boundary_loops = 0;
  bool manifold = true;
};
//! With `face_types`, also the #F types the counts were taken from (the per-face types of a result).
StructureStats measure_structure(const PolyMesh& m, std::vector<FaceType>* face_types = nullptr);

//! What a boundary cell (FaceType::BoundaryCell) is compared with (boundary_cells.cpp).
struct BoundaryCellOptions {
  //! Two boundary cells are one shape when their outlines in their best-fit planes are congruent
  //! (congruence.h: rotation, translation and mirror image allowed) with no corner farther than
  //! this from its match, in the mesh's units: the flatness tolerance. 0 → tolerance_relative.
  double tolerance = 0;
  //! × the boundary cells' median diameter when `tolerance` is 0 (the flatness tolerance's default).
  double tolerance_relative = 1e-4;
  //! Area of the lattice's cell in the mesh's units², the full cell when there is no interior
  //! hexagon; 0 = not known.
  double nominal_cell_area = 0;
};
enum class FullCellSource : uint8_t { None, InteriorHexagons, Nominal };
const char* to_string(FullCellSource s);  //!< "none", "interior_hexagons", "nominal"
struct BoundaryCellStats {
  int count = 0;  //!< faces with a boundary edge (FaceType::BoundaryCell) of ≥ 3 corners
  //! A full cell's area: the median area of the interior hexagons (each in its best-fit plane),
  //! else BoundaryCellOptions::nominal_cell_area; 0 when neither is known (no fractions then).
  double full_cell_area = 0;
  FullCellSource full_cell_source = FullCellSource::None;
  //! A boundary cell's area (in its best-fit plane) over full_cell_area: the smallest, the 10th
  //! percentile and the median (nearest rank), and how many are below 0.4. 0 without a full cell.
  double fraction_min = 0, fraction_p10 = 0, fraction_median = 0;
  int below_40_percent = 0;
  int distinct_shapes = 0;      //!< classes of congruent boundary cells (group_congruent)
  double shape_tolerance = 0;   //!< the congruence tolerance used, the mesh's units
};
//! The boundary cells of `m`, `types` its classify_faces.
BoundaryCellStats measure_boundary_cells(const PolyMesh& m, const std::vector<FaceType>& types,
                                         const BoundaryCellOptions& opt = {});

struct MeshStatistics {
  StructureStats structure;
  BoundaryCellStats boundary_cells;
  DistanceStats distance;
  double planarity_mean = 0, planarity_max = 0;   //!< over faces, paper planarity %
  double fraction_planar = 0;                     //!< faces ≤ 1 %
  double plane_distance_max = 0;                  //!< max FacePlanarity::plane_distance (× mean edge length)
  std::vector<FacePlanarity> face_planarity;
  std::vector<FaceType> face_type;  //!< #F, the types structure.faces_by_type counts
};
//! What measure_all samples beyond the per-face planarity and the structure, which it always measures.
struct MeasureOptions {
  bool distance = true;      //!< sample the output/input distance (the slow part: CGAL AABB trees)
  int samples_per_face = 8;  //!< distance samples per reference triangle
  BoundaryCellOptions boundary_cells{};
};
//! Structure, boundary cells, per-face planarity and their summary, and with `distance` the sampled distance
//! (else `distance` stays zero with an empty face_max). The summary is the same either way.
MeshStatistics measure_all(const TriMesh& reference, const PolyMesh& output, const MeasureOptions& opt = {},
                           const CancelToken* cancel = nullptr, const ProgressCallback& progress = {});

}  // namespace dupin
