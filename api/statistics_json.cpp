// MeshStatistics (stage 9's measures) → JSON: the "statistics" of a response and `dupin measure --json`.
#include "api.h"

namespace dupin::api {
namespace {

// The area fractions only where a full cell is known; else a note says why they are missing.
nlohmann::json boundary_cells_to_json(const BoundaryCellStats& b) {
  nlohmann::json j = {{"count", b.count},
                      {"distinct_shapes", b.distinct_shapes},
                      {"shape_tolerance", b.shape_tolerance},
                      {"full_cell_from", to_string(b.full_cell_source)}};
  if (b.full_cell_source == FullCellSource::None) {
    j["note"] = "no interior hexagon and no nominal cell size: area fractions left out";
    return j;
  }
  j["full_cell_area"] = b.full_cell_area;
  j["area_fraction"] = {{"min", b.fraction_min}, {"p10", b.fraction_p10}, {"median", b.fraction_median}};
  j["below_40_percent"] = b.below_40_percent;
  return j;
}

}  // namespace

nlohmann::json statistics_to_json(const MeshStatistics& s, bool per_face) {
  using nlohmann::json;
  auto degree_map = [](const std::map<int, int>& m) {
    json j = json::object();
    for (auto [k, v] : m) j[std::to_string(k)] = v;
    return j;
  };
  const auto& st = s.structure;
  const auto& d = s.distance;
  json face_types = json::object();
  for (int t = 0; t < kNumFaceTypes; ++t) face_types[to_string(FaceType(t))] = st.faces_by_type[t];
  json j = {
      {"structure",
       {{"faces_by_degree", degree_map(st.faces_by_degree)},
        {"interior_vertices_by_degree", degree_map(st.interior_vertices_by_degree)},
        {"num_faces", st.num_faces},
        {"num_vertices", st.num_vertices},
        {"num_non_hex", st.num_non_hex},
        {"num_interior_faces", st.num_interior_faces},
        {"num_interior_non_hex", st.num_interior_non_hex},
        {"face_types", face_types},
        // the interior hexagons of face_types, under their older names
        {"convex_hex", st.count(FaceType::HexConvex)},
        {"rectangular_hex", st.count(FaceType::HexRectangular)},
        {"concave_hex", st.count(FaceType::HexConcave)},
        {"euler_characteristic", st.euler_characteristic},
        {"boundary_loops", st.boundary_loops},
        {"manifold", st.manifold}}},
      {"distance",
       {{"mean", d.mean},
        {"rms", d.rms},
        {"max", d.max},
        {"mean_out_to_in", d.mean_out_to_in},
        {"max_out_to_in", d.max_out_to_in},
        {"mean_in_to_out", d.mean_in_to_out},
        {"max_in_to_out", d.max_in_to_out}}},
      {"planarity_mean", s.planarity_mean},
      {"planarity_max", s.planarity_max},
      {"fraction_planar", s.fraction_planar},
      {"plane_distance_max", s.plane_distance_max},
  };
  j["boundary_cells"] = boundary_cells_to_json(s.boundary_cells);
  if (per_face) {
    json mean = json::array(), rms = json::array(), mx = json::array(), pd = json::array();
    for (const auto& p : s.face_planarity) {
      mean.push_back(p.mean_percent);
      rms.push_back(p.rms_percent);
      mx.push_back(p.max_percent);
      pd.push_back(p.plane_distance);
    }
    j["face_planarity"] = {{"mean_percent", mean}, {"rms_percent", rms}, {"max_percent", mx}, {"plane_distance", pd}};
  }
  return j;
}

}  // namespace dupin::api
