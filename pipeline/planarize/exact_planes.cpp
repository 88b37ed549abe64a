// Vertices onto the intersection of their faces' planes (exact_planes), conditioned by the
// spread of the normals: nearly parallel planes meet far away, so such vertices stay put.
#include "planarize/exact_planes.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace dupin::planarize_detail {

ExactPlanesReport snap_to_face_planes(PolyMesh& mesh, const FacePlanes& planes, double min_angle_deg,
                                      double max_move, const std::vector<int>& fixed) {
  ExactPlanesReport rep;
  std::vector<std::vector<int>> faces_of(mesh.num_vertices());
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int v : mesh.F[f]) faces_of[v].push_back(f);
  std::vector<uint8_t> is_fixed(mesh.num_vertices(), 0);
  for (int v : fixed)
    if (v >= 0 && v < mesh.num_vertices()) is_fixed[v] = 1;
  const double min_sigma = std::sin(min_angle_deg * std::numbers::pi / 180.0);
  std::vector<Vec3> out = mesh.V;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const auto& fs = faces_of[v];
    if (is_fixed[v] || fs.empty()) continue;
    if (fs.size() > 3) {
      ++rep.over_determined;
      continue;
    }
    const int k = int(fs.size());
    Eigen::MatrixXd N(k, 3);
    Eigen::VectorXd r(k);
    for (int i = 0; i < k; ++i) {
      N.row(i) = planes.normal[fs[i]].transpose();
      r(i) = planes.offset[fs[i]] - planes.normal[fs[i]].dot(mesh.V[v]);
    }
    // Minimal move onto all k planes: N⁺ r (k ≤ 3 rows, full row rank when well conditioned).
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(N, Eigen::ComputeFullU | Eigen::ComputeFullV);
    if (svd.singularValues().minCoeff() < min_sigma * (k > 1 ? 1.0 : 0.0)) {
      ++rep.ill_conditioned;
      continue;
    }
    const Vec3 move = svd.solve(r);
    if (!move.allFinite() || move.norm() > max_move) {
      ++rep.ill_conditioned;
      continue;
    }
    out[v] = mesh.V[v] + move;
    rep.max_move = std::max(rep.max_move, move.norm());
    ++rep.moved;
  }
  mesh.V = std::move(out);
  return rep;
}

}  // namespace dupin::planarize_detail
