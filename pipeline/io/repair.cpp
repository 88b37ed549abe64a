// Stage 0 repair passes (docs/method.md "Validation and repair"): each linear in the mesh size; see
// repair.h for what each one does and reports.
#include "io/repair.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

#include "core/algorithms.h"
#include "core/errors.h"
#include "io/triangulate.h"

namespace dupin {

namespace {

std::string fname(int f) { return "faces[" + std::to_string(f) + "]"; }
std::string vname(int v) { return "vertices[" + std::to_string(v) + "]"; }

std::string fmt(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

// "faces[3], faces[9], ... (12 in all)": a few examples keep messages short on huge meshes.
std::string examples(const std::vector<int>& ids, std::string (*name)(int), size_t max = 5) {
  std::string s;
  for (size_t i = 0; i < ids.size() && i < max; ++i) s += (i ? ", " : "") + name(ids[i]);
  if (ids.size() > max) s += ", ...";
  return s;
}

// Far outliers: vertices farther from the coordinate-wise median vertex than 1e4 x the
// radius holding 90 % of the vertices. One stray vertex at 1e12 stretches the bounding box, and
// the weld tolerance (relative to its diagonal) then merges the rest of the mesh; errors that
// follow name the outlier instead of only the faces that collapsed.
std::vector<int> far_outliers(const std::vector<Vec3>& V) {
  std::vector<int> out;
  if (V.size() < 4) return out;
  Vec3 med;
  std::vector<double> c(V.size());
  for (int a = 0; a < 3; ++a) {
    for (size_t v = 0; v < V.size(); ++v) c[v] = V[v][a];
    std::nth_element(c.begin(), c.begin() + c.size() / 2, c.end());
    med[a] = c[c.size() / 2];
  }
  std::vector<double> d(V.size());
  for (size_t v = 0; v < V.size(); ++v) d[v] = (V[v] - med).norm();
  const double r90 = quantile(d, 0.9);
  if (!(r90 > 0)) return out;
  for (size_t v = 0; v < V.size(); ++v)
    if (d[v] > 1e4 * r90) out.push_back(static_cast<int>(v));
  return out;
}

std::string outlier_hint(const std::vector<Vec3>& V, const std::vector<int>& far) {
  if (far.empty()) return "";
  const Vec3& p = V[far[0]];
  return "; " + vname(far[0]) + " at (" + fmt(p.x()) + ", " + fmt(p.y()) + ", " + fmt(p.z()) + ")" +
         (far.size() > 1 ? " and " + std::to_string(far.size() - 1) + " more vertices (" + examples(far, vname) + ")" : "") +
         " lie more than 1e4 x farther from the median vertex than 90 % of the vertices: such far outliers stretch "
         "the bounding box, so the weld tolerance merges the rest of the mesh; remove them";
}

void add_repair(ValidationReport& r, std::string kind, std::string msg, int count) {
  if (count > 0) r.repairs.push_back({std::move(kind), std::move(msg), count});
}

// Greedy weld on a uniform hash grid: each vertex joins the first earlier representative within
// eps, else becomes one. Cells are 16·eps wide, so a query touches 1.4 cells on average (at most
// 8): O(n) expected. Cells are at least 1/2e6 of the largest extent so that the three cell
// coordinates pack into one 64-bit key (21 bits each). Returns rep[i] (an input index).
std::vector<int> weld_on_grid(const std::vector<Vec3>& V, double eps) {
  const int n = static_cast<int>(V.size());
  std::vector<int> rep(n);
  Vec3 lo = V[0], hi = V[0];
  for (const auto& p : V) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double extent = (hi - lo).maxCoeff();
  double cell = std::max(16 * eps, extent / 2.0e6);
  if (!(cell > 0)) cell = 1.0;  // all vertices coincide
  struct Slot {
    uint64_t key;
    int head;  // first representative in this cell
  };
  const uint64_t empty = ~uint64_t(0);
  size_t cap = 16;
  while (cap < static_cast<size_t>(n) + static_cast<size_t>(n) / 2) cap <<= 1;
  std::vector<Slot> table(cap, Slot{empty, -1});
  std::vector<int> next_in_cell(n, -1);
  auto cidx = [&](double c, double l) { return static_cast<uint64_t>(std::floor((c - l) / cell) + 1); };
  auto pack = [](uint64_t x, uint64_t y, uint64_t z) { return x | (y << 21) | (z << 42); };
  auto slot_of = [&](uint64_t key) -> Slot& {
    uint64_t h = key * 0x9E3779B97F4A7C15ull;
    size_t i = (h ^ (h >> 31)) & (cap - 1);
    while (table[i].key != empty && table[i].key != key) i = (i + 1) & (cap - 1);
    return table[i];
  };
  const double eps2 = eps * eps;
  for (int i = 0; i < n; ++i) {
    const Vec3& p = V[i];
    int found = -1;
    uint64_t a0[3], a1[3];
    for (int k = 0; k < 3; ++k) {
      a0[k] = cidx(p[k] - eps, lo[k]);
      a1[k] = cidx(p[k] + eps, lo[k]);
    }
    for (uint64_t x = a0[0]; x <= a1[0] && found < 0; ++x)
      for (uint64_t y = a0[1]; y <= a1[1] && found < 0; ++y)
        for (uint64_t z = a0[2]; z <= a1[2] && found < 0; ++z) {
          const Slot& s = slot_of(pack(x, y, z));
          for (int r = s.head; r >= 0; r = next_in_cell[r])
            if ((V[r] - p).squaredNorm() <= eps2) {
              found = r;
              break;
            }
        }
    if (found >= 0) {
      rep[i] = found;
      continue;
    }
    rep[i] = i;
    uint64_t key = pack(cidx(p.x(), lo.x()), cidx(p.y(), lo.y()), cidx(p.z(), lo.z()));
    Slot& s = slot_of(key);
    s.key = key;
    next_in_cell[i] = s.head;
    s.head = i;
  }
  return rep;
}

// Drops consecutive (cyclic) repeats in place; returns how many corners were removed.
int collapse_consecutive(std::vector<int>& f) {
  int before = static_cast<int>(f.size());
  f.erase(std::unique(f.begin(), f.end()), f.end());
  while (f.size() > 1 && f.front() == f.back()) f.pop_back();
  return before - static_cast<int>(f.size());
}

// Index of a corner whose vertex appeared earlier in f (O(n²) for small faces, sort otherwise).
bool find_repeat(const std::vector<int>& f, int& first, int& second) {
  const int n = static_cast<int>(f.size());
  if (n <= 16) {
    for (int j = 1; j < n; ++j)
      for (int i = 0; i < j; ++i)
        if (f[i] == f[j]) {
          first = i, second = j;
          return true;
        }
    return false;
  }
  std::vector<std::pair<int, int>> s(n);
  for (int i = 0; i < n; ++i) s[i] = {f[i], i};
  std::sort(s.begin(), s.end());
  for (int i = 1; i < n; ++i)
    if (s[i].first == s[i - 1].first) {
      first = s[i - 1].second, second = s[i].second;
      return true;
    }
  return false;
}

// Splits a polygon that visits a vertex twice (a "figure eight" created by welding) into
// simple loops; loops with fewer than 3 corners are dropped.
void split_pinched(std::vector<int> f, std::vector<std::vector<int>>& out) {
  std::vector<std::vector<int>> todo;  // explicit stack: a long polygon must not recurse deeply
  todo.push_back(std::move(f));
  while (!todo.empty()) {
    std::vector<int> g = std::move(todo.back());
    todo.pop_back();
    collapse_consecutive(g);
    if (g.size() < 3) continue;
    int i, j;
    if (!find_repeat(g, i, j)) {
      out.push_back(std::move(g));
      continue;
    }
    std::vector<int> a(g.begin() + i, g.begin() + j);
    std::vector<int> b(g.begin(), g.begin() + i);
    b.insert(b.end(), g.begin() + j, g.end());
    todo.push_back(std::move(a));
    todo.push_back(std::move(b));
  }
}

int tail(const TriangleSoup& s, int h) { return s.T[h / 3][h % 3]; }
int head(const TriangleSoup& s, int h) { return s.T[h / 3][(h % 3 + 1) % 3]; }

}  // namespace

long long check_raw_mesh(const PolyMesh& raw, const ValidateOptions& opt, ValidationReport& rep) {
  const int nv = raw.num_vertices(), nf = raw.num_faces();
  if (nf == 0 && nv == 0) throw InvalidInput("validate: the mesh is empty (no vertices, no faces)", "faces");
  if (nf == 0)  // a point cloud, or faces the reader did not find: say what did arrive
    throw InvalidInput("validate: the input has " + std::to_string(nv) + (nv == 1 ? " vertex" : " vertices") +
                           " and no faces (a point cloud?); remeshing needs a surface of triangles or polygons",
                       "faces");
  if (nv == 0)
    throw InvalidInput("validate: the input has " + std::to_string(nf) + " faces and no vertices", "vertices");
  if (nf > opt.max_faces)
    throw TooLarge("validate: the mesh has " + std::to_string(nf) + " faces; the limit is " +
                       std::to_string(opt.max_faces),
                   "faces");
  for (int v = 0; v < nv; ++v)
    if (!raw.V[v].allFinite())
      throw InvalidInput("validate: " + vname(v) + " has a non-finite coordinate (" + fmt(raw.V[v].x()) +
                             ", " + fmt(raw.V[v].y()) + ", " + fmt(raw.V[v].z()) + ")",
                         vname(v));
  long long triangles = 0;
  int collapsed_faces = 0;
  std::vector<int> collapsed_examples;
  std::vector<int> face;  // reused buffer: no allocation per face
  for (int f = 0; f < nf; ++f) {
    face.assign(raw.F[f].begin(), raw.F[f].end());
    if (face.size() < 3)
      throw InvalidInput("validate: " + fname(f) + " has " + std::to_string(face.size()) +
                             " vertices; a face needs at least 3",
                         fname(f));
    for (size_t k = 0; k < face.size(); ++k) {
      int i = face[k];
      std::string el = fname(f) + "[" + std::to_string(k) + "]";
      if (i < 0) throw InvalidInput("validate: " + el + " = " + std::to_string(i) + " is a negative vertex index", el);
      if (i >= nv)
        throw InvalidInput("validate: " + el + " = " + std::to_string(i) + " is out of range (the mesh has " +
                               std::to_string(nv) + " vertices)",
                           el);
    }
    // Consecutive repeats ("f 1 2 3 3", Rhino's triangle-as-quad) are harmless: collapse them.
    // A vertex visited twice with others in between is an indexing error.
    if (collapse_consecutive(face) > 0) {
      ++collapsed_faces;
      if (collapsed_examples.size() < 5) collapsed_examples.push_back(f);
    }
    int a, b;
    if (face.size() >= 3 && find_repeat(face, a, b))
      throw InvalidInput("validate: " + fname(f) + " uses vertex " + std::to_string(face[a]) +
                             " twice (a face must not repeat a vertex)",
                         fname(f));
    if (static_cast<int>(face.size()) > kMaxEarClipCorners &&
        !polygon_is_convex(raw.V, face.data(), static_cast<int>(face.size())))
      throw InvalidInput("validate: " + fname(f) + " is a non-convex polygon with " +
                             std::to_string(face.size()) + " corners; at most " +
                             std::to_string(kMaxEarClipCorners) + " are supported (triangulate it first)",
                         fname(f));
    triangles += std::max<long long>(0, static_cast<long long>(face.size()) - 2);
  }
  if (triangles > opt.max_faces)
    throw TooLarge("validate: the mesh has " + std::to_string(triangles) +
                       " triangles after triangulation; the limit is " + std::to_string(opt.max_faces),
                   "faces");
  add_repair(rep, "collapse_repeated_corner",
             "collapsed consecutive repeated corners in " + std::to_string(collapsed_faces) + " faces (" +
                 examples(collapsed_examples, fname) + ")",
             collapsed_faces);
  return triangles;
}

WeldResult weld_vertices(const std::vector<Vec3>& V, double tolerance, ValidationReport& rep) {
  WeldResult w;
  w.diagonal = bbox_diagonal(V);
  if (!std::isfinite(w.diagonal))
    throw InvalidInput("validate: coordinates are too large (the bounding box diagonal overflows)", "vertices");
  const double eps = std::max(0.0, tolerance) * w.diagonal;
  w.representative = weld_on_grid(V, eps);
  const std::vector<int>& weld = w.representative;
  const int nv = static_cast<int>(V.size());
  int merged = 0, ex_from = -1;
  for (int v = 0; v < nv; ++v)
    if (weld[v] != v) {
      if (ex_from < 0) ex_from = v;
      ++merged;
    }
  if (2 * merged > nv) w.far_outliers = far_outliers(V);  // only worth the search when most merged
  w.outlier_hint = outlier_hint(V, w.far_outliers);
  add_repair(rep, "weld",
             "welded " + std::to_string(merged) + " vertices onto others closer than " + fmt(tolerance) +
                 " x bbox diagonal (" + fmt(eps) + " model units)" +
                 (ex_from >= 0 ? ", e.g. " + vname(ex_from) + " onto " + vname(weld[ex_from]) : "") +
                 w.outlier_hint,
             merged);
  return w;
}

TriangleSoup triangulate_faces(const PolyMesh& raw, const std::vector<int>& representative,
                               ValidationReport& rep, long long expected_triangles) {
  TriangleSoup s;
  s.V = raw.V;
  s.source_vertex.resize(raw.V.size());
  std::iota(s.source_vertex.begin(), s.source_vertex.end(), 0);
  std::vector<std::array<int, 3>>& T = s.T;
  std::vector<int>& src = s.source_face;
  T.reserve(expected_triangles);
  src.reserve(expected_triangles);
  std::vector<int> degenerate, pinched;
  int polys = 0, quads = 0, poly_tris = 0;
  std::vector<std::vector<int>> loops;
  std::vector<int> face;  // reused buffer: no allocation per face
  for (int f = 0; f < raw.num_faces(); ++f) {
    face.clear();
    for (int i : raw.F[f]) face.push_back(representative[i]);
    collapse_consecutive(face);
    if (face.size() < 3) {
      degenerate.push_back(f);
      continue;
    }
    loops.clear();
    int a, b;
    const bool is_pinched = find_repeat(face, a, b);
    if (is_pinched) {
      pinched.push_back(f);
      split_pinched(face, loops);
      if (loops.empty()) degenerate.push_back(f);
    }
    for (size_t li = 0; li < (is_pinched ? loops.size() : 1); ++li) {
      const auto& loop = is_pinched ? loops[li] : face;
      size_t before = T.size();
      if (loop.size() > 3) {
        ++polys;
        quads += loop.size() == 4;
      }
      triangulate_polygon(raw.V, loop.data(), static_cast<int>(loop.size()), T);
      if (loop.size() > 3) poly_tris += static_cast<int>(T.size() - before);
      src.resize(T.size(), f);
    }
  }
  add_repair(rep, "drop_degenerate",
             "dropped " + std::to_string(degenerate.size()) +
                 " faces with fewer than 3 distinct vertices after welding (" + examples(degenerate, fname) + ")",
             static_cast<int>(degenerate.size()));
  add_repair(rep, "split_pinched_face",
             "split " + std::to_string(pinched.size()) +
                 " faces that visit a vertex twice after welding into simple loops (" + examples(pinched, fname) + ")",
             static_cast<int>(pinched.size()));
  add_repair(rep, "triangulate",
             "triangulated " + std::to_string(polys) + " polygons (" + std::to_string(quads) + " quads, " +
                 std::to_string(polys - quads) + " n-gons) into " + std::to_string(poly_tris) +
                 " triangles by ear clipping in their best-fit planes",
             polys);
  return s;
}

void drop_zero_area_triangles(TriangleSoup& s, double min_face_area, double diagonal, ValidationReport& rep) {
  const double min_area = min_face_area * diagonal * diagonal;
  std::vector<int> zero;
  size_t w = 0;
  for (size_t t = 0; t < s.T.size(); ++t) {
    const auto& tr = s.T[t];
    double area = 0.5 * (s.V[tr[1]] - s.V[tr[0]]).cross(s.V[tr[2]] - s.V[tr[0]]).norm();
    if (!(area > min_area)) {
      if (zero.empty() || zero.back() != s.source_face[t]) zero.push_back(s.source_face[t]);
      continue;
    }
    s.T[w] = tr;
    s.source_face[w++] = s.source_face[t];
  }
  s.T.resize(w);
  s.source_face.resize(w);
  add_repair(rep, "drop_zero_area",
             "dropped zero-area triangles (area <= " + fmt(min_face_area) + " x bbox diagonal^2) from " +
                 std::to_string(zero.size()) + " faces (" + examples(zero, fname) + ")",
             static_cast<int>(zero.size()));
}

void drop_duplicate_triangles(TriangleSoup& s, ValidationReport& rep) {
  // Same vertex set = duplicate (either orientation). Counting sort by the smallest vertex,
  // then the small buckets by (middle, largest, id): linear, keeps the first occurrence.
  const int nv = static_cast<int>(s.V.size());
  const int n = static_cast<int>(s.T.size());
  std::vector<std::array<int, 3>> keys(n);
  std::vector<int> first(nv + 1, 0), order(n);
  for (int t = 0; t < n; ++t) {
    keys[t] = s.T[t];
    std::sort(keys[t].begin(), keys[t].end());
    first[keys[t][0] + 1]++;
  }
  for (int v = 0; v < nv; ++v) first[v + 1] += first[v];
  {
    std::vector<int> fill(first.begin(), first.end() - 1);
    for (int t = 0; t < n; ++t) order[fill[keys[t][0]]++] = t;
  }
  std::vector<uint8_t> drop(n, 0);
  std::vector<int> dups;
  for (int v = 0; v < nv; ++v) {
    auto b = order.begin() + first[v], e = order.begin() + first[v + 1];
    if (e - b < 2) continue;
    std::sort(b, e, [&](int x, int y) {
      return keys[x][1] != keys[y][1] ? keys[x][1] < keys[y][1]
             : keys[x][2] != keys[y][2] ? keys[x][2] < keys[y][2] : x < y;
    });
    for (auto i = b + 1; i != e; ++i)
      if (keys[*i] == keys[*(i - 1)]) {
        drop[*i] = 1;
        dups.push_back(s.source_face[*i]);
      }
  }
  std::sort(dups.begin(), dups.end());
  size_t w = 0;
  for (int t = 0; t < n; ++t)
    if (!drop[t]) {
      s.T[w] = s.T[t];
      s.source_face[w++] = s.source_face[t];
    }
  s.T.resize(w);
  s.source_face.resize(w);
  add_repair(rep, "drop_duplicate_face",
             "dropped " + std::to_string(dups.size()) + " triangles that repeat another triangle's vertices (" +
                 examples(dups, fname) + ")",
             static_cast<int>(dups.size()));
}

void check_triangles_left(const TriangleSoup& s, const WeldResult& weld) {
  if (s.T.empty())
    throw TopologyError("validate: no faces left after dropping degenerate, zero-area and duplicate faces" +
                            weld.outlier_hint,
                        weld.far_outliers.empty() ? "faces" : vname(weld.far_outliers[0]));
}

HalfEdgeTwins pair_half_edges(const TriangleSoup& s) {
  // Half-edges are bucketed by their lower vertex (counting sort), each bucket sorted by the
  // upper vertex: linear.
  const int nv = static_cast<int>(s.V.size()), nt = static_cast<int>(s.T.size());
  auto lo = [&](int h) { return std::min(tail(s, h), head(s, h)); };
  auto hi = [&](int h) { return std::max(tail(s, h), head(s, h)); };
  HalfEdgeTwins tw;
  tw.opposite.assign(3 * nt, -1);
  tw.same_dir.assign(3 * nt, 0);
  std::vector<int> start(nv + 1, 0), bucket(3 * nt);
  for (int h = 0; h < 3 * nt; ++h) start[lo(h) + 1]++;
  for (int v = 0; v < nv; ++v) start[v + 1] += start[v];
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int h = 0; h < 3 * nt; ++h) bucket[fill[lo(h)]++] = h;
  }
  for (int v = 0; v < nv; ++v) {
    auto b = bucket.begin() + start[v], e = bucket.begin() + start[v + 1];
    std::sort(b, e, [&](int x, int y) { return hi(x) != hi(y) ? hi(x) < hi(y) : x < y; });
    for (auto i = b; i != e;) {
      int other = hi(*i);
      auto j = i;
      while (j != e && hi(*j) == other) ++j;
      long k = j - i;
      if (k > 2) {
        std::vector<int> fs;
        for (auto q = i; q != j; ++q) fs.push_back(s.source_face[*q / 3]);
        throw TopologyError("validate: edge (" + std::to_string(v) + ", " + std::to_string(other) +
                                ") is shared by " + std::to_string(k) + " faces (" + examples(fs, fname, 8) +
                                "): non-manifold edge",
                            fname(fs[2]));
      }
      if (k == 2) {
        tw.opposite[*i] = *(i + 1);
        tw.opposite[*(i + 1)] = *i;
        tw.same_dir[*i] = tw.same_dir[*(i + 1)] = tail(s, *i) == tail(s, *(i + 1));
      }
      i = j;
    }
  }
  return tw;
}

namespace {

// Signed volume of a closed component seen from its centroid, with `flip` applied: < 0 = inward.
double enclosed_volume(const TriangleSoup& s, const std::vector<int>& members, const std::vector<uint8_t>& flip) {
  Vec3 c = Vec3::Zero();
  for (int f : members) c += s.V[s.T[f][0]];
  c /= static_cast<double>(members.size());
  double vol = 0;
  for (int f : members) {
    Vec3 a = s.V[s.T[f][0]] - c, b = s.V[s.T[f][1]] - c, d = s.V[s.T[f][2]] - c;
    double x = a.dot(b.cross(d));
    vol += flip[f] ? -x : x;
  }
  return vol;
}

}  // namespace

void orient_consistently(TriangleSoup& s, HalfEdgeTwins& twins, bool fix_orientation, ValidationReport& rep) {
  // BFS per component; crossing a twin that runs the same way toggles the flip parity.
  const int nt = static_cast<int>(s.T.size());
  const std::vector<int>& src = s.source_face;
  const std::vector<int>& opposite = twins.opposite;
  const std::vector<uint8_t>& same_dir = twins.same_dir;
  std::vector<int> comp(nt, -1);
  std::vector<uint8_t> flip(nt, 0);
  int ncomp = 0, flipped = 0, outward_components = 0, outward_faces = 0;
  std::vector<int> queue, members;
  for (int f0 = 0; f0 < nt; ++f0) {
    if (comp[f0] >= 0) continue;
    members.clear();
    queue.assign(1, f0);
    comp[f0] = ncomp;
    bool closed = true;
    for (size_t qi = 0; qi < queue.size(); ++qi) {
      int f = queue[qi];
      members.push_back(f);
      for (int i = 0; i < 3; ++i) {
        int h = 3 * f + i, o = opposite[h];
        if (o < 0) {
          closed = false;
          continue;
        }
        int g = o / 3;
        uint8_t want = flip[f] ^ same_dir[h];
        if (comp[g] < 0) {
          comp[g] = ncomp;
          flip[g] = want;
          queue.push_back(g);
        } else if (flip[g] != want) {
          throw TopologyError("validate: the surface containing " + fname(src[f]) +
                                  " is not orientable (Moebius strip or Klein bottle): orientation "
                                  "conflict across edge (" + std::to_string(tail(s, h)) + ", " +
                                  std::to_string(head(s, h)) + ") between " + fname(src[f]) + " and " +
                                  fname(src[g]),
                              fname(src[g]));
        }
        if (same_dir[h] && !fix_orientation)
          throw TopologyError("validate: " + fname(src[f]) + " and " + fname(src[g]) +
                                  " have opposite orientations across edge (" + std::to_string(tail(s, h)) +
                                  ", " + std::to_string(head(s, h)) + ") and fix_orientation is off",
                              fname(src[g]));
      }
    }
    // Keep the majority orientation: flip the smaller set.
    int nflip = 0;
    for (int f : members) nflip += flip[f];
    if (2 * nflip > static_cast<int>(members.size()))
      for (int f : members) flip[f] ^= 1;
    flipped += std::min(nflip, static_cast<int>(members.size()) - nflip);
    // A closed component should face outward (positive enclosed volume).
    if (closed && fix_orientation && enclosed_volume(s, members, flip) < 0) {
      for (int f : members) flip[f] ^= 1;
      ++outward_components;
      outward_faces += static_cast<int>(members.size());
    }
    ++ncomp;
  }
  for (int f = 0; f < nt; ++f)
    if (flip[f]) std::swap(s.T[f][1], s.T[f][2]);
  // Reversing (a,b,c) to (a,c,b) moves the half-edge of corner i to corner 2 - i.
  auto moved = [&](int h) { return flip[h / 3] ? 3 * (h / 3) + 2 - h % 3 : h; };
  std::vector<int> opp(3 * nt, -1);
  for (int h = 0; h < 3 * nt; ++h)
    if (opposite[h] >= 0) opp[moved(h)] = moved(opposite[h]);
  twins.opposite.swap(opp);
  std::fill(twins.same_dir.begin(), twins.same_dir.end(), 0);
  add_repair(rep, "flip",
             "flipped " + std::to_string(flipped) +
                 " faces to make the orientation consistent (each component keeps its majority orientation)",
             flipped);
  add_repair(rep, "orient_outward",
             "reversed " + std::to_string(outward_components) + " closed components (" +
                 std::to_string(outward_faces) + " faces) that faced inward",
             outward_components);
}

void split_nonmanifold_vertices(TriangleSoup& s, const HalfEdgeTwins& twins, bool split, ValidationReport& rep) {
  // The outgoing half-edges of one vertex that are linked through twins (a→b, b→a) form its
  // fans (union-find, linear); the first fan keeps the vertex, each other one gets a copy.
  const int nv = static_cast<int>(s.V.size()), nt = static_cast<int>(s.T.size());
  const std::vector<int>& opposite = twins.opposite;
  auto nxt = [](int h) { return 3 * (h / 3) + (h % 3 + 1) % 3; };
  UnionFind uf(3 * nt);
  for (int h = 0; h < 3 * nt; ++h) {
    int o = opposite[h];
    if (o > h) {
      uf.unite(h, nxt(o));  // both leave tail(h)
      uf.unite(o, nxt(h));  // both leave tail(o)
    }
  }
  std::vector<int> vertex_of_root(3 * nt, -1);
  std::vector<uint8_t> claimed(nv, 0);
  std::vector<int> split_vertices;
  std::vector<int> first_face_of_vertex(nv, -1);
  for (int h = 0; h < 3 * nt; ++h) {
    int v = tail(s, h), r = uf.find(h);
    if (vertex_of_root[r] < 0) {
      if (!claimed[v]) {
        claimed[v] = 1;
        vertex_of_root[r] = v;
        first_face_of_vertex[v] = s.source_face[h / 3];
      } else {
        if (!split)
          throw TopologyError("validate: " + vname(v) +
                                  " is non-manifold: its faces form separate fans that meet only at "
                                  "this vertex (bow-tie), e.g. " + fname(first_face_of_vertex[v]) + " and " +
                                  fname(s.source_face[h / 3]),
                              vname(v));
        vertex_of_root[r] = static_cast<int>(s.V.size());
        s.V.push_back(s.V[v]);
        s.source_vertex.push_back(v);
        if (split_vertices.empty() || split_vertices.back() != v) split_vertices.push_back(v);
      }
    }
  }
  if (!split_vertices.empty()) {
    for (int h = 0; h < 3 * nt; ++h) s.T[h / 3][h % 3] = vertex_of_root[uf.find(h)];
    std::sort(split_vertices.begin(), split_vertices.end());
    split_vertices.erase(std::unique(split_vertices.begin(), split_vertices.end()), split_vertices.end());
  }
  add_repair(rep, "split_nonmanifold_vertex",
             "split " + std::to_string(split_vertices.size()) + " non-manifold (bow-tie) vertices, one copy per fan (" +
                 examples(split_vertices, vname) + ")",
             static_cast<int>(split_vertices.size()));
}

void compact_vertices(TriangleSoup&& s, const std::vector<int>& representative, bool drop_unreferenced,
                      ValidatedMesh& out) {
  const int nv = static_cast<int>(representative.size());
  const int nv2 = static_cast<int>(s.V.size()), nt = static_cast<int>(s.T.size());
  std::vector<uint8_t> used(nv2, 0);
  for (const auto& t : s.T)
    for (int v : t) used[v] = 1;
  std::vector<int> newid(nv2, -1);
  int unreferenced = 0, kept = 0;
  std::vector<int> unref_examples;
  for (int v = 0; v < nv2; ++v) {
    bool is_rep = v >= nv || representative[v] == v;
    if (!is_rep) continue;  // welded away: reported by "weld"
    if (!used[v]) {
      ++unreferenced;
      if (unref_examples.size() < 5) unref_examples.push_back(s.source_vertex[v]);
      if (drop_unreferenced) continue;
    }
    newid[v] = kept++;
  }
  if (drop_unreferenced)
    add_repair(out.report, "drop_unreferenced",
               "dropped " + std::to_string(unreferenced) + " vertices that no face uses (" +
                   examples(unref_examples, vname) + ")",
               unreferenced);
  out.mesh.V.resize(kept);
  out.source_vertex.resize(kept);
  for (int v = 0; v < nv2; ++v)
    if (newid[v] >= 0) {
      out.mesh.V[newid[v]] = s.V[v];
      out.source_vertex[newid[v]] = s.source_vertex[v];
    }
  out.mesh.F.resize(nt);
  for (int f = 0; f < nt; ++f)
    for (int k = 0; k < 3; ++k) out.mesh.F[f][k] = newid[s.T[f][k]];
  out.source_face = std::move(s.source_face);
}

void label_components(ValidatedMesh& out) {
  ValidationReport& rep = out.report;
  out.topology = build_topology(out.mesh);
  out.component = face_components(out.mesh, out.topology, &rep.components);
  rep.boundary_loops = static_cast<int>(out.topology.boundary_loops.size());
  rep.euler_characteristic = euler_characteristic(out.mesh, out.topology);
  rep.output_vertices = out.mesh.num_vertices();
  rep.output_faces = out.mesh.num_faces();
}

}  // namespace dupin
