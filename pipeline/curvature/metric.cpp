// TEMPORARY placeholder so the whole pipeline links while this stage is written; replace wholesale.
#include "curvature/metric.h"
#include "core/errors.h"
namespace dupin {
MetricResult compute_metric(const TriMesh&, const TriTopology&, const CurvatureResult&, const MetricOptions&) { throw SolverError("metric: not implemented yet"); }
CurvatureShape compute_curvature_shape(const TriMesh&, const TriTopology&, const MetricResult&) { throw SolverError("metric: not implemented yet"); }
std::vector<Vec3> embed_curvature_shape(const TriMesh&, const TriTopology&, const CurvatureShape&) { throw SolverError("metric: not implemented yet"); }
}
