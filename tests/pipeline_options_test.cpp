// validate_options and every stage's check read one range table per options struct
// (core/option_range.h): each bound is enforced, and an error names the option as a request
// parameter ("params.<name>") when the driver checks a request, else as "<stage>.<name>".
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "core/errors.h"
#include "option_tables_util.h"

using namespace dupin;
using namespace dupin::option_tables;

namespace {

struct Thrown {
  std::string field = "no error", message;
};

template <class F>
Thrown thrown_by(F&& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    return {e.field(), e.what()};
  }
  return {};
}

Thrown validating(const PipelineOptions& o) {
  return thrown_by([&] { validate_options(o); });
}

}  // namespace

TEST(PipelineOptions, DefaultsAreInTheirRanges) {
  EXPECT_EQ(validating({}).field, "no error");
  for_each_option([](std::string_view stage, const auto& r, auto access) {
    PipelineOptions d;
    EXPECT_TRUE(r.range.contains(r.value(access(d)))) << stage << "." << r.name;
  });
}

// Just outside each bound of each table entry, and NaN: the driver rejects it and names it.
TEST(PipelineOptions, EveryBoundOfEveryTableIsEnforced) {
  int checked = 0;
  for_each_option([&](std::string_view stage, const auto& r, auto access) {
    const std::string want = (r.use == OptionUse::Param ? std::string("params") : std::string(stage)) + "." + r.name;
    std::vector<double> bad = values_outside(r);
    if (r.real) bad.push_back(std::numeric_limits<double>::quiet_NaN());
    for (double x : bad) {
      PipelineOptions o;
      set(access(o), r, x);
      EXPECT_EQ(validating(o).field, want) << x;
      ++checked;
    }
  });
  EXPECT_GT(checked, 60);
}

// A stage checking its own options names them after itself, request parameters included.
TEST(PipelineOptions, StagesNameTheirOptions) {
  for_each_option([](std::string_view stage, const auto& r, auto access) {
    using T = std::remove_cvref_t<decltype(access(std::declval<PipelineOptions&>()))>;
    if constexpr (!std::is_same_v<T, PipelineOptions>) {
      for (double x : values_outside(r)) {
        T o;
        set(o, r, x);
        EXPECT_EQ(thrown_by([&] { check_options(o); }).field, std::string(stage) + "." + r.name) << x;
      }
      EXPECT_EQ(thrown_by([&] { check_options(T{}); }).field, "no error") << stage;
    }
  });
}

// validate_options once reported a negative fairness weight as closeness_weight.
TEST(PipelineOptions, FairnessWeightNamesItself) {
  PipelineOptions o;
  o.planarize.w_fairness = -1;
  const Thrown e = validating(o);
  EXPECT_EQ(e.field, "params.fairness_weight");
  EXPECT_EQ(e.message, "planarize: fairness_weight must be in [0, 1000000] (got -1)");
  EXPECT_EQ(thrown_by([&] { check_options(o.planarize); }).field, "planarize.fairness_weight");
  o.planarize.w_fairness = 0;
  EXPECT_EQ(validating(o).field, "no error");
}

// Neither was checked by validate_options before.
TEST(PipelineOptions, UmbilicAnisotropyAndSliverFraction) {
  for (double u : {-0.01, 1.01}) {
    PipelineOptions o;
    o.metric.umbilic_anisotropy = u;
    EXPECT_EQ(validating(o).field, "params.umbilic_anisotropy") << u;
  }
  for (double u : {0.0, 1.0}) {
    PipelineOptions o;
    o.metric.umbilic_anisotropy = u;
    EXPECT_EQ(validating(o).field, "no error") << u;
  }
  for (double s : {-0.01, 1.0}) {
    PipelineOptions o;
    o.extract.sliver_fraction = s;
    EXPECT_EQ(validating(o).field, "params.sliver_fraction") << s;
  }
  PipelineOptions o;
  o.extract.sliver_fraction = 0.995;
  EXPECT_EQ(validating(o).field, "no error");
}

TEST(PipelineOptions, RulesBetweenOptions) {
  PipelineOptions o;
  o.curvature.delta_min = 0.5;
  o.curvature.delta_max = 0.5;
  EXPECT_EQ(validating(o).field, "params.delta_max");
  o.curvature.delta_max = 0.45;
  EXPECT_EQ(validating(o).field, "no error");

  o = {};
  o.planarize.w_closeness = 0;  // singular unless a vertex is fixed
  EXPECT_EQ(validating(o).field, "params.closeness_weight");
  o.planarize.fixed_vertices = {0};
  EXPECT_EQ(validating(o).field, "no error");

  o = {};
  o.param.snap = 0.3;  // in (0, 1] but not dyadic
  EXPECT_EQ(validating(o).field, "param.snap");
}

TEST(PipelineOptions, InternalOptionsAreNamedByTheirStage) {
  PipelineOptions o;
  o.max_output_faces = 0;
  EXPECT_EQ(validating(o).field, "pipeline.max_output_faces");
  o = {};
  o.planarize.strict_factor = 0.5;
  const Thrown e = validating(o);
  EXPECT_EQ(e.field, "planarize.strict_factor");
  EXPECT_EQ(e.message, "planarize: strict_factor must be >= 1 (got 0.5)");
}
