// Every range table of the pipeline's options (core/option_range.h) with the stage that names it
// and the way to its struct inside PipelineOptions, for the tests that walk them all.
#pragma once
#include <cmath>
#include <limits>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "pipeline.h"

namespace dupin::option_tables {

//! Calls f(stage, option, access) for every entry of every table: `access(PipelineOptions&)` is
//! the entry's struct, `option` its OptionRange.
template <class F>
void for_each_option(F&& f) {
  auto each = [&](std::string_view stage, auto access) {
    using T = std::remove_reference_t<decltype(access(std::declval<PipelineOptions&>()))>;
    for (const auto& r : option_ranges<T>()) f(stage, r, access);
  };
  each("pipeline", [](PipelineOptions& o) -> PipelineOptions& { return o; });
  each("validate", [](PipelineOptions& o) -> ValidateOptions& { return o.validate; });
  each("guidance", [](PipelineOptions& o) -> GuidanceOptions& { return o.guidance; });
  each("features", [](PipelineOptions& o) -> FeatureOptions& { return o.features; });
  each("curvature", [](PipelineOptions& o) -> CurvatureOptions& { return o.curvature; });
  each("metric", [](PipelineOptions& o) -> MetricOptions& { return o.metric; });
  each("field", [](PipelineOptions& o) -> FieldOptions& { return o.field; });
  each("param", [](PipelineOptions& o) -> ParamOptions& { return o.param; });
  each("extract", [](PipelineOptions& o) -> ExtractOptions& { return o.extract; });
  each("reshape", [](PipelineOptions& o) -> ReshapeOptions& { return o.reshape; });
  each("planarize", [](PipelineOptions& o) -> PlanarizeOptions& { return o.planarize; });
  each("tpi", [](PipelineOptions& o) -> TpiOptions& { return o.tpi; });
  each("fabricate", [](PipelineOptions& o) -> FabricateOptions& { return o.fabricate; });
}

//! Values just outside `option`'s range: the next representable double beyond a finite bound (or
//! the bound itself when it is excluded), one beyond it for an int.
template <class T>
std::vector<double> values_outside(const OptionRange<T>& option) {
  const Range& r = option.range;
  const bool integer = option.integer != nullptr;
  std::vector<double> out;
  if (std::isfinite(r.min))
    out.push_back(r.min_open ? r.min : integer ? r.min - 1 : std::nextafter(r.min, -Range::kInf));
  if (std::isfinite(r.max))
    out.push_back(r.max_open ? r.max : integer ? r.max + 1 : std::nextafter(r.max, Range::kInf));
  return out;
}

//! Sets `option` of `o` to x (an int member gets x as an int, x must fit).
template <class T>
void set(T& o, const OptionRange<T>& option, double x) {
  if (option.real)
    o.*option.real = x;
  else
    o.*option.integer = static_cast<int>(x);
}

}  // namespace dupin::option_tables
