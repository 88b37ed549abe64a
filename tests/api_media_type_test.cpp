// HTTP media types → mesh formats (api/media_type.h): parameters and case ignored, the
// guessed mappings (text/plain → OBJ, application/octet-stream → Draco) kept.
#include <gtest/gtest.h>

#include "media_type.h"

using namespace dupin;
using dupin::api::format_from_content_type;

TEST(ApiMediaType, FormatFromContentType) {
  EXPECT_EQ(format_from_content_type("model/obj"), MeshFormat::Obj);
  EXPECT_EQ(format_from_content_type("text/plain; charset=utf-8"), MeshFormat::Obj);
  EXPECT_EQ(format_from_content_type("application/octet-stream"), MeshFormat::Draco);
  EXPECT_EQ(format_from_content_type("application/draco"), MeshFormat::Draco);
  EXPECT_EQ(format_from_content_type("model/stl"), MeshFormat::Stl);
  EXPECT_EQ(format_from_content_type("application/sla"), MeshFormat::Stl);
  EXPECT_EQ(format_from_content_type("Model/PLY"), MeshFormat::Ply);
  EXPECT_EQ(format_from_content_type("application/ply"), MeshFormat::Ply);
  EXPECT_EQ(format_from_content_type("model/off"), MeshFormat::Off);
  EXPECT_EQ(format_from_content_type("application/json"), MeshFormat::Json);
  EXPECT_EQ(format_from_content_type("image/png"), MeshFormat::Unknown);
  EXPECT_EQ(format_from_content_type("  model/obj \t; charset=x"), MeshFormat::Obj);
  EXPECT_EQ(format_from_content_type(""), MeshFormat::Unknown);
}
