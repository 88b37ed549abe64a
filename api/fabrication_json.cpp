// FabricationResult → the JSON result's "panels", "nodes", "beams", "panel_types" and
// "fabrication" members (docs/fabrication.md "The API").
#include <algorithm>
#include <cmath>

#include "api.h"

namespace dupin::api {
namespace {

nlohmann::json vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json vec(const Vec2& v) { return {v.x(), v.y()}; }
// NaN (a boundary beam's dihedral angle) and -1 (no face) are null on the wire.
nlohmann::json number_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }
nlohmann::json index_or_null(int i) { return i >= 0 ? nlohmann::json(i) : nlohmann::json(); }

nlohmann::json panels_json(const FabricationResult& f, const std::vector<FaceType>& face_type) {
  std::vector<const SheetPart*> part(f.panels.size(), nullptr);
  for (const auto& p : f.sheets.parts)
    if (p.id >= 0 && size_t(p.id) < part.size()) part[p.id] = &p;
  nlohmann::json out = nlohmann::json::array();
  for (const Panel& p : f.panels) {
    nlohmann::json outline = nlohmann::json::array();
    for (const auto& q : p.outline) outline.push_back(vec(q));
    nlohmann::json j = {{"id", p.id}, {"vertices", p.vertices}, {"normal", vec(p.normal)}, {"offset", p.offset},
                        {"origin", vec(p.origin)}, {"x_axis", vec(p.x_axis)}, {"y_axis", vec(p.y_axis)},
                        {"outline", outline}, {"area", p.area}, {"perimeter", p.perimeter}, {"diameter", p.diameter},
                        {"max_plane_distance", p.max_plane_distance}, {"planarity", p.planarity},
                        {"type", p.type}, {"inner_angles", p.inner_angles}, {"outer_angles", p.outer_angles}};
    if (size_t(p.id) < face_type.size()) j["face_type"] = to_string(face_type[p.id]);
    if (const SheetPart* s = part[p.id]) {
      j["sheet"] = s->sheet;
      j["sheet_offset"] = vec(s->offset);
    }
    out.push_back(std::move(j));
  }
  return out;
}

nlohmann::json nodes_json(const FabricationResult& f) {
  nlohmann::json out = nlohmann::json::array();
  for (const Node& n : f.nodes)
    out.push_back({{"id", n.id}, {"valence", n.valence}, {"boundary", n.boundary}, {"normal", vec(n.normal)},
                   {"beams", n.beams}, {"angles", n.angles}});
  return out;
}

nlohmann::json beams_json(const FabricationResult& f) {
  nlohmann::json out = nlohmann::json::array();
  for (const Beam& b : f.beams)
    out.push_back({{"id", b.id}, {"vertices", {b.vertices[0], b.vertices[1]}},
                   {"faces", {index_or_null(b.faces[0]), index_or_null(b.faces[1])}}, {"length", b.length},
                   {"dihedral_angle", number_or_null(b.dihedral_angle)}, {"node_axis_deviation", b.node_axis_deviation}});
  return out;
}

// Types by size, largest first (ties by id), at most `count`.
nlohmann::json largest_types(const std::vector<PanelType>& types, size_t count) {
  std::vector<const PanelType*> order;
  for (const auto& t : types) order.push_back(&t);
  std::stable_sort(order.begin(), order.end(), [](auto* a, auto* b) { return a->panels.size() > b->panels.size(); });
  nlohmann::json out = nlohmann::json::array();
  for (size_t i = 0; i < std::min(count, order.size()); ++i)
    out.push_back({{"type", order[i]->id}, {"count", order[i]->panels.size()}, {"representative", order[i]->representative}});
  return out;
}

}  // namespace

void add_fabrication_json(nlohmann::json& j, const FabricationResult& f, const std::vector<FaceType>& face_type) {
  j["panels"] = panels_json(f, face_type);
  j["nodes"] = nodes_json(f);
  j["beams"] = beams_json(f);
  nlohmann::json types = nlohmann::json::array();
  for (const auto& t : f.types)
    types.push_back({{"id", t.id}, {"representative", t.representative}, {"count", t.panels.size()}, {"panels", t.panels}});
  j["panel_types"] = std::move(types);
  const auto& s = f.statistics;
  j["fabrication"] = {
      {"statistics", {{"panels", f.panels.size()}, {"nodes", f.nodes.size()}, {"beams", f.beams.size()},
                      {"edge_length_min", s.edge_length_min}, {"edge_length_median", s.edge_length_median},
                      {"edge_length_max", s.edge_length_max}, {"distinct_lengths", s.distinct_lengths},
                      {"length_tolerance", s.length_tolerance}, {"panel_types", s.panel_types},
                      {"congruence_tolerance", s.congruence_tolerance}}},
      {"largest_types", largest_types(f.types, 10)},
      {"sheets", {{"count", f.sheets.num_sheets}, {"width", f.sheets.width}, {"height", f.sheets.height},
                  {"spacing", f.sheets.spacing}, {"text_height", f.sheets.text_height}}}};
}

nlohmann::json fabrication_to_json(const PipelineResult& r) {
  nlohmann::json j = nlohmann::json::object();
  add_fabrication_json(j, r.fabrication, r.face_type);
  return j;
}

}  // namespace dupin::api
