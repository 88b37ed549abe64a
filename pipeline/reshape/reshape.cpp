// Stage 7: hex reshaping (paper §5.3, §6 "Reshaping", Fig. 3, 11, 13; docs/method.md
// "Reshaping"). Every vertex moves away from its matched neighbour along their
// common hex edge by δ·R (δ = 0 convex, ¼ rectangular, ½ concave), using the alternative
// positions the extraction lifted to the surface.
#include "reshape/reshape.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "core/errors.h"

namespace dupin {
namespace {

// δ voted by the classes of the input faces holding the three candidate positions (paper §6:
// majority; all different → parabolic). Planar faces abstain.
struct Vote {
  double delta = 0;
  bool voted = false, split = false;
};
Vote vote(const std::array<CurvatureClass, 3>& cls) {
  int n[4] = {0, 0, 0, 0};
  for (auto c : cls) n[static_cast<int>(c)]++;
  const int e = n[int(CurvatureClass::Elliptic)], p = n[int(CurvatureClass::Parabolic)],
            h = n[int(CurvatureClass::Hyperbolic)];
  Vote v;
  if (e + p + h == 0) return v;
  v.voted = true;
  const int top = std::max({e, p, h});
  const int winners = (e == top) + (p == top) + (h == top);
  if (winners > 1) {  // all different, or a tie between two
    v.split = true;
    v.delta = 0.25;
  } else if (e == top) {
    v.delta = 0;
  } else if (p == top) {
    v.delta = 0.25;
  } else {
    v.delta = 0.5;
  }
  return v;
}

Vec3 position_at(const Vec3& x, const std::array<Vec3, 2>& alt, double delta) {
  if (delta <= 0.25) return x + (alt[0] - x) * (delta / 0.25);
  return alt[0] + (alt[1] - alt[0]) * ((delta - 0.25) / 0.25);
}

}  // namespace

ReshapeResult reshape_hexes(const TriMesh& m, const HexMesh& hex, const CurvatureResult& curvature,
                            const MetricResult& metric, const ReshapeOptions& opt, const CancelToken* cancel) {
  const PolyMesh& pm = hex.mesh;
  const int nv = pm.num_vertices(), nf_in = m.num_faces();
  if (static_cast<int>(hex.vertex_info.size()) != nv)
    throw InvalidInput("reshape: hex mesh has " + std::to_string(nv) + " vertices but " +
                       std::to_string(hex.vertex_info.size()) + " vertex records");
  check_options(opt);
  ReshapeResult r;
  r.mesh = pm;
  r.vertex_delta.assign(nv, 0.0);
  r.vertex_line.assign(nv, -1);

  if (opt.enabled) {
    // Guide per input face: G_u from the metric stage, else the curvature direction it follows.
    auto guide = [&](int f) -> Vec3 {
      if (f < 0 || f >= nf_in) return Vec3::Zero();
      if (static_cast<int>(metric.guide.size()) == nf_in) return metric.guide[f];
      if (static_cast<int>(curvature.d_max.size()) == nf_in)
        return metric.guide_is_dmax ? curvature.d_max[f] : curvature.d_min[f];
      return Vec3::Zero();
    };
    auto face_class = [&](int f) {
      return f >= 0 && f < static_cast<int>(curvature.face_class.size()) ? curvature.face_class[f]
                                                                         : CurvatureClass::Planar;
    };
    std::vector<uint8_t> eligible(nv, 0);
    std::vector<std::array<double, 3>> score(nv, {0, 0, 0});
    std::vector<int> preferred(nv, -1);
    check_cancel(cancel, "reshape");
    for (int v = 0; v < nv; ++v) {
      const HexVertex& hv = hex.vertex_info[v];
      if (!hv.hex || hv.boundary) continue;
      bool full = true;
      for (int j = 0; j < 3; ++j) full &= hv.neighbor[j] >= 0;
      const Vec3 g = guide(hv.face);
      if (!full || g.squaredNorm() == 0) continue;
      eligible[v] = 1;
      for (int j = 0; j < 3; ++j) score[v][j] = std::abs(hv.direction[j].dot(g.normalized()));
      preferred[v] = int(std::max_element(score[v].begin(), score[v].end()) - score[v].begin());
    }
    // (1) Matching: preferred edges, greedily by joint alignment, both ends must agree.
    struct Cand {
      double s;
      int a, b;
    };
    std::vector<Cand> cands;
    auto index_of = [&](int w, int v) {
      for (int j = 0; j < 3; ++j)
        if (hex.vertex_info[w].neighbor[j] == v) return j;
      return -1;
    };
    check_cancel(cancel, "reshape");
    for (int v = 0; v < nv; ++v) {
      if (!eligible[v]) continue;
      if (score[v][preferred[v]] < opt.min_alignment) continue;
      const int w = hex.vertex_info[v].neighbor[preferred[v]];
      if (!eligible[w]) continue;
      const int jw = index_of(w, v);
      if (jw < 0) continue;
      if (preferred[w] == jw && w < v) continue;  // mutual: listed once, from the smaller id
      cands.push_back({score[v][preferred[v]] + score[w][jw], std::min(v, w), std::max(v, w)});
    }
    std::stable_sort(cands.begin(), cands.end(), [](const Cand& x, const Cand& y) {
      if (x.s != y.s) return x.s > y.s;
      return std::tie(x.a, x.b) < std::tie(y.a, y.b);
    });
    std::vector<int> mate(nv, -1);
    for (const Cand& c : cands) {
      if (mate[c.a] >= 0 || mate[c.b] >= 0) continue;
      mate[c.a] = c.b;
      mate[c.b] = c.a;
    }
    check_cancel(cancel, "reshape");
    for (int v = 0; v < nv; ++v) {
      if (!eligible[v]) continue;
      if (mate[v] >= 0) r.vertex_line[v] = index_of(v, mate[v]);
      if (mate[v] < 0 || r.vertex_line[v] != preferred[v]) r.report.matching_conflicts++;
    }
    // (2) δ by the curvature vote, optionally blended over rings of neighbours (Fig. 11).
    std::vector<Vote> votes(nv);
    check_cancel(cancel, "reshape");
    for (int v = 0; v < nv; ++v) {
      const int j = r.vertex_line[v];
      if (j < 0) continue;
      const HexVertex& hv = hex.vertex_info[v];
      votes[v] = vote({face_class(hv.face), face_class(hv.alternative_face[j][0]),
                       face_class(hv.alternative_face[j][1])});
      r.report.split_votes += votes[v].split;
    }
    std::vector<std::vector<int>> adj(nv);
    for (const auto& F : pm.F)
      for (size_t i = 0; i < F.size(); ++i) {
        const int a = F[i], b = F[(i + 1) % F.size()];
        adj[a].push_back(b);
        adj[b].push_back(a);
      }
    for (auto& a : adj) {
      std::sort(a.begin(), a.end());
      a.erase(std::unique(a.begin(), a.end()), a.end());
    }
    std::vector<int> mark(nv, -1), ring, next;
    check_cancel(cancel, "reshape");
    for (int v = 0; v < nv; ++v) {
      if (r.vertex_line[v] < 0) continue;
      if (!opt.smooth_blend || opt.blend_rings == 0) {
        r.vertex_delta[v] = votes[v].delta;
        continue;
      }
      double sum = 0;
      int cnt = 0;
      ring.assign(1, v);
      mark[v] = v;
      for (int k = 0; k <= opt.blend_rings; ++k) {
        next.clear();
        for (int x : ring) {
          if (votes[x].voted) sum += votes[x].delta, ++cnt;
          if (k < opt.blend_rings)
            for (int y : adj[x])
              if (mark[y] != v) mark[y] = v, next.push_back(y);
        }
        ring.swap(next);
      }
      r.vertex_delta[v] = cnt ? sum / cnt : 0.0;
    }
    // (3) Move along the matched edge, away from the mate.
    check_cancel(cancel, "reshape");
    for (int v = 0; v < nv; ++v) {
      const int j = r.vertex_line[v];
      if (j < 0 || r.vertex_delta[v] == 0) continue;
      r.mesh.V[v] = position_at(pm.V[v], hex.vertex_info[v].alternative[j], r.vertex_delta[v]);
    }
  }

  r.face_shape.resize(r.mesh.num_faces());
  check_cancel(cancel, "reshape");
  for (int f = 0; f < r.mesh.num_faces(); ++f) {
    r.face_shape[f] = classify_hex_shape(r.mesh, f);
    switch (r.face_shape[f]) {
      case HexShape::Convex: r.report.convex++; break;
      case HexShape::Rectangular: r.report.rectangular++; break;
      case HexShape::Concave: r.report.concave++; break;
      default: break;
    }
  }
  return r;
}

}  // namespace dupin
