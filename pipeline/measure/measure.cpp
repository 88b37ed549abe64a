// TEMPORARY placeholder so the whole pipeline links while this stage is written; replace wholesale.
#include "measure/measure.h"
#include <nlohmann/json.hpp>
#include "core/errors.h"
namespace dupin {
FacePlanarity measure_face_planarity(const PolyMesh&, int) { throw SolverError("measure: not implemented yet"); }
std::vector<FacePlanarity> measure_planarity(const PolyMesh&) { throw SolverError("measure: not implemented yet"); }
DistanceStats measure_distance(const TriMesh&, const PolyMesh&, int) { throw SolverError("measure: not implemented yet"); }
StructureStats measure_structure(const PolyMesh&) { throw SolverError("measure: not implemented yet"); }
MeshStatistics measure_all(const TriMesh&, const PolyMesh&) { throw SolverError("measure: not implemented yet"); }
nlohmann::json to_json(const MeshStatistics&, bool) { throw SolverError("measure: not implemented yet"); }
}
