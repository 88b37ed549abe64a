// Baseline: tangent-plane intersection dual (Troche 2008, Zimmer 2013; docs/method.md
// "Tangent-plane baseline").
#include "tpi/tpi.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <string>

#include "core/errors.h"

namespace dupin {

TpiResult compute_tpi(const TriMesh& m, const TriTopology& t, const TpiOptions& opt) {
  const int nv = m.num_vertices(), nf = m.num_faces();
  if (static_cast<int>(t.vertex_halfedge.size()) != nv || static_cast<int>(t.opposite.size()) != 3 * nf)
    throw InvalidInput("tpi: topology does not belong to this mesh");
  check_options(opt);
  TpiResult r;

  // Area-weighted vertex normals: the unnormalised face cross product is 2·area·n.
  r.vertex_normals.assign(nv, Vec3::Zero());
  for (int f = 0; f < nf; ++f) {
    const auto& F = m.F[f];
    const Vec3 n = (m.V[F[1]] - m.V[F[0]]).cross(m.V[F[2]] - m.V[F[0]]);
    for (int v : F) r.vertex_normals[v] += n;
  }
  for (int v = 0; v < nv; ++v) {
    const double l = r.vertex_normals[v].norm();
    if (l > 0) r.vertex_normals[v] /= l;
  }

  // Dual vertex per triangle.
  std::vector<Vec3> dual(nf);
  for (int f = 0; f < nf; ++f) {
    const auto& F = m.F[f];
    Eigen::Matrix3d N;
    Vec3 d;
    for (int i = 0; i < 3; ++i) {
      N.row(i) = r.vertex_normals[F[i]].transpose();
      d[i] = r.vertex_normals[F[i]].dot(m.V[F[i]]);
    }
    const Eigen::Matrix3d A = N.transpose() * N;
    const Vec3 ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(A, Eigen::EigenvaluesOnly).eigenvalues();
    const bool degenerate = !(ev[2] > 0) || ev[0] < opt.degenerate_condition * ev[2];
    if (!degenerate) {
      // Solve N x = d itself, not the normal equations: cond(N) is the square root of cond(A).
      dual[f] = N.fullPivLu().solve(d);
    } else {
      const Vec3 c = (m.V[F[0]] + m.V[F[1]] + m.V[F[2]]) / 3.0;
      const double mu = opt.regularization;
      dual[f] = (A + mu * Eigen::Matrix3d::Identity()).ldlt().solve(N.transpose() * d + mu * c);
      r.degenerate.push_back(f);
    }
  }

  // One face per interior vertex: its triangles in CCW order (outgoing half-edges).
  std::vector<int> new_index(nf, -1);
  for (int v = 0; v < nv; ++v) {
    if (t.is_boundary_vertex[v] || t.vertex_halfedge[v] < 0) continue;
    std::vector<int> face;
    for (int h : outgoing_halfedges(m, t, v)) {
      const int f = face_of(h);
      if (new_index[f] < 0) {
        new_index[f] = r.mesh.num_vertices();
        r.mesh.V.push_back(dual[f]);
        r.vertex_triangle.push_back(f);
      }
      face.push_back(new_index[f]);
    }
    r.mesh.F.push_back(std::move(face));
    r.face_vertex.push_back(v);
  }
  const double edge = mean_edge_length(m);
  for (int k = 0; k < r.mesh.num_vertices(); ++k) {
    const auto& F = m.F[r.vertex_triangle[k]];
    const Vec3 c = (m.V[F[0]] + m.V[F[1]] + m.V[F[2]]) / 3.0;
    if (edge > 0) r.max_offset = std::max(r.max_offset, (r.mesh.V[k] - c).norm() / edge);
  }
  if (r.mesh.F.empty())
    throw TopologyError("tpi: the mesh has no interior vertex, so its dual has no face");
  return r;
}

}  // namespace dupin
