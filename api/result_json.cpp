// PipelineResult → JSON response body.
#include "api.h"
#include "io/mesh_io.h"

namespace dupin::api {

nlohmann::json result_to_json(const PipelineResult& r, bool include_mesh) {
  nlohmann::json j;
  if (include_mesh) j["mesh"] = mesh_to_json(r.mesh);
  nlohmann::json faces = nlohmann::json::array();
  for (size_t f = 0; f < r.face_type.size(); ++f) {
    faces.push_back({{"planarity", f < r.planarity.size() ? r.planarity[f] : 0.0},
                     {"planarity_before", f < r.planarity_before.size() ? r.planarity_before[f] : 0.0},
                     {"type", to_string(r.face_type[f])},
                     {"curvature", to_string(r.face_class[f])}});
  }
  j["faces"] = std::move(faces);
  j["statistics"] = to_json(r.statistics, false);
  j["statistics"]["singularities"] = r.num_singularities;
  nlohmann::json repairs = nlohmann::json::array();
  for (auto& rep : r.validation.repairs)
    repairs.push_back({{"kind", rep.kind}, {"message", rep.message}, {"count", rep.count}});
  j["validation"] = {{"input_vertices", r.validation.input_vertices},
                     {"input_faces", r.validation.input_faces},
                     {"output_vertices", r.validation.output_vertices},
                     {"output_faces", r.validation.output_faces},
                     {"components", r.validation.components},
                     {"boundary_loops", r.validation.boundary_loops},
                     {"euler_characteristic", r.validation.euler_characteristic},
                     {"repairs", repairs}};
  nlohmann::json times = nlohmann::json::object();
  double total = 0;
  for (auto& t : r.times) {
    times[t.stage] = t.seconds;
    total += t.seconds;
  }
  times["total"] = total;
  j["times"] = times;
  j["warnings"] = r.warnings;
  return j;
}

}  // namespace dupin::api
