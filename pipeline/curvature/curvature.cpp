// TEMPORARY placeholder so the whole pipeline links while this stage is written; replace wholesale.
#include "curvature/curvature.h"
#include "core/errors.h"
namespace dupin {
const char* to_string(CurvatureClass c) { switch (c) { case CurvatureClass::Planar: return "planar"; case CurvatureClass::Elliptic: return "elliptic"; case CurvatureClass::Parabolic: return "parabolic"; default: return "hyperbolic"; } }
CurvatureResult compute_curvature(const TriMesh&, const TriTopology&, const CurvatureOptions&, const CancelToken*) { throw SolverError("curvature: not implemented yet"); }
}
