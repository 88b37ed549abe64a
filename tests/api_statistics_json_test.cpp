// MeshStatistics → JSON: every field of stage 9's measures under its documented name.
#include <gtest/gtest.h>

#include "api.h"
#include "generate/generators.h"
#include "measure/measure.h"

using namespace dupin;

namespace {

// n × n quads on z = x·y over [-1, 1]²: non-planar faces, one boundary loop.
PolyMesh saddle_quads(int n) {
  PolyMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = -1 + 2.0 * i / n, y = -1 + 2.0 * j / n;
      m.V.emplace_back(x, y, x * y);
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      m.F.push_back({a, a + 1, a + n + 2, a + n + 1});
    }
  return m;
}

}  // namespace

TEST(ApiStatisticsJson, CarriesEveryField) {
  const auto s = measure_all(make_hyperbolic_paraboloid(1, 12), saddle_quads(3));
  const auto j = api::statistics_to_json(s, true);
  EXPECT_EQ(j["structure"]["faces_by_degree"]["4"], 9);
  EXPECT_EQ(j["structure"]["interior_vertices_by_degree"]["4"], 4);
  EXPECT_EQ(j["structure"]["num_faces"], 9);
  EXPECT_EQ(j["structure"]["num_vertices"], 16);
  EXPECT_EQ(j["structure"]["num_non_hex"], 9);
  EXPECT_EQ(j["structure"]["num_interior_faces"], 1);
  EXPECT_EQ(j["structure"]["boundary_loops"], 1);
  EXPECT_EQ(j["structure"]["euler_characteristic"], 1);
  EXPECT_EQ(j["structure"]["manifold"], true);
  for (const char* k : {"convex_hex", "rectangular_hex", "concave_hex", "num_interior_non_hex"})
    EXPECT_TRUE(j["structure"].contains(k)) << k;
  // Every type by name, zeros too: the ring of eight quads touches the boundary, the centre does not.
  EXPECT_EQ(j["structure"]["face_types"],
            (nlohmann::json{{"hex_convex", 0}, {"hex_rectangular", 0}, {"hex_concave", 0}, {"pentagon", 0},
                            {"heptagon", 0}, {"polygon", 1}, {"boundary_cell", 8}}));
  for (const char* k : {"mean", "rms", "max", "mean_out_to_in", "max_out_to_in", "mean_in_to_out", "max_in_to_out"})
    EXPECT_TRUE(j["distance"][k].is_number()) << k;
  EXPECT_EQ(j["distance"]["max"].get<double>(), s.distance.max);
  EXPECT_GT(s.distance.max, 0);
  EXPECT_EQ(j["planarity_mean"].get<double>(), s.planarity_mean);
  EXPECT_EQ(j["planarity_max"].get<double>(), s.planarity_max);
  EXPECT_EQ(j["fraction_planar"].get<double>(), s.fraction_planar);
  EXPECT_EQ(j["plane_distance_max"].get<double>(), s.plane_distance_max);
  EXPECT_GT(s.planarity_max, 0);  // a quad on z = xy is twisted
  ASSERT_EQ(j["face_planarity"]["mean_percent"].size(), 9u);
  EXPECT_EQ(j["face_planarity"]["rms_percent"].size(), 9u);
  EXPECT_EQ(j["face_planarity"]["max_percent"].size(), 9u);
  EXPECT_EQ(j["face_planarity"]["plane_distance"][4].get<double>(), s.face_planarity[4].plane_distance);
  EXPECT_FALSE(j["distance"].contains("face_max"));  // per-face distances go in the faces list
  // Eight boundary quads, no interior hexagon and no nominal cell: counted, no fractions, a note.
  const auto& b = j["boundary_cells"];
  EXPECT_EQ(b["count"], 8);
  EXPECT_EQ(b["full_cell_from"], "none");
  EXPECT_TRUE(b["note"].is_string());
  EXPECT_FALSE(b.contains("area_fraction"));
  EXPECT_GE(b["distinct_shapes"].get<int>(), 1);
  EXPECT_LE(b["distinct_shapes"].get<int>(), 8);
  EXPECT_GT(b["shape_tolerance"].get<double>(), 0);
  // With a nominal cell the fractions are there.
  MeasureOptions nominal;
  nominal.boundary_cells.nominal_cell_area = 4.0 / 9;  // one of the quads, seen from above
  const auto n = api::statistics_to_json(measure_all(make_hyperbolic_paraboloid(1, 12), saddle_quads(3), nominal));
  EXPECT_EQ(n["boundary_cells"]["full_cell_from"], "nominal");
  EXPECT_FALSE(n["boundary_cells"].contains("note"));
  EXPECT_GE(n["boundary_cells"]["area_fraction"]["min"].get<double>(), 1.0);  // tilted: bigger than their shadow
  EXPECT_EQ(n["boundary_cells"]["below_40_percent"], 0);
}

TEST(ApiStatisticsJson, PerFaceOnlyWhenAsked) {
  const auto s = measure_all(make_hyperbolic_paraboloid(1, 12), saddle_quads(2), {.distance = false});
  EXPECT_FALSE(api::statistics_to_json(s).contains("face_planarity"));
  EXPECT_EQ(api::statistics_to_json(s)["distance"]["max"], 0.0);
}
