// The parameter table: one entry per user-facing option, with range and meaning; --help,
// GET /v1/info and request parsing are generated from it.
#include <cmath>
#include <functional>
#include <sstream>

#include "api.h"
#include "core/errors.h"

namespace dupin::api {
namespace {

struct Entry {
  OptionSpec spec;
  std::function<nlohmann::json(const PipelineOptions&)> get;
  std::function<void(PipelineOptions&, const nlohmann::json&)> set;
};

template <class T>
Entry number(std::string name, double lo, double hi, std::string text, T PipelineOptions::*group,
             double T::*field) {
  return {{name, "number", {}, lo, hi, {}, text},
          [=](const PipelineOptions& o) { return nlohmann::json((o.*group).*field); },
          [=](PipelineOptions& o, const nlohmann::json& v) { (o.*group).*field = v.get<double>(); }};
}
template <class T>
Entry integer(std::string name, double lo, double hi, std::string text, T PipelineOptions::*group,
              int T::*field) {
  return {{name, "integer", {}, lo, hi, {}, text},
          [=](const PipelineOptions& o) { return nlohmann::json((o.*group).*field); },
          [=](PipelineOptions& o, const nlohmann::json& v) { (o.*group).*field = v.get<int>(); }};
}
template <class T>
Entry boolean(std::string name, std::string text, T PipelineOptions::*group, bool T::*field) {
  return {{name, "boolean", {}, 0, 1, {}, text},
          [=](const PipelineOptions& o) { return nlohmann::json((o.*group).*field); },
          [=](PipelineOptions& o, const nlohmann::json& v) { (o.*group).*field = v.get<bool>(); }};
}

const std::vector<Entry>& entries() {
  static const std::vector<Entry> table = [] {
    std::vector<Entry> t;
    t.push_back({{"method", "string", {}, 0, 0, {"dupin", "tpi"},
                  "dupin: the paper's parametrization method; tpi: tangent-plane intersection baseline"},
                 [](const PipelineOptions& o) { return nlohmann::json(o.method == Method::Dupin ? "dupin" : "tpi"); },
                 [](PipelineOptions& o, const nlohmann::json& v) {
                   o.method = v.get<std::string>() == "tpi" ? Method::Tpi : Method::Dupin;
                 }});
    t.push_back({{"hex_size", "number", {}, 0, 1e12, {},
                  "hex diameter (vertex to vertex) in model units where the surface is flat; 0 = use target_faces"},
                 [](const PipelineOptions& o) { return nlohmann::json(o.hex_size); },
                 [](PipelineOptions& o, const nlohmann::json& v) { o.hex_size = v.get<double>(); }});
    t.push_back({{"target_faces", "integer", {}, 0, 1e6, {},
                  "wanted number of hexagons when hex_size = 0; 0 = automatic (about 0.4 x #triangles)"},
                 [](const PipelineOptions& o) { return nlohmann::json(o.target_faces); },
                 [](PipelineOptions& o, const nlohmann::json& v) { o.target_faces = v.get<int>(); }});
    t.push_back({{"stop_after", "string", {}, 0, 0, {"done", "extract", "reshape"},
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
    t.push_back({{"deterministic", "boolean", {}, 0, 1, {}, "stable orders and fixed seeds: identical input gives identical output"},
                 [](const PipelineOptions& o) { return nlohmann::json(o.deterministic); },
                 [](PipelineOptions& o, const nlohmann::json& v) { o.deterministic = v.get<bool>(); }});
    t.push_back({{"compute_distance", "boolean", {}, 0, 1, {}, "measure the distance between output and input surfaces"},
                 [](const PipelineOptions& o) { return nlohmann::json(o.compute_distance); },
                 [](PipelineOptions& o, const nlohmann::json& v) { o.compute_distance = v.get<bool>(); }});
    using P = PipelineOptions;
    t.push_back(number("curvature_radius", 0.5, 20, "normal-cycle neighbourhood radius in mean edge lengths", &P::curvature, &CurvatureOptions::radius));
    t.push_back(number("delta_min", 0, 0.9, "delta_min: bottom fraction of faces by curvature magnitude treated as planar", &P::curvature, &CurvatureOptions::delta_min));
    t.push_back(number("delta_max", 0, 0.9, "delta_max: top fraction of faces by curvature magnitude aligned as hard constraints", &P::curvature, &CurvatureOptions::delta_max));
    t.push_back(number("tau", 0, 1, "tau: a face is parabolic when min|k| < tau * max|k|", &P::curvature, &CurvatureOptions::tau));
    t.push_back(number("a", 0.01, 100, "a in f(x) = 1 + a x / kappa: anisotropy of the metric (0.1 isotropic, 50 strongly anisotropic)", &P::metric, &MetricOptions::a));
    t.push_back(number("lambda", 0, 100, "lambda: alignment weight of the field (4 lambda parabolic, 2 lambda hyperbolic, lambda elliptic)", &P::metric, &MetricOptions::lambda));
    t.push_back(number("umbilic_anisotropy", 0, 1, "elliptic faces less anisotropic than this get a proportionally smaller alignment weight and are never hard (0 = paper)", &P::metric, &MetricOptions::umbilic_anisotropy));
    t.push_back(boolean("reshape", "reshape hexagons to convex / rectangular / concave by curvature (paper 5.3)", &P::reshape, &ReshapeOptions::enabled));
    t.push_back(boolean("smooth_blend", "blend hexagon shapes smoothly across curvature regions", &P::reshape, &ReshapeOptions::smooth_blend));
    t.push_back(number("planarity_tolerance", 0, 1e12, "flatness tolerance in model units: the largest distance of a face's vertex from the face's plane (Rhino's IsPlanar(tol)); 0 = use planarity_tolerance_relative", &P::planarize, &PlanarizeOptions::tolerance));
    t.push_back(number("planarity_tolerance_relative", 1e-12, 0.1, "flatness tolerance as a fraction of each face's diameter (1e-4: 0.1 mm on a 1 m panel); used when planarity_tolerance is 0", &P::planarize, &PlanarizeOptions::tolerance_relative));
    t.push_back(boolean("exact_planes", "after planarization, put every vertex whose faces' planes meet well (normals apart by more than exact_min_angle) on their common point: those faces are flat to round-off", &P::planarize, &PlanarizeOptions::exact_planes));
    t.push_back(number("exact_min_angle", 0.01, 45, "exact_planes: smallest spread (degrees) of a vertex's face normals for which it is moved to their planes' intersection", &P::planarize, &PlanarizeOptions::exact_min_angle));
    t.push_back({{"planarize_solver", "string", {}, 0, 0, {"guided_projection", "local_global"},
                  "guided_projection: flatness as a hard constraint, to the tolerance; local_global: the soft solver alone, stopped at planarity_target (paper measure)"},
                 [](const PipelineOptions& o) {
                   return nlohmann::json(o.planarize.solver == PlanarizeSolver::LocalGlobal ? "local_global" : "guided_projection");
                 },
                 [](PipelineOptions& o, const nlohmann::json& v) {
                   o.planarize.solver = v.get<std::string>() == "local_global" ? PlanarizeSolver::LocalGlobal : PlanarizeSolver::GuidedProjection;
                 }});
    t.push_back(integer("projection_iterations", 0, 10000, "guided projection: most Gauss-Newton iterations", &P::planarize, &PlanarizeOptions::projection_iterations));
    t.push_back(integer("warm_start_iterations", 0, 100000, "guided projection: local/global iterations before it (its warm start)", &P::planarize, &PlanarizeOptions::warm_start_iterations));
    t.push_back(number("planarity_target", 0.001, 100, "local/global solver: stop when every face's paper planarity (percent) is below this", &P::planarize, &PlanarizeOptions::target_planarity));
    t.push_back(integer("planarize_iterations", 0, 100000, "local/global solver: maximum iterations", &P::planarize, &PlanarizeOptions::max_iterations));
    t.push_back(number("closeness_weight", 0, 1e6, "local/global solver: attraction to the input surface", &P::planarize, &PlanarizeOptions::w_closeness));
    t.push_back(number("fairness_weight", 0, 1e6, "local/global solver: fairness (regular hexagons)", &P::planarize, &PlanarizeOptions::w_fairness));
    t.push_back(number("surface_distance_limit", 1e-6, 1, "planarization: no vertex moves farther than this from the input surface (fraction of the bbox diagonal; grows to 0.15 x the mean edge length for big panels)", &P::planarize, &PlanarizeOptions::max_surface_distance));
    t.push_back(boolean("hold_at_distance_limit", "planarization: vertices reaching the distance limit are held on it while the rest flatten (false: stop there)", &P::planarize, &PlanarizeOptions::hold_at_distance_limit));
    t.push_back({{"planarize_method", "string", {}, 0, 0, {"plane", "quad_runs"},
                  "plane: best-fit plane per face; quad_runs: planarity of consecutive 4-vertex runs (Liu 2006)"},
                 [](const PipelineOptions& o) { return nlohmann::json(o.planarize.method == PlanarizeMethod::Plane ? "plane" : "quad_runs"); },
                 [](PipelineOptions& o, const nlohmann::json& v) {
                   o.planarize.method = v.get<std::string>() == "quad_runs" ? PlanarizeMethod::QuadRuns : PlanarizeMethod::Plane;
                 }});
    t.push_back({{"fixed_vertices", "array", {}, 0, 0, {},
                  "output vertex indices kept fixed by planarization (integers)"},
                 [](const PipelineOptions& o) { return nlohmann::json(o.planarize.fixed_vertices); },
                 [](PipelineOptions& o, const nlohmann::json& v) { o.planarize.fixed_vertices = v.get<std::vector<int>>(); }});
    t.push_back(number("sliver_fraction", 0, 0.99, "boundary cells smaller than this fraction of a full cell are merged into a neighbour", &P::extract, &ExtractOptions::sliver_fraction));
    t.push_back({{"extract_overlay", "string", {}, 0, 0, {"arrangement", "clipping"},
                  "extraction overlay: arrangement = CGAL Arrangement_2 per triangle (paper); clipping = same faces by exact clipping, faster"},
                 [](const PipelineOptions& o) {
                   return nlohmann::json(o.extract.overlay == ExtractOverlay::Clipping ? "clipping" : "arrangement");
                 },
                 [](PipelineOptions& o, const nlohmann::json& v) {
                   o.extract.overlay = v.get<std::string>() == "clipping" ? ExtractOverlay::Clipping : ExtractOverlay::Arrangement;
                 }});
    t.push_back(number("weld_tolerance", 0, 0.1, "weld input vertices closer than this fraction of the bbox diagonal", &P::validate, &ValidateOptions::weld_tolerance));
    t.push_back(integer("max_faces", 1, 1e8, "largest accepted input (triangles after triangulation)", &P::validate, &ValidateOptions::max_faces));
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
  if (s.type == "array") {
    if (!v.is_array()) throw bad("must be an array of integers");
    // Unsigned above 2^63 would read back negative, and anything above 2^31 - 1 wrap in get<int>.
    for (auto& x : v)
      if (!x.is_number_integer() || (x.is_number_unsigned() ? x.get<uint64_t>() > 2147483647u
                                                             : x.get<long long>() < 0 || x.get<long long>() > 2147483647LL))
        throw bad("must contain integers in [0, 2147483647]");
    return v;
  }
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
  if (x < s.min || x > s.max) {
    std::ostringstream m;
    m << "must be in [" << s.min << ", " << s.max << "] (got " << x << ")";
    throw bad(m.str());
  }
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

nlohmann::json describe_options() {
  nlohmann::json out = nlohmann::json::object();
  for (auto& s : option_specs()) {
    nlohmann::json d = {{"type", s.type}, {"default", s.default_value}, {"description", s.description}};
    if (s.type == "number" || s.type == "integer") {
      d["min"] = s.min;
      d["max"] = s.max;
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
    e->set(o, coerce(e->spec, it.value(), field));
  }
  validate_options(o);
  return o;
}

}  // namespace dupin::api
