// Exact flatness (stage 8, exact_planes): every vertex onto the common point of its faces' planes.
#pragma once
#include <vector>

#include "core/mesh.h"
#include "planarize/guided_projection.h"

namespace dupin::planarize_detail {

struct ExactPlanesReport {
  int moved = 0;             //!< vertices put on the intersection of their faces' planes
  int ill_conditioned = 0;   //!< left in place: the normals are within the angle of each other
  int over_determined = 0;   //!< left in place: four or more faces, whose planes need not meet
  double max_move = 0;       //!< largest move (mesh units)
};

//! A vertex with one face goes onto its plane, with two onto the planes' line (the nearest
//! point), with three onto their common point, when the smallest singular value of its faces'
//! unit normals is at least sin(min_angle_deg) and the move stays below `max_move`; a face all
//! of whose vertices moved is flat to round-off. `fixed` vertices never move.
ExactPlanesReport snap_to_face_planes(PolyMesh& mesh, const FacePlanes& planes, double min_angle_deg,
                                      double max_move, const std::vector<int>& fixed);

}  // namespace dupin::planarize_detail
