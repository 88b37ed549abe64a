// Stage 9: two-sided surface distance with CGAL AABB trees (docs/method.md "Measures", fidelity).
// The only file of the measure stage that instantiates CGAL templates.
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/errors.h"
#include "core/parallel.h"
#include "measure/measure.h"

namespace dupin {
namespace {

using K = CGAL::Simple_cartesian<double>;
using Point = K::Point_3;
using Triangle = K::Triangle_3;
using Primitive = CGAL::AABB_triangle_primitive<K, std::vector<Triangle>::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

Point to_point(const Vec3& p) { return Point(p.x(), p.y(), p.z()); }

// Deterministic, well-spread barycentric samples: the R2 low-discrepancy sequence folded into
// the triangle (a point with u + v > 1 is reflected back).
std::vector<Vec3> barycentric_samples(int count) {
  const double a1 = 0.7548776662466927, a2 = 0.5698402909980532;  // 1/φ₂, 1/φ₂²
  std::vector<Vec3> out;
  for (int i = 0; i < count; ++i) {
    double u = std::fmod(0.5 + a1 * (i + 1), 1.0), v = std::fmod(0.5 + a2 * (i + 1), 1.0);
    if (u + v > 1) u = 1 - u, v = 1 - v;
    out.emplace_back(1 - u - v, u, v);
  }
  return out;
}

struct Sided {
  double mean = 0, rms = 0, max = 0;
};

// Sums and max of one chunk of source triangles.
struct Partial {
  double wsum = 0, dsum = 0, d2sum = 0, dmax = 0;
};

// Source triangles per chunk of the parallel loops: a few thousand distance queries, well under a
// millisecond between cancellation checks.
constexpr int kTrianglesPerChunk = 256;

// Samples `source` triangles (their corners, for the max, and area-weighted interior samples, for
// mean and RMS) against the tree of the other surface, in parallel chunks whose sums are added in
// chunk order (the same bits with any number of threads).
// `samples[i]` is the number of samples of source triangle i. With `owner`, the max over each
// triangle's samples also goes to (*owner_max)[owner[i]].
Sided sample_against(const std::vector<Triangle>& source, const std::vector<int>& samples,
                     const std::vector<Vec3>& corners, const Tree& tree, const CancelToken* cancel,
                     const std::function<void(double)>& done_fraction,
                     const std::vector<int>* owner = nullptr, std::vector<double>* owner_max = nullptr) {
  std::vector<std::vector<Vec3>> bary_by_count;  // filled before the loop: the chunks only read it
  for (int count : samples) {
    if (static_cast<int>(bary_by_count.size()) <= count) bary_by_count.resize(count + 1);
    if (bary_by_count[count].empty()) bary_by_count[count] = barycentric_samples(count);
  }
  const int n = int(source.size());
  std::vector<Partial> part(size_t(parallel_chunks(n, kTrianglesPerChunk)));
  std::vector<double> triangle_max(owner ? source.size() : 0, 0.0);
  parallel_for(n, kTrianglesPerChunk, [&](int chunk, int begin, int end) {
    check_cancel(cancel, "measure");
    Partial& q = part[size_t(chunk)];
    for (int i = begin; i < end; ++i) {
      const auto& t = source[i];
      const auto& bary = bary_by_count[samples[i]];
      const double w = std::sqrt(t.squared_area()) / bary.size();
      // A triangle's first sample asks the tree's own hint search; the next ones start from the
      // previous sample's closest point, a tight bound that prunes most of the traversal.
      Tree::Point_and_primitive_id hint;
      for (size_t k = 0; k < bary.size(); ++k) {
        const Vec3& b = bary[k];
        const Point p(b[0] * t[0].x() + b[1] * t[1].x() + b[2] * t[2].x(), b[0] * t[0].y() + b[1] * t[1].y() + b[2] * t[2].y(),
                      b[0] * t[0].z() + b[1] * t[1].z() + b[2] * t[2].z());
        hint = k == 0 ? tree.closest_point_and_primitive(p) : tree.closest_point_and_primitive(p, hint);
        const double d2 = CGAL::squared_distance(p, hint.first), d = std::sqrt(d2);
        q.wsum += w;
        q.dsum += w * d;
        q.d2sum += w * d2;
        q.dmax = std::max(q.dmax, d);
        if (owner) triangle_max[size_t(i)] = std::max(triangle_max[size_t(i)], d);
      }
    }
  }, done_fraction);
  std::vector<double> corner_max(size_t(parallel_chunks(int(corners.size()), 16 * kTrianglesPerChunk)), 0.0);
  parallel_for(int(corners.size()), 16 * kTrianglesPerChunk, [&](int chunk, int begin, int end) {
    check_cancel(cancel, "measure");
    for (int i = begin; i < end; ++i)
      corner_max[size_t(chunk)] = std::max(corner_max[size_t(chunk)], std::sqrt(tree.squared_distance(to_point(corners[size_t(i)]))));
  });
  Partial all;
  for (const Partial& q : part) {
    all.wsum += q.wsum;
    all.dsum += q.dsum;
    all.d2sum += q.d2sum;
    all.dmax = std::max(all.dmax, q.dmax);
  }
  for (double d : corner_max) all.dmax = std::max(all.dmax, d);
  if (owner)
    for (size_t i = 0; i < source.size(); ++i) (*owner_max)[(*owner)[i]] = std::max((*owner_max)[(*owner)[i]], triangle_max[i]);
  Sided s;
  if (all.wsum > 0) {
    s.mean = all.dsum / all.wsum;
    s.rms = std::sqrt(all.d2sum / all.wsum);
  }
  s.max = all.dmax;
  return s;
}

}  // namespace

DistanceStats measure_distance(const TriMesh& reference, const PolyMesh& output, int samples_per_face,
                               const CancelToken* cancel, const std::function<void(double)>& done_fraction) {
  // Two passes, each about half of the queries.
  auto half = [&](double from) {
    return [&done_fraction, from](double f) {
      if (done_fraction) done_fraction(from + 0.5 * f);
    };
  };
  if (reference.num_faces() == 0) throw InvalidInput("measure: reference mesh has no faces", "reference");
  if (output.num_faces() == 0) throw InvalidInput("measure: output mesh has no faces", "output");
  samples_per_face = std::max(samples_per_face, 1);
  std::vector<Triangle> ref, out;
  std::vector<int> ref_samples, out_samples, out_owner;  // per triangle; out_owner: its output face
  ref.reserve(reference.num_faces());
  for (const auto& f : reference.F)
    for (int v : f)
      if (v < 0 || v >= reference.num_vertices())
        throw InvalidInput("measure: reference face has vertex index " + std::to_string(v) + " out of range", "reference");
  for (const auto& f : reference.F) ref.emplace_back(to_point(reference.V[f[0]]), to_point(reference.V[f[1]]), to_point(reference.V[f[2]]));
  // Polygons as fans around their vertex centroid: exact for planar convex faces, and a
  // reasonable surface for slightly non-planar ones.
  for (int f = 0; f < output.num_faces(); ++f) {
    const auto& F = output.F[f];
    if (F.size() < 3) continue;
    Vec3 c = Vec3::Zero();
    for (int v : F) {
      if (v < 0 || v >= output.num_vertices())
        throw InvalidInput("measure: output face " + std::to_string(f) + " has vertex index " + std::to_string(v) +
                               " out of range", "faces[" + std::to_string(f) + "]");
      c += output.V[v];
    }
    c /= static_cast<double>(F.size());
    // About samples_per_face per polygon, spread over its fan (at least one per fan triangle).
    const int n = static_cast<int>(F.size());
    const int per_fan = std::max(1, (samples_per_face + n - 1) / n);
    for (int i = 0; i < n; ++i) {
      out.emplace_back(to_point(c), to_point(output.V[F[i]]), to_point(output.V[F[(i + 1) % n]]));
      out_samples.push_back(per_fan);
      out_owner.push_back(f);
    }
  }
  if (out.empty()) throw InvalidInput("measure: output mesh has no polygon with 3 or more vertices", "output");
  std::vector<uint8_t> used(output.num_vertices(), 0);
  for (const auto& F : output.F)
    for (int v : F) used[v] = 1;
  // Degenerate triangles break CGAL's closest-point code; they add nothing to the surface.
  ref_samples.assign(ref.size(), samples_per_face);
  auto drop_degenerate = [](std::vector<Triangle>& T, std::vector<int>& counts, std::vector<int>* owner) {
    size_t k = 0;
    for (size_t i = 0; i < T.size(); ++i)
      if (!T[i].is_degenerate()) {
        T[k] = T[i];
        counts[k] = counts[i];
        if (owner) (*owner)[k] = (*owner)[i];
        ++k;
      }
    T.resize(k);
    counts.resize(k);
    if (owner) owner->resize(k);
  };
  drop_degenerate(ref, ref_samples, nullptr);
  drop_degenerate(out, out_samples, &out_owner);
  if (ref.empty()) throw InvalidInput("measure: reference mesh has only degenerate faces", "reference");
  if (out.empty()) throw InvalidInput("measure: output mesh has only degenerate faces", "output");

  Tree ref_tree(ref.begin(), ref.end()), out_tree(out.begin(), out.end());
  ref_tree.accelerate_distance_queries();
  out_tree.accelerate_distance_queries();
  // Output corners count for the max, once each: the one-sided max and every face's max.
  std::vector<double> face_max(output.num_faces(), 0.0), corner(output.num_vertices(), 0.0);
  check_cancel(cancel, "measure");
  Sided o2i = sample_against(out, out_samples, {}, ref_tree, cancel, half(0.0), &out_owner, &face_max);
  parallel_for(output.num_vertices(), 16 * kTrianglesPerChunk, [&](int, int begin, int end) {
    check_cancel(cancel, "measure");
    for (int v = begin; v < end; ++v)
      if (used[v]) corner[v] = std::sqrt(ref_tree.squared_distance(to_point(output.V[v])));
  });
  for (int v = 0; v < output.num_vertices(); ++v) o2i.max = std::max(o2i.max, corner[v]);
  for (int f = 0; f < output.num_faces(); ++f)
    if (output.F[f].size() >= 3)
      for (int v : output.F[f]) face_max[f] = std::max(face_max[f], corner[v]);
  std::vector<uint8_t> ref_used(reference.num_vertices(), 0);
  std::vector<Vec3> ref_corners;  // unreferenced vertices are not part of the surface
  for (const auto& f : reference.F)
    for (int v : f) ref_used[v] = 1;
  for (int v = 0; v < reference.num_vertices(); ++v)
    if (ref_used[v]) ref_corners.push_back(reference.V[v]);
  const Sided i2o = sample_against(ref, ref_samples, ref_corners, out_tree, cancel, half(0.5));

  const double pct = 100.0 / bbox_diagonal(reference.V);
  DistanceStats s;
  s.mean_out_to_in = o2i.mean * pct;
  s.max_out_to_in = o2i.max * pct;
  s.mean_in_to_out = i2o.mean * pct;
  s.max_in_to_out = i2o.max * pct;
  s.mean = 0.5 * (o2i.mean + i2o.mean) * pct;
  s.rms = std::sqrt(0.5 * (o2i.rms * o2i.rms + i2o.rms * i2o.rms)) * pct;
  s.max = std::max(o2i.max, i2o.max) * pct;
  for (double& d : face_max) d *= pct;
  s.face_max = std::move(face_max);
  return s;
}

}  // namespace dupin
