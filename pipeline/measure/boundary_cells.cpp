// Boundary cells against a full cell: their count, their areas as fractions of a full cell's, and
// how many distinct shapes they come in (congruence.h), the numbers that say how much a boundary
// costs to build (docs/method.md "Measures").
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/algorithms.h"
#include "measure/congruence.h"
#include "measure/measure.h"

namespace dupin {
namespace {

// The face's corners in its best-fit plane, counter-clockwise about its normal (any in-plane
// axes do: congruence ignores rotation).
std::vector<Vec2> flat_outline(const PolyMesh& m, int f) {
  const FacePlaneFit fit = fit_face_plane(m, f);
  const Vec3 n = fit.normal;
  const Vec3 seed = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 e1 = n.cross(seed).normalized(), e2 = n.cross(e1);
  std::vector<Vec2> q;
  for (int v : m.F[f]) q.emplace_back((m.V[v] - fit.centroid).dot(e1), (m.V[v] - fit.centroid).dot(e2));
  return q;
}

double outline_area(const std::vector<Vec2>& q) {
  double a = 0;
  for (size_t i = 0; i < q.size(); ++i) {
    const Vec2 &p = q[i], &r = q[(i + 1) % q.size()];
    a += 0.5 * (p.x() * r.y() - p.y() * r.x());
  }
  return std::abs(a);
}

double outline_diameter(const std::vector<Vec2>& q) {
  double d = 0;
  for (size_t i = 0; i < q.size(); ++i)
    for (size_t j = i + 1; j < q.size(); ++j) d = std::max(d, (q[i] - q[j]).norm());
  return d;
}

bool is_interior_hexagon(FaceType t) {
  return t == FaceType::HexConvex || t == FaceType::HexRectangular || t == FaceType::HexConcave;
}

}  // namespace

const char* to_string(FullCellSource s) {
  switch (s) {
    case FullCellSource::InteriorHexagons: return "interior_hexagons";
    case FullCellSource::Nominal: return "nominal";
    default: return "none";
  }
}

BoundaryCellStats measure_boundary_cells(const PolyMesh& m, const std::vector<FaceType>& types,
                                         const BoundaryCellOptions& opt) {
  BoundaryCellStats s;
  std::vector<std::vector<Vec2>> outlines;
  std::vector<double> hex_areas, diameters;
  for (int f = 0; f < m.num_faces() && f < int(types.size()); ++f) {
    if (m.F[f].size() < 3) continue;
    if (types[f] == FaceType::BoundaryCell) {
      outlines.push_back(flat_outline(m, f));
      diameters.push_back(outline_diameter(outlines.back()));
    } else if (is_interior_hexagon(types[f])) {
      hex_areas.push_back(outline_area(flat_outline(m, f)));
    }
  }
  s.count = int(outlines.size());
  if (!hex_areas.empty()) {
    s.full_cell_area = quantile(hex_areas, 0.5);
    s.full_cell_source = FullCellSource::InteriorHexagons;
  } else if (opt.nominal_cell_area > 0) {
    s.full_cell_area = opt.nominal_cell_area;
    s.full_cell_source = FullCellSource::Nominal;
  }
  if (s.count == 0) return s;
  if (s.full_cell_area > 0) {
    std::vector<double> fraction;
    for (const auto& q : outlines) fraction.push_back(outline_area(q) / s.full_cell_area);
    s.fraction_min = *std::min_element(fraction.begin(), fraction.end());
    s.fraction_p10 = quantile(fraction, 0.1);
    s.fraction_median = quantile(fraction, 0.5);
    s.below_40_percent = int(std::count_if(fraction.begin(), fraction.end(), [](double x) { return x < 0.4; }));
  }
  s.shape_tolerance = opt.tolerance > 0 ? opt.tolerance : opt.tolerance_relative * quantile(diameters, 0.5);
  const std::vector<int> cls = group_congruent(outlines, s.shape_tolerance);
  s.distinct_shapes = cls.empty() ? 0 : *std::max_element(cls.begin(), cls.end()) + 1;
  return s;
}

}  // namespace dupin
