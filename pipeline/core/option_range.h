// Valid values of a stage's numeric options, written once in a table next to its options struct:
// the stage's own check, the driver's validate_options, the API's request parsing, `dupin --help`
// and GET /v1/info all read that table. Plain C++: names, doubles and pointers to members.
#pragma once
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>

namespace dupin {

//! An interval of the real line; an open end excludes its bound. NaN is in no range.
struct Range {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  double min = -kInf, max = kInf;
  bool min_open = false, max_open = false;

  static constexpr Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static constexpr Range half_open(double lo, double hi) { return {lo, hi, false, true}; }  //!< [lo, hi)
  static constexpr Range left_open(double lo, double hi) { return {lo, hi, true, false}; }  //!< (lo, hi]
  static constexpr Range at_least(double lo) { return {lo, kInf, false, false}; }
  static constexpr Range above(double lo) { return {lo, kInf, true, false}; }

  constexpr bool contains(double x) const {
    return (min_open ? x > min : x >= min) && (max_open ? x < max : x <= max);
  }
  //! What a value must be, for messages: "in [0, 0.9)", ">= 0", "> 0".
  std::string text() const;
};

//! Shortest decimal that reads back as `x` ("0.001", "1e+12", "2147483647").
std::string format_number(double x);

//! Who may set an option: a request (GET /v1/info lists it under the name in the table), or only
//! code (tuning constants, values the driver derives).
enum class OptionUse : uint8_t { Param, Internal };

//! One numeric member of options struct T and its valid values.
template <class T>
struct OptionRange {
  const char* name;           //!< as the API spells it ("planarity_target"); internal ones: the member
  double T::*real = nullptr;  //!< the member, a double ...
  int T::*integer = nullptr;  //!< ... or an int
  Range range;
  OptionUse use = OptionUse::Param;

  constexpr OptionRange(const char* n, double T::*m, Range r, OptionUse u = OptionUse::Param)
      : name(n), real(m), range(r), use(u) {}
  constexpr OptionRange(const char* n, int T::*m, Range r, OptionUse u = OptionUse::Param)
      : name(n), integer(m), range(r), use(u) {}

  double value(const T& o) const { return real ? o.*real : double(o.*integer); }
};

//! The range table of options struct T, specialised next to T (`curvature/curvature.h`, ...).
template <class T>
constexpr std::span<const OptionRange<T>> option_ranges();

//! The entry of `field` in T's table, or null.
template <class T>
constexpr const OptionRange<T>* find_option(double T::*field) {
  for (const auto& r : option_ranges<T>())
    if (r.real == field) return &r;
  return nullptr;
}
template <class T>
constexpr const OptionRange<T>* find_option(int T::*field) {
  for (const auto& r : option_ranges<T>())
    if (r.integer == field) return &r;
  return nullptr;
}

//! Where an option error points. A stage checking its own options names them "<stage>.<name>";
//! the driver checking a request names the request parameters "params.<name>", as the API does.
struct OptionScope {
  std::string_view stage;  //!< "planarize"; also starts the message
  bool request = false;
};

//! Throws InvalidInput "<stage>: <what>" with the field `scope` gives option `name`.
[[noreturn]] void throw_invalid_option(const OptionScope& scope, const char* name, OptionUse use,
                                       const std::string& what);

//! The same for an option of T's table that is in range but at odds with another:
//! "<stage>: <name> <why>".
template <class T>
[[noreturn]] void throw_invalid_option(const OptionScope& scope, const OptionRange<T>& option, const std::string& why) {
  throw_invalid_option(scope, option.name, option.use, std::string(option.name) + " " + why);
}

//! Throws InvalidInput for the first option of T's table outside its range:
//! "planarize: fairness_weight must be in [0, 1000000] (got -1)".
template <class T>
void check_ranges(const T& o, const OptionScope& scope) {
  for (const auto& r : option_ranges<T>()) {
    const double x = r.value(o);
    if (!r.range.contains(x))
      throw_invalid_option(scope, r.name, r.use,
                           std::string(r.name) + " must be " + r.range.text() + " (got " + format_number(x) + ")");
  }
}

}  // namespace dupin
