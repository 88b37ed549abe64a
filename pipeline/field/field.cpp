// TEMPORARY placeholder so the whole pipeline links while this stage is written; replace wholesale.
#include "field/field.h"
#include "core/errors.h"
namespace dupin {
FieldResult compute_rosy_field(const TriMesh&, const TriTopology&, const MetricResult&, const CurvatureShape&, const FieldOptions&, const CancelToken*) { throw SolverError("field: not implemented yet"); }
}
