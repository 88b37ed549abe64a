// Panel diameters against the size limits: the distribution and the faces outside (guidance.h).
#include <algorithm>
#include <cmath>
#include <limits>

#include "guidance/guidance.h"

namespace dupin {

namespace {

// Nearest-rank percentile of sorted values.
double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0;
  const size_t k = size_t(std::lround(p * double(sorted.size() - 1)));
  return sorted[std::min(k, sorted.size() - 1)];
}

}  // namespace

PanelSizes measure_panel_sizes(const std::vector<double>& diameter, double min_diameter, double max_diameter) {
  PanelSizes s;
  std::vector<double> sorted = diameter;
  std::sort(sorted.begin(), sorted.end());
  if (!sorted.empty()) {
    s.min = sorted.front();
    s.max = sorted.back();
    s.p10 = percentile(sorted, 0.1);
    s.median = percentile(sorted, 0.5);
    s.p90 = percentile(sorted, 0.9);
  }
  if (!(max_diameter > 0) && !(min_diameter > 0)) return s;
  s.outside.assign(diameter.size(), 0);
  double worst = 1;  // how far outside, as a ratio ≥ 1
  for (size_t f = 0; f < diameter.size(); ++f) {
    const double d = diameter[f];
    double ratio = 1;
    if (max_diameter > 0 && d > max_diameter) {
      ++s.num_above;
      if (int(s.above.size()) < PanelSizes::kMaxListed) s.above.push_back(int(f));
      ratio = d / max_diameter;
    } else if (min_diameter > 0 && d < min_diameter) {
      ++s.num_below;
      if (int(s.below.size()) < PanelSizes::kMaxListed) s.below.push_back(int(f));
      ratio = d > 0 ? min_diameter / d : std::numeric_limits<double>::infinity();
    } else {
      continue;
    }
    s.outside[f] = 1;
    if (ratio > worst || s.worst_face < 0) worst = ratio, s.worst_face = int(f), s.worst_diameter = d;
  }
  return s;
}

}  // namespace dupin
