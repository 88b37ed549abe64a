// The streaming JSON reader (io/json_stream.h): limits enforced while parsing, the mesh arrays
// streamed, element errors named as the DOM reader named them.
#include <gtest/gtest.h>

#include <string>

#include "core/errors.h"
#include "io/json_stream.h"

using namespace dupin;

namespace {

std::string faces_body(int n) {
  std::string s = "{\"mesh\": {\"vertices\": [[0,0,0],[1,0,0],[0,1,0]], \"faces\": [";
  for (int i = 0; i < n; ++i) s += i ? ",[0,1,2]" : "[0,1,2]";
  return s + "]}, \"params\": {\"method\": \"tpi\"}}";
}

}  // namespace

TEST(JsonStream, MeshArraysStreamAndTheRestIsADom) {
  StreamedJson s = parse_json_streaming(faces_body(5), {}, "request");
  EXPECT_EQ(s.nested.mesh.V.size(), 3u);
  EXPECT_EQ(s.nested.mesh.F.size(), 5u);
  EXPECT_TRUE(s.nested.vertices_array && s.nested.faces_array);
  EXPECT_FALSE(s.top.has_vertices || s.top.has_faces);
  EXPECT_EQ(s.doc["params"]["method"], "tpi");
  EXPECT_TRUE(s.doc["mesh"].is_object());
  EXPECT_FALSE(s.doc["mesh"].contains("faces"));  // streamed, not in the DOM
}

TEST(JsonStream, StopsAtTheFaceLimitWhileParsing) {
  EXPECT_NO_THROW(parse_json_streaming(faces_body(100), {.max_faces = 100}, "request"));
  try {
    parse_json_streaming(faces_body(101), {.max_faces = 100}, "request");
    FAIL() << "101 faces passed a limit of 100";
  } catch (const TooLarge& e) {
    EXPECT_EQ(e.field(), "faces");
  }
}

TEST(JsonStream, DepthIsRefusedWhileParsing) {
  const int n = 200000;
  for (const std::string& body : {std::string(n, '[') + std::string(n, ']'),
                                  "{\"params\": {\"a\": " + std::string(n, '[') + std::string(n, ']') + "}}"}) {
    try {
      parse_json_streaming(body, {}, "request");
      FAIL() << "no depth error";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("nested deeper than 64"), std::string::npos) << e.what();
      EXPECT_EQ(e.field(), "body");
    }
  }
  const std::string at_limit = std::string(64, '[') + std::string(64, ']');
  EXPECT_NO_THROW(parse_json_bounded(at_limit, "hops", "HexSize"));
  EXPECT_THROW(parse_json_bounded("[" + at_limit + "]", "hops", "HexSize"), InvalidInput);
}

TEST(JsonStream, MalformedIsReportedOrFlagged) {
  EXPECT_THROW(parse_json_bounded("{\"a\": ", "hops", "x"), InvalidInput);
  bool malformed = false;
  EXPECT_TRUE(parse_json_bounded("dupin", "hops", "x", kMaxJsonDepth, -1, &malformed).is_null());
  EXPECT_TRUE(malformed);
  EXPECT_EQ(parse_json_bounded("1.5", "hops", "x", kMaxJsonDepth, -1, &malformed), 1.5);
  EXPECT_FALSE(malformed);
  // Depth is an error even when malformed text is tolerated.
  EXPECT_THROW(parse_json_bounded(std::string(100, '['), "hops", "x", kMaxJsonDepth, -1, &malformed), InvalidInput);
}

TEST(JsonStream, ElementErrorsNameTheElement) {
  auto field_of = [](const std::string& text) {
    try {
      read_json_mesh(text);
    } catch (const InvalidInput& e) {
      return e.field();
    }
    return std::string("(accepted)");
  };
  const std::string v = "\"vertices\": [[0,0,0],[1,0,0],[0,1,0]]";
  EXPECT_EQ(field_of("{\"vertices\": [[0,0,0],[1,0]], \"faces\": []}"), "vertices[1]");
  EXPECT_EQ(field_of("{\"vertices\": [[0,0,0],[1,0,0,0]], \"faces\": []}"), "vertices[1]");
  EXPECT_EQ(field_of("{\"vertices\": [[0,0,\"z\"]], \"faces\": []}"), "vertices[0]");
  EXPECT_EQ(field_of("{" + v + ", \"faces\": [[0,1,2],[0,1.5,2]]}"), "faces[1][1]");
  EXPECT_EQ(field_of("{" + v + ", \"faces\": [[0,1,2147483648]]}"), "faces[0][2]");
  EXPECT_EQ(field_of("{" + v + ", \"faces\": [[0,1,2], 7]}"), "faces[1]");
  EXPECT_EQ(field_of("{" + v + ", \"faces\": [[0,[1],2]]}"), "faces[0][1]");
  EXPECT_EQ(field_of("{" + v + ", \"faces\": 3}"), "faces");
  EXPECT_EQ(field_of("{" + v + ", \"faces\": [[0,1,2]]}"), "(accepted)");
  EXPECT_THROW(read_json_mesh("{" + v + ", \"faces\": [[0,1,2]]} x"), IOError);
}

TEST(JsonStream, ReportsItsMemoryAsItGrows) {
  size_t last = 0;
  int calls = 0;
  parse_json_streaming(faces_body(200000), {.on_memory = [&](size_t b) {
                                             EXPECT_GE(b, last);
                                             last = b;
                                             ++calls;
                                           }},
                       "request");
  EXPECT_GE(calls, 3);
  EXPECT_GE(last, 131072u * 32);  // at least each face's own heap block
  // A callback that throws stops the parse (the server's memory budget).
  EXPECT_THROW(parse_json_streaming(faces_body(200000), {.on_memory = [](size_t) { throw TooLarge("budget"); }}, "request"),
               TooLarge);
}
