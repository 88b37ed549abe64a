// Stage 8's options check: the ranges of planarize.h's table and the one rule between options.
#include "core/option_range.h"
#include "planarize/planarize.h"

namespace dupin {

void check_options(const PlanarizeOptions& opt, const OptionScope& scope) {
  check_ranges(opt, scope);
  if (!(opt.w_closeness > 0) && opt.fixed_vertices.empty())
    throw_invalid_option(scope, *find_option(&PlanarizeOptions::w_closeness),
                         "must be > 0 when no vertex is fixed (the system would be singular)");
}

}  // namespace dupin
