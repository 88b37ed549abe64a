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
  std::string type;         //!< "number", "integer", "boolean", "string", "array"
  nlohmann::json default_value;
  //! range for numbers/integers: the stage table's (core/option_range.h); exclusive ends excluded
  double min = 0, max = 0;
  bool min_exclusive = false, max_exclusive = false;
  std::vector<std::string> choices;  //!< for strings
  std::string description;
};

//! All parameters, in display order, defaults read from a default-constructed PipelineOptions.
const std::vector<OptionSpec>& option_specs();

//! {"name": {"type", "default", "min", "max", "choices", "description"}, ...}; "min_exclusive" /
//! "max_exclusive": true where that end is excluded.
nlohmann::json describe_options();

//! A vertex list (fixed_vertices) as any channel sends it: a JSON array of integers (body), or a
//! string of comma-separated decimal integers (query string, `--fixed-vertices`; blanks around
//! items and empty items are skipped). Each item must be a vertex index in [0, 2147483647]; the
//! first bad one throws InvalidInput with field "params.<name>[i]", i its position in the list.
std::vector<int> parse_vertex_list(const nlohmann::json& v, const std::string& name);

//! A per-vertex number list (size_field, size_multiplier): a JSON array of numbers, or a string of
//! comma-separated decimals (query string, CLI). Every item must be positive and finite; the first
//! bad one throws InvalidInput with field "params.<name>[i]".
std::vector<double> parse_number_list(const nlohmann::json& v, const std::string& name);
//! "attractors": an array of {"points": [[x,y,z],...], "radius", "factor", "falloff"} (a JSON
//! string of one in a query string). Throws InvalidInput naming the item ("params.attractors[1].radius").
std::vector<Attractor> parse_attractors(const nlohmann::json& v);
nlohmann::json attractors_to_json(const std::vector<Attractor>& a);

//! Reads `params` (an object; unknown keys and out-of-range values throw InvalidInput whose field
//! is "params.<name>"). String values are accepted for numbers/booleans (query strings).
PipelineOptions options_from_json(const nlohmann::json& params);

//! JSON response body: mesh (vertices, faces), per-face planarity/type/class, the feature curves
//! followed ("features": {"curves": [[[x, y, z], ...], ...]}, model units), statistics,
//! validation repairs, per-stage times, warnings; with include_analysis also the input's
//! per-triangle curvature class, principal curvatures and directions ("analysis"); with
//! include_fabrication, when the fabrication stage ran, what add_fabrication_json adds.
nlohmann::json result_to_json(const PipelineResult& r, bool include_mesh = true, bool include_analysis = false,
                              bool include_fabrication = true);

//! The "variants" member of an answer with several layout alternatives: per result, in order,
//! {"seed", "mesh", "faces", "statistics", "warnings"} as result_to_json writes them; the seeds
//! are first_seed, first_seed + 1, ...
nlohmann::json variants_to_json(const std::vector<const PipelineResult*>& results, int first_seed);
//! The JSON answer to a request for layout alternatives: result_to_json(first) (seed `seed`), and
//! when there are `more` (seeds seed + 1, ...) the "variants" of all of them, the first included.
nlohmann::json answer_to_json(const PipelineResult& first, const std::vector<PipelineResult>& more, int seed);

//! Adds the fabrication stage's output to `j`: "panels" (#F), "nodes" (#V), "beams" (#E),
//! "panel_types" and "fabrication" {"statistics", "largest_types", "sheets"}; model units,
//! angles in degrees, null for a boundary beam's missing face and dihedral angle
//! (docs/fabrication.md "The API").
void add_fabrication_json(nlohmann::json& j, const FabricationResult& f, const std::vector<FaceType>& face_type);
//! The same members alone (`dupin remesh --panels`).
nlohmann::json fabrication_to_json(const PipelineResult& r);

//! {"structure": {...StructureStats fields; degree maps keyed by the degree as a string},
//!  "distance": {...DistanceStats fields}, "planarity_mean", "planarity_max", "fraction_planar",
//!  "plane_distance_max", "boundary_cells": {"count", "distinct_shapes", "shape_tolerance",
//!  "full_cell_from", and with a full cell "full_cell_area", "area_fraction": {"min", "p10",
//!  "median"}, "below_40_percent"; without one a "note"}, and with per_face "face_planarity": {"mean_percent": [#F],
//!  "rms_percent": [#F], "max_percent": [#F], "plane_distance": [#F]}}.
nlohmann::json statistics_to_json(const MeshStatistics& s, bool per_face = false);

//! Strict decimal number: optional '-', digits, optional fraction and exponent, nothing else (no
//! hex "0x10", no "inf", no spaces; strtod alone accepts all of those). False when malformed or
//! not finite.
bool parse_decimal(const std::string& s, double* out);
//! Strict decimal integer: optional '-', digits only; false when malformed or outside long long.
bool parse_integer(const std::string& s, long long* out);

}  // namespace dupin::api
