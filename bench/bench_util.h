// Helpers shared by the benchmark's tables: the process's peak memory and a fitted growth rate.
#pragma once
#include <sys/resource.h>

#include <cmath>
#include <utility>
#include <vector>

namespace dupin::bench {

//! Peak resident set size of this process so far, MB.
inline long peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024;
}

//! Least-squares slope of log y against log x over the points with x, y > 0 (the exponent p of
//! y ∝ x^p); NaN with fewer than two such points.
inline double growth_exponent(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<std::pair<double, double>> p;
  for (size_t i = 0; i < x.size() && i < y.size(); ++i)
    if (x[i] > 0 && y[i] > 0) p.push_back({std::log(x[i]), std::log(y[i])});
  if (p.size() < 2) return NAN;
  double mx = 0, my = 0;
  for (auto& [a, b] : p) mx += a / double(p.size()), my += b / double(p.size());
  double sxy = 0, sxx = 0;
  for (auto& [a, b] : p) sxy += (a - mx) * (b - my), sxx += (a - mx) * (a - mx);
  return sxx > 0 ? sxy / sxx : NAN;
}

}  // namespace dupin::bench
