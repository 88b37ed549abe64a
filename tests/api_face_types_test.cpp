// The per-face types of a result and the structure's counts of them are one rule (classify_faces):
// on an open mesh, whose boundary cells include clipped hexagons, the per-face types add up to
// statistics.structure.face_types, in the pipeline's result and in its JSON.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "api.h"
#include "generate/generators.h"
#include "pipeline.h"

using namespace dupin;

namespace {

class ApiFaceTypes : public ::testing::TestWithParam<Method> {};

TEST_P(ApiFaceTypes, PerFaceTypesSumToTheStructureCounts) {
  PipelineOptions opt;
  opt.method = GetParam();
  opt.deterministic = true;
  const PipelineResult r = run_pipeline(to_poly_mesh(make_hyperbolic_paraboloid(1.0, 24)), opt);
  const StructureStats& s = r.statistics.structure;
  ASSERT_EQ(r.face_type.size(), r.mesh.F.size());
  ASSERT_GT(s.count(FaceType::BoundaryCell), 0) << "the saddle is open: some faces touch its boundary";

  std::array<int, kNumFaceTypes> counted{};
  for (FaceType t : r.face_type) ++counted[static_cast<int>(t)];
  EXPECT_EQ(counted, s.faces_by_type);
  int sum = 0;
  for (int n : s.faces_by_type) sum += n;
  EXPECT_EQ(sum, s.num_faces);
  EXPECT_EQ(s.num_faces - s.count(FaceType::BoundaryCell), s.num_interior_faces);

  // The JSON: the faces' "type" strings, counted, are structure.face_types; the hexagon shape
  // counts under their older names are the interior hexagons among them.
  const nlohmann::json j = api::result_to_json(r, false, false);
  std::map<std::string, int> per_face;
  for (const auto& f : j["faces"]) per_face[f["type"].get<std::string>()]++;
  const auto& st = j["statistics"]["structure"];
  ASSERT_TRUE(st.contains("face_types"));
  EXPECT_EQ(st["face_types"].size(), size_t(kNumFaceTypes));
  int json_sum = 0;
  for (const auto& [type, n] : st["face_types"].items()) {
    EXPECT_EQ(n.get<int>(), per_face[type]) << type;
    json_sum += n.get<int>();
  }
  EXPECT_EQ(json_sum, st["num_faces"].get<int>());
  EXPECT_EQ(st["convex_hex"].get<int>(), per_face["hex_convex"]);
  EXPECT_EQ(st["rectangular_hex"].get<int>(), per_face["hex_rectangular"]);
  EXPECT_EQ(st["concave_hex"].get<int>(), per_face["hex_concave"]);
}

INSTANTIATE_TEST_SUITE_P(Methods, ApiFaceTypes, ::testing::Values(Method::Dupin, Method::Tpi),
                         [](const auto& p) { return std::string(p.param == Method::Tpi ? "tpi" : "dupin"); });

}  // namespace
