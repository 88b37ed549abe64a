// Stage 4: 6-RoSy field as the power vector z = u⁶ (Knöppel et al. 2013), aligned to the pulled
// back guiding field with per-class weights (paper §5.2, §6 "Alignment"); singularity indices.
#include "field/field.h"

#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/errors.h"
#include "core/sparse_cholesky.h"

namespace dupin {

namespace {

using Cplx = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

// Angle difference reduced to the closest of the six branches: result in [−π/6, π/6].
double branch_residual(double a) { return a - (kPi / 3) * std::round(a / (kPi / 3)); }

// Per-face alignment weight λ'_f and target g_f = e^{6i(θ_G + π/2)}.
void alignment_targets(const MetricResult& metric, const CurvatureShape& shape, const FieldOptions& opt,
                       bool have_hard, double mean_area, std::vector<double>& lambda,
                       std::vector<Cplx>& target) {
  const int nf = static_cast<int>(lambda.size());
  double soft_sum = 0;
  int soft_count = 0;
  for (int f = 0; f < nf; ++f) {
    const Vec2& g = metric.guide_q[f];
    const double th = std::atan2(g.y(), g.x()) + kPi / 2;
    target[f] = std::polar(1.0, 6 * th);
    const bool hard = have_hard && metric.hard[f];
    if (!hard && metric.alignment_weight[f] > 0) soft_sum += metric.alignment_weight[f], ++soft_count;
  }
  for (int f = 0; f < nf; ++f) {
    double w = metric.alignment_weight[f];
    if (!opt.hard_in_curved && have_hard && metric.hard[f])
      w = soft_count ? soft_sum / soft_count : 0.0;
    if (!(w >= 0) || !std::isfinite(w))
      throw InvalidInput("field: face " + std::to_string(f) + " has alignment weight " +
                             std::to_string(w),
                         "faces[" + std::to_string(f) + "]");
    lambda[f] = opt.alignment_scale * w * shape.area[f] / mean_area;
  }
}

// Hard faces dominate their edges' diamond weights (about √3 each) by six orders of magnitude.
constexpr double kHardWeight = 1e6;

// A model-space tangent vector of face f in the face's q-frame: the linear map that takes the
// triangle's edges to its q-edges.
Vec2 to_q_frame(const TriMesh& m, const CurvatureShape& shape, int f, const Vec3& d) {
  const Vec3 e1 = m.V[m.F[f][1]] - m.V[m.F[f][0]], e2 = m.V[m.F[f][2]] - m.V[m.F[f][0]];
  Eigen::Matrix2d G;
  G << e1.dot(e1), e1.dot(e2), e1.dot(e2), e2.dot(e2);
  const double det = G(0, 0) * G(1, 1) - G(0, 1) * G(1, 0);
  if (!(std::abs(det) > 0)) return Vec2::Zero();
  const double r1 = e1.dot(d), r2 = e2.dot(d);
  const Eigen::Vector2d ab((G(1, 1) * r1 - G(0, 1) * r2) / det, (G(0, 0) * r2 - G(1, 0) * r1) / det);
  return ab.x() * (shape.q[f][1] - shape.q[f][0]) + ab.y() * (shape.q[f][2] - shape.q[f][0]);
}

// Constrained faces take the direction (a-axis on it: g = e^{6iθ}) and their weight: hard, or
// `weight` times the mean curvature weight of the faces that have one.
void apply_constraints(const TriMesh& m, const CurvatureShape& shape, const FieldConstraints& c,
                       double mean_area, std::vector<double>& lambda, std::vector<Cplx>& target,
                       std::vector<double>& wanted) {
  const int nf = static_cast<int>(lambda.size());
  auto need = [&](size_t n, const char* what) {
    if (n != size_t(nf))
      throw InvalidInput(std::string("field: constraints.") + what + " has " + std::to_string(n) +
                         " entries, expected " + std::to_string(nf));
  };
  need(c.direction.size(), "direction");
  need(c.weight.size(), "weight");
  need(c.hard.size(), "hard");
  double sum = 0;
  int count = 0;
  for (int f = 0; f < nf; ++f)
    if (lambda[f] > 0) sum += lambda[f] * mean_area / shape.area[f], ++count;
  const double mean_lambda = count ? sum / count : 1.0;
  wanted.assign(nf, std::numeric_limits<double>::quiet_NaN());
  for (int f = 0; f < nf; ++f) {
    if (!(c.weight[f] > 0) && !c.hard[f]) continue;
    if (!std::isfinite(c.weight[f]) || !c.direction[f].allFinite())
      throw InvalidInput("field: constraint on face " + std::to_string(f) + " is not finite",
                         "faces[" + std::to_string(f) + "]");
    const Vec2 dq = to_q_frame(m, shape, f, c.direction[f]);
    if (!(dq.squaredNorm() > 0)) continue;  // no tangent component: nothing to follow
    wanted[f] = std::atan2(dq.y(), dq.x());
    target[f] = std::polar(1.0, 6 * wanted[f]);
    lambda[f] = c.hard[f] ? kHardWeight : c.weight[f] * mean_lambda * shape.area[f] / mean_area;
  }
}

// Connection Laplacian (Hermitian) plus the alignment diagonal, factorised into `solver`;
// edge_w gets the diamond weight of every interior half-edge.
void factor_system(const TriTopology& t, const CurvatureShape& shape, const std::vector<double>& lambda,
                   double mean_area, std::vector<double>& edge_w, SparseCholesky& solver) {
  const int nf = static_cast<int>(lambda.size());
  std::vector<Eigen::Triplet<Cplx>> trip;
  trip.reserve(7 * nf);
  std::vector<double> diag(nf, 0.0);
  for (int h = 0; h < 3 * nf; ++h) {
    const int o = t.opposite[h];
    if (o < h) continue;  // boundary (−1) or visited from the twin
    const int f = face_of(h), g = face_of(o);
    const Vec2 ef = shape.q[f][(corner_of(h) + 1) % 3] - shape.q[f][corner_of(h)];
    const Vec2 eg = shape.q[g][(corner_of(o) + 1) % 3] - shape.q[g][corner_of(o)];
    const double l2 = 0.5 * (ef.squaredNorm() + eg.squaredNorm());
    const double w = 3 * l2 / (2 * (shape.area[f] + shape.area[g]));
    edge_w[h] = edge_w[o] = w;
    const Cplx rho = std::polar(1.0, 6 * shape.connection[h]);
    diag[f] += w;
    diag[g] += w;
    // |z_g − ρ z_f|²: entry (g, f) = −w ρ, (f, g) = −w ρ̄; the solver reads the lower triangle.
    if (g > f) trip.emplace_back(g, f, -w * rho);
    else trip.emplace_back(f, g, -w * std::conj(rho));
  }
  double mean_diag = 0;
  for (int f = 0; f < nf; ++f) mean_diag += diag[f] + lambda[f];
  mean_diag /= nf;
  if (!(mean_diag > 0)) mean_diag = 1;
  // The shift makes L + εM definite on components that admit a parallel field; it also is the
  // inverse-iteration shift there.
  const double eps = 1e-7 * mean_diag;
  for (int f = 0; f < nf; ++f)
    trip.emplace_back(f, f, Cplx(diag[f] + lambda[f] + eps * shape.area[f] / mean_area, 0.0));
  Eigen::SparseMatrix<Cplx> A(nf, nf);
  A.setFromTriplets(trip.begin(), trip.end());
  // Nested dissection from 100k faces: one factorisation repays its analysis only there (on 50k
  // faces AMD was 0.07 s faster, on 200k nested dissection 0.4 s).
  if (!solver.analyze(A, {.nested_dissection = nf >= 100000}) || !solver.factorize(A))
    throw SolverError("field: factorisation of the connection Laplacian failed (" +
                      std::to_string(nf) + " faces)");
}

// Components without any alignment: smallest eigenvector by inverse iteration (the other
// components decouple in A, so masking keeps them untouched). Returns their number.
int solve_free_components(const TriMesh& m, const TriTopology& t, const CurvatureShape& shape,
                          const FieldOptions& opt, const CancelToken* cancel, const SparseCholesky& solver,
                          const std::vector<double>& lambda, const std::vector<Cplx>& target,
                          double mean_area, Eigen::VectorXcd& z, StageProgress& progress) {
  const int nf = static_cast<int>(lambda.size());
  int ncomp = 0;
  const std::vector<int> comp = face_components(m, t, &ncomp);
  std::vector<uint8_t> free_comp(ncomp, 1);
  for (int f = 0; f < nf; ++f)
    if (lambda[f] > 0) free_comp[comp[f]] = 0;
  int n_eigen = 0;
  for (int c = 0; c < ncomp; ++c) n_eigen += free_comp[c];
  if (n_eigen == 0) return 0;
  Eigen::VectorXcd x = Eigen::VectorXcd::Zero(nf);
  for (int f = 0; f < nf; ++f)  // start from the (normalised) guide: deterministic, sensible
    if (free_comp[comp[f]]) x[f] = target[f];
  if (opt.free_rotation_deg != 0) {  // u turned by θ is z = u⁶ turned by 6θ
    const Cplx turn = std::polar(1.0, 6 * opt.free_rotation_deg * kPi / 180);
    for (int f = 0; f < nf; ++f) x[f] *= turn;
  }
  for (int it = 0; it < opt.eigen_iterations; ++it) {
    Eigen::VectorXcd mx(nf);
    for (int f = 0; f < nf; ++f) mx[f] = free_comp[comp[f]] ? x[f] * (shape.area[f] / mean_area) : Cplx(0);
    x = solver.solve_complex(mx);
    if (x.size() != nf) throw SolverError("field: the inverse iteration's solve failed");
    std::vector<double> norm2(ncomp, 0.0);
    for (int f = 0; f < nf; ++f) norm2[comp[f]] += std::norm(x[f]) * shape.area[f] / mean_area;
    for (int f = 0; f < nf; ++f)
      if (free_comp[comp[f]] && norm2[comp[f]] > 0) x[f] /= std::sqrt(norm2[comp[f]]);
    check_cancel(cancel, "field");
    progress(0.6, 0.9, double(it + 1) / opt.eigen_iterations);
  }
  for (int f = 0; f < nf; ++f)
    if (free_comp[comp[f]]) z[f] = x[f];
  return n_eigen;
}

// Matching (period jumps) on every interior edge, and both energies of the unit field.
void match_and_measure(const TriTopology& t, const CurvatureShape& shape, const std::vector<double>& edge_w,
                       const std::vector<double>& lambda, const std::vector<Cplx>& target, FieldResult& res) {
  const int nf = static_cast<int>(lambda.size());
  FieldReport& rep = res.report;
  res.period_jump.assign(3 * nf, 0);
  for (int h = 0; h < 3 * nf; ++h) {
    const int o = t.opposite[h];
    if (o < h) continue;
    const int f = face_of(h), g = face_of(o);
    const double d = res.angle[g] - res.angle[f] - shape.connection[h];
    const int p = static_cast<int>(std::lround(d / (kPi / 3)));
    res.period_jump[h] = p;
    res.period_jump[o] = -p;
    rep.smoothness_energy +=
        edge_w[h] * std::norm(res.power[g] - std::polar(1.0, 6 * shape.connection[h]) * res.power[f]);
  }
  for (int f = 0; f < nf; ++f) rep.alignment_energy += lambda[f] * std::norm(res.power[f] - target[f]);
}

// Indices: exact integers from the matching and the connection's holonomy.
void vertex_indices(const TriMesh& m, const TriTopology& t, const CurvatureShape& shape, FieldResult& res) {
  const int nv = m.num_vertices();
  res.vertex_index_sixths.assign(nv, 0);
  for (int v = 0; v < nv; ++v) {
    if (t.vertex_halfedge[v] < 0 || t.is_boundary_vertex[v]) continue;
    long sum_p = 0;
    double sum_r = 0;
    for (int h : outgoing_halfedges(m, t, v)) {
      const int c = prev_halfedge(h);
      sum_p += res.period_jump[c];
      sum_r += shape.connection[c];
    }
    const double mv = (sum_r - shape.angle_defect[v]) / (2 * kPi);
    const long mi = std::lround(mv);
    if (std::abs(mv - mi) > 1e-3)
      throw SolverError("field: vertex " + std::to_string(v) +
                        ": connection holonomy does not match the angle defect (off by " +
                        std::to_string(mv - mi) + " turns)");
    res.vertex_index_sixths[v] = static_cast<int>(-sum_p - 6 * mi);
  }
}

// Dipoles: a +1/6 and a −1/6 on the two ends of one edge are an artefact at the scale of a
// single edge (noisy guide); they would be pinned to integer points at distance ≤ 1 and collapse
// triangles. Re-matching the edge by one branch cancels both (p_h += d moves d sixths from the
// head of h to its tail) without touching the field.
void cancel_dipoles(const TriMesh& m, const TriTopology& t, FieldResult& res) {
  std::vector<int>& idx = res.vertex_index_sixths;
  for (int e = 0; e < t.num_edges(); ++e) {
    const int h = t.edge_halfedges[e][0], o = t.edge_halfedges[e][1];
    if (o < 0) continue;
    const int v = tail_vertex(m, h), w = head_vertex(m, h);
    if (t.is_boundary_vertex[v] || t.is_boundary_vertex[w]) continue;
    if (std::abs(idx[v]) != 1 || idx[w] != -idx[v]) continue;
    const int d = -idx[v];
    res.period_jump[h] += d;
    res.period_jump[o] -= d;
    idx[v] = idx[w] = 0;
    ++res.report.cancelled_dipoles;
  }
}

// Alignment error: closest branch of u against the target it was solved for (θ_G + π/2, turned
// where the elliptic turn was kept; the sixth of its argument is that direction up to the
// lattice's 60°). Faces with λ = 0 in `lambda` are left out.
void alignment_errors(const MetricResult& metric, const std::vector<CurvatureClass>* face_class,
                      bool have_hard, const std::vector<double>& lambda, const std::vector<Cplx>& target,
                      FieldResult& res) {
  const int nf = static_cast<int>(lambda.size());
  FieldReport& rep = res.report;
  std::array<double, 4> sum{}, mx{};
  std::array<int, 4> cnt{};
  double sum_all = 0, sum_hard = 0;
  for (int f = 0; f < nf; ++f) {
    if (!(lambda[f] > 0)) continue;
    const double th = std::arg(target[f]) / 6;
    const double err = std::abs(branch_residual(res.angle[f] - th)) * 180 / kPi;
    ++rep.num_aligned_faces;
    sum_all += err;
    rep.max_alignment_error_all_deg = std::max(rep.max_alignment_error_all_deg, err);
    if (have_hard && metric.hard[f]) {
      ++rep.num_hard_faces;
      sum_hard += err;
      rep.max_alignment_error_hard_deg = std::max(rep.max_alignment_error_hard_deg, err);
    }
    if (face_class) {
      const int c = static_cast<int>((*face_class)[f]);
      if (c >= 0 && c < 4) {
        sum[c] += err;
        cnt[c]++;
        mx[c] = std::max(mx[c], err);
      }
    }
  }
  if (rep.num_aligned_faces) rep.mean_alignment_error_all_deg = sum_all / rep.num_aligned_faces;
  if (rep.num_hard_faces) rep.mean_alignment_error_hard_deg = sum_hard / rep.num_hard_faces;
  for (int c = 0; c < 4; ++c) {
    rep.mean_alignment_error_deg[c] = cnt[c] ? sum[c] / cnt[c] : 0.0;
    rep.max_alignment_error_deg[c] = mx[c];
  }
}

// Largest error of the a-axis against the constrained directions, hard and soft faces apart.
void constraint_errors(const FieldConstraints& c, const std::vector<double>& wanted, FieldResult& res) {
  FieldReport& rep = res.report;
  for (size_t f = 0; f < wanted.size(); ++f) {
    if (!std::isfinite(wanted[f])) continue;
    const double err = std::abs(branch_residual(res.angle[f] - wanted[f])) * 180 / kPi;
    ++rep.num_constrained_faces;
    if (c.hard[f]) {
      ++rep.num_hard_constrained;
      rep.max_constraint_error_hard_deg = std::max(rep.max_constraint_error_hard_deg, err);
    } else {
      rep.max_constraint_error_soft_deg = std::max(rep.max_constraint_error_soft_deg, err);
    }
  }
}

// The field for the targets: the solve on the factorised system, free components, matching,
// indices, dipoles; fills res (but for the alignment errors) and returns its singular vertices.
int field_from_targets(const TriMesh& m, const TriTopology& t, const CurvatureShape& shape, const FieldOptions& opt,
                       const CancelToken* cancel, const SparseCholesky& solver, const std::vector<double>& lambda,
                       const std::vector<Cplx>& target, double mean_area, const std::vector<double>& edge_w,
                       StageProgress& progress, FieldResult& res) {
  const int nf = m.num_faces(), nv = m.num_vertices();
  Eigen::VectorXcd rhs(nf);
  for (int f = 0; f < nf; ++f) rhs[f] = lambda[f] * target[f];
  Eigen::VectorXcd z = solver.solve_complex(rhs);
  if (z.size() != nf) throw SolverError("field: the alignment solve failed (" + std::to_string(nf) + " faces)");
  res.report.eigen_components =
      solve_free_components(m, t, shape, opt, cancel, solver, lambda, target, mean_area, z, progress);

  res.power.resize(nf);
  res.angle.resize(nf);
  for (int f = 0; f < nf; ++f) {
    const double a = std::abs(z[f]);
    const Cplx u = (a > 1e-300 && std::isfinite(a)) ? z[f] / a : target[f];
    res.power[f] = u;
    res.angle[f] = std::arg(u) / 6;
  }

  match_and_measure(t, shape, edge_w, lambda, target, res);
  vertex_indices(m, t, shape, res);
  if (opt.cancel_dipoles) cancel_dipoles(m, t, res);
  FieldReport& rep = res.report;
  for (int v = 0; v < nv; ++v) {
    const int idx = res.vertex_index_sixths[v];
    rep.index_sum_sixths += idx;
    if (idx != 0) {
      res.singularities.push_back({v, idx});
      (idx > 0 ? rep.num_positive : rep.num_negative)++;
    }
  }
  return rep.num_positive + rep.num_negative;
}

FieldResult solve_field(const TriMesh& m, const TriTopology& t, const MetricResult& metric,
                        const CurvatureShape& shape, const std::vector<CurvatureClass>* face_class,
                        const FieldOptions& opt, const CancelToken* cancel, StageProgress& progress,
                        const FieldConstraints* constraints) {
  const int nf = m.num_faces(), nv = m.num_vertices();
  auto need = [&](size_t n, size_t want, const char* what) {
    if (n != want)
      throw InvalidInput(std::string("field: ") + what + " has " + std::to_string(n) +
                         " entries, expected " + std::to_string(want));
  };
  need(metric.guide_q.size(), nf, "metric.guide_q");
  need(metric.alignment_weight.size(), nf, "metric.alignment_weight");
  need(shape.q.size(), nf, "shape.q");
  need(shape.area.size(), nf, "shape.area");
  need(shape.connection.size(), 3 * size_t(nf), "shape.connection");
  need(shape.angle_defect.size(), nv, "shape.angle_defect");
  if (face_class) need(face_class->size(), nf, "face_class");
  check_options(opt);

  FieldResult res;
  if (nf == 0) return res;
  const bool have_hard = metric.hard.size() == size_t(nf);

  double mean_area = 0;
  for (int f = 0; f < nf; ++f) mean_area += shape.area[f];
  mean_area /= nf;
  if (!(mean_area > 0)) throw SolverError("field: total q-area is not positive");

  std::vector<double> lambda(nf, 0.0);
  std::vector<Cplx> target(nf);
  alignment_targets(metric, shape, opt, have_hard, mean_area, lambda, target);
  std::vector<double> wanted;
  const bool constrained = constraints && !constraints->empty();
  if (constrained) apply_constraints(m, shape, *constraints, mean_area, lambda, target, wanted);
  // The elliptic turn: the targets of the elliptic faces no constraint holds, turned; empty when
  // no such face is aligned.
  std::vector<Cplx> turned_target;
  if (face_class && opt.elliptic_rotation_deg != 0) {
    const Cplx turn = std::polar(1.0, 6 * opt.elliptic_rotation_deg * kPi / 180);
    bool aligned = false;
    turned_target = target;
    for (int f = 0; f < nf; ++f)
      if ((*face_class)[f] == CurvatureClass::Elliptic && (wanted.empty() || !std::isfinite(wanted[f]))) {
        turned_target[f] *= turn;
        aligned = aligned || lambda[f] > 0;
      }
    if (!aligned) turned_target.clear();
  }
  std::vector<double> edge_w(3 * nf, 0.0);
  SparseCholesky solver;
  factor_system(t, shape, lambda, mean_area, edge_w, solver);
  check_cancel(cancel, "field");
  progress(0.5);  // the factorisation is most of the solve

  if (turned_target.empty()) {
    field_from_targets(m, t, shape, opt, cancel, solver, lambda, target, mean_area, edge_w, progress, res);
  } else {
    // The elliptic turn is free only where it costs no singularity: next to parabolic or
    // hyperbolic regions the field must twist back, and may do so through new ones. Then the
    // paper's guide stays (the same factorisation, another right-hand side).
    const int turned_singular =
        field_from_targets(m, t, shape, opt, cancel, solver, lambda, turned_target, mean_area, edge_w, progress, res);
    FieldResult plain;
    if (field_from_targets(m, t, shape, opt, cancel, solver, lambda, target, mean_area, edge_w, progress, plain) <
        turned_singular) {
      res = std::move(plain);
    } else {
      res.report.elliptic_rotation_deg = opt.elliptic_rotation_deg;
      target = std::move(turned_target);
    }
  }
  if (constrained) {
    std::vector<double> curvature_lambda = lambda;  // the curvature errors leave constrained faces out
    for (int f = 0; f < nf; ++f)
      if (std::isfinite(wanted[f])) curvature_lambda[f] = 0;
    alignment_errors(metric, face_class, have_hard, curvature_lambda, target, res);
    constraint_errors(*constraints, wanted, res);
  } else {
    alignment_errors(metric, face_class, have_hard, lambda, target, res);
  }
  return res;
}

}  // namespace

FieldResult compute_rosy_field(const TriMesh& m, const TriTopology& t, const MetricResult& metric,
                               const CurvatureShape& shape, const FieldOptions& opt,
                               const CancelToken* cancel) {
  StageProgress none({}, "field");
  return solve_field(m, t, metric, shape, nullptr, opt, cancel, none, nullptr);
}

FieldResult compute_rosy_field(const TriMesh& m, const TriTopology& t, const MetricResult& metric,
                               const CurvatureShape& shape,
                               const std::vector<CurvatureClass>& face_class,
                               const FieldOptions& opt, const CancelToken* cancel,
                               const ProgressCallback& progress_callback,
                               const FieldConstraints* constraints) {
  StageProgress progress(progress_callback, "field");
  return solve_field(m, t, metric, shape, &face_class, opt, cancel, progress, constraints);
}

}  // namespace dupin
