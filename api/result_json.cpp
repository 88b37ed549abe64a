// PipelineResult → JSON response body.
#include "api.h"
#include "io/mesh_io.h"

namespace dupin::api {

nlohmann::json result_to_json(const PipelineResult& r, bool include_mesh, bool include_analysis,
                              bool include_fabrication) {
  nlohmann::json j;
  if (include_mesh) j["mesh"] = mesh_to_json(r.mesh);
  nlohmann::json faces = nlohmann::json::array();
  for (size_t f = 0; f < r.face_type.size(); ++f) {
    faces.push_back({{"planarity", f < r.planarity.size() ? r.planarity[f] : 0.0},
                     {"planarity_before", f < r.planarity_before.size() ? r.planarity_before[f] : 0.0},
                     {"type", to_string(r.face_type[f])},
                     {"curvature", to_string(r.face_class[f])}});
    if (f < r.surface_distance.size()) faces.back()["distance"] = r.surface_distance[f];
    if (f < r.plane_distance.size()) {
      faces.back()["plane_distance"] = r.plane_distance[f];
      faces.back()["plane_distance_relative"] = r.plane_distance_relative[f];
      faces.back()["within_tolerance"] = bool(r.within_tolerance[f]);
    }
    if (f < r.panel_sizes.outside.size()) faces.back()["outside_size_limits"] = bool(r.panel_sizes.outside[f]);
  }
  j["faces"] = std::move(faces);
  j["statistics"] = statistics_to_json(r.statistics, false);
  j["statistics"]["singularities"] = r.num_singularities;
  j["statistics"]["features"] = {{"edges", r.features.edges},     {"chains", r.features.chains},
                                 {"corners", r.features.corners}, {"dropped", r.features.dropped},
                                 {"too_dense", r.features.too_dense},
                                 {"given_edges", r.features.given_edges},
                                 {"given_polylines", r.features.given_polylines}};
  nlohmann::json curves = nlohmann::json::array();
  for (const auto& curve : r.features.curves) {
    nlohmann::json line = nlohmann::json::array();
    for (const Vec3& p : curve) line.push_back({p.x(), p.y(), p.z()});
    curves.push_back(std::move(line));
  }
  j["features"] = {{"curves", std::move(curves)}};
  const auto& fl = r.flatness;
  j["statistics"]["flatness"] = {{"tolerance", fl.tolerance},
                                 {"tolerance_relative", fl.tolerance_relative},
                                 {"max", fl.max},
                                 {"mean", fl.mean},
                                 {"max_relative", fl.max_relative},
                                 {"mean_relative", fl.mean_relative},
                                 {"faces_above_tolerance", fl.faces_above},
                                 {"fraction_within_tolerance", fl.fraction_within},
                                 {"projection_iterations", fl.projection_iterations},
                                 {"exact_vertices", fl.exact_vertices},
                                 {"exact_ill_conditioned", fl.exact_ill_conditioned},
                                 {"exact_over_determined", fl.exact_over_determined}};
  const PanelSizes& ps = r.panel_sizes;
  j["statistics"]["panel_size"] = {
      {"diameter", {{"min", ps.min}, {"p10", ps.p10}, {"median", ps.median}, {"p90", ps.p90}, {"max", ps.max}}},
      {"faces_above_max", ps.num_above},
      {"faces_below_min", ps.num_below},
      {"above_max", ps.above},
      {"below_min", ps.below},
      {"size_multiplier", {{"min", r.guidance.min_multiplier},
                           {"max", r.guidance.max_multiplier},
                           {"clamped_vertices", r.guidance.clamped_vertices},
                           {"limited_faces", r.guidance.limited_faces},
                           {"floor", r.guidance.floor}}}};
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
  if (include_analysis && !r.analysis.face_class.empty()) {
    const auto& a = r.analysis;
    nlohmann::json cls = nlohmann::json::array(), curved = nlohmann::json::array(), kmin = nlohmann::json::array(),
                   kmax = nlohmann::json::array(), dmin = nlohmann::json::array(), dmax = nlohmann::json::array();
    for (size_t f = 0; f < a.face_class.size(); ++f) {
      cls.push_back(to_string(a.face_class[f]));
      curved.push_back(bool(a.highly_curved[f]));
      kmin.push_back(a.k_min[f]);
      kmax.push_back(a.k_max[f]);
      dmin.push_back({a.d_min[f].x(), a.d_min[f].y(), a.d_min[f].z()});
      dmax.push_back({a.d_max[f].x(), a.d_max[f].y(), a.d_max[f].z()});
    }
    j["analysis"] = {{"face_class", cls}, {"highly_curved", curved}, {"k_min", kmin}, {"k_max", kmax},
                     {"d_min", dmin}, {"d_max", dmax}};
  }
  if (include_fabrication && !r.fabrication.panels.empty()) add_fabrication_json(j, r.fabrication, r.face_type);
  return j;
}

nlohmann::json variants_to_json(const std::vector<const PipelineResult*>& results, int first_seed) {
  nlohmann::json out = nlohmann::json::array();
  for (size_t i = 0; i < results.size(); ++i) {
    nlohmann::json full = result_to_json(*results[i], true, false, false);
    out.push_back({{"seed", first_seed + static_cast<long long>(i)},
                   {"mesh", std::move(full["mesh"])},
                   {"faces", std::move(full["faces"])},
                   {"statistics", std::move(full["statistics"])},
                   {"warnings", std::move(full["warnings"])}});
  }
  return out;
}

nlohmann::json answer_to_json(const PipelineResult& first, const std::vector<PipelineResult>& more, int seed) {
  nlohmann::json j = result_to_json(first);
  if (more.empty()) return j;
  std::vector<const PipelineResult*> all{&first};
  for (const auto& r : more) all.push_back(&r);
  j["variants"] = variants_to_json(all, seed);
  return j;
}

}  // namespace dupin::api
