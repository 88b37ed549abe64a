// Stage 6: the exact clipper's polygon loop and its rational fallbacks (paper §6 "Hex-Mesh
// Generation"). The only extraction file that builds exact numbers outside the arrangement.
#include "extract/clip.h"

#include <CGAL/Gmpq.h>

namespace dupin::extract_detail {
namespace {

using Q = CGAL::Gmpq;

// ℓ_l at corner i of the clipper's triangle, exactly.
Q exact_value(const Clipper& cl, int l, int i) {
  return Q(double(cl.K[l])) - Q(kW[l][0]) * Q(cl.P[i][0]) - Q(kW[l][1]) * Q(cl.P[i][1]);
}

}  // namespace

int8_t Clipper::exact_corner_sign(int l, int i) {
  ++*fallbacks;
  return int8_t(CGAL::sign(exact_value(*this, l, i)));
}

int Clipper::exact_crossing_determinant_sign(int i, int lp, int l) {
  const int j = (i + 1) % 3;
  ++*fallbacks;
  return CGAL::sign(exact_value(*this, lp, i) * exact_value(*this, l, j) -
                    exact_value(*this, l, i) * exact_value(*this, lp, j));
}

bool Clipper::clip(std::vector<PVert>& poly, std::vector<int8_t>& sup, std::vector<PVert>& out,
                   std::vector<int8_t>& osup) {
  poly.assign({PVert{0, 0, 0}, PVert{0, 1, 0}, PVert{0, 2, 0}});
  sup.assign({0, 1, 2});
  std::vector<int> sg;
  for (int l = 0; l < 6; ++l) {
    const int n = static_cast<int>(poly.size());
    sg.resize(n);
    bool any_pos = false, any_neg = false;
    for (int k = 0; k < n; ++k) {
      sg[k] = sign(poly[k], l);
      any_pos |= sg[k] > 0;
      any_neg |= sg[k] < 0;
    }
    if (!any_pos) return false;
    if (!any_neg) continue;
    out.clear();
    osup.clear();
    for (int k = 0; k < n; ++k) {
      const int kb = (k + 1) % n;
      const int sa = sg[k], sb = sg[kb];
      const int8_t S = sup[k];
      if (sa > 0) {
        out.push_back(poly[k]);
        osup.push_back(S);
        if (sb < 0) {
          out.push_back(cross(S, l));
          osup.push_back(int8_t(3 + l));
        }
      } else if (sa == 0) {
        out.push_back(poly[k]);
        osup.push_back(sb < 0 ? int8_t(3 + l) : S);
      } else if (sb > 0) {
        out.push_back(cross(S, l));
        osup.push_back(S);
      }
    }
    poly.swap(out);
    sup.swap(osup);
  }
  return poly.size() >= 3;
}

PVert Clipper::cross(int8_t S, int l) const {
  PVert r{};
  if (S < 3) {
    r.kind = 1;
    r.i = S;
    r.l = int8_t(l);
  } else {
    r.kind = 2;
    bisector_intersection(S - 3, l, r.H0, r.H1);
  }
  return r;
}

// Shewchuk's orient2d error bound, then rationals.
int exact_orientation(const std::array<Vec2, 3>& P, int* fallbacks) {
  const double l = (P[1][0] - P[0][0]) * (P[2][1] - P[0][1]);
  const double r = (P[1][1] - P[0][1]) * (P[2][0] - P[0][0]);
  const double det = l - r;
  if (std::abs(det) > 3.4e-16 * (std::abs(l) + std::abs(r))) return det > 0 ? 1 : -1;
  ++*fallbacks;
  const Q d = (Q(P[1][0]) - Q(P[0][0])) * (Q(P[2][1]) - Q(P[0][1])) -
              (Q(P[1][1]) - Q(P[0][1])) * (Q(P[2][0]) - Q(P[0][0]));
  return CGAL::sign(d);
}

}  // namespace dupin::extract_detail
