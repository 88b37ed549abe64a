// Grasshopper Hops compatibility (McNeel's compute/Hops JSON protocol): component metadata for
// GET / and GET /remesh, and the solve request/answer of POST /solve. HTTP-agnostic.
//
// Protocol as Hops speaks it: metadata {"Description", "Inputs": [{"Name", "Nickname",
// "Description", "ParamType", "AtLeast", "AtMost", "Default", "Minimum", "Maximum"}], "Outputs"};
// a solve body {"pointer": "<url or name>", "values": [{"ParamName": "...", "InnerTree":
// {"{0}": [{"type": "System.Double", "data": "1.5"}]}}]} where every `data` is a JSON-encoded
// string; the answer {"values": [...same shape...], "errors": [...], "warnings": [...]}.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pipeline.h"
#include "request.h"

namespace dupin::api::hops {

//! Metadata of the remesh component (GET /remesh).
nlohmann::json remesh_metadata();
//! Every component (GET /): a list of metadata objects with their "Uri".
nlohmann::json components();

//! True when a solve `pointer` ("remesh", "/remesh", "http://host:8080/remesh", ".../remesh/")
//! names the remesh component.
bool pointer_is_remesh(const std::string& pointer);

//! Solve body → mesh and options. Throws InvalidInput naming the Hops input ("Vertices[3]",
//! "Faces{2}", "HexSize") on missing or malformed data.
RemeshRequest parse_solve(const nlohmann::json& body);

//! Successful answer: Vertices, Faces (tree, one branch per face), Planarity, Stats.
nlohmann::json solve_answer(const PipelineResult& r);
//! Failure answer: empty values, the messages in errors.
nlohmann::json failure_answer(const std::vector<std::string>& errors,
                              const std::vector<std::string>& warnings = {});

//! One item's value: its `data` decoded as JSON (nesting bounded as the body is; a string that is
//! not JSON is taken as text), or a non-string `data` as it is. Throws InvalidInput naming `field`
//! when the item is not an object with "data" or nests deeper than kMaxJsonDepth.
nlohmann::json decode_item(const nlohmann::json& item, const std::string& field);

//! Parses a Grasshopper path key "{0;1}", "{0}" or "0" / "0;1" into its indices; throws
//! InvalidInput (field = `field`) when malformed.
std::vector<int> parse_path(const std::string& key, const std::string& field);

}  // namespace dupin::api::hops
