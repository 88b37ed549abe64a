// Size guidance's options check: the range table, and every per-vertex value and attractor.
#include <cmath>
#include <string>

#include "core/errors.h"
#include "guidance/guidance.h"

namespace dupin {

namespace {

std::string field_name(const OptionScope& scope, const std::string& item) {
  return (scope.request ? "params." : std::string(scope.stage) + ".") + item;
}

[[noreturn]] void bad(const OptionScope& scope, const std::string& item, const std::string& why) {
  throw InvalidInput(std::string(scope.stage) + ": " + item + " " + why, field_name(scope, item));
}

void check_values(const std::vector<double>& values, const char* name, const OptionScope& scope) {
  for (size_t i = 0; i < values.size(); ++i)
    if (!(values[i] > 0) || !std::isfinite(values[i]))
      bad(scope, std::string(name) + "[" + std::to_string(i) + "]",
          "must be a positive finite number (got " + format_number(values[i]) + ")");
}

}  // namespace

void check_options(const GuidanceOptions& opt, const OptionScope& scope) {
  check_ranges(opt, scope);
  if (opt.max_panel_diameter > 0 && opt.min_panel_diameter > opt.max_panel_diameter)
    throw_invalid_option(scope, *find_option(&GuidanceOptions::min_panel_diameter),
                         "must not be above max_panel_diameter (" + format_number(opt.max_panel_diameter) + ")");
  if (!opt.size_field.empty() && !opt.size_multiplier.empty())
    bad(scope, "size_multiplier", "cannot be given together with size_field");
  check_values(opt.size_field, "size_field", scope);
  check_values(opt.size_multiplier, "size_multiplier", scope);
  for (size_t i = 0; i < opt.attractors.size(); ++i) {
    const Attractor& a = opt.attractors[i];
    const std::string item = "attractors[" + std::to_string(i) + "]";
    if (a.points.empty()) bad(scope, item + ".points", "must list at least one point [x, y, z]");
    for (size_t k = 0; k < a.points.size(); ++k)
      if (!a.points[k].allFinite()) bad(scope, item + ".points[" + std::to_string(k) + "]", "must be finite");
    if (!(a.radius > 0) || !std::isfinite(a.radius))
      bad(scope, item + ".radius", "must be a positive finite number (got " + format_number(a.radius) + ")");
    if (!(a.factor > 0) || !std::isfinite(a.factor))
      bad(scope, item + ".factor", "must be a positive finite number (got " + format_number(a.factor) + ")");
  }
}

void check_vertex_count(const GuidanceOptions& opt, int num_vertices, const OptionScope& scope) {
  auto check = [&](const std::vector<double>& values, const char* name) {
    if (!values.empty() && values.size() != size_t(num_vertices))
      bad(scope, name,
          "must have one value per input vertex: " + std::to_string(num_vertices) + " (got " +
              std::to_string(values.size()) + ")");
  };
  check(opt.size_field, "size_field");
  check(opt.size_multiplier, "size_multiplier");
}

}  // namespace dupin
