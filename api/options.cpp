// The parameter table: one entry per user-facing option, with its meaning; --help, GET /v1/info
// and request parsing are generated from it. Numeric ranges are the stages' tables
// (core/option_range.h), looked up by member.
#include <array>
#include <climits>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "api.h"
#include "core/errors.h"
#include "io/json_stream.h"

namespace dupin::api {
namespace {

struct Entry {
  OptionSpec spec;
  std::function<nlohmann::json(const PipelineOptions&)> get;
  std::function<void(PipelineOptions&, const nlohmann::json&)> set;
  //! Reads a value of its own form (a list of pairs or polylines; as_sent: `set` reads it and names
  //! the bad item); empty: coerce() by type.
  std::function<nlohmann::json(const nlohmann::json&, const std::string& field)> parse = {};
};

// A list param as any channel sends it: a JSON array (body), or that array as JSON text (query
// string, CLI flag, Hops text).
nlohmann::json as_list(const nlohmann::json& v, const std::string& name, const std::string& form) {
  nlohmann::json list = v;
  bool malformed = false;  // depth-bounded like a body: the text may be as long as a query string
  if (v.is_string()) list = parse_json_bounded(v.get_ref<const std::string&>(), "params", "params." + name, kMaxJsonDepth, -1, &malformed);
  if (!list.is_array())
    throw InvalidInput("params: " + name + " must be a list of " + form + " (a JSON array, or its JSON text)",
                       "params." + name);
  return list;
}

// feature_edges: [[i, j], ...] of input vertex indices.
nlohmann::json parse_feature_edges(const nlohmann::json& v, const std::string& field) {
  const nlohmann::json list = as_list(v, "feature_edges", "[i, j] vertex index pairs");
  for (size_t k = 0; k < list.size(); ++k) {
    const std::string item = "feature_edges[" + std::to_string(k) + "]";
    const auto& e = list[k];
    bool ok = e.is_array() && e.size() == 2;
    for (size_t i = 0; ok && i < 2; ++i)
      ok = e[i].is_number_integer() && (e[i].is_number_unsigned() ? e[i].get<uint64_t>() <= uint64_t(INT_MAX)
                                                                  : e[i].get<long long>() >= 0 && e[i].get<long long>() <= INT_MAX);
    if (!ok)
      throw InvalidInput("params: " + item + " must be a pair [i, j] of vertex indices in [0, " +
                             std::to_string(INT_MAX) + "] (got " + e.dump() + ")",
                         field + "[" + std::to_string(k) + "]");
  }
  return list;
}

// Polylines (feature_polylines, guide_curves): [[[x, y, z], ...], ...], finite coordinates, two
// points or more each; `field` is "params.<name>".
nlohmann::json parse_polylines(const nlohmann::json& v, const std::string& field) {
  const std::string name = field.rfind("params.", 0) == 0 ? field.substr(7) : field;
  const nlohmann::json list = as_list(v, name, "polylines, each a list of [x, y, z] points");
  for (size_t k = 0; k < list.size(); ++k) {
    const std::string line = name + "[" + std::to_string(k) + "]";
    if (!list[k].is_array() || list[k].size() < 2)
      throw InvalidInput("params: " + line + " must be a list of at least two [x, y, z] points", field + "[" + std::to_string(k) + "]");
    for (size_t i = 0; i < list[k].size(); ++i) {
      const auto& p = list[k][i];
      bool ok = p.is_array() && p.size() == 3;
      for (size_t c = 0; ok && c < 3; ++c) ok = p[c].is_number() && std::isfinite(p[c].get<double>());
      if (!ok)
        throw InvalidInput("params: " + line + "[" + std::to_string(i) + "] must be a point [x, y, z] of finite numbers (got " +
                               p.dump() + ")",
                           field + "[" + std::to_string(k) + "][" + std::to_string(i) + "]");
    }
  }
  return list;
}

// The plan direction at `degrees` from +X towards +Y: [cos, sin, 0], exact at multiples of 90°
// (so that 90 and [0, 1, 0] are one request).
nlohmann::json plan_direction(double degrees) {
  const double turn = std::fmod(degrees, 360.0) + (degrees < 0 ? 360.0 : 0.0);
  if (turn == 0 || turn == 360) return nlohmann::json::array({1.0, 0.0, 0.0});
  if (turn == 90) return nlohmann::json::array({0.0, 1.0, 0.0});
  if (turn == 180) return nlohmann::json::array({-1.0, 0.0, 0.0});
  if (turn == 270) return nlohmann::json::array({0.0, -1.0, 0.0});
  const double a = turn * (3.14159265358979323846 / 180);
  return nlohmann::json::array({std::cos(a), std::sin(a), 0.0});
}

// orientation: a direction [x, y, z] of finite numbers ([0, 0, 0] for none), or an angle in
// degrees in plan (one number: the rows at that angle from +X towards +Y, seen from +Z); as JSON
// or as text (query strings, the CLI): its JSON or the bare comma-separated list ("1,0,0", "30").
nlohmann::json parse_direction(const nlohmann::json& v, const std::string& field) {
  nlohmann::json d = v;
  if (v.is_string()) {
    const std::string& text = v.get_ref<const std::string&>();
    const size_t first = text.find_first_not_of(" \t");
    d = nlohmann::json::parse(first != std::string::npos && text[first] == '[' ? text : "[" + text + "]", nullptr, false);
  }
  if (d.is_array() && d.size() == 1) d = d[0];
  if (d.is_number() && std::isfinite(d.get<double>())) return plan_direction(d.get<double>());
  bool ok = d.is_array() && d.size() == 3;
  for (size_t c = 0; ok && c < 3; ++c) ok = d[c].is_number() && std::isfinite(d[c].get<double>());
  if (!ok)
    throw InvalidInput("params: " + field.substr(7) + " must be a direction [x, y, z] of finite numbers or an angle in "
                       "degrees in plan (got " + v.dump() + ")", field);
  return d;
}

std::vector<std::vector<Vec3>> polylines_from_json(const nlohmann::json& v) {
  std::vector<std::vector<Vec3>> lines;
  for (const auto& line : v) {
    lines.emplace_back();
    for (const auto& p : line) lines.back().emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  }
  return lines;
}

nlohmann::json polylines_to_json(const std::vector<std::vector<Vec3>>& lines) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& line : lines) {
    out.push_back(nlohmann::json::array());
    for (const auto& p : line) out.back().push_back({p.x(), p.y(), p.z()});
  }
  return out;
}

// A numeric option of `group(options)`: name, type and range are its stage table's entry, so a
// request parameter without one, or with a range an int cannot hold, fails at the table's first use.
template <class T, class M, class Group>
Entry numeric(M T::*field, Group group, std::string text) {
  const OptionRange<T>* r = find_option(field);
  if (!r || r->use != OptionUse::Param) throw std::logic_error("api: an option has no request-parameter range");
  if (std::is_same_v<M, int> && !(r->range.min >= INT_MIN && r->range.max <= INT_MAX))
    throw std::logic_error(std::string("api: the range of ") + r->name + " does not fit an int");
  const Range& g = r->range;
  return {{r->name, std::is_same_v<M, int> ? "integer" : "number", {}, g.min, g.max, g.min_open, g.max_open, {}, text},
          [=](const PipelineOptions& o) { return nlohmann::json(group(o).*field); },
          [=](PipelineOptions& o, const nlohmann::json& v) { group(o).*field = v.get<M>(); }};
}
template <class T, class M>
Entry number(T PipelineOptions::*group, M T::*field, std::string text) {
  return numeric(field, [group](auto& o) -> auto& { return o.*group; }, std::move(text));
}
template <class M>
Entry number(M PipelineOptions::*field, std::string text) {
  return numeric(field, [](auto& o) -> auto& { return o; }, std::move(text));
}
template <class T>
Entry boolean(std::string name, std::string text, T PipelineOptions::*group, bool T::*field) {
  return {{name, "boolean", {}, 0, 1, false, false, {}, text},
          [=](const PipelineOptions& o) { return nlohmann::json((o.*group).*field); },
          [=](PipelineOptions& o, const nlohmann::json& v) { (o.*group).*field = v.get<bool>(); }};
}

// Size guidance (docs/guidance.md "Panel size"): the per-vertex arrays and attractors parse
// themselves (guidance_json.cpp), so a bad item is named by its index.
nlohmann::json as_sent(const nlohmann::json& v, const std::string&) { return v; }

void add_guidance_entries(std::vector<Entry>& t) {
  using P = PipelineOptions;
  auto array_entry = [](const char* name, std::vector<double> GuidanceOptions::*field, const char* text) {
    return Entry{{name, "array", {}, 0, 0, false, false, {}, text},
                 [=](const P& o) { return nlohmann::json(o.guidance.*field); },
                 [=](P& o, const nlohmann::json& v) { o.guidance.*field = parse_number_list(v, name); },
                 as_sent};
  };
  t.push_back(array_entry("size_field", &GuidanceOptions::size_field,
                          "target hex diameter per input vertex (model units, > 0; an array, or a comma-separated list); "
                          "sets the global size to its median when hex_size is 0"));
  t.push_back(array_entry("size_multiplier", &GuidanceOptions::size_multiplier,
                          "factor on the global hex size per input vertex (> 0, 1 = the global size; an array, or a "
                          "comma-separated list); not with size_field"));
  t.push_back({{"attractors", "array", {}, 0, 0, false, false, {},
                "smaller (or larger) cells near points and polylines: [{\"points\": [[x,y,z],...], \"radius\": r, "
                "\"factor\": 0.5, \"falloff\": \"linear\"|\"smooth\"}, ...] (model units); the factor at the "
                "attractor, 1 from the radius on"},
               [](const P& o) { return attractors_to_json(o.guidance.attractors); },
               [](P& o, const nlohmann::json& v) { o.guidance.attractors = parse_attractors(v); },
               as_sent});
  t.push_back({{"attractor_combine", "string", {}, 0, 0, false, false, {"min", "product"},
                "how several attractors' factors combine at a vertex (the result multiplies the size field's)"},
               [](const P& o) { return nlohmann::json(o.guidance.combine == AttractorCombine::Product ? "product" : "min"); },
               [](P& o, const nlohmann::json& v) {
                 o.guidance.combine = v.get<std::string>() == "product" ? AttractorCombine::Product : AttractorCombine::Min;
               }});
  t.push_back(number(&P::guidance, &GuidanceOptions::max_panel_diameter,
                     "largest panel diameter wanted (model units, 0 = off): caps the cells' size; faces above it are reported"));
  t.push_back(number(&P::guidance, &GuidanceOptions::min_panel_diameter,
                     "smallest panel diameter wanted (model units, 0 = off): floors the cells' size; faces below it are reported"));
}

const std::vector<Entry>& entries() {
  static const std::vector<Entry> table = [] {
    std::vector<Entry> t;
    t.push_back({{"method", "string", {}, 0, 0, false, false, {"dupin", "tpi"},
                  "dupin: the paper's parametrization method; tpi: tangent-plane intersection baseline"},
                 [](const PipelineOptions& o) { return nlohmann::json(o.method == Method::Dupin ? "dupin" : "tpi"); },
                 [](PipelineOptions& o, const nlohmann::json& v) {
                   o.method = v.get<std::string>() == "tpi" ? Method::Tpi : Method::Dupin;
                 }});
    using P = PipelineOptions;
    t.push_back(number(&P::hex_size, "hex diameter (vertex to vertex) in model units where the surface is flat; 0 = use target_faces"));
    t.push_back(number(&P::target_faces, "wanted number of hexagons when hex_size = 0; 0 = automatic (about 0.4 x #triangles)"));
    t.push_back(number(&P::variant, "layout alternative: another seed moves the lattice, turns the rows where nothing "
                                    "guides them (flat or umbilic parts without orientation), turns the hexagons of "
                                    "elliptic (dome-like) parts where that adds no singularity and, where singularities "
                                    "pin the lattice, rounds one of its integer choices the other way; cell size and "
                                    "shape class stay; 0 = the plain layout; with variants, the first seed"));
    t.push_back({{"stop_after", "string", {}, 0, 0, false, false, {"done", "extract", "reshape"},
                  "stop after this stage and return its (unplanarized) mesh"},
                 [](const PipelineOptions& o) {
                   return nlohmann::json(o.stop_after == StopAfter::Extract   ? "extract"
                                         : o.stop_after == StopAfter::Reshape ? "reshape"
                                                                              : "done");
                 },
                 [](PipelineOptions& o, const nlohmann::json& v) {
                   auto s = v.get<std::string>();
                   o.stop_after = s == "extract" ? StopAfter::Extract : s == "reshape" ? StopAfter::Reshape : StopAfter::Done;
                 }});
    t.push_back({{"deterministic", "boolean", {}, 0, 1, false, false, {}, "stable orders and fixed seeds: identical input gives identical output"},
                 [](const PipelineOptions& o) { return nlohmann::json(o.deterministic); },
                 [](PipelineOptions& o, const nlohmann::json& v) { o.deterministic = v.get<bool>(); }});
    t.push_back({{"compute_distance", "boolean", {}, 0, 1, false, false, {}, "measure the distance between output and input surfaces"},
                 [](const PipelineOptions& o) { return nlohmann::json(o.compute_distance); },
                 [](PipelineOptions& o, const nlohmann::json& v) { o.compute_distance = v.get<bool>(); }});
    t.push_back(boolean("detect_features", "treat edges sharper than feature_angle as creases: cells are split along them, panels never bend over them, vertices on them stay on them", &P::features, &FeatureOptions::detect));
    t.push_back(number(&P::features, &FeatureOptions::angle_deg, "an edge whose faces' normals differ by this many degrees (half a degree less counts: a fold drawn at exactly this angle is found) is a crease, and edges continuing a crease join it from 3/4 of this angle (with detect_features)"));
    t.push_back(boolean("align_features", "rows of cells run along the feature curves (the field's lattice axis is held to them), so the cells beside a crease are cut alike", &P::field, &FieldOptions::align_features));
    t.push_back(boolean("align_boundary", "rows of cells run along the boundary of an open mesh (the field's lattice axis is held to it), so the boundary cells repeat a few shapes", &P::field, &FieldOptions::align_boundary));
    t.push_back({{"feature_edges", "array", {}, 0, 0, false, false, {},
                  "feature edges the output follows like creases, as [[i, j], ...]: pairs of input vertex indices that are edges of the (welded) input; with detect_features or without"},
                 [](const PipelineOptions& o) { return nlohmann::json(o.features.edges); },
                 [](PipelineOptions& o, const nlohmann::json& v) { o.features.edges = v.get<std::vector<std::array<int, 2>>>(); },
                 parse_feature_edges});
    t.push_back({{"feature_polylines", "array", {}, 0, 0, false, false, {},
                  "feature curves the output follows like creases, as [[[x, y, z], ...], ...] in model units: each point snaps to the nearest vertex of its closest input triangle (at most 5 % of the bbox diagonal away), consecutive ones are joined by the mesh edges closest to the straight segment between them"},
                 [](const PipelineOptions& o) { return polylines_to_json(o.feature_polylines); },
                 [](PipelineOptions& o, const nlohmann::json& v) { o.feature_polylines = polylines_from_json(v); },
                 parse_polylines});
    t.push_back({{"guide_curves", "array", {}, 0, 0, false, false, {},
                  "guide strokes [[[x, y, z], ...], ...] in model units: within guide_radius of a curve the rows of cells run along it"},
                 [](const PipelineOptions& o) { return polylines_to_json(o.field.guide_curves); },
                 [](PipelineOptions& o, const nlohmann::json& v) { o.field.guide_curves = polylines_from_json(v); },
                 parse_polylines});
    t.push_back(number(&P::field, &FieldOptions::guide_radius, "width of a guide curve's band each side, model units; 0 = 1.5 cell diameters"));
    t.push_back(number(&P::field, &FieldOptions::guide_weight, "pull of a guide curve on the rows, relative to the curvature's on an average face"));
    t.push_back(boolean("guide_hard", "guide curves are hard constraints inside their band (the rows follow them exactly)", &P::field, &FieldOptions::guide_hard));
    t.push_back({{"orientation", "array", {}, 0, 0, false, false, {},
                  "direction [x, y, z] the rows of cells follow where the surface is planar or nearly umbilic (its tangent part), or "
                  "one number: an angle in degrees in plan, the rows at that angle from +X towards +Y seen from +Z (90 = [0, 1, 0]); [0, 0, 0] = none"},
                 [](const PipelineOptions& o) { const Vec3& d = o.field.orientation; return nlohmann::json::array({d.x(), d.y(), d.z()}); },
                 [](PipelineOptions& o, const nlohmann::json& v) { o.field.orientation = Vec3(v[0].get<double>(), v[1].get<double>(), v[2].get<double>()); },
                 parse_direction});
    t.push_back(number(&P::curvature, &CurvatureOptions::radius, "normal-cycle neighbourhood radius in mean edge lengths"));
    t.push_back(number(&P::curvature, &CurvatureOptions::delta_min, "delta_min: bottom fraction of faces by curvature magnitude treated as planar"));
    t.push_back(number(&P::curvature, &CurvatureOptions::delta_max, "delta_max: top fraction of faces by curvature magnitude aligned as hard constraints"));
    t.push_back(number(&P::curvature, &CurvatureOptions::tau, "tau: a face is parabolic when min|k| < tau * max|k|"));
    t.push_back(number(&P::metric, &MetricOptions::a, "a in f(x) = 1 + a x / kappa: anisotropy of the metric (0.1 isotropic, 50 strongly anisotropic)"));
    t.push_back(number(&P::metric, &MetricOptions::lambda, "lambda: alignment weight of the field (4 lambda parabolic, 2 lambda hyperbolic, lambda elliptic)"));
    t.push_back(number(&P::metric, &MetricOptions::umbilic_anisotropy, "elliptic faces less anisotropic than this get a proportionally smaller alignment weight and are never hard (0 = paper)"));
    t.push_back(boolean("reshape", "reshape hexagons to convex / rectangular / concave by curvature (paper 5.3)", &P::reshape, &ReshapeOptions::enabled));
    t.push_back(boolean("smooth_blend", "blend hexagon shapes smoothly across curvature regions", &P::reshape, &ReshapeOptions::smooth_blend));
    t.push_back(number(&P::planarize, &PlanarizeOptions::tolerance, "flatness tolerance in model units: the largest distance of a face's vertex from the face's plane (Rhino's IsPlanar(tol)); 0 = use planarity_tolerance_relative"));
    t.push_back(number(&P::planarize, &PlanarizeOptions::tolerance_relative, "flatness tolerance as a fraction of each face's diameter (1e-4: 0.1 mm on a 1 m panel); used when planarity_tolerance is 0"));
    t.push_back(boolean("exact_planes", "after planarization, put every vertex whose faces' planes meet well (normals apart by more than exact_min_angle) on their common point: those faces are flat to round-off", &P::planarize, &PlanarizeOptions::exact_planes));
    t.push_back(number(&P::planarize, &PlanarizeOptions::exact_min_angle, "exact_planes: smallest spread (degrees) of a vertex's face normals for which it is moved to their planes' intersection"));
    t.push_back({{"planarize_solver", "string", {}, 0, 0, false, false, {"guided_projection", "local_global"},
                  "guided_projection: flatness as a hard constraint, to the tolerance; local_global: the soft solver alone, stopped at planarity_target (paper measure)"},
                 [](const PipelineOptions& o) {
                   return nlohmann::json(o.planarize.solver == PlanarizeSolver::LocalGlobal ? "local_global" : "guided_projection");
                 },
                 [](PipelineOptions& o, const nlohmann::json& v) {
                   o.planarize.solver = v.get<std::string>() == "local_global" ? PlanarizeSolver::LocalGlobal : PlanarizeSolver::GuidedProjection;
                 }});
    t.push_back(number(&P::planarize, &PlanarizeOptions::projection_iterations, "guided projection: most Gauss-Newton iterations"));
    t.push_back(number(&P::planarize, &PlanarizeOptions::warm_start_iterations, "guided projection: local/global iterations before it (its warm start)"));
    t.push_back(number(&P::planarize, &PlanarizeOptions::target_planarity, "local/global solver: stop when every face's paper planarity (percent) is below this"));
    t.push_back(number(&P::planarize, &PlanarizeOptions::max_iterations, "local/global solver: maximum iterations"));
    t.push_back(number(&P::planarize, &PlanarizeOptions::w_closeness, "local/global solver: attraction to the input surface"));
    t.push_back(number(&P::planarize, &PlanarizeOptions::w_fairness, "local/global solver: fairness (regular hexagons)"));
    t.push_back(number(&P::planarize, &PlanarizeOptions::max_surface_distance, "planarization: no vertex moves farther than this from the input surface (fraction of the bbox diagonal; grows to 0.15 x the mean edge length for big panels)"));
    t.push_back(boolean("hold_at_distance_limit", "planarization: vertices reaching the distance limit are held on it while the rest flatten (false: stop there)", &P::planarize, &PlanarizeOptions::hold_at_distance_limit));
    t.push_back({{"planarize_method", "string", {}, 0, 0, false, false, {"plane", "quad_runs"},
                  "plane: best-fit plane per face; quad_runs: planarity of consecutive 4-vertex runs (Liu 2006)"},
                 [](const PipelineOptions& o) { return nlohmann::json(o.planarize.method == PlanarizeMethod::Plane ? "plane" : "quad_runs"); },
                 [](PipelineOptions& o, const nlohmann::json& v) {
                   o.planarize.method = v.get<std::string>() == "quad_runs" ? PlanarizeMethod::QuadRuns : PlanarizeMethod::Plane;
                 }});
    t.push_back({{"fixed_vertices", "array", {}, 0, 0, false, false, {},
                  "output vertex indices kept fixed by planarization (an array of integers, or a comma-separated list)"},
                 [](const PipelineOptions& o) { return nlohmann::json(o.planarize.fixed_vertices); },
                 [](PipelineOptions& o, const nlohmann::json& v) { o.planarize.fixed_vertices = v.get<std::vector<int>>(); }});
    t.push_back(number(&P::extract, &ExtractOptions::sliver_fraction, "boundary cells smaller than this fraction of a full cell are merged into a neighbour"));
    t.push_back({{"extract_overlay", "string", {}, 0, 0, false, false, {"arrangement", "clipping"},
                  "extraction overlay: clipping = exact clipping of each triangle by the cells near it (default); arrangement = CGAL Arrangement_2 per triangle (the paper's way): the same faces, 4-6x slower"},
                 [](const PipelineOptions& o) {
                   return nlohmann::json(o.extract.overlay == ExtractOverlay::Clipping ? "clipping" : "arrangement");
                 },
                 [](PipelineOptions& o, const nlohmann::json& v) {
                   o.extract.overlay = v.get<std::string>() == "clipping" ? ExtractOverlay::Clipping : ExtractOverlay::Arrangement;
                 }});
    // The fabrication stage's (it runs with include=fabrication, or when cut sheets are asked for).
    t.push_back(number(&P::fabricate, &FabricateOptions::congruence_tolerance, "fabrication: panels whose flat outlines match within this (model units; rotations and mirror images count) are one panel type; 0 = 1e-3 x the mean edge length"));
    t.push_back(number(&P::fabricate, &FabricateOptions::length_tolerance, "fabrication: beam lengths within this (model units) count as one length; 0 = congruence_tolerance"));
    t.push_back(number(&P::fabricate, &FabricateOptions::sheet_width, "fabrication: cut-sheet width in model units; 0 = a square sheet of 10 median panel diameters (or the widest part)"));
    t.push_back(number(&P::fabricate, &FabricateOptions::sheet_height, "fabrication: cut-sheet height in model units; 0 = sheet_width"));
    t.push_back(number(&P::fabricate, &FabricateOptions::sheet_spacing, "fabrication: gap between parts on a sheet and to its border, model units; 0 = 5 % of the median panel diameter"));
    t.push_back(number(&P::fabricate, &FabricateOptions::joint_width, "fabrication: gap between neighbouring panels; cut outlines are offset inward by half of it (model units)"));
    add_guidance_entries(t);
    t.push_back(number(&P::validate, &ValidateOptions::weld_tolerance, "weld input vertices closer than this fraction of the bbox diagonal"));
    t.push_back(number(&P::validate, &ValidateOptions::max_faces, "largest accepted input (triangles after triangulation)"));
    PipelineOptions defaults;
    for (auto& e : t) e.spec.default_value = e.get(defaults);
    return t;
  }();
  return table;
}

// Query strings deliver every value as a string: convert to the declared type.
nlohmann::json coerce(const OptionSpec& s, const nlohmann::json& v, const std::string& field) {
  auto bad = [&](const std::string& why) -> InvalidInput {
    std::ostringstream m;
    m << "params: " << s.name << " " << why;
    return InvalidInput(m.str(), field);
  };
  if (s.type == "string") {
    if (!v.is_string()) throw bad("must be a string, one of its choices");
    auto str = v.get<std::string>();
    bool ok = false;
    for (auto& c : s.choices) ok |= c == str;
    if (!ok) {
      std::string list;
      for (auto& c : s.choices) list += (list.empty() ? "" : ", ") + c;
      throw bad("must be one of " + list + " (got '" + str + "')");
    }
    return v;
  }
  if (s.type == "array") return parse_vertex_list(v, s.name);
  if (s.type == "boolean") {
    if (v.is_boolean()) return v;
    if (v.is_string()) {
      auto str = v.get<std::string>();
      if (str == "true" || str == "1") return true;
      if (str == "false" || str == "0") return false;
    }
    // Compared as 64-bit: get<int>() would wrap 4294967296 to 0 (false).
    if (v.is_number_unsigned() && v.get<uint64_t>() <= 1) return v.get<uint64_t>() == 1;
    if (v.is_number_integer() && !v.is_number_unsigned() && (v.get<long long>() == 0 || v.get<long long>() == 1))
      return v.get<long long>() == 1;
    throw bad("must be a boolean");
  }
  double x;
  if (v.is_number()) {
    x = v.get<double>();
  } else if (v.is_string()) {
    // Decimal only: strtod alone would read "0x10" as 16 and " 5" as 5.
    const auto& str = v.get_ref<const std::string&>();
    long long i = 0;
    if (s.type == "integer" ? !parse_integer(str, &i) : !parse_decimal(str, &x))
      throw bad("must be a decimal " + s.type + " (got '" + str + "')");
    if (s.type == "integer") x = static_cast<double>(i);
  } else {
    throw bad("must be a " + s.type);
  }
  if (!std::isfinite(x)) throw bad("must be finite");
  if (s.type == "integer" && x != std::floor(x)) throw bad("must be an integer");
  const Range range{s.min, s.max, s.min_exclusive, s.max_exclusive};
  if (!range.contains(x)) throw bad("must be " + range.text() + " (got " + format_number(x) + ")");
  if (s.type == "integer") return static_cast<long long>(x);
  return x;
}

}  // namespace

const std::vector<OptionSpec>& option_specs() {
  static const std::vector<OptionSpec> specs = [] {
    std::vector<OptionSpec> s;
    for (auto& e : entries()) s.push_back(e.spec);
    return s;
  }();
  return specs;
}

std::vector<int> parse_vertex_list(const nlohmann::json& v, const std::string& name) {
  constexpr long long kMaxIndex = std::numeric_limits<int>::max();
  auto bad = [&](size_t i, const std::string& got) {
    const std::string item = name + "[" + std::to_string(i) + "]";
    return InvalidInput("params: " + item + " must be a vertex index in [0, " + std::to_string(kMaxIndex) +
                            "] (got " + got + ")",
                        "params." + item);
  };
  std::vector<int> out;
  if (v.is_array()) {
    for (size_t i = 0; i < v.size(); ++i) {
      const auto& x = v[i];
      // Compared as 64-bit: unsigned above 2^63 would read back negative, get<int> wrap above 2^31 - 1.
      if (!x.is_number_integer() || (x.is_number_unsigned() ? x.get<uint64_t>() > uint64_t(kMaxIndex)
                                                             : x.get<long long>() < 0 || x.get<long long>() > kMaxIndex))
        throw bad(i, x.is_structured() ? std::string("an ") + x.type_name() : x.dump());
      out.push_back(x.get<int>());
    }
    return out;
  }
  if (!v.is_string())
    throw InvalidInput("params: " + name + " must be an array of vertex indices or a comma-separated list of them",
                       "params." + name);
  const std::string& list = v.get_ref<const std::string&>();
  size_t begin = 0;
  for (size_t i = 0; begin <= list.size(); ++i) {
    size_t end = list.find(',', begin);
    if (end == std::string::npos) end = list.size();
    std::string item = list.substr(begin, end - begin);
    const size_t b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    item = b == std::string::npos ? "" : item.substr(b, e - b + 1);
    long long k = -1;
    if (!item.empty() && (!parse_integer(item, &k) || k < 0 || k > kMaxIndex)) throw bad(i, "'" + item + "'");
    if (!item.empty()) out.push_back(static_cast<int>(k));
    begin = end + 1;
  }
  return out;
}

nlohmann::json describe_options() {
  nlohmann::json out = nlohmann::json::object();
  for (auto& s : option_specs()) {
    nlohmann::json d = {{"type", s.type}, {"default", s.default_value}, {"description", s.description}};
    if (s.type == "number" || s.type == "integer") {
      d["min"] = s.min;
      d["max"] = s.max;
      if (s.min_exclusive) d["min_exclusive"] = true;
      if (s.max_exclusive) d["max_exclusive"] = true;
    }
    if (!s.choices.empty()) d["choices"] = s.choices;
    out[s.name] = d;
  }
  return out;
}

PipelineOptions options_from_json(const nlohmann::json& params) {
  PipelineOptions o;
  if (params.is_null()) return o;
  if (!params.is_object()) throw InvalidInput("params: must be an object", "params");
  for (auto it = params.begin(); it != params.end(); ++it) {
    const Entry* e = nullptr;
    for (auto& x : entries())
      if (x.spec.name == it.key()) e = &x;
    std::string field = "params." + it.key();
    if (!e) {
      std::string known;
      for (auto& x : entries()) known += (known.empty() ? "" : ", ") + x.spec.name;
      throw InvalidInput("params: unknown parameter '" + it.key() + "'; known: " + known, field);
    }
    e->set(o, e->parse ? e->parse(it.value(), field) : coerce(e->spec, it.value(), field));
  }
  validate_options(o);
  return o;
}

}  // namespace dupin::api
