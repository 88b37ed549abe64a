// Size of a remesh request before the pipeline runs: triangles and expected output faces.
#include "request_size.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace dupin::api {

RequestSize estimate_request_size(const RemeshRequest& r) {
  double tri = 0, area = 0;
  const int n = static_cast<int>(r.mesh.V.size());
  for (const auto& f : r.mesh.F) {
    if (f.size() < 3) continue;
    tri += double(f.size() - 2);
    for (size_t k = 1; k + 1 < f.size(); ++k) {
      const int a = f[0], b = f[k], c = f[k + 1];
      if (a < 0 || b < 0 || c < 0 || a >= n || b >= n || c >= n) continue;
      const double t = 0.5 * (r.mesh.V[b] - r.mesh.V[a]).cross(r.mesh.V[c] - r.mesh.V[a]).norm();
      if (std::isfinite(t)) area += t;
    }
  }
  const PipelineOptions& o = r.options;
  double out = o.hex_size > 0 ? area / (o.hex_size * o.hex_size * 3 * std::sqrt(3.0) / 8)
                              : o.target_faces > 0 ? o.target_faces : 0.4 * tri;
  out = std::min(out, double(o.max_output_faces));
  return {.triangles = tri, .output_faces = out * std::max(1, r.variants)};
}

}  // namespace dupin::api
