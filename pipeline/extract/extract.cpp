// TEMPORARY placeholder so the whole pipeline links while this stage is written; replace wholesale.
#include "extract/extract.h"
#include "core/errors.h"
namespace dupin {
HexMesh extract_hex_mesh(const TriMesh&, const TriTopology&, const CurvatureResult&, const ParamResult&, const ExtractOptions&, const CancelToken*) { throw SolverError("extract: not implemented yet"); }
}
