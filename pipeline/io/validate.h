// Stage 0 validation and repair: turns a raw polygon soup into a clean manifold TriMesh or
// throws an error naming the element and the reason. Every repair is listed in the report.
#pragma once
#include <string>
#include <vector>

#include "core/mesh.h"

namespace dupin {

struct ValidateOptions {
  double weld_tolerance = 1e-7;   //!< weld vertices closer than this × bbox diagonal (Rhino splits them)
  double min_face_area = 1e-14;   //!< faces below this × bbox diagonal² are dropped as zero-area
  int max_faces = 2'000'000;      //!< triangle limit after triangulation; above → TooLarge
  bool fix_orientation = true;    //!< flip faces to make orientation consistent per component
  bool drop_unreferenced = true;  //!< remove vertices no face uses
};

struct Repair {
  std::string kind;     //!< "weld", "triangulate", "drop_zero_area", "flip", "drop_unreferenced", "drop_duplicate_face"
  std::string message;  //!< human readable, names the elements
  int count = 0;
};

struct ValidationReport {
  std::vector<Repair> repairs;
  int input_vertices = 0, input_faces = 0;
  int output_vertices = 0, output_faces = 0;
  int components = 0, boundary_loops = 0, euler_characteristic = 0;
};

struct ValidatedMesh {
  TriMesh mesh;
  TriTopology topology;
  std::vector<int> component;  //!< #F component id
  ValidationReport report;
};

//! Throws InvalidInput (NaN/Inf, index out of range, repeated index in a face, empty),
//! TooLarge (face limit), TopologyError (non-manifold edge/vertex, unorientable).
ValidatedMesh validate_mesh(const PolyMesh& raw, const ValidateOptions& opt = {});

}  // namespace dupin
