// Size guidance's request values → GuidanceOptions: per-vertex number lists and attractors, each
// bad item named by its index ("params.attractors[1].radius").
#include <cmath>
#include <set>
#include <string>

#include "api.h"
#include "core/errors.h"
#include "request.h"

namespace dupin::api {

namespace {

InvalidInput bad_item(const std::string& item, const std::string& why) {
  return InvalidInput("params: " + item + " " + why, "params." + item);
}

// A JSON number that is finite, else throws naming `item`.
double finite_number(const nlohmann::json& x, const std::string& item) {
  if (!x.is_number()) throw bad_item(item, "must be a number (got " + (x.is_structured() ? std::string(x.type_name()) : x.dump()) + ")");
  const double d = x.get<double>();
  if (!std::isfinite(d)) throw bad_item(item, "must be finite");
  return d;
}

double positive_number(const nlohmann::json& x, const std::string& item) {
  const double d = finite_number(x, item);
  if (!(d > 0)) throw bad_item(item, "must be positive (got " + format_number(d) + ")");
  return d;
}

Vec3 point(const nlohmann::json& x, const std::string& item) {
  if (!x.is_array() || x.size() != 3) throw bad_item(item, "must be a point [x, y, z]");
  return {finite_number(x[0], item + "[0]"), finite_number(x[1], item + "[1]"), finite_number(x[2], item + "[2]")};
}

Attractor attractor(const nlohmann::json& x, const std::string& item) {
  if (!x.is_object())
    throw bad_item(item, "must be an object {\"points\": [[x, y, z], ...], \"radius\": r, \"factor\": f, \"falloff\": \"linear\"}");
  static const std::set<std::string> known = {"points", "radius", "factor", "falloff"};
  for (auto it = x.begin(); it != x.end(); ++it)
    if (!known.count(it.key()))
      throw bad_item(item + "." + it.key(), "is not an attractor member (points, radius, factor, falloff)");
  Attractor a;
  if (!x.contains("points") || !x["points"].is_array() || x["points"].empty())
    throw bad_item(item + ".points", "must be a non-empty array of points [x, y, z]");
  for (size_t k = 0; k < x["points"].size(); ++k) a.points.push_back(point(x["points"][k], item + ".points[" + std::to_string(k) + "]"));
  if (!x.contains("radius")) throw bad_item(item + ".radius", "is required (model units, > 0)");
  a.radius = positive_number(x["radius"], item + ".radius");
  if (x.contains("factor")) a.factor = positive_number(x["factor"], item + ".factor");
  if (x.contains("falloff")) {
    const auto& f = x["falloff"];
    if (!f.is_string() || (f != "linear" && f != "smooth"))
      throw bad_item(item + ".falloff", "must be one of linear, smooth (got " + f.dump() + ")");
    a.falloff = f == "smooth" ? Falloff::Smooth : Falloff::Linear;
  }
  return a;
}

}  // namespace

std::vector<double> parse_number_list(const nlohmann::json& v, const std::string& name) {
  std::vector<double> out;
  auto item = [&](size_t i) { return name + "[" + std::to_string(i) + "]"; };
  if (v.is_array()) {
    out.reserve(v.size());
    for (size_t i = 0; i < v.size(); ++i) out.push_back(positive_number(v[i], item(i)));
    return out;
  }
  if (!v.is_string())
    throw InvalidInput("params: " + name + " must be an array of numbers or a comma-separated list of them", "params." + name);
  const std::string& list = v.get_ref<const std::string&>();
  size_t begin = 0;
  for (size_t i = 0; begin <= list.size(); ++i) {
    size_t end = list.find(',', begin);
    if (end == std::string::npos) end = list.size();
    std::string s = list.substr(begin, end - begin);
    const size_t b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
    s = b == std::string::npos ? "" : s.substr(b, e - b + 1);
    double x = 0;
    if (!parse_decimal(s, &x)) throw bad_item(item(i), "must be a decimal number (got '" + s + "')");
    if (!(x > 0)) throw bad_item(item(i), "must be positive (got " + format_number(x) + ")");
    out.push_back(x);
    begin = end + 1;
  }
  return out;
}

std::vector<Attractor> parse_attractors(const nlohmann::json& v) {
  nlohmann::json list = v;
  if (v.is_string()) {  // query strings and the CLI send the array as JSON text
    list = nlohmann::json::parse(v.get<std::string>(), nullptr, false);
    if (list.is_discarded()) throw InvalidInput("params: attractors must be a JSON array of attractor objects", "params.attractors");
    check_json_depth(list, 8, "params.attractors");
  }
  if (!list.is_array()) throw InvalidInput("params: attractors must be an array of attractor objects", "params.attractors");
  std::vector<Attractor> out;
  for (size_t i = 0; i < list.size(); ++i) out.push_back(attractor(list[i], "attractors[" + std::to_string(i) + "]"));
  return out;
}

nlohmann::json attractors_to_json(const std::vector<Attractor>& list) {
  nlohmann::json out = nlohmann::json::array();
  for (const Attractor& a : list) {
    nlohmann::json pts = nlohmann::json::array();
    for (const Vec3& p : a.points) pts.push_back({p.x(), p.y(), p.z()});
    out.push_back({{"points", pts}, {"radius", a.radius}, {"factor", a.factor},
                   {"falloff", a.falloff == Falloff::Smooth ? "smooth" : "linear"}});
  }
  return out;
}

}  // namespace dupin::api
