// Request parsing for POST /v1/remesh (api layer, docs/architecture.md "Layers"): JSON or raw mesh
// bodies and query-string params → RemeshRequest.
#include "request.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <sstream>

#include "api.h"
#include "core/errors.h"
#include "io/json_stream.h"
#include "media_type.h"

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

}  // namespace

bool parse_decimal(const std::string& s, double* out) {
  size_t i = 0;
  const size_t n = s.size();
  auto digits = [&] {
    const size_t b = i;
    while (i < n && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
    return i > b;
  };
  if (i < n && (s[i] == '-' || s[i] == '+')) ++i;
  const bool whole = digits();
  bool frac = false;
  if (i < n && s[i] == '.') {
    ++i;
    frac = digits();
  }
  if (!whole && !frac) return false;
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < n && (s[i] == '-' || s[i] == '+')) ++i;
    if (!digits()) return false;
  }
  if (i != n) return false;
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + n || !std::isfinite(x)) return false;
  *out = x;
  return true;
}

bool parse_integer(const std::string& s, long long* out) {
  size_t i = s.empty() || (s[0] != '-' && s[0] != '+') ? 0 : 1;
  if (i == s.size()) return false;
  for (size_t k = i; k < s.size(); ++k)
    if (!std::isdigit(static_cast<unsigned char>(s[k]))) return false;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (errno == ERANGE || end != s.c_str() + s.size()) return false;
  *out = v;
  return true;
}

bool is_request_param(const std::string& name) {
  return name == "timeout_s" || name == "include" || name == "variants" || name.rfind("_test_", 0) == 0;
}

namespace {

// "include": a comma-separated string (query strings) or an array of strings; turns stages on.
void apply_include(RemeshRequest& r, const nlohmann::json& v) {
  std::vector<std::string> items;
  if (v.is_string()) {
    std::stringstream ss(v.get<std::string>());
    for (std::string item; std::getline(ss, item, ',');)
      if (!trim(item).empty()) items.push_back(trim(item));
  } else if (v.is_array()) {
    for (const auto& x : v) {
      if (!x.is_string()) throw InvalidInput("params: include must list strings", "params.include");
      items.push_back(x.get<std::string>());
    }
  } else {
    throw InvalidInput("params: include must be a string or an array of strings", "params.include");
  }
  for (const auto& item : items) {
    bool known = false;
    for (const char* c : kIncludeChoices) known = known || item == c;
    if (!known) throw InvalidInput("params: include may name fabrication (got '" + item + "')", "params.include");
    if (item == "fabrication") r.options.fabrication = true;
  }
}

// "variants": an integer in [1, kMaxVariants] (a decimal string from a query string); the seeds
// variant_seed ... variant_seed + variants - 1 must all be valid seeds.
void apply_variants(RemeshRequest& r, const nlohmann::json& v) {
  long long n = 0;
  bool integer = false;
  if (v.is_number_unsigned()) {  // read as unsigned: above 2^63 a signed read wraps
    integer = v.get<uint64_t>() <= uint64_t(kMaxVariants);
    if (integer) n = static_cast<long long>(v.get<uint64_t>());
  } else if (v.is_number_integer()) {
    integer = true, n = v.get<long long>();
  } else if (v.is_string()) {
    integer = parse_integer(v.get_ref<const std::string&>(), &n);
  }
  if (!integer || n < 1 || n > kMaxVariants)
    throw InvalidInput("params: variants must be an integer in [1, " + std::to_string(kMaxVariants) + "] (got " +
                           v.dump() + ")",
                       "params.variants");
  if (r.options.variant + n - 1 > kMaxVariantSeed)
    throw InvalidInput("params: variant_seed + variants - 1 must be at most " + std::to_string(kMaxVariantSeed),
                       "params.variant_seed");
  r.variants = static_cast<int>(n);
}

}  // namespace

nlohmann::json params_from_query(const std::multimap<std::string, std::string>& query) {
  nlohmann::json p = nlohmann::json::object();
  for (auto& [key, value] : query) {
    if (p.contains(key)) throw InvalidInput("params: '" + key + "' is given more than once", "params." + key);
    p[key] = value;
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
  if (r.request_params.contains("include")) apply_include(r, r.request_params["include"]);
  if (r.request_params.contains("variants")) apply_variants(r, r.request_params["variants"]);
  if (r.request_params.contains("timeout_s")) {
    const auto& v = r.request_params["timeout_s"];
    double t = 0;
    bool ok = true;
    if (v.is_number()) {
      t = v.get<double>();
    } else if (v.is_string()) {
      ok = parse_decimal(v.get_ref<const std::string&>(), &t);
    } else {
      ok = false;
    }
    if (!ok || !std::isfinite(t) || t < kMinTimeoutS)
      throw InvalidInput("params: timeout_s must be a number of seconds >= " + nlohmann::json(kMinTimeoutS).dump(),
                         "params.timeout_s");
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

RemeshRequest parse_json_request(const std::string& body, const nlohmann::json& query_params, long long max_faces,
                                 const std::function<void(size_t)>& on_memory) {
  // The mesh arrays stream into the mesh without a DOM; depth and size are bounded while parsing.
  StreamedJson s = parse_json_streaming(body, {.max_faces = max_faces, .on_memory = on_memory}, "request");
  const nlohmann::json& j = s.doc;
  if (!j.is_object()) throw InvalidInput("request: the body must be a JSON object {\"mesh\": ..., \"params\": ...}", "body");
  // {"vertices", "faces"} at the top level is accepted as a mesh without params.
  nlohmann::json params = query_params.is_object() ? query_params : nlohmann::json::object();
  const bool bare = !j.contains("mesh") && (s.top.has_vertices || s.top.has_faces);
  // The first unknown member in name order (as a DOM would list them; the streamed ones included).
  std::vector<std::string> unknown;
  if (!bare && s.top.has_vertices) unknown.push_back("vertices");
  if (!bare && s.top.has_faces) unknown.push_back("faces");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "params" && (bare || it.key() != "mesh")) unknown.push_back(it.key());
  if (!unknown.empty()) {
    const std::string k = *std::min_element(unknown.begin(), unknown.end());
    throw InvalidInput("request: unknown member '" + k + "' (expected \"mesh\" and \"params\")", k);
  }
  if (!bare) {
    if (!j.contains("mesh")) throw InvalidInput("request: missing \"mesh\": {\"vertices\": [[x,y,z],...], \"faces\": [[i,j,k],...]}", "mesh");
    if (!j["mesh"].is_object()) throw InvalidInput("request: \"mesh\" must be an object with \"vertices\" and \"faces\"", "mesh");
  }
  if (j.contains("params")) {
    const auto& p = j["params"];
    if (!p.is_object() && !p.is_null()) throw InvalidInput("request: \"params\" must be an object", "params");
    if (p.is_object())
      for (auto it = p.begin(); it != p.end(); ++it) params[it.key()] = it.value();
  }
  RemeshRequest r;
  apply_params(r, params);  // options first: a bad param is reported before a bad mesh element
  StreamedMesh& m = bare ? s.top : s.nested;
  if (!m.vertices_array) throw InvalidInput("io: JSON mesh needs \"vertices\": an array of [x, y, z]", "vertices");
  if (!m.faces_array) throw InvalidInput("io: JSON mesh needs \"faces\": an array of vertex index arrays", "faces");
  m.throw_if_bad();
  r.mesh = std::move(m.mesh);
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
    if (t == "application/x-ndjson" || t == "text/event-stream") {
      ResponseFormat r;
      r.kind = ResponseKind::Progress;
      r.content_type = t;
      return r;
    }
    if (t == "image/svg+xml" || t == "application/dxf" || t == "image/vnd.dxf" || t == "image/x-dxf") {
      ResponseFormat r;
      r.kind = ResponseKind::Sheets;
      r.sheet_format = t == "image/svg+xml" ? SheetFormat::Svg : SheetFormat::Dxf;
      r.content_type = t;
      return r;
    }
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
