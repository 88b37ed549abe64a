// TEMPORARY placeholder so the whole pipeline links while this stage is written; replace wholesale.
#include "tpi/tpi.h"
#include "core/errors.h"
namespace dupin {
TpiResult compute_tpi(const TriMesh&, const TriTopology&, const TpiOptions&) { throw SolverError("tpi: not implemented yet"); }
}
