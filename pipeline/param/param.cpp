// TEMPORARY placeholder so the whole pipeline links while this stage is written; replace wholesale.
#include "param/param.h"
#include "core/errors.h"
namespace dupin {
Mat2i lattice_rotation(int k) { k = ((k % 6) + 6) % 6; Mat2i R; R << 0, -1, 1, 1; Mat2i M = Mat2i::Identity(); for (int i = 0; i < k; ++i) M = R * M; return M; }
ParamResult compute_seamless_param(const TriMesh&, const TriTopology&, const MetricResult&, const CurvatureShape&, const FieldResult&, const ParamOptions&, const CancelToken*) { throw SolverError("param: not implemented yet"); }
}
