// Feature curves the user gives (features stage input): pairs of input vertices and polylines
// near the surface, turned into edges of the validated mesh for FeatureOptions::edges.
#pragma once
#include <array>
#include <vector>

#include "core/mesh.h"

namespace dupin {

//! Pairs of input vertex indices (into the raw mesh before validation) as vertex pairs of the
//! validated mesh `m`. `source_vertex` (#m.V) and `welded_onto` (#raw.V) are the validation's
//! maps (ValidatedMesh): input vertex i is any vertex v of m with source_vertex[v] ==
//! welded_onto[i]. Throws InvalidInput naming "params.feature_edges[k]" for an index out of
//! range or a pair that is not an edge of m (two vertices welded into one, or not adjacent).
std::vector<std::array<int, 2>> map_input_edges(const TriMesh& m, const TriTopology& t,
                                                const std::vector<int>& source_vertex,
                                                const std::vector<int>& welded_onto,
                                                const std::vector<std::array<int, 2>>& pairs);

struct PolylineOptions {
  //! A point may lie at most this far from the surface, as a fraction of m's bbox diagonal.
  double max_distance = 0.05;
  //! Cost of an edge on the path between two snapped points: its length × (1 + w · d / ℓ), d the
  //! distance of its midpoint from the straight segment between the two points' closest surface
  //! points, ℓ the mesh's mean edge length: an edge one ℓ off the segment costs 1 + w times its length.
  double off_segment_weight = 1;
};

struct MappedPolylines {
  //! Per polyline, the vertices of m it runs through in order; consecutive ones share an edge.
  std::vector<std::vector<int>> chains;
  std::vector<std::array<int, 2>> edges;  //!< every edge of the chains once, (lower, higher) vertex
};

//! Maps polylines (points in m's units) to chains of mesh edges. Each point snaps to the vertex
//! of its closest triangle nearest to its closest surface point; consecutive snapped vertices are
//! joined by the cheapest path along mesh edges (A* on the edge graph, the cost above; its
//! straight-line heuristic never overestimates, so the path is the cheapest). Throws InvalidInput
//! naming "params.feature_polylines[k]" for a polyline of fewer than two points and
//! "params.feature_polylines[k][i]" for a point farther than max_distance from the surface (or
//! not finite) or one the surface does not connect to the point before it.
MappedPolylines map_feature_polylines(const TriMesh& m, const TriTopology& t,
                                      const std::vector<std::vector<Vec3>>& polylines,
                                      const PolylineOptions& opt = {});

}  // namespace dupin
