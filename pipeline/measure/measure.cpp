// Stage 9: planarity and structure measures (paper §7; docs/method.md "Measures"). The CGAL
// distance measure lives in distance.cpp.
#include "measure/measure.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <unordered_map>

#include "core/errors.h"
#include "core/parallel.h"

namespace dupin {
namespace {

constexpr double kPi = std::numbers::pi;
// Within 10° of 180° counts as straight (a lifted "brick" angle wobbles around 180°); beyond
// 190° an angle is reflex.
constexpr double kStraightTolerance = 10.0 * kPi / 180;
constexpr double kReflexTolerance = kStraightTolerance;

// Distance between the diagonal lines a + s·u and b + t·w, measured along their common normal.
// Runs through a reflex vertex (S-shaped runs of concave hexagons and clipped boundary cells) can
// have nearly parallel diagonals; there the common normal swings into the face's plane and the
// line distance measures an in-plane offset, amplified by 1/sin θ (a boundary cell flat to 0.06 %
// of its edge scored 54 %; exactly parallel diagonals of a planar run scored their offset). Below
// kMinDiagonalAngle the divisor is held at sin(kMinDiagonalAngle)·|u||w|: continuous, equal to the
// paper's figure for every run whose diagonals meet at 15° or more, zero for coplanar points.
constexpr double kMinDiagonalAngle = 15.0 * kPi / 180;

double line_distance(const Vec3& a, const Vec3& u, const Vec3& b, const Vec3& w) {
  const Vec3 n = u.cross(w);
  const double floor = std::sin(kMinDiagonalAngle) * u.norm() * w.norm();
  if (!(floor > 0)) return 0.0;  // a diagonal of zero length: the run has three distinct points
  return std::abs((b - a).dot(n)) / std::max(n.norm(), floor);
}

// Best-fit plane (PCA) of a point set: centroid and unit normal (smallest covariance direction),
// with the sign of the Newell normal so it agrees with the face's CCW orientation.
void fit_plane(const std::vector<Vec3>& P, Vec3& centroid, Vec3& normal, Vec3& e1, Vec3& e2) {
  centroid = Vec3::Zero();
  for (const auto& p : P) centroid += p;
  centroid /= static_cast<double>(P.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const auto& p : P) C += (p - centroid) * (p - centroid).transpose();
  // The closed form: a plane fit runs for every face at every solver step; its normal (the
  // smallest eigenvalue's vector, well apart from the others for any face that is not a
  // segment) is as accurate as the iterative solver's.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(C);
  normal = es.eigenvectors().col(0);
  e1 = es.eigenvectors().col(2);
  Vec3 newell = Vec3::Zero();
  for (size_t i = 0; i < P.size(); ++i) newell += P[i].cross(P[(i + 1) % P.size()]);
  if (newell.dot(normal) < 0) normal = -normal;
  e2 = normal.cross(e1);
}

std::vector<Vec3> face_points(const PolyMesh& m, int f) {
  std::vector<Vec3> P;
  P.reserve(m.F[f].size());
  for (int v : m.F[f]) P.push_back(m.V[v]);
  return P;
}

// Interior angles of the polygon in its best-fit plane, CCW about its own normal.
HexShape classify_polygon(const std::vector<Vec3>& P) {
  Vec3 c, n, e1, e2;
  fit_plane(P, c, n, e1, e2);
  const size_t k = P.size();
  std::vector<Vec2> q(k);
  for (size_t i = 0; i < k; ++i) q[i] = Vec2((P[i] - c).dot(e1), (P[i] - c).dot(e2));
  int straight = 0;
  bool reflex = false;
  for (size_t i = 0; i < k; ++i) {
    const Vec2 a = q[(i + k - 1) % k], b = q[i], d = q[(i + 1) % k];
    const Vec2 in = b - a, out = d - b;
    const double turn = std::atan2(in.x() * out.y() - in.y() * out.x(), in.dot(out));  // left > 0
    const double interior = kPi - turn;
    if (interior > kPi + kReflexTolerance) reflex = true;
    if (std::abs(interior - kPi) <= kStraightTolerance) ++straight;
  }
  if (reflex) return HexShape::Concave;
  if (straight >= 2) return HexShape::Rectangular;
  return HexShape::Convex;
}

// Every directed edge (tail, head) of a polygon mesh, with how many faces use it.
using DirectedEdges = std::unordered_map<uint64_t, int>;
uint64_t edge_key(int a, int b) { return (uint64_t(uint32_t(a)) << 32) | uint32_t(b); }

DirectedEdges directed_edges(const PolyMesh& m) {
  DirectedEdges directed;
  for (int f = 0; f < m.num_faces(); ++f) {
    const auto& F = m.F[f];
    for (size_t i = 0; i < F.size(); ++i) {
      if (F[i] < 0 || F[i] >= m.num_vertices())
        throw InvalidInput("measure: face " + std::to_string(f) + " has vertex index " + std::to_string(F[i]) +
                               " out of range", "faces[" + std::to_string(f) + "]");
      ++directed[edge_key(F[i], F[(i + 1) % F.size()])];
    }
  }
  return directed;
}

std::vector<FaceType> classify_faces(const PolyMesh& m, const DirectedEdges& directed) {
  std::vector<FaceType> types(m.num_faces());
  for (int f = 0; f < m.num_faces(); ++f) {
    const auto& F = m.F[f];
    bool boundary = false;
    for (size_t i = 0; i < F.size() && !boundary; ++i) boundary = !directed.count(edge_key(F[(i + 1) % F.size()], F[i]));
    FaceType& t = types[f];
    if (boundary) t = FaceType::BoundaryCell;
    else if (F.size() == 5) t = FaceType::Pentagon;
    else if (F.size() == 7) t = FaceType::Heptagon;
    else if (F.size() != 6) t = FaceType::OtherPolygon;
    else if (const HexShape h = classify_polygon(face_points(m, f)); h == HexShape::Concave) t = FaceType::HexConcave;
    else t = h == HexShape::Rectangular ? FaceType::HexRectangular : FaceType::HexConvex;
  }
  return types;
}

}  // namespace

const char* to_string(HexShape s) {
  switch (s) {
    case HexShape::Convex: return "convex";
    case HexShape::Rectangular: return "rectangular";
    case HexShape::Concave: return "concave";
    default: return "non_hex";
  }
}

const char* to_string(FaceType t) {
  switch (t) {
    case FaceType::HexConvex: return "hex_convex";
    case FaceType::HexRectangular: return "hex_rectangular";
    case FaceType::HexConcave: return "hex_concave";
    case FaceType::Pentagon: return "pentagon";
    case FaceType::Heptagon: return "heptagon";
    case FaceType::OtherPolygon: return "polygon";
    case FaceType::BoundaryCell: return "boundary_cell";
  }
  return "polygon";
}

std::vector<FaceType> classify_faces(const PolyMesh& m) { return classify_faces(m, directed_edges(m)); }

HexShape classify_hex_shape(const PolyMesh& m, int face) {
  if (m.F.at(face).size() != 6) return HexShape::NonHex;
  return classify_polygon(face_points(m, face));
}

namespace {
// The run of four vertices from corner i: distance of its diagonals over their mean length, %.
double run_planarity_percent(const PolyMesh& m, const std::vector<int>& F, int i) {
  const int n = static_cast<int>(F.size());
  const Vec3& a = m.V[F[i]];
  const Vec3& b = m.V[F[(i + 1) % n]];
  const Vec3& c = m.V[F[(i + 2) % n]];
  const Vec3& d = m.V[F[(i + 3) % n]];
  const Vec3 u = c - a, w = d - b;
  const double mean_diag = 0.5 * (u.norm() + w.norm());
  return mean_diag > 0 ? 100.0 * line_distance(a, u, b, w) / mean_diag : 0.0;
}

}  // namespace

double paper_planarity_percent(const PolyMesh& m, int face) {
  const auto& F = m.F[face];
  const int n = static_cast<int>(F.size());
  if (n < 4) return 0.0;
  double sum = 0;
  for (int i = 0; i < n; ++i) sum += run_planarity_percent(m, F, i);
  return sum / n;
}

FacePlanarity measure_face_planarity(const PolyMesh& m, int face) {
  if (face < 0 || face >= m.num_faces())
    throw InvalidInput("measure: face " + std::to_string(face) + " out of range", "faces[" + std::to_string(face) + "]");
  const auto& F = m.F[face];
  const int n = static_cast<int>(F.size());
  FacePlanarity r;
  if (n < 4) return r;
  for (int v : F)
    if (v < 0 || v >= m.num_vertices())
      throw InvalidInput("measure: face " + std::to_string(face) + " has vertex index " + std::to_string(v) +
                             " out of range", "faces[" + std::to_string(face) + "]");
  double sum = 0, sum2 = 0, mx = 0;
  for (int i = 0; i < n; ++i) {
    const double p = run_planarity_percent(m, F, i);
    sum += p;
    sum2 += p * p;
    mx = std::max(mx, p);
  }
  r.mean_percent = sum / n;
  r.rms_percent = std::sqrt(sum2 / n);
  r.max_percent = mx;
  const FacePlaneFit fit = fit_face_plane(m, face);
  double edge = 0;
  for (int i = 0; i < n; ++i) edge += (m.V[F[(i + 1) % n]] - m.V[F[i]]).norm();
  edge /= n;
  r.plane_distance = edge > 0 ? fit.max_distance / edge : 0.0;
  r.plane_distance_abs = fit.max_distance;
  r.diameter = fit.diameter;
  r.plane_distance_relative = fit.diameter > 0 ? fit.max_distance / fit.diameter : 0.0;
  return r;
}

FacePlaneFit fit_face_plane(const PolyMesh& m, int face) {
  const auto P = face_points(m, face);
  FacePlaneFit r;
  const size_t n = P.size();
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) r.diameter = std::max(r.diameter, (P[i] - P[j]).norm());
  if (n < 3) return r;
  Vec3 e1, e2;
  fit_plane(P, r.centroid, r.normal, e1, e2);
  if (n == 3) return r;
  for (const auto& p : P) r.max_distance = std::max(r.max_distance, std::abs((p - r.centroid).dot(r.normal)));
  return r;
}

std::vector<FacePlanarity> measure_planarity(const PolyMesh& m) {
  std::vector<FacePlanarity> out(m.num_faces());
  parallel_for(m.num_faces(), 1024, [&](int, int begin, int end) {
    for (int f = begin; f < end; ++f) out[f] = measure_face_planarity(m, f);
  });
  return out;
}

StructureStats measure_structure(const PolyMesh& m, std::vector<FaceType>* face_types) {
  StructureStats s;
  s.num_faces = m.num_faces();
  const DirectedEdges directed = directed_edges(m);
  std::vector<int> used(m.num_vertices(), 0);
  for (const auto& F : m.F) {
    const int n = static_cast<int>(F.size());
    s.faces_by_degree[n]++;
    if (n != 6) ++s.num_non_hex;
    if (n < 3) s.manifold = false;
    for (int i = 0; i < n; ++i) {
      used[F[i]] = 1;
      if (F[i] == F[(i + 1) % n]) s.manifold = false;
    }
  }
  for (const auto& [k, count] : directed)
    if (count > 1) s.manifold = false;  // same direction twice: fin or flip
  std::vector<FaceType> types = classify_faces(m, directed);
  for (FaceType t : types) ++s.faces_by_type[static_cast<int>(t)];
  s.num_interior_faces = s.num_faces - s.count(FaceType::BoundaryCell);
  s.num_interior_non_hex = s.count(FaceType::Pentagon) + s.count(FaceType::Heptagon) + s.count(FaceType::OtherPolygon);
  if (face_types) *face_types = std::move(types);
  s.num_vertices = static_cast<int>(std::count(used.begin(), used.end(), 1));
  // Undirected edges, vertex degrees and boundary half-edges (those without a twin).
  int edges = 0;
  std::vector<int> degree(m.num_vertices(), 0);
  std::vector<uint8_t> on_boundary(m.num_vertices(), 0);
  std::unordered_multimap<int, int> boundary_out;  // tail → head
  for (const auto& [k, count] : directed) {
    const int a = int(k >> 32), b = int(k & 0xffffffffu);
    const bool twin = directed.count(edge_key(b, a)) > 0;
    if (!twin || a < b) {
      ++edges;
      ++degree[a];
      ++degree[b];
    }
    if (!twin) {
      boundary_out.emplace(a, b);
      on_boundary[a] = on_boundary[b] = 1;
    }
  }
  s.euler_characteristic = s.num_vertices - edges + s.num_faces;
  for (int v = 0; v < m.num_vertices(); ++v)
    if (used[v] && !on_boundary[v]) s.interior_vertices_by_degree[degree[v]]++;
  // Boundary loops: walk tail → head until back at the start; at a vertex where several boundary
  // fans meet (non-manifold) any unused continuation is taken.
  while (!boundary_out.empty()) {
    auto it = boundary_out.begin();
    const int start = it->first;
    int head = it->second;
    boundary_out.erase(it);
    while (head != start) {
      auto nx = boundary_out.find(head);
      if (nx == boundary_out.end()) break;  // open chain (only on non-manifold input)
      head = nx->second;
      boundary_out.erase(nx);
    }
    ++s.boundary_loops;
  }
  return s;
}

MeshStatistics measure_all(const TriMesh& reference, const PolyMesh& output, const MeasureOptions& opt,
                           const CancelToken* cancel, const ProgressCallback& progress_callback) {
  StageProgress progress(progress_callback, "measure");
  MeshStatistics s;
  s.structure = measure_structure(output, &s.face_type);
  s.boundary_cells = measure_boundary_cells(output, s.face_type, opt.boundary_cells);
  if (opt.distance) {
    s.distance =
        measure_distance(reference, output, opt.samples_per_face, cancel, [&](double f) { progress(0.0, 0.9, f); });
    check_cancel(cancel, "measure");
  }
  s.face_planarity = measure_planarity(output);
  int planar = 0;
  double sum = 0;
  for (const auto& p : s.face_planarity) {
    sum += p.mean_percent;
    s.planarity_max = std::max(s.planarity_max, p.mean_percent);
    s.plane_distance_max = std::max(s.plane_distance_max, p.plane_distance);
    planar += p.mean_percent <= 1.0;
  }
  if (!s.face_planarity.empty()) {
    s.planarity_mean = sum / s.face_planarity.size();
    s.fraction_planar = double(planar) / s.face_planarity.size();
  }
  return s;
}

}  // namespace dupin
