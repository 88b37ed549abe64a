// Stage 0 validation and repair (docs/method.md "Validation and repair"):
// raw polygon soup → manifold, consistently oriented TriMesh, in linear time. The passes are in
// repair.h; this driver runs them in order and checks `cancel` between them.
#include "io/validate.h"

#include <utility>

#include "io/repair.h"

namespace dupin {

ValidatedMesh validate_mesh(const PolyMesh& raw, const ValidateOptions& opt, const CancelToken* cancel) {
  check_options(opt);
  ValidatedMesh out;
  ValidationReport& rep = out.report;
  rep.input_vertices = raw.num_vertices();
  rep.input_faces = raw.num_faces();

  const long long triangles = check_raw_mesh(raw, opt, rep);
  check_cancel(cancel, "validate");
  const WeldResult weld = weld_vertices(raw.V, opt.weld_tolerance, rep);
  check_cancel(cancel, "validate");
  TriangleSoup soup = triangulate_faces(raw, weld.representative, rep, triangles);
  check_cancel(cancel, "validate");
  drop_zero_area_triangles(soup, opt.min_face_area, weld.diagonal, rep);
  drop_duplicate_triangles(soup, rep);
  check_triangles_left(soup, weld);
  check_cancel(cancel, "validate");
  HalfEdgeTwins twins = pair_half_edges(soup);
  check_cancel(cancel, "validate");
  orient_consistently(soup, twins, opt.fix_orientation, rep);
  check_cancel(cancel, "validate");
  split_nonmanifold_vertices(soup, twins, opt.split_nonmanifold_vertices, rep);
  check_cancel(cancel, "validate");
  compact_vertices(std::move(soup), weld.representative, opt.drop_unreferenced, out);
  out.welded_onto = weld.representative;
  label_components(out);
  return out;
}

}  // namespace dupin
