// Messages for option range errors (core/option_range.h).
#include "core/option_range.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/errors.h"

namespace dupin {

std::string format_number(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[32];
  // Counts and round bounds read best in full: 1000000, not 1e+06.
  if (x == std::floor(x) && std::fabs(x) < 1e9) {
    std::snprintf(buf, sizeof buf, "%.0f", x);
    return buf;
  }
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

std::string Range::text() const {
  const bool bounded_below = min > -kInf, bounded_above = max < kInf;
  if (bounded_below && !bounded_above) return (min_open ? "> " : ">= ") + format_number(min);
  if (!bounded_below && bounded_above) return (max_open ? "< " : "<= ") + format_number(max);
  if (!bounded_below) return "a number";
  return std::string("in ") + (min_open ? "(" : "[") + format_number(min) + ", " + format_number(max) +
         (max_open ? ")" : "]");
}

void throw_invalid_option(const OptionScope& scope, const char* name, OptionUse use, const std::string& what) {
  const std::string prefix = scope.request && use == OptionUse::Param ? "params" : std::string(scope.stage);
  throw InvalidInput(std::string(scope.stage) + ": " + what, prefix + "." + name);
}

}  // namespace dupin
