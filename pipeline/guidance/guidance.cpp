// Size guidance: the per-vertex factor on the global hex size (guidance.h has the rules).
#include "guidance/guidance.h"
#include "core/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dupin {

namespace {

double distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  return (p - closest_on_segment(p, a, b)).norm();
}

double distance_to_attractor(const Attractor& a, const Vec3& p) {
  if (a.points.size() == 1) return (p - a.points[0]).norm();
  double d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < a.points.size(); ++i) d = std::min(d, distance_to_segment(p, a.points[i], a.points[i + 1]));
  return d;
}

// The factor the size arrays give a raw vertex (1 without them).
double field_factor(const GuidanceOptions& opt, int raw_vertex, double hex_size) {
  if (!opt.size_field.empty()) return opt.size_field[raw_vertex] / hex_size;
  if (!opt.size_multiplier.empty()) return opt.size_multiplier[raw_vertex];
  return 1.0;
}

double attractors_factor(const GuidanceOptions& opt, const Vec3& p) {
  if (opt.attractors.empty()) return 1.0;
  double out = opt.combine == AttractorCombine::Min ? std::numeric_limits<double>::infinity() : 1.0;
  for (const Attractor& a : opt.attractors) {
    const double f = attractor_factor(a, p);
    out = opt.combine == AttractorCombine::Min ? std::min(out, f) : out * f;
  }
  return out;
}

}  // namespace

double attractor_factor(const Attractor& a, const Vec3& p) {
  const double t = distance_to_attractor(a, p) / a.radius;
  if (!(t < 1)) return 1.0;
  const double w = a.falloff == Falloff::Smooth ? t * t * (3 - 2 * t) : t;
  return a.factor + (1 - a.factor) * w;
}

GuidanceResult compute_size_multiplier(const TriMesh& m, const std::vector<int>& source_vertex, double hex_size,
                                       const GuidanceOptions& opt) {
  check_options(opt);
  GuidanceResult r;
  if (!opt.has_field()) return r;
  const int nv = m.num_vertices();
  r.multiplier.resize(nv);
  r.min = std::numeric_limits<double>::infinity();
  r.max = 0;
  for (int v = 0; v < nv; ++v) {
    const int raw = v < int(source_vertex.size()) ? source_vertex[v] : v;
    const double s = field_factor(opt, raw, hex_size) * attractors_factor(opt, m.V[v]);
    const double c = std::clamp(s, opt.min_multiplier, opt.max_multiplier);
    r.clamped += c != s;
    r.multiplier[v] = c;
    r.min = std::min(r.min, c);
    r.max = std::max(r.max, c);
  }
  if (nv == 0) r.min = r.max = 1;
  return r;
}

std::vector<double> face_multipliers(const TriMesh& m, const std::vector<double>& vm) {
  std::vector<double> out;
  if (vm.empty()) return out;
  out.resize(m.num_faces());
  for (int f = 0; f < m.num_faces(); ++f)
    out[f] = std::cbrt(vm[m.F[f][0]] * vm[m.F[f][1]] * vm[m.F[f][2]]);
  return out;
}

}  // namespace dupin
