// Fabrication stage (after measure, optional; docs/fabrication.md): the numbers that price and
// build a planar polygon mesh — a panel schedule with flat outlines, nodes and beams, congruent
// panel types, and the outlines laid out on cut sheets. Works in model units.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "core/cancel.h"
#include "core/mesh.h"
#include "core/option_range.h"
#include "core/sheets.h"
#include "measure/congruence.h"

namespace dupin {

//! Every length is in model units; a 0 picks the automatic value named.
struct FabricateOptions {
  //! Two panels are one type when, after the best rotation, translation and (or) mirror image
  //! of one outline onto the other, no corner is farther than this from its match.
  //! 0 → 1e-3 × the mesh's mean edge length.
  double congruence_tolerance = 0;
  //! Beam lengths within this of a group's shortest count as one length. 0 → congruence_tolerance.
  double length_tolerance = 0;
  //! Cut-sheet size. 0 → a square sheet of side max(10 × the median panel diameter, the widest part + 2 × spacing).
  double sheet_width = 0;
  double sheet_height = 0;   //!< 0 → sheet_width
  double sheet_spacing = 0;  //!< gap between parts and to the border; 0 → 5 % of the median panel diameter
  //! Gap between neighbouring panels on the building: each cut outline is offset inward by half
  //! of it (mitred corners). 0 → the outlines as they are.
  double joint_width = 0;
};

//! Valid values of FabricateOptions (core/option_range.h), set by a request.
inline constexpr OptionRange<FabricateOptions> kFabricateOptionRanges[] = {
    {"congruence_tolerance", &FabricateOptions::congruence_tolerance, Range::closed(0, 1e12)},
    {"length_tolerance", &FabricateOptions::length_tolerance, Range::closed(0, 1e12)},
    {"sheet_width", &FabricateOptions::sheet_width, Range::closed(0, 1e12)},
    {"sheet_height", &FabricateOptions::sheet_height, Range::closed(0, 1e12)},
    {"sheet_spacing", &FabricateOptions::sheet_spacing, Range::closed(0, 1e12)},
    {"joint_width", &FabricateOptions::joint_width, Range::closed(0, 1e12)},
};
template <>
constexpr std::span<const OptionRange<FabricateOptions>> option_ranges<FabricateOptions>() {
  return kFabricateOptionRanges;
}
//! Throws InvalidInput for an option outside its range.
inline void check_options(const FabricateOptions& opt, const OptionScope& scope = {"fabricate"}) {
  check_ranges(opt, scope);
}

//! One face as a flat part. The frame: origin at the outline's area centroid on the best-fit
//! plane, x along the face's longest edge (projected), y = normal × x.
struct Panel {
  int id = 0;                       //!< the face's index in the mesh
  std::vector<int> vertices;        //!< the face's vertex ids, counter-clockwise
  Vec3 normal = Vec3::UnitZ();      //!< unit normal of the best-fit plane, oriented like the face
  double offset = 0;                //!< the plane is {x : normal · x = offset}
  Vec3 origin = Vec3::Zero();       //!< frame origin (3D)
  Vec3 x_axis = Vec3::UnitX(), y_axis = Vec3::UnitY();  //!< frame axes (3D, unit)
  std::vector<Vec2> outline;        //!< #vertices: the corners projected on the plane, in the frame, counter-clockwise
  double area = 0;                  //!< of the outline (positive when counter-clockwise)
  double perimeter = 0;             //!< of the outline
  double diameter = 0;              //!< largest distance between two corners
  double max_plane_distance = 0;    //!< largest distance of a vertex from the plane
  double planarity = 0;             //!< paper planarity, percent (measure/measure.h)
  std::vector<double> inner_angles; //!< #vertices, degrees, the outline's interior angle at each corner
  std::vector<double> outer_angles; //!< #vertices, degrees, 360 − inner
  int type = -1;                    //!< panel type (cluster_panels); -1 before clustering
};

//! A mesh vertex as a node connector.
struct Node {
  int id = 0;
  int valence = 0;               //!< incident edges (beams)
  bool boundary = false;         //!< on a boundary edge
  Vec3 normal = Vec3::UnitZ();   //!< node axis: area-weighted mean of the incident panels' normals
  std::vector<int> beams;        //!< #valence, counter-clockwise around the normal
  //! Angles (degrees, in space) between consecutive beams of `beams`, cyclically: #valence
  //! values, or one for valence 2, none below.
  std::vector<double> angles;
};

//! A mesh edge as a beam.
struct Beam {
  int id = 0;
  std::array<int, 2> vertices{0, 0};   //!< as the first face that uses it runs along it
  std::array<int, 2> faces{-1, -1};    //!< the face running vertices[0] → [1], then the other; -1: none
  double length = 0;
  //! Angle between the two panels on their back side, degrees: 180 flat, below 180 where the
  //! mesh folds away from the normals (a box's edges: 90), above where it folds towards them.
  //! NaN on a boundary edge.
  double dihedral_angle = 0;
  //! Torsion at the nodes, degrees: the angle between the planes through the beam and the node
  //! axis at either end (0 for a torsion-free beam, whose node axes are coplanar with it).
  double node_axis_deviation = 0;
};

//! Panels of one type.
struct PanelType {
  int id = 0;
  int representative = 0;   //!< the first panel of the type; every member is within tolerance of it
  std::vector<int> panels;  //!< members in id order
};

struct FabricationStatistics {
  double edge_length_min = 0, edge_length_median = 0, edge_length_max = 0;
  int distinct_lengths = 0;         //!< groups of beam lengths within length_tolerance
  double length_tolerance = 0;      //!< as used (model units)
  double congruence_tolerance = 0;  //!< as used (model units)
  int panel_types = 0;
};

struct FabricationResult {
  std::vector<Panel> panels;     //!< #F
  std::vector<Node> nodes;       //!< #V
  std::vector<Beam> beams;       //!< #E, in order of first use by the faces
  std::vector<PanelType> types;  //!< by id: the order of their first panel
  SheetLayout sheets;
  FabricationStatistics statistics;
  std::vector<std::string> warnings;
};

//! The panel schedule, every field but `type`. Faces with fewer than 3 vertices get an empty outline.
std::vector<Panel> compute_panels(const PolyMesh& m);

struct NodesBeams {
  std::vector<Node> nodes;
  std::vector<Beam> beams;
};
//! Nodes and beams of `m` with its panels (for the normals). Throws TopologyError naming the edge
//! when one is used by more than two faces.
NodesBeams compute_nodes_beams(const PolyMesh& m, const std::vector<Panel>& panels);

//! Groups panels into types (sets Panel::type) by group_congruent (measure/congruence.h): each
//! panel joins the lowest-id type whose representative it is congruent with, else starts a type.
std::vector<PanelType> cluster_panels(std::vector<Panel>& panels, double tolerance, const CancelToken* cancel = nullptr);

//! Groups of sorted lengths: a group holds the lengths within `tolerance` of its shortest.
int count_distinct(std::vector<double> lengths, double tolerance);

//! The outline moved inward by `distance` (each side parallel, mitred corners). Empty when
//! the offset outline is no longer a polygon of the same orientation (the offset is too big).
std::vector<Vec2> offset_outline(const std::vector<Vec2>& outline, double distance);

//! Lays the panels' outlines (offset inward by joint_width / 2) out on sheets, rows of parts
//! sorted by height. Sheet size and spacing resolved as FabricateOptions says. A part bigger
//! than a sheet goes on a sheet of its own, with a warning. Throws InvalidInput (field
//! "params.joint_width") when the joint offset swallows a panel.
SheetLayout layout_sheets(const std::vector<Panel>& panels, const FabricateOptions& opt,
                          std::vector<std::string>* warnings = nullptr);

//! The whole stage on a mesh in model units.
FabricationResult fabricate(const PolyMesh& m, const FabricateOptions& opt = {}, const CancelToken* cancel = nullptr);

}  // namespace dupin
