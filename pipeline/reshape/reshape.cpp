// TEMPORARY placeholder so the whole pipeline links while this stage is written; replace wholesale.
#include "reshape/reshape.h"
#include "core/errors.h"
namespace dupin {
const char* to_string(HexShape s) { switch (s) { case HexShape::Convex: return "convex"; case HexShape::Rectangular: return "rectangular"; case HexShape::Concave: return "concave"; default: return "non_hex"; } }
ReshapeResult reshape_hexes(const TriMesh&, const HexMesh&, const CurvatureResult&, const MetricResult&, const ReshapeOptions&) { throw SolverError("reshape: not implemented yet"); }
HexShape classify_hex_shape(const PolyMesh&, int) { return HexShape::NonHex; }
}
