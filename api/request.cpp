// Request parsing for POST /v1/remesh (service layer, DESIGN.md "Service"): JSON or raw mesh
// bodies and query-string params → RemeshRequest.
#include "request.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "api.h"
#include "core/errors.h"

namespace dupin::api {
namespace {

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  size_t b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  size_t e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

const OptionSpec* find_spec(const std::string& name) {
  for (auto& s : option_specs())
    if (s.name == name) return &s;
  return nullptr;
}

}  // namespace

bool is_request_param(const std::string& name) { return name == "timeout_s" || name.rfind("_test_", 0) == 0; }

nlohmann::json params_from_query(const std::multimap<std::string, std::string>& query) {
  nlohmann::json p = nlohmann::json::object();
  for (auto& [key, value] : query) {
    if (p.contains(key)) throw InvalidInput("params: '" + key + "' is given more than once", "params." + key);
    const OptionSpec* spec = find_spec(key);
    if (spec && spec->type == "array") {
      // fixed_vertices=1,2,3 (empty value → empty list)
      nlohmann::json arr = nlohmann::json::array();
      std::stringstream ss(value);
      std::string item;
      while (std::getline(ss, item, ',')) {
        item = trim(item);
        if (item.empty()) continue;
        char* end = nullptr;
        long long v = std::strtoll(item.c_str(), &end, 10);
        if (end != item.c_str() + item.size() || v < 0 || v > 2147483647LL)
          throw InvalidInput("params: " + key + " must be a comma-separated list of vertex indices (got '" + item + "')",
                             "params." + key);
        arr.push_back(v);
      }
      p[key] = arr;
    } else {
      p[key] = value;
    }
  }
  return p;
}

void apply_params(RemeshRequest& r, const nlohmann::json& params) {
  if (params.is_null()) return;
  if (!params.is_object()) throw InvalidInput("request: \"params\" must be an object", "params");
  nlohmann::json pipeline = nlohmann::json::object();
  for (auto it = params.begin(); it != params.end(); ++it) {
    if (is_request_param(it.key()))
      r.request_params[it.key()] = it.value();
    else
      pipeline[it.key()] = it.value();
  }
  r.params = pipeline;
  r.options = options_from_json(pipeline);
  if (r.request_params.contains("timeout_s")) {
    const auto& v = r.request_params["timeout_s"];
    double t = 0;
    bool ok = true;
    if (v.is_number()) {
      t = v.get<double>();
    } else if (v.is_string()) {
      const auto& s = v.get_ref<const std::string&>();
      char* end = nullptr;
      t = std::strtod(s.c_str(), &end);
      ok = !s.empty() && end == s.c_str() + s.size();
    } else {
      ok = false;
    }
    if (!ok || !std::isfinite(t) || t <= 0)
      throw InvalidInput("params: timeout_s must be a number of seconds > 0", "params.timeout_s");
    r.timeout_s = t;
  }
}

void check_json_depth(const nlohmann::json& j, int max_depth, const std::string& field) {
  std::vector<std::pair<const nlohmann::json*, int>> stack{{&j, 1}};
  while (!stack.empty()) {
    auto [v, d] = stack.back();
    stack.pop_back();
    if (!v->is_structured()) continue;
    if (d > max_depth)
      throw InvalidInput("request: JSON nested deeper than " + std::to_string(max_depth) + " levels", field);
    for (const auto& c : *v)
      if (c.is_structured()) stack.emplace_back(&c, d + 1);
  }
}

RemeshRequest parse_json_request(const std::string& body, const nlohmann::json& query_params) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(body);
  } catch (const nlohmann::json::parse_error& e) {
    std::ostringstream m;
    m << "request: malformed JSON at byte " << e.byte << " (" << e.what() << ")";
    throw InvalidInput(m.str(), "body");
  } catch (const nlohmann::json::exception& e) {  // e.g. a number literal that overflows a double
    throw InvalidInput(std::string("request: malformed JSON (") + e.what() + ")", "body");
  }
  check_json_depth(j, kMaxJsonDepth, "body");
  if (!j.is_object()) throw InvalidInput("request: the body must be a JSON object {\"mesh\": ..., \"params\": ...}", "body");
  // {"vertices", "faces"} at the top level is accepted as a mesh without params.
  nlohmann::json mesh_json;
  nlohmann::json params = query_params.is_object() ? query_params : nlohmann::json::object();
  const bool bare = !j.contains("mesh") && (j.contains("vertices") || j.contains("faces"));
  for (auto it = j.begin(); it != j.end(); ++it) {
    const auto& k = it.key();
    if (bare ? (k == "vertices" || k == "faces" || k == "params") : (k == "mesh" || k == "params")) continue;
    throw InvalidInput("request: unknown member '" + k + "' (expected \"mesh\" and \"params\")", k);
  }
  if (bare) {
    mesh_json = {{"vertices", j.value("vertices", nlohmann::json())}, {"faces", j.value("faces", nlohmann::json())}};
  } else {
    if (!j.contains("mesh")) throw InvalidInput("request: missing \"mesh\": {\"vertices\": [[x,y,z],...], \"faces\": [[i,j,k],...]}", "mesh");
    mesh_json = j["mesh"];
    if (!mesh_json.is_object()) throw InvalidInput("request: \"mesh\" must be an object with \"vertices\" and \"faces\"", "mesh");
  }
  if (j.contains("params")) {
    const auto& p = j["params"];
    if (!p.is_object() && !p.is_null()) throw InvalidInput("request: \"params\" must be an object", "params");
    if (p.is_object())
      for (auto it = p.begin(); it != p.end(); ++it) params[it.key()] = it.value();
  }
  RemeshRequest r;
  apply_params(r, params);  // options first: a bad param is reported before a big mesh is read
  r.mesh = mesh_from_json(mesh_json);
  return r;
}

RemeshRequest parse_mesh_request(const std::string& body, MeshFormat format, const nlohmann::json& query_params,
                                 long long max_faces) {
  RemeshRequest r;
  apply_params(r, query_params);
  if (body.empty()) throw InvalidInput("request: empty body (send a mesh)", "body");
  r.mesh = read_mesh_from_memory(body, format, nullptr, std::min<long long>(max_faces, r.options.validate.max_faces));
  return r;
}

std::string media_type(const std::string& content_type) {
  return lower(trim(content_type.substr(0, content_type.find(';'))));
}

ResponseFormat response_format(const std::string& accept) {
  std::stringstream ss(accept);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::string t = media_type(item);
    if (t.empty()) continue;
    if (t == "application/json" || t == "*/*" || t == "application/*" || t == "text/json") return {};
    MeshFormat f = format_from_content_type(t);
    if (f != MeshFormat::Unknown && f != MeshFormat::Json) {
      ResponseFormat r;
      r.kind = ResponseKind::Mesh;
      r.mesh_format = f;
      r.content_type = t == "text/plain" ? "model/obj" : t;
      return r;
    }
  }
  return {};
}

}  // namespace dupin::api
