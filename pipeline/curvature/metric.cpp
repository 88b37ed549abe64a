// Stages 2–3: anisotropy metric II+ (paper §5.1, §6 "Anisotropic metric"), guiding direction
// and alignment weights (§6), abstract curvature shape (docs/method.md "Curvature shape").
#include "curvature/metric.h"
#include "core/algorithms.h"

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <Eigen/SVD>
#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <string>

#include "core/errors.h"
#include "curvature/sym2.h"

namespace dupin {

namespace {


double wrap_angle(double a) {  // to (−π, π]
  a = std::remainder(a, 2 * M_PI);
  if (a <= -M_PI) a += 2 * M_PI;
  return a;
}

Eigen::Matrix<double, 3, 2> basis(const FaceFrame& fr) {
  Eigen::Matrix<double, 3, 2> B;
  B.col(0) = fr.e1;
  B.col(1) = fr.e2;
  return B;
}

// Symmetric 3×3 ↔ 6 numbers (xx, xy, xz, yy, yz, zz).
using Sym6 = Eigen::Matrix<double, 6, 1>;
Sym6 pack(const Eigen::Matrix3d& M) {
  Sym6 s;
  s << M(0, 0), M(0, 1), M(0, 2), M(1, 1), M(1, 2), M(2, 2);
  return s;
}
Eigen::Matrix3d unpack(const Sym6& s) {
  Eigen::Matrix3d M;
  M << s[0], s[1], s[2], s[1], s[3], s[4], s[2], s[4], s[5];
  return M;
}

}  // namespace

FaceFrame face_frame(const TriMesh& m, int f) {
  const Vec3 &p0 = m.V[m.F[f][0]], &p1 = m.V[m.F[f][1]], &p2 = m.V[m.F[f][2]];
  FaceFrame fr;
  Vec3 e1 = p1 - p0, n = e1.cross(p2 - p0);
  const double ln = n.norm(), l1 = e1.norm();
  if (ln > 0 && l1 > 0) {
    fr.n = n / ln;
    fr.e1 = e1 / l1;
  } else {  // degenerate: any orthonormal frame
    fr.n = Vec3::UnitZ();
    fr.e1 = Vec3::UnitX();
  }
  fr.e2 = fr.n.cross(fr.e1);
  return fr;
}

namespace {

// κ over the non-planar faces only: planar faces' |k| is noise (and may be 98 % of a mostly
// flat roof, which would make κ tiny and every real curvature saturate).
double robust_kappa(const CurvatureResult& c, double kappa_quantile) {
  const int nf = static_cast<int>(c.k_min.size());
  std::vector<double> kabs;
  kabs.reserve(nf);
  for (int f = 0; f < nf; ++f)
    if (c.face_class[f] != CurvatureClass::Planar)
      kabs.push_back(std::max(std::abs(c.k_min[f]), std::abs(c.k_max[f])));
  return quantile(kabs, kappa_quantile);
}

// Guiding direction vote (paper §6): each parabolic face adds |H| to the side of its curved
// direction; per triangle as in the paper (not area-weighted).
void vote_guiding_direction(const CurvatureResult& c, MetricResult& res) {
  for (size_t f = 0; f < c.face_class.size(); ++f) {
    if (c.face_class[f] != CurvatureClass::Parabolic) continue;
    const double H = std::abs(0.5 * (c.k_min[f] + c.k_max[f]));
    (std::abs(c.k_max[f]) >= std::abs(c.k_min[f]) ? res.vote_dmax : res.vote_dmin) += H;
  }
  res.guide_is_dmax = res.vote_dmax >= res.vote_dmin;
}

// Per face: its frame, the guide direction dir2 and, on non-planar faces, the log-metric
// log II+ = U diag(log f(k_min), log f(k_max)) Uᵀ in the frame. Returns the number of planar faces.
template <class F>
int face_log_metrics(const TriMesh& m, const CurvatureResult& c, const F& f_of, MetricResult& res,
                     std::vector<Eigen::Matrix2d>& logt, std::vector<Eigen::Vector2d>& dir2) {
  const int nf = m.num_faces();
  int n_planar = 0;
  for (int f = 0; f < nf; ++f) {
    res.frame[f] = face_frame(m, f);
    const FaceFrame& fr = res.frame[f];
    Eigen::Vector2d umin(c.d_min[f].dot(fr.e1), c.d_min[f].dot(fr.e2));
    Eigen::Vector2d umax(c.d_max[f].dot(fr.e1), c.d_max[f].dot(fr.e2));
    if (umin.norm() < 1e-12 || umax.norm() < 1e-12) {  // no directions (e.g. zero curvature)
      umin = Eigen::Vector2d::UnitX();
      umax = Eigen::Vector2d::UnitY();
    }
    umin.normalize();
    umax = Eigen::Vector2d(-umin.y(), umin.x());  // exactly orthogonal (sign is irrelevant)
    dir2[f] = res.guide_is_dmax ? umax : umin;
    if (c.face_class[f] == CurvatureClass::Planar) {
      ++n_planar;
      continue;
    }
    const double lmin = std::log(f_of(c.k_min[f])), lmax = std::log(f_of(c.k_max[f]));
    logt[f] = lmin * umin * umin.transpose() + lmax * umax * umax.transpose();
  }
  return n_planar;
}

// Planar faces: harmonic interpolation over the dual graph of (a) the log-metric and (b) the
// guide's line tensor d dᵀ, both as ambient 3×3 tensors so that neighbouring face frames need
// no explicit transport; Dirichlet data from the non-planar faces. A planar region touching
// no non-planar face keeps the identity metric. Crease edges (`feature_edge`, may be null) join
// nothing: a flat panel beside a crease is not stretched by the curvature across it.
void fill_planar_faces(const TriTopology& t, const CurvatureResult& c, const std::vector<FaceFrame>& frame,
                       int n_planar, const std::vector<uint8_t>* feature_edge, std::vector<Eigen::Matrix2d>& logt,
                       std::vector<Eigen::Vector2d>& dir2) {
  const int nf = static_cast<int>(frame.size());
  // The face across half-edge h, or −1 across the boundary and creases.
  auto across = [&](int h) {
    const int o = t.opposite[h];
    if (o < 0 || (feature_edge && (*feature_edge)[t.edge_of[h]])) return -1;
    return face_of(o);
  };
  std::vector<int> idx(nf, -1);
  std::vector<int> planar;
  planar.reserve(n_planar);
  for (int f = 0; f < nf; ++f)
    if (c.face_class[f] == CurvatureClass::Planar) {
      idx[f] = static_cast<int>(planar.size());
      planar.push_back(f);
    }
  // Planar components and whether they touch data.
  std::vector<int> comp(n_planar, -1);
  std::vector<uint8_t> touches;
  std::vector<int> stack;
  for (int s = 0; s < n_planar; ++s) {
    if (comp[s] >= 0) continue;
    const int id = static_cast<int>(touches.size());
    touches.push_back(0);
    comp[s] = id;
    stack.push_back(s);
    while (!stack.empty()) {
      const int f = planar[stack.back()];
      stack.pop_back();
      for (int i = 0; i < 3; ++i) {
        const int g = across(3 * f + i);
        if (g < 0) continue;
        if (idx[g] < 0) {
          touches[id] = 1;
        } else if (comp[idx[g]] < 0) {
          comp[idx[g]] = id;
          stack.push_back(idx[g]);
        }
      }
    }
  }
  // Unknowns: planar faces of touching components.
  std::vector<int> unk(n_planar, -1);
  int nu = 0;
  for (int s = 0; s < n_planar; ++s)
    if (touches[comp[s]]) unk[s] = nu++;
  std::vector<Eigen::Matrix3d> L3(nf), D3(nf);
  for (int f = 0; f < nf; ++f) {
    const auto B = basis(frame[f]);
    L3[f] = B * logt[f] * B.transpose();
    D3[f] = B * dir2[f] * dir2[f].transpose() * B.transpose();
  }
  if (nu == 0) return;
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(4 * nu);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nu, 12);
  for (int s = 0; s < n_planar; ++s) {
    const int r = unk[s];
    if (r < 0) continue;
    const int f = planar[s];
    double diag = 0;
    for (int i = 0; i < 3; ++i) {
      const int g = across(3 * f + i);
      if (g < 0) continue;
      diag += 1;
      if (idx[g] >= 0) {
        trip.emplace_back(r, unk[idx[g]], -1.0);
      } else {
        rhs.row(r).head<6>() += pack(L3[g]).transpose();
        rhs.row(r).tail<6>() += pack(D3[g]).transpose();
      }
    }
    trip.emplace_back(r, r, diag);
  }
  Eigen::SparseMatrix<double> A(nu, nu);
  A.setFromTriplets(trip.begin(), trip.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  if (solver.info() != Eigen::Success)
    throw SolverError("metric: factorisation of the planar-region Laplacian failed (" +
                      std::to_string(nu) + " planar faces)");
  const Eigen::MatrixXd X = solver.solve(rhs);
  for (int s = 0; s < n_planar; ++s) {
    const int r = unk[s];
    if (r < 0) continue;
    const int f = planar[s];
    const auto B = basis(frame[f]);
    Sym6 l = X.row(r).head<6>().transpose(), d = X.row(r).tail<6>().transpose();
    Eigen::Matrix2d L2 = B.transpose() * unpack(l) * B;
    logt[f] = 0.5 * (L2 + L2.transpose());
    const Eigen::Matrix2d D2 = B.transpose() * unpack(d) * B;
    const sym2::Eig de = sym2::eig(D2);
    // Keep the face's own direction where the interpolated line field is undecided.
    if (de.l1 - de.l0 > 1e-6 * std::max(1.0, std::abs(de.l1))) dir2[f] = de.u1;
  }
}

// II+ and its square root from the log-metric, G_u on the surface and in the q-frame, and the
// alignment weights by class (near-umbilic elliptic faces scaled, highly curved ones hard).
void finish_faces(const CurvatureResult& c, const MetricOptions& opt,
                  const std::vector<Eigen::Matrix2d>& logt, const std::vector<Eigen::Vector2d>& dir2,
                  MetricResult& res) {
  const int nf = static_cast<int>(logt.size());
  for (int f = 0; f < nf; ++f) {
    const sym2::Eig e = sym2::eig(logt[f]);
    res.tensor[f] = sym2::apply(e, [](double x) { return std::exp(x); });
    res.sqrt_tensor[f] = sym2::apply(e, [](double x) { return std::exp(0.5 * x); });
    const FaceFrame& fr = res.frame[f];
    res.guide[f] = dir2[f].x() * fr.e1 + dir2[f].y() * fr.e2;
    res.guide_q[f] = (res.sqrt_tensor[f] * dir2[f]).normalized();
    switch (c.face_class[f]) {
      case CurvatureClass::Planar: res.alignment_weight[f] = 0; break;
      case CurvatureClass::Parabolic: res.alignment_weight[f] = 4 * opt.lambda; break;
      case CurvatureClass::Hyperbolic: res.alignment_weight[f] = 2 * opt.lambda; break;
      case CurvatureClass::Elliptic: res.alignment_weight[f] = opt.lambda; break;
    }
    bool umbilic = false;
    if (c.face_class[f] == CurvatureClass::Elliptic && opt.umbilic_anisotropy > 0) {
      const double lo = std::min(std::abs(c.k_min[f]), std::abs(c.k_max[f]));
      const double hi = std::max(std::abs(c.k_min[f]), std::abs(c.k_max[f]));
      const double alpha = hi > 0 ? (hi - lo) / (hi + lo) : 0.0;
      if (alpha < opt.umbilic_anisotropy) {
        // Zero below half the threshold (a whole umbilic region then takes the smoothest field,
        // the eigenvector), ramping to full weight at the threshold.
        umbilic = true;
        res.alignment_weight[f] *= std::clamp(2 * alpha / opt.umbilic_anisotropy - 1, 0.0, 1.0);
      }
    }
    if (!umbilic && c.face_class[f] != CurvatureClass::Planar && f < static_cast<int>(c.highly_curved.size()) &&
        c.highly_curved[f]) {
      res.alignment_weight[f] = opt.hard_weight;
      res.hard[f] = 1;
    }
  }
}

}  // namespace

MetricResult compute_metric(const TriMesh& m, const TriTopology& t, const CurvatureResult& c,
                            const MetricOptions& opt, const std::vector<uint8_t>* feature_edge) {
  const int nf = m.num_faces();
  if (static_cast<int>(c.k_min.size()) != nf || static_cast<int>(c.face_class.size()) != nf)
    throw InvalidInput("metric: curvature result has " + std::to_string(c.k_min.size()) +
                       " faces, mesh has " + std::to_string(nf));
  check_options(opt);
  MetricResult res;
  res.frame.resize(nf);
  res.tensor.assign(nf, Eigen::Matrix2d::Identity());
  res.sqrt_tensor.assign(nf, Eigen::Matrix2d::Identity());
  res.guide.assign(nf, Vec3::Zero());
  res.guide_q.assign(nf, Vec2::UnitX());
  res.alignment_weight.assign(nf, 0.0);
  res.hard.assign(nf, 0);
  if (nf == 0) return res;

  res.kappa = robust_kappa(c, opt.kappa_quantile);
  const double scale = res.kappa > 0 ? opt.a / res.kappa : 0.0;
  const double kappa = res.kappa;
  auto f_of = [&](double x) { return 1.0 + scale * std::min(std::abs(x), kappa); };
  vote_guiding_direction(c, res);

  std::vector<Eigen::Matrix2d> logt(nf, Eigen::Matrix2d::Zero());
  std::vector<Eigen::Vector2d> dir2(nf);
  const int n_planar = face_log_metrics(m, c, f_of, res, logt, dir2);
  if (n_planar > 0) fill_planar_faces(t, c, res.frame, n_planar, feature_edge, logt, dir2);
  finish_faces(c, opt, logt, dir2, res);
  return res;
}

CurvatureShape compute_curvature_shape(const TriMesh& m, const TriTopology& t,
                                       const MetricResult& metric) {
  const int nf = m.num_faces(), nv = m.num_vertices();
  if (static_cast<int>(metric.sqrt_tensor.size()) != nf ||
      static_cast<int>(metric.frame.size()) != nf)
    throw InvalidInput("curvature_shape: metric has " + std::to_string(metric.sqrt_tensor.size()) +
                       " faces, mesh has " + std::to_string(nf));
  CurvatureShape s;
  s.q.resize(nf);
  s.cot.resize(nf);
  s.area.resize(nf);
  s.connection.assign(3 * nf, 0.0);
  s.angle_defect.assign(nv, 0.0);
  std::vector<double> angle_sum(nv, 0.0);
  for (int f = 0; f < nf; ++f) {
    const FaceFrame& fr = metric.frame[f];
    const Vec3& p0 = m.V[m.F[f][0]];
    for (int i = 0; i < 3; ++i) {
      const Vec3 d = m.V[m.F[f][i]] - p0;
      s.q[f][i] = metric.sqrt_tensor[f] * Vec2(d.dot(fr.e1), d.dot(fr.e2));
    }
    const Vec2 a = s.q[f][1] - s.q[f][0], b = s.q[f][2] - s.q[f][0];
    s.area[f] = 0.5 * (a.x() * b.y() - a.y() * b.x());
    if (!(s.area[f] > 0))
      throw TopologyError("curvature_shape: face " + std::to_string(f) +
                              " is degenerate (q-triangle area " + std::to_string(s.area[f]) + ")",
                          "faces[" + std::to_string(f) + "]");
    for (int i = 0; i < 3; ++i) {
      const Vec2 u = s.q[f][(i + 1) % 3] - s.q[f][i], w = s.q[f][(i + 2) % 3] - s.q[f][i];
      const double cr = u.x() * w.y() - u.y() * w.x(), dt = u.dot(w);
      s.cot[f][i] = dt / cr;
      angle_sum[m.F[f][i]] += std::atan2(cr, dt);
    }
  }
  for (int h = 0; h < 3 * nf; ++h) {
    const int o = t.opposite[h];
    if (o < 0 || o < h) continue;
    const int f = face_of(h), i = corner_of(h), g = face_of(o), j = corner_of(o);
    // Edge A→B of h; in g, o runs B→A, so A is corner j+1 and B is corner j.
    const Vec2 ef = s.q[f][(i + 1) % 3] - s.q[f][i];
    const Vec2 eg = s.q[g][j] - s.q[g][(j + 1) % 3];
    const double r = wrap_angle(std::atan2(eg.y(), eg.x()) - std::atan2(ef.y(), ef.x()));
    s.connection[h] = r;
    s.connection[o] = -r;
  }
  for (int v = 0; v < nv; ++v) {
    if (t.vertex_halfedge[v] < 0) continue;
    s.angle_defect[v] = (t.is_boundary_vertex[v] ? M_PI : 2 * M_PI) - angle_sum[v];
  }
  return s;
}

// Uniform edge weights need no topology; t keeps the signature of the other curvature functions.
std::vector<Vec3> embed_curvature_shape(const TriMesh& m, const TriTopology& /*t*/,
                                        const CurvatureShape& shape) {
  // Local/global (ARAP-style) fit of 3D triangles to the q-triangles, starting from the input:
  // local step = best rotation of each q-triangle onto its current 3D triangle (3×2 Procrustes),
  // global step = one Poisson solve with uniform edge weights and a weak pull to the previous
  // iterate (fixes the translation). Display only: a few iterations suffice.
  const int nf = m.num_faces(), nv = m.num_vertices();
  std::vector<Vec3> X = m.V;
  if (nf == 0) return X;
  if (static_cast<int>(shape.q.size()) != nf)
    throw InvalidInput("curvature_shape: curvature shape has " + std::to_string(shape.q.size()) +
                       " faces, mesh has " + std::to_string(nf));
  const double eps = 1e-4;
  std::vector<Eigen::Triplet<double>> trip;
  for (int f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i) {
      const int a = m.F[f][i], b = m.F[f][(i + 1) % 3];
      trip.emplace_back(a, a, 1.0);
      trip.emplace_back(b, b, 1.0);
      trip.emplace_back(a, b, -1.0);
      trip.emplace_back(b, a, -1.0);
    }
  for (int v = 0; v < nv; ++v) trip.emplace_back(v, v, eps);
  Eigen::SparseMatrix<double> A(nv, nv);
  A.setFromTriplets(trip.begin(), trip.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  if (solver.info() != Eigen::Success)
    throw SolverError("curvature_shape: factorisation for the embedding failed");
  std::vector<Eigen::Matrix<double, 3, 2>> Rf(nf);
  Eigen::MatrixXd rhs(nv, 3);
  for (int it = 0; it < 8; ++it) {
    for (int f = 0; f < nf; ++f) {
      Eigen::Matrix<double, 3, 2> C = Eigen::Matrix<double, 3, 2>::Zero();
      for (int i = 0; i < 3; ++i) {
        const int a = m.F[f][i], b = m.F[f][(i + 1) % 3];
        C += (X[b] - X[a]) * (shape.q[f][(i + 1) % 3] - shape.q[f][i]).transpose();
      }
      Eigen::JacobiSVD<Eigen::Matrix<double, 3, 2>> svd(C, Eigen::ComputeFullU | Eigen::ComputeFullV);
      Rf[f] = svd.matrixU().leftCols<2>() * svd.matrixV().transpose();
    }
    rhs.setZero();
    for (int v = 0; v < nv; ++v) rhs.row(v) = eps * X[v].transpose();
    for (int f = 0; f < nf; ++f)
      for (int i = 0; i < 3; ++i) {
        const int a = m.F[f][i], b = m.F[f][(i + 1) % 3];
        const Vec3 target = Rf[f] * (shape.q[f][(i + 1) % 3] - shape.q[f][i]);
        rhs.row(b) += target.transpose();
        rhs.row(a) -= target.transpose();
      }
    const Eigen::MatrixXd Y = solver.solve(rhs);
    for (int v = 0; v < nv; ++v) X[v] = Y.row(v).transpose();
  }
  return X;
}

}  // namespace dupin
