// Bounded JSON reading for untrusted bodies: nesting depth refused while parsing (before any value
// is built), and JSON meshes streamed straight into vertex/face arrays (no DOM for them), counted
// as they arrive and stopped at the face limit.
//
// Why: nlohmann's parser is iterative, but copying, comparing and dumping a DOM recurse, so a
// value nested 100,000 deep overflows a thread's stack the first time it is copied; and a DOM
// costs about 50 bytes per number, so a 60 MB mesh body held as a DOM peaked at 2.2 GB.
#pragma once
#include <nlohmann/json.hpp>
#include <functional>
#include <string>
#include <string_view>

#include "io/mesh_io.h"

namespace dupin {

//! Deepest nesting of arrays/objects any JSON body may have (the top-level value is level 1).
constexpr int kMaxJsonDepth = 64;
//! Values (numbers, strings, ...) a request body may hold outside its mesh arrays; a DOM holds
//! them at about 50 bytes each.
constexpr long long kMaxJsonDomValues = 1'000'000;

//! Parses `text` into a DOM, refusing nesting deeper than `max_depth` (InvalidInput naming `field`
//! "... nested deeper than N levels") and more than `max_values` scalar values (TooLarge; -1 =
//! unbounded). Malformed JSON throws InvalidInput naming `field` with the byte offset, or, when
//! `malformed` is given, sets it and returns null. Messages start with `who` ("request", "hops").
nlohmann::json parse_json_bounded(std::string_view text, const std::string& who, const std::string& field,
                                  int max_depth = kMaxJsonDepth, long long max_values = -1, bool* malformed = nullptr);

//! The "vertices" and "faces" members of one JSON object, streamed.
struct StreamedMesh {
  bool has_vertices = false, has_faces = false;        //!< the member was present
  bool vertices_array = false, faces_array = false;    //!< ... and was an array
  RawMesh mesh;                                        //!< elements read (up to the first bad one)
  //! The first malformed element of each member ("" = none) and its field ("faces[2][1]").
  std::string vertices_error, vertices_field, faces_error, faces_field;
  //! Throws the recorded element error (InvalidInput), if any.
  void throw_if_bad() const;
};

//! A request body {"mesh": {"vertices", "faces"}, ...} or a bare {"vertices", "faces", ...}.
struct StreamedJson {
  nlohmann::json doc;   //!< the document without the streamed members
  StreamedMesh top;     //!< "vertices"/"faces" of the top-level object
  StreamedMesh nested;  //!< "vertices"/"faces" of the top-level object's "mesh" object
};

struct JsonStreamLimits {
  int max_depth = kMaxJsonDepth;
  long long max_faces = kMaxReadFaces;           //!< more faces in either mesh: TooLarge at once
  long long max_dom_values = kMaxJsonDomValues;  //!< values outside the mesh arrays
  //! Called every 65,536 mesh elements with the bytes the streamed meshes hold (capacity
  //! included); may throw to stop the parse (the server's memory budget).
  std::function<void(size_t)> on_memory = {};
};

//! Parses a body whose mesh arrays are streamed (see StreamedJson). Throws InvalidInput for
//! malformed JSON or too deep nesting (field `field`), TooLarge as soon as a mesh holds more than
//! max_faces faces or 3·max_faces + 3 vertices. Element errors ("vertices[3] must be an array of
//! 3 numbers") are recorded in the StreamedMesh, not thrown, so callers can report their own
//! structural errors first.
StreamedJson parse_json_streaming(std::string_view text, const JsonStreamLimits& limits, const std::string& who,
                                  const std::string& field = "body");

//! A JSON mesh file/body {"vertices": [[x,y,z],...], "faces": [[i,j,k,...],...]} read without a
//! DOM; errors as mesh_from_json (InvalidInput naming "vertices[i]"), IOError for malformed JSON.
RawMesh read_json_mesh(std::string_view text, long long max_faces = kMaxReadFaces);

}  // namespace dupin
