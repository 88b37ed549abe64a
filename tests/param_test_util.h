// Test helpers for the field and param stages: an isotropic metric / curvature shape with an
// analytic guide (docs/method.md "Curvature shape" with II+ = I), the real stage chain, and the
// exact seamlessness check the extraction stage relies on.
#pragma once
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <ctime>
#include <cmath>
#include <functional>
#include <string>

#include "core/mesh.h"
#include "curvature/curvature.h"
#include "curvature/metric.h"
#include "field/field.h"
#include "param/param.h"

namespace dupin::testing {

constexpr double kPi = 3.14159265358979323846;

struct StageInput {
  TriMesh mesh;
  TriTopology topo;
  CurvatureResult curvature;  // empty for the isotropic builder
  MetricResult metric;
  CurvatureShape shape;
  std::vector<CurvatureClass> face_class;
};

//! Isotropic metric (II+ = I): q = the triangle in its face frame (e1 along the first edge),
//! connection edge-direction to edge-direction, guide = guide_fn(centroid, normal) projected into
//! the face, alignment weight `weight` everywhere (class Elliptic, or Planar where weight = 0).
inline StageInput make_isotropic_input(TriMesh mesh,
                                       const std::function<Vec3(const Vec3&, const Vec3&)>& guide_fn,
                                       double weight = 0.1) {
  StageInput in;
  in.mesh = std::move(mesh);
  const TriMesh& m = in.mesh;
  in.topo = build_topology(m);
  const int nf = m.num_faces();
  MetricResult& mr = in.metric;
  mr.frame.resize(nf);
  mr.tensor.assign(nf, Eigen::Matrix2d::Identity());
  mr.sqrt_tensor.assign(nf, Eigen::Matrix2d::Identity());
  mr.guide.resize(nf);
  mr.guide_q.resize(nf);
  mr.alignment_weight.assign(nf, weight);
  mr.hard.assign(nf, 0);
  in.face_class.assign(nf, weight > 0 ? CurvatureClass::Elliptic : CurvatureClass::Planar);
  for (int f = 0; f < nf; ++f) {
    const Vec3 &p0 = m.V[m.F[f][0]], &p1 = m.V[m.F[f][1]], &p2 = m.V[m.F[f][2]];
    FaceFrame fr;
    fr.e1 = (p1 - p0).normalized();
    fr.n = (p1 - p0).cross(p2 - p0).normalized();
    fr.e2 = fr.n.cross(fr.e1);
    mr.frame[f] = fr;
    const Vec3 c = (p0 + p1 + p2) / 3;
    Vec3 g = guide_fn(c, fr.n);
    g -= g.dot(fr.n) * fr.n;
    if (g.norm() < 1e-12) g = fr.e1;
    g.normalize();
    mr.guide[f] = g;
    mr.guide_q[f] = Vec2(g.dot(fr.e1), g.dot(fr.e2));
  }
  // With II+ = I the q-triangles are the triangles themselves in their face frames.
  in.shape = compute_curvature_shape(m, in.topo, mr);
  return in;
}

//! The real stages 1–3 on a mesh normalised to unit bbox diagonal.
inline StageInput make_real_input(TriMesh mesh) {
  StageInput in;
  const Normalization n = compute_normalization(mesh.V);
  for (auto& p : mesh.V) p = n.to_unit(p);
  in.mesh = std::move(mesh);
  in.topo = build_topology(in.mesh);
  in.curvature = compute_curvature(in.mesh, in.topo);
  in.metric = compute_metric(in.mesh, in.topo, in.curvature);
  in.shape = compute_curvature_shape(in.mesh, in.topo, in.metric);
  in.face_class = in.curvature.face_class;
  return in;
}

inline FieldResult run_field(const StageInput& in, const FieldOptions& opt = FieldOptions{}) {
  return compute_rosy_field(in.mesh, in.topo, in.metric, in.shape, in.face_class, opt);
}

//! Exact seamlessness: for every interior half-edge h (face f, twin in g) and both shared
//! vertices, uv_g == R^{rotation[h]} uv_f + translation[h] bit for bit; the twin stores the
//! inverse; uncut edges have the identity. Returns the number of violations (0 expected).
inline int count_seam_violations(const TriMesh& m, const TriTopology& t, const ParamResult& p,
                                 std::string* first = nullptr) {
  int bad = 0;
  auto fail = [&](const std::string& s) {
    if (!bad && first) *first = s;
    ++bad;
  };
  for (int h = 0; h < 3 * m.num_faces(); ++h) {
    const int o = t.opposite[h];
    const int k = p.rotation[h];
    const Vec2i tr = p.translation[h];
    if (k < 0 || k >= 6) fail("rotation out of range at half-edge " + std::to_string(h));
    if (o < 0) {
      if (k != 0 || tr != Vec2i::Zero()) fail("boundary half-edge with a transition " + std::to_string(h));
      continue;
    }
    const bool cut = p.is_cut[t.edge_of[h]];
    if (!cut && (k != 0 || tr != Vec2i::Zero())) fail("uncut edge with a transition " + std::to_string(h));
    // Twin consistency: T_o ∘ T_h = identity.
    const Mat2i Rh = lattice_rotation(k), Ro = lattice_rotation(p.rotation[o]);
    if (Ro * Rh != Mat2i::Identity() || Ro * tr + p.translation[o] != Vec2i::Zero())
      fail("twin transitions not inverse at half-edge " + std::to_string(h));
    const int f = face_of(h), g = face_of(o);
    // h runs A→B: A = corner i of f = corner j+1 of g, B = corner i+1 of f = corner j of g.
    const int i = corner_of(h), j = corner_of(o);
    const Vec2 fa = p.uv[f][i], fb = p.uv[f][(i + 1) % 3];
    const Vec2 ga = p.uv[g][(j + 1) % 3], gb = p.uv[g][j];
    const Eigen::Matrix2d R = Rh.cast<double>();
    const Vec2 T = tr.cast<double>();
    const Vec2 ma = R * fa + T, mb = R * fb + T;
    if (ma.x() != ga.x() || ma.y() != ga.y() || mb.x() != gb.x() || mb.y() != gb.y())
      fail("seam mismatch at half-edge " + std::to_string(h) + " (|d| = " +
           std::to_string(std::max((ma - ga).norm(), (mb - gb).norm())) + ")");
  }
  return bad;
}

//! Thread CPU time in ms: timings stay meaningful on a loaded machine (the stages are serial).
inline double cpu_ms() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

//! Torus (R + r cos θ) around z: the φ-direction (around the z axis) at p.
inline Vec3 torus_phi_direction(const Vec3& p, const Vec3&) { return Vec3(-p.y(), p.x(), 0.0); }

}  // namespace dupin::testing
