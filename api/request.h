// Request parsing for POST /v1/remesh: a JSON body {"mesh", "params"} or a raw mesh body with
// params in the query string, turned into the pipeline's types. HTTP-agnostic (no httplib here).
#pragma once
#include <nlohmann/json.hpp>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "io/mesh_io.h"
#include "io/sheets.h"
#include "pipeline.h"

namespace dupin::api {

//! Parameters that belong to the request, not to PipelineOptions (they never reach
//! options_from_json): "timeout_s", "include", "variants", and "_test_*" hooks the server honours
//! only when enabled.
bool is_request_param(const std::string& name);

//! Smallest per-request deadline "timeout_s" accepted (the server's /v1/info advertises it).
constexpr double kMinTimeoutS = 0.001;

//! Most layout alternatives one request may ask for ("variants"): each is a whole pipeline run.
constexpr int kMaxVariants = 8;

struct RemeshRequest {
  PolyMesh mesh;                 //!< raw polygon soup as sent (validated later by the pipeline)
  PipelineOptions options;       //!< parsed and range-checked
  nlohmann::json params = nlohmann::json::object();          //!< pipeline params as given
  nlohmann::json request_params = nlohmann::json::object();  //!< timeout_s, _test_* (as given)
  double timeout_s = 0;          //!< requested deadline in seconds; 0 = server default
  //! Layout alternatives wanted ("variants", 1..kMaxVariants): pipeline runs with
  //! options.variant, options.variant + 1, ... (variant_seed is the first).
  int variants = 1;
};

//! What "include" may name: extra members of the JSON result. "fabrication" runs the
//! fabrication stage and adds its panels, nodes, beams and panel types.
inline constexpr const char* kIncludeChoices[] = {"fabrication"};

//! Query-string pairs → params object. Values stay strings: options_from_json coerces them, a
//! comma-separated fixed_vertices too (parse_vertex_list). A repeated key throws InvalidInput
//! naming "params.<key>".
nlohmann::json params_from_query(const std::multimap<std::string, std::string>& query);

//! Throws InvalidInput (field `field`) when `j` nests arrays/objects deeper than `max_depth`.
//! Iterative: nlohmann's copy, dump and compare recurse, so a 2 MB body of 1M '[' would
//! overflow a handler thread's stack (it crashed the server) once the value is copied.
void check_json_depth(const nlohmann::json& j, int max_depth, const std::string& field);
constexpr int kMaxJsonDepth = 64;  //!< same as io/json_stream.h's dupin::kMaxJsonDepth

//! Parses a JSON body: {"mesh": {"vertices", "faces"}, "params": {...}}. `query_params` (from
//! params_from_query) are defaults that the body's params override. Throws InvalidInput with
//! field "body" for malformed JSON or nesting deeper than kMaxJsonDepth, "mesh"/"params" for
//! missing or mistyped members, and the mesh reader's field ("vertices[3]") for bad elements.
//! The mesh arrays are streamed (io/json_stream.h): no DOM for them, and TooLarge as soon as
//! more than `max_faces` faces have been read.
//! `on_memory` (may throw) hears the bytes the mesh holds as it grows, every 65,536 elements.
RemeshRequest parse_json_request(const std::string& body, const nlohmann::json& query_params = nlohmann::json::object(),
                                 long long max_faces = kMaxReadFaces,
                                 const std::function<void(size_t)>& on_memory = {});

//! Parses a raw mesh body of the given format with params from the query string. A Draco body
//! claiming more faces than the request's max_faces or `max_faces` throws TooLarge unread.
RemeshRequest parse_mesh_request(const std::string& body, MeshFormat format,
                                 const nlohmann::json& query_params = nlohmann::json::object(),
                                 long long max_faces = kMaxReadFaces);

//! Splits params into pipeline and request params and fills `r` (options, timeout_s). Exposed for
//! the Hops endpoint, which builds its mesh itself.
void apply_params(RemeshRequest& r, const nlohmann::json& params);

//! Media type without parameters, lower-case: "Application/JSON; charset=utf-8" → "application/json".
std::string media_type(const std::string& content_type);

//! What the client asked the response to be, from its Accept header. Progress: the JSON result
//! as the last of a stream of progress events, one JSON object a line (application/x-ndjson) or
//! as server-sent events (text/event-stream). Sheets: the fabrication stage's cut sheets.
enum class ResponseKind { Json, Mesh, Progress, Sheets };
struct ResponseFormat {
  ResponseKind kind = ResponseKind::Json;
  MeshFormat mesh_format = MeshFormat::Unknown;  //!< for Mesh
  SheetFormat sheet_format = SheetFormat::Unknown;  //!< for Sheets: the fabrication stage's cut sheets
  std::string content_type = "application/json";
};
//! First entry of the Accept list (in the order written; q-values are ignored) that names JSON,
//! */*, a progress stream, a mesh media type (model/obj, application/octet-stream = Draco, ...)
//! or cut sheets (image/svg+xml; application/dxf, image/vnd.dxf, image/x-dxf). Empty or
//! unrecognised → JSON.
ResponseFormat response_format(const std::string& accept);

}  // namespace dupin::api
