// Stage 6: exact hex extraction (paper §6 "Hex-Mesh Generation", docs/method.md "Extraction").
//
// Overlay: every triangle's (a, b) image with the hexagonal tiling. By default the exact clipper
// (clip.h): each triangle is clipped against the six bisector half-planes of every cell near it,
// giving the (triangle ∩ cell) pieces. ExtractOverlay::Arrangement computes the same faces the
// paper's way, as a CGAL Arrangement_2 over an exact kernel (arrangement.cpp), 4–6× slower;
// tests check both agree.
//
// Either way every polygon vertex gets a symbolic, chart-independent key, so crossings seen
// from the two sides of an edge (also across cuts) coincide (pieces.cpp). Stitching: pieces of
// one lattice cell are united across triangle edges where they share a segment; the union's
// boundary is the output face (stitch.cpp). Then the output mesh and what reshaping needs
// (output.cpp). This file checks the input and runs the phases in order.
#include "extract/extract.h"

#include <string>
#include <utility>

#include "core/errors.h"
#include "extract/clip.h"
#include "extract/phases.h"

namespace dupin {
namespace {

// The extraction proper, one line per phase over one Overlay. Triangles marked `unusable`
// (flipped or degenerate in the map, and a ring around them) produce no pieces; each connected
// region of them becomes one "fill" face bounded by the clipped cells around it (or is absorbed
// by its only neighbour cell).
HexMesh extract_core(const TriMesh& m, const TriTopology& t, const CurvatureResult& curvature,
                     const ParamResult& param, const ExtractOptions& opt, const CancelToken* cancel,
                     const std::vector<uint8_t>& unusable, StageProgress& progress,
                     const FeatureCurves* features) {
  using namespace extract_detail;
  HexMesh out;
  Overlay ov;
  if (features && !features->empty()) {
    ov.feature_edge = features->is_feature_edge;
    ov.feature_vertex.resize(features->valence.size());
    for (size_t v = 0; v < features->valence.size(); ++v) ov.feature_vertex[v] = features->valence[v] > 0;
    ov.feature_corner = features->is_corner;
  }
  // The overlay, one triangle at a time, takes most of the stage.
  overlay_pieces(m, t, param, opt, unusable, cancel, ov, out.report, [&](double f) { progress(0.0, 0.8, f); });
  add_fill_faces(m, t, param, unusable, ov, out.report);
  mark_feature_points(ov);
  check_cancel(cancel, "extract");  // between phases: each is one linear pass over the pieces
  progress(0.8);
  stitch_pieces(t, param, ov);
  absorb_fill_regions(ov, out.report);
  check_cancel(cancel, "extract");
  progress(0.85);
  merge_slivers(t, opt, ov, out.report);
  check_cancel(cancel, "extract");
  progress(0.9);
  build_cells(m, t, opt, ov, out.report);
  check_cancel(cancel, "extract");
  progress(0.95);
  build_output_mesh(ov, out);
  set_face_info(m, t, curvature, param, ov, out);
  check_cancel(cancel, "extract");
  set_vertex_info(ov, out);
  find_lines_of_motion(t, param, ov, out);
  compute_alternatives(m, t, param, ov, out);
  if (opt.feature_tips || opt.boundary_tips) collapse_tips(out, opt.feature_tips, opt.boundary_tips);
  count_output(out);
  return out;
}

// The same map with (a, b) ↦ (b, a): preserves the lattice and the hex tiling and conjugates
// R^k into R^−k, turning a globally mirrored map into a direct one.
ParamResult swap_lattice_axes(const ParamResult& param) {
  ParamResult sw = param;
  for (auto& P : sw.uv)
    for (auto& p : P) std::swap(p[0], p[1]);
  for (int h = 0; h < static_cast<int>(sw.rotation.size()); ++h) {
    sw.rotation[h] = (6 - param.rotation[h]) % 6;
    std::swap(sw.translation[h][0], sw.translation[h][1]);
  }
  return sw;
}

// Seamlessness is what makes the two sides of an edge agree; checked exactly up front.
void check_exactly_seamless(const TriTopology& t, const ParamResult& param) {
  for (int h = 0; h < static_cast<int>(param.rotation.size()); ++h) {
    const int o = t.opposite[h];
    if (o < 0) continue;
    const int k = param.rotation[h];
    const Eigen::Matrix2d R = lattice_rotation(k).cast<double>();
    const Vec2 tr = param.translation[h].cast<double>();
    const int f = h / 3, g = o / 3;
    // Tail of h is the head of o.
    const Vec2 a_f = param.uv[f][h % 3], b_f = param.uv[f][(h % 3 + 1) % 3];
    const Vec2 a_g = param.uv[g][(o % 3 + 1) % 3], b_g = param.uv[g][o % 3];
    if (R * a_f + tr != a_g || R * b_f + tr != b_g)
      throw SolverError("extract: the parametrization is not exactly seamless across edge " +
                            std::to_string(t.edge_of[h]) + " (faces " + std::to_string(f) + ", " +
                            std::to_string(g) + ")",
                        "edges[" + std::to_string(t.edge_of[h]) + "]");
  }
}

// Adds to `mask` one more ring of triangles (sharing a vertex) around it.
void grow_ring(const TriMesh& m, std::vector<uint8_t>& mask) {
  const int nf = m.num_faces();
  std::vector<uint8_t> vmark(m.num_vertices(), 0);
  for (int f = 0; f < nf; ++f)
    if (mask[f])
      for (int v : m.F[f]) vmark[v] = 1;
  for (int f = 0; f < nf; ++f)
    if (vmark[m.F[f][0]] || vmark[m.F[f][1]] || vmark[m.F[f][2]]) mask[f] = 1;
}

}  // namespace

HexMesh extract_hex_mesh(const TriMesh& m, const TriTopology& t, const CurvatureResult& curvature,
                         const ParamResult& param, const ExtractOptions& opt,
                         const CancelToken* cancel, const ProgressCallback& progress_callback,
                         const FeatureCurves* features) {
  StageProgress progress(progress_callback, "extract");
  const int nf = m.num_faces();
  if (static_cast<int>(param.uv.size()) != nf || static_cast<int>(param.rotation.size()) != 3 * nf ||
      static_cast<int>(param.translation.size()) != 3 * nf)
    throw InvalidInput("extract: parametrization has " + std::to_string(param.uv.size()) +
                       " faces, mesh has " + std::to_string(nf));
  check_options(opt);

  // A globally mirrored map (every triangle clockwise) is as good as a direct one.
  {
    int negative = 0, dummy = 0;
    for (int f = 0; f < nf; ++f) negative += extract_detail::exact_orientation(param.uv[f], &dummy) < 0;
    if (nf > 0 && negative == nf) {
      HexMesh r = extract_hex_mesh(m, t, curvature, swap_lattice_axes(param), opt, cancel, progress_callback, features);
      for (auto& v : r.vertex_info) std::swap(v.lattice[0], v.lattice[1]);
      for (auto& f : r.face_info) std::swap(f.cell[0], f.cell[1]);
      // Faces come out counter-clockwise in the swapped chart, i.e. as the input triangles.
      return r;
    }
  }
  check_exactly_seamless(t, param);

  // Flipped or degenerate triangles cannot be overlaid consistently; they and a ring around
  // them become fill faces. If the stitching still fails there, widen the ring and retry.
  std::vector<uint8_t> bad(nf, 0);
  int nbad = 0, dummy = 0;
  for (int f = 0; f < nf; ++f) {
    bad[f] = extract_detail::exact_orientation(param.uv[f], &dummy) <= 0;
    nbad += bad[f];
  }
  if (nbad == 0) return extract_core(m, t, curvature, param, opt, cancel, bad, progress, features);
  std::vector<uint8_t> mask = bad;
  for (int attempt = 0;; ++attempt) {
    grow_ring(m, mask);
    try {
      HexMesh r = extract_core(m, t, curvature, param, opt, cancel, mask, progress, features);
      r.report.unusable_triangles = nbad;
      return r;
    } catch (const SolverError& e) {
      if (attempt >= 3)
        throw SolverError(std::string(e.what()) + " (after excluding " + std::to_string(nbad) +
                              " flipped or degenerate triangles and " + std::to_string(attempt + 1) +
                              " rings around them)",
                          e.field());
    }
  }
}

}  // namespace dupin
