// Stage 5's options check: the ranges of param.h's table, and a snap grid of dyadic rationals.
#include <cmath>

#include "core/option_range.h"
#include "param/param.h"

namespace dupin {

void check_options(const ParamOptions& opt, const OptionScope& scope) {
  check_ranges(opt, scope);
  // Seams are exact only on a dyadic grid: sums of snapped values stay on it.
  if (std::exp2(std::round(std::log2(opt.snap))) != opt.snap)
    throw_invalid_option(scope, *find_option(&ParamOptions::snap),
                         "must be a power of two (got " + format_number(opt.snap) + ")");
}

}  // namespace dupin
