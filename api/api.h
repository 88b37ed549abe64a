// The one place that turns JSON (and CLI flags) into pipeline types and back. The option table
// is written once here and serves `dupin --help`, GET /v1/info and request parsing.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "error_codes.h"
#include "pipeline.h"

namespace dupin::api {

//! One user-facing parameter of PipelineOptions.
struct OptionSpec {
  std::string name;         //!< JSON / query / CLI name (snake_case; CLI uses --name with '-' for '_')
  std::string type;         //!< "number", "integer", "boolean", "string"
  nlohmann::json default_value;
  double min = 0, max = 0;  //!< range for numbers/integers
  std::vector<std::string> choices;  //!< for strings
  std::string description;
};

//! All parameters, in display order, defaults read from a default-constructed PipelineOptions.
const std::vector<OptionSpec>& option_specs();

//! {"name": {"type", "default", "min", "max", "choices", "description"}, ...}
nlohmann::json describe_options();

//! Reads `params` (an object; unknown keys and out-of-range values throw InvalidInput whose field
//! is "params.<name>"). String values are accepted for numbers/booleans (query strings).
PipelineOptions options_from_json(const nlohmann::json& params);

//! JSON response body: mesh (vertices, faces), per-face planarity/type/class, statistics,
//! validation repairs, per-stage times, warnings; with include_analysis also the input's
//! per-triangle curvature class, principal curvatures and directions ("analysis").
nlohmann::json result_to_json(const PipelineResult& r, bool include_mesh = true, bool include_analysis = false);

//! {"structure": {...StructureStats fields; degree maps keyed by the degree as a string},
//!  "distance": {...DistanceStats fields}, "planarity_mean", "planarity_max", "fraction_planar",
//!  "plane_distance_max", and with per_face "face_planarity": {"mean_percent": [#F],
//!  "rms_percent": [#F], "max_percent": [#F], "plane_distance": [#F]}}.
nlohmann::json statistics_to_json(const MeshStatistics& s, bool per_face = false);

//! Strict decimal number: optional '-', digits, optional fraction and exponent, nothing else (no
//! hex "0x10", no "inf", no spaces; strtod alone accepts all of those). False when malformed or
//! not finite.
bool parse_decimal(const std::string& s, double* out);
//! Strict decimal integer: optional '-', digits only; false when malformed or outside long long.
bool parse_integer(const std::string& s, long long* out);

}  // namespace dupin::api
