// Grasshopper Hops compatibility: metadata and solve translation for the remesh component
// (api layer, docs/architecture.md "Layers").
#include "hops.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>

#include "api.h"
#include "core/errors.h"
#include "io/json_stream.h"

namespace dupin::api::hops {
namespace {

// The pipeline parameters exposed as Hops inputs. Type, default, range and description come
// from option_specs(), so nothing here is written twice.
const std::vector<std::pair<std::string, std::string>>& exposed() {
  static const std::vector<std::pair<std::string, std::string>> e = {
      {"Method", "method"},
      {"HexSize", "hex_size"},
      {"TargetFaces", "target_faces"},
      {"Anisotropy", "a"},
      {"PlanarityTarget", "planarity_target"},
      {"Reshape", "reshape"},
      {"Deterministic", "deterministic"},
      {"TimeoutS", "timeout_s"},
      {"AttractorCombine", "attractor_combine"},
      {"GuideRadius", "guide_radius"},
      {"GuideWeight", "guide_weight"},
      {"GuideHard", "guide_hard"},
      {"MaxPanelDiameter", "max_panel_diameter"},
      {"MinPanelDiameter", "min_panel_diameter"},
  };
  return e;
}

const OptionSpec* spec_of(const std::string& name) {
  for (auto& s : option_specs())
    if (s.name == name) return &s;
  return nullptr;
}

std::string param_type(const std::string& t) {
  if (t == "number") return "Number";
  if (t == "integer") return "Integer";
  if (t == "boolean") return "Boolean";
  return "Text";
}

// "HexSize", "hexsize", "hex_size" all name the same input.
std::string norm(const std::string& s) {
  std::string o;
  for (char c : s)
    if (c != '_' && c != ' ') o += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return o;
}

// The .NET type of one item of a Hops parameter (what its "type" fields carry).
std::string result_type(const std::string& param_type) {
  if (param_type == "Point") return "Rhino.Geometry.Point3d";
  if (param_type == "Vector") return "Rhino.Geometry.Vector3d";
  if (param_type == "Integer") return "System.Int32";
  if (param_type == "Number") return "System.Double";
  if (param_type == "Boolean") return "System.Boolean";
  return "System.String";
}

constexpr int kList = 2147483647;  // AtMost of a list parameter (Hops: the largest 32-bit int)

// A Hops parameter as the reference Hops server describes one: AtLeast/AtMost 1/1 an item,
// 1/2^31-1 a list, -1/-1 a tree; optional inputs have AtLeast 0.
nlohmann::json param(const std::string& name, const std::string& nick, const std::string& desc,
                     const std::string& type, int at_least, int at_most) {
  return {{"Name", name},       {"Nickname", nick},        {"Description", desc},
          {"ParamType", type},  {"ResultType", result_type(type)},
          {"AtLeast", at_least}, {"AtMost", at_most},      {"TreeAccess", at_least < 0}};
}

// The Stats output as a Panel shows it: one "name: value" line per statistic, nested groups
// flattened to dotted names (the JSON itself is the StatsJSON output).
void stats_lines(const nlohmann::json& j, const std::string& prefix, std::string& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it.value().is_object()) {
      stats_lines(it.value(), key, out);
    } else {
      out += key + ": " + (it.value().is_string() ? it.value().get<std::string>() : it.value().dump()) + "\n";
    }
  }
}

double as_number(const nlohmann::json& v, const std::string& field) {
  if (v.is_number()) return v.get<double>();
  double x = 0;
  if (v.is_string() && parse_decimal(v.get_ref<const std::string&>(), &x)) return x;
  throw InvalidInput("hops: " + field + " must be a number", field);
}

// Branches of a tree in path order (so {10} comes after {9}).
std::vector<std::pair<std::vector<int>, const nlohmann::json*>> branches(const nlohmann::json& tree,
                                                                         const std::string& name) {
  if (!tree.is_object()) throw InvalidInput("hops: " + name + " needs an \"InnerTree\" object", name);
  std::vector<std::pair<std::vector<int>, const nlohmann::json*>> out;
  for (auto it = tree.begin(); it != tree.end(); ++it) {
    if (!it.value().is_array())
      throw InvalidInput("hops: " + name + " branch " + it.key() + " must be a list", name + it.key());
    out.emplace_back(parse_path(it.key(), name), &it.value());
  }
  std::sort(out.begin(), out.end(), [](auto& a, auto& b) { return a.first < b.first; });
  return out;
}

std::string path_key(int i) {
  // Appended, not "{" + ...: GCC 12 flags the prepend of a literal with a false -Wrestrict.
  std::string key = "{";
  key += std::to_string(i);
  key += '}';
  return key;
}

nlohmann::json item(const char* type, const nlohmann::json& value) { return {{"type", type}, {"data", value.dump()}}; }

}  // namespace

// `data` is a JSON-encoded string; Hops sends "1.5", "true", "\"text\"" or a point object.
// Some clients send the bare value instead: accept it too.
nlohmann::json decode_item(const nlohmann::json& item, const std::string& field) {
  if (!item.is_object() || !item.contains("data"))
    throw InvalidInput("hops: " + field + " must be an object {\"type\", \"data\"}", field);
  const auto& d = item["data"];
  if (!d.is_string()) return d;
  // Depth-bounded as the body is: the decoded value is copied and dumped (both recursive).
  bool malformed = false;
  nlohmann::json v = parse_json_bounded(d.get_ref<const std::string&>(), "hops", field, kMaxJsonDepth, -1, &malformed);
  return malformed ? d : v;  // malformed: an unquoted string ("dupin")
}

std::vector<int> parse_path(const std::string& key, const std::string& field) {
  std::string s = key;
  if (!s.empty() && s.front() == '{') {
    if (s.back() != '}') throw InvalidInput("hops: bad tree path '" + key + "'", field);
    s = s.substr(1, s.size() - 2);
  }
  std::vector<int> out;
  std::stringstream ss(s);
  std::string part;
  while (std::getline(ss, part, ';')) {
    long long v = -1;
    if (!parse_integer(part, &v) || v < 0 || v > 2147483647LL)
      throw InvalidInput("hops: bad tree path '" + key + "'", field);
    out.push_back(static_cast<int>(v));
  }
  if (out.empty()) throw InvalidInput("hops: bad tree path '" + key + "'", field);
  return out;
}

namespace {

// A point or vector item {"X", "Y", "Z"} as [x, y, z]; `what` names it in the error.
nlohmann::json xyz(const nlohmann::json& item, const std::string& field, const char* what) {
  auto p = decode_item(item, field);
  if (!p.is_object() || !p.contains("X") || !p.contains("Y") || !p.contains("Z"))
    throw InvalidInput("hops: " + field + " must be a " + what + " {\"X\", \"Y\", \"Z\"}", field);
  return nlohmann::json::array({as_number(p["X"], field), as_number(p["Y"], field), as_number(p["Z"], field)});
}

// A point tree (FeaturePolylines, GuideCurves, AttractorPoints), one branch per polyline, as
// [[[x, y, z], ...], ...]; empty branches (an unconnected input sends one) are left out.
nlohmann::json point_tree(const nlohmann::json& tree, const std::string& name) {
  nlohmann::json lines = nlohmann::json::array();
  for (auto& [path, list] : branches(tree, name)) {
    if (list->empty()) continue;
    nlohmann::json line = nlohmann::json::array();
    for (auto& it : *list) {
      std::string field = name;
      field += path_key(int(lines.size()));
      field += '[';
      field += std::to_string(line.size());
      field += ']';
      line.push_back(xyz(it, field, "point"));
    }
    lines.push_back(std::move(line));
  }
  return lines;
}

// Every item of every branch, in path order.
std::vector<nlohmann::json> tree_items(const nlohmann::json& tree, const std::string& name) {
  std::vector<nlohmann::json> out;
  for (auto& [path, list] : branches(tree, name))
    for (auto& it : *list) out.push_back(decode_item(it, name + "[" + std::to_string(out.size()) + "]"));
  return out;
}

// The guidance inputs as request params: GuideCurves, Orientation (or OrientationAngle, degrees in
// plan), and AttractorPoints (one branch an attractor: one point, or a polyline through several)
// with AttractorRadius, AttractorFactor, AttractorFalloff, each a list whose k-th item is the k-th
// attractor's (the last one repeated).
void guidance_params(const std::function<const nlohmann::json*(const char*)>& find, nlohmann::json& params) {
  if (const auto* gc = find("GuideCurves")) {
    nlohmann::json lines = point_tree(*gc, "GuideCurves");
    if (!lines.empty()) params["guide_curves"] = std::move(lines);
  }
  if (const auto* o = find("Orientation")) {
    auto br = branches(*o, "Orientation");
    if (!br.empty() && !br.front().second->empty())
      params["orientation"] = xyz(br.front().second->front(), "Orientation", "vector");
  }
  if (const auto* o = find("OrientationAngle")) {
    const std::vector<nlohmann::json> items = tree_items(*o, "OrientationAngle");
    if (!items.empty()) {
      if (params.contains("orientation"))
        throw InvalidInput("hops: give Orientation or OrientationAngle, not both", "OrientationAngle");
      params["orientation"] = as_number(items.front(), "OrientationAngle");  // an angle in plan
    }
  }
  const auto* ap = find("AttractorPoints");
  if (!ap) return;
  const nlohmann::json lines = point_tree(*ap, "AttractorPoints");
  if (lines.empty()) return;
  auto list = [&](const char* name) {
    const auto* t = find(name);
    return t ? tree_items(*t, name) : std::vector<nlohmann::json>{};
  };
  const auto radius = list("AttractorRadius"), factor = list("AttractorFactor"), falloff = list("AttractorFalloff");
  if (radius.empty())
    throw InvalidInput("hops: AttractorRadius is required with AttractorPoints (model units, one per attractor)",
                       "AttractorRadius");
  auto pick = [](const std::vector<nlohmann::json>& v, size_t k) -> const nlohmann::json& {
    return v[std::min(k, v.size() - 1)];
  };
  nlohmann::json attractors = nlohmann::json::array();
  for (size_t k = 0; k < lines.size(); ++k) {
    nlohmann::json a = {{"points", lines[k]}, {"radius", as_number(pick(radius, k), "AttractorRadius")}};
    if (!factor.empty()) a["factor"] = as_number(pick(factor, k), "AttractorFactor");
    if (!falloff.empty()) a["falloff"] = pick(falloff, k);
    attractors.push_back(std::move(a));
  }
  params["attractors"] = std::move(attractors);
}

// A request param's error field as the Hops input it came from: "params.hex_size" → "HexSize",
// "params.guide_curves[1][2]" → "GuideCurves{1}[2]", "params.attractors[0].radius" → "AttractorRadius".
std::string hops_field(const std::string& field) {
  for (auto& [hops_name, name] : exposed())
    if (field == "params." + name) return hops_name;
  if (field == "params.orientation") return "Orientation";
  for (auto [param, hops_name] : {std::pair{"params.feature_polylines", "FeaturePolylines"},
                                  std::pair{"params.guide_curves", "GuideCurves"}}) {
    const std::string prefix = param;
    if (field.rfind(prefix, 0) != 0) continue;
    const std::string rest = field.substr(prefix.size());
    std::string out = hops_name;
    if (const auto close = rest.find(']'); !rest.empty() && rest[0] == '[' && close != std::string::npos) {
      out += '{';
      out += rest.substr(1, close - 1);
      out += '}';
      out += rest.substr(close + 1);
    } else {
      out += rest;
    }
    return out;
  }
  if (const std::string a = "params.attractors"; field.rfind(a, 0) == 0) {
    for (auto [member, hops_name] : {std::pair{"].radius", "AttractorRadius"}, std::pair{"].factor", "AttractorFactor"},
                                     std::pair{"].falloff", "AttractorFalloff"}})
      if (field.find(member) != std::string::npos) return hops_name;
    return "AttractorPoints";
  }
  return field;
}

}  // namespace

nlohmann::json remesh_metadata() {
  nlohmann::json inputs = nlohmann::json::array();
  inputs.push_back(param("Vertices", "V", "mesh vertices", "Point", 1, kList));
  inputs.push_back(param("Faces", "F", "mesh faces: one branch per face holding its vertex indices (graft them)",
                         "Integer", -1, -1));
  inputs.push_back(param("FeaturePolylines", "FP",
                         "optional feature curves the panels follow like creases: one branch per polyline holding its "
                         "points (near the surface; each joined to the next along the mesh edges)",
                         "Point", -1, -1));
  inputs.push_back(param("GuideCurves", "GC",
                         "optional guide strokes the rows of cells follow within GuideRadius: one branch per polyline "
                         "holding its points (model units)",
                         "Point", -1, -1));
  inputs.push_back(param("Orientation", "O",
                         "optional direction the rows of cells follow where the surface is planar or nearly umbilic",
                         "Vector", 0, 1));
  inputs.push_back(param("OrientationAngle", "OA",
                         "optional instead of Orientation: the rows' angle in plan, degrees from +X towards +Y",
                         "Number", 0, 1));
  inputs.push_back(param("AttractorPoints", "AP",
                         "optional attractors: one branch each, one point (a point attractor) or several (a "
                         "polyline through them); cells are AttractorFactor times the size there, the size from "
                         "AttractorRadius on",
                         "Point", -1, -1));
  inputs.push_back(param("AttractorRadius", "AR",
                         "per attractor (the last repeated): radius in model units, required with AttractorPoints",
                         "Number", 0, kList));
  inputs.push_back(param("AttractorFactor", "AF",
                         "per attractor (the last repeated): size factor at the attractor (default 0.5)", "Number", 0,
                         kList));
  inputs.push_back(param("AttractorFalloff", "AFo",
                         "per attractor (the last repeated): linear or smooth (default linear)", "Text", 0, kList));
  for (auto& [hops_name, name] : exposed()) {
    nlohmann::json in;
    if (name == "timeout_s") {
      in = param(hops_name, name, "time limit in seconds (capped by the server)", "Number", 0, 1);
    } else {
      const OptionSpec* s = spec_of(name);
      if (!s) continue;
      std::string desc = s->description;
      if (!s->choices.empty()) {
        desc += " (";
        for (size_t i = 0; i < s->choices.size(); ++i) desc += (i ? ", " : "") + s->choices[i];
        desc += ")";
      }
      in = param(hops_name, name, desc, param_type(s->type), 0, 1);  // optional: AtLeast 0
      in["Default"] = s->default_value;
      if (s->type == "number" || s->type == "integer") {
        in["Minimum"] = s->min;
        in["Maximum"] = s->max;
      }
    }
    inputs.push_back(in);
  }
  nlohmann::json outputs = nlohmann::json::array(
      {param("Vertices", "V", "PHex mesh vertices", "Point", 1, kList),
       param("Faces", "F", "PHex faces: one branch per face holding its vertex indices", "Integer", -1, -1),
       param("Planarity", "P", "per face: planarity in percent (paper measure; 1 % is the usual glass limit)",
             "Number", 1, kList),
       param("Stats", "S", "statistics, one 'name: value' line each (for a Panel)", "Text", 1, 1),
       param("StatsJSON", "J", "the same statistics as one JSON object (for scripts)", "Text", 1, 1)});
  nlohmann::json names_in = nlohmann::json::array(), names_out = nlohmann::json::array();
  for (auto& i : inputs) names_in.push_back(i["Name"]);
  for (auto& o : outputs) names_out.push_back(o["Name"]);
  return {{"Uri", "/remesh"},
          {"Name", "Dupin Remesh"},
          {"Nickname", "PHex"},
          {"Description", "Planar hex-dominant remeshing (Dupin meshing): triangle mesh in, planar hexagons out"},
          {"Category", "Dupin"},
          {"Subcategory", "Remesh"},
          {"Inputs", inputs},
          {"Outputs", outputs},
          {"InputNames", names_in},
          {"OutputNames", names_out},
          {"Warnings", nlohmann::json::array()},
          {"Errors", nlohmann::json::array()}};
}

nlohmann::json components() { return nlohmann::json::array({remesh_metadata()}); }

bool pointer_is_remesh(const std::string& pointer) {
  std::string p = pointer.substr(0, pointer.find_first_of("?#"));
  while (!p.empty() && p.back() == '/') p.pop_back();
  auto slash = p.rfind('/');
  std::string last = slash == std::string::npos ? p : p.substr(slash + 1);
  return last == "remesh";
}

RemeshRequest parse_solve(const nlohmann::json& body) {
  check_json_depth(body, kMaxJsonDepth, "body");  // before anything copies it (recursive)
  if (!body.is_object()) throw InvalidInput("hops: the solve body must be a JSON object", "body");
  if (!body.contains("values") || !body["values"].is_array())
    throw InvalidInput("hops: the solve body needs \"values\": a list of {\"ParamName\", \"InnerTree\"}", "values");
  std::map<std::string, const nlohmann::json*> trees;  // by normalised ParamName
  for (auto& v : body["values"]) {
    if (!v.is_object() || !v.contains("ParamName") || !v["ParamName"].is_string())
      throw InvalidInput("hops: every entry of \"values\" needs a \"ParamName\"", "values");
    if (!v.contains("InnerTree"))
      throw InvalidInput("hops: " + v["ParamName"].get<std::string>() + " has no \"InnerTree\"", v["ParamName"].get<std::string>());
    trees[norm(v["ParamName"].get<std::string>())] = &v["InnerTree"];
  }
  auto need = [&](const char* name) -> const nlohmann::json& {
    auto it = trees.find(norm(name));
    if (it == trees.end()) throw InvalidInput(std::string("hops: missing input ") + name, name);
    return *it->second;
  };

  RemeshRequest r;
  // Vertices: all items of all branches, in path order.
  for (auto& [path, list] : branches(need("Vertices"), "Vertices")) {
    for (auto& it : *list) {
      std::string field = "Vertices[" + std::to_string(r.mesh.V.size()) + "]";
      auto p = decode_item(it, field);
      if (!p.is_object() || !p.contains("X") || !p.contains("Y") || !p.contains("Z"))
        throw InvalidInput("hops: " + field + " must be a point {\"X\", \"Y\", \"Z\"}", field);
      r.mesh.V.emplace_back(as_number(p["X"], field), as_number(p["Y"], field), as_number(p["Z"], field));
    }
  }
  // Faces: one branch per face.
  for (auto& [path, list] : branches(need("Faces"), "Faces")) {
    std::string field = "Faces{" + std::to_string(r.mesh.F.size()) + "}";
    std::vector<int> face;
    for (auto& it : *list) {
      auto v = decode_item(it, field);
      double x = as_number(v, field);
      if (x != std::floor(x) || x < 0 || x > 2147483647.0)
        throw InvalidInput("hops: " + field + " must hold vertex indices", field);
      face.push_back(static_cast<int>(x));
    }
    if (!face.empty()) r.mesh.F.push_back(std::move(face));
  }
  // All indices in one branch: the usual wiring mistake (Deconstruct Face not grafted).
  if (r.mesh.F.size() == 1 && r.mesh.F[0].size() > 4)
    throw InvalidInput("hops: Faces holds one branch of " + std::to_string(r.mesh.F[0].size()) +
                           " indices, but needs one branch per face: graft the A, B, C (and D) outputs of "
                           "Deconstruct Face before merging them into Faces",
                       "Faces");
  // Optional parameter items: the first item of the first branch.
  nlohmann::json params = nlohmann::json::object();
  auto find = [&](const char* name) -> const nlohmann::json* {
    auto it = trees.find(norm(name));
    return it == trees.end() ? nullptr : it->second;
  };
  if (const auto* fp = find("FeaturePolylines")) {
    nlohmann::json lines = point_tree(*fp, "FeaturePolylines");
    if (!lines.empty()) params["feature_polylines"] = std::move(lines);
  }
  guidance_params(find, params);
  for (auto& [hops_name, name] : exposed()) {
    auto it = trees.find(norm(hops_name));
    if (it == trees.end()) it = trees.find(norm(name));
    if (it == trees.end()) continue;
    auto br = branches(*it->second, hops_name);
    if (br.empty() || br.front().second->empty()) continue;  // unconnected optional input
    auto v = decode_item(br.front().second->front(), hops_name);
    const OptionSpec* s = spec_of(name);
    // Hops sends integers for Number inputs fed by integer sliders, and strings as text:
    // hand everything over as strings so options_from_json coerces by the declared type.
    if (s && s->type == "string" && !v.is_string()) throw InvalidInput("hops: " + hops_name + " must be text", hops_name);
    params[name] = v.is_string() ? v : nlohmann::json(v.dump());
  }
  try {
    apply_params(r, params);
  } catch (const Error& e) {
    throw InvalidInput(e.what(), hops_field(e.field()));  // name the Hops input, not the JSON param
  }
  return r;
}

nlohmann::json solve_answer(const PipelineResult& r) {
  nlohmann::json verts = nlohmann::json::array();
  for (auto& p : r.mesh.V) verts.push_back(item("Rhino.Geometry.Point3d", {{"X", p.x()}, {"Y", p.y()}, {"Z", p.z()}}));
  nlohmann::json faces = nlohmann::json::object();
  for (int f = 0; f < r.mesh.num_faces(); ++f) {
    nlohmann::json b = nlohmann::json::array();
    for (int v : r.mesh.F[f]) b.push_back(item("System.Int32", v));
    faces[path_key(f)] = b;
  }
  nlohmann::json plan = nlohmann::json::array();
  for (double x : r.planarity) plan.push_back(item("System.Double", x));
  nlohmann::json stats = result_to_json(r, false);
  stats.erase("faces");     // per-face data is already in Planarity
  stats.erase("features");  // the curves are geometry, not a line of text
  std::string text;
  stats_lines(stats, "", text);
  nlohmann::json values = nlohmann::json::array(
      {{{"ParamName", "Vertices"}, {"InnerTree", {{path_key(0), verts}}}},
       {{"ParamName", "Faces"}, {"InnerTree", faces}},
       {{"ParamName", "Planarity"}, {"InnerTree", {{path_key(0), plan}}}},
       {{"ParamName", "Stats"}, {"InnerTree", {{path_key(0), nlohmann::json::array({item("System.String", text)})}}}},
       {{"ParamName", "StatsJSON"},
        {"InnerTree", {{path_key(0), nlohmann::json::array({item("System.String", stats.dump())})}}}}});
  return {{"values", values}, {"errors", nlohmann::json::array()}, {"warnings", r.warnings}};
}

nlohmann::json failure_answer(const std::vector<std::string>& errors, const std::vector<std::string>& warnings) {
  return {{"values", nlohmann::json::array()}, {"errors", errors}, {"warnings", warnings}};
}

}  // namespace dupin::api::hops
