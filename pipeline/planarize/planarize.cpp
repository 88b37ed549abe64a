// TEMPORARY placeholder so the whole pipeline links while this stage is written; replace wholesale.
#include "planarize/planarize.h"
#include "core/errors.h"
namespace dupin {
PlanarizeResult planarize(const PolyMesh&, const TriMesh&, const PlanarizeOptions&, const CancelToken*) { throw SolverError("planarize: not implemented yet"); }
}
