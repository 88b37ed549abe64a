// Stage 1's options check: the ranges of curvature.h's table and the one rule between options.
#include "core/option_range.h"
#include "curvature/curvature.h"

namespace dupin {

void check_options(const CurvatureOptions& opt, const OptionScope& scope) {
  check_ranges(opt, scope);
  if (!(opt.delta_min + opt.delta_max < 1))
    throw_invalid_option(scope, *find_option(&CurvatureOptions::delta_max),
                         "must be < 1 - delta_min (got " + format_number(opt.delta_max) + " with delta_min " +
                             format_number(opt.delta_min) + ")");
}

}  // namespace dupin
