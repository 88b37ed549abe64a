// The pipeline driver (paper Fig. 7): reads top to bottom, one line per stage, each timed.
#include "pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <sstream>

#include "core/errors.h"
#include "core/parallel.h"
#include "features/given_curves.h"

namespace dupin {

namespace {

class StageTimer {
 public:
  StageTimer(std::vector<StageTime>& times, const ProgressCallback& progress, const CancelToken* cancel)
      : times_(times), progress_(progress), cancel_(cancel) {}
  // Runs f as stage `name`: checks the cancel token, reports progress, accumulates its time
  // (components of one input add up under one name).
  template <class F>
  auto operator()(const char* name, F&& f) {
    check_cancel(cancel_, name);
    if (progress_) progress_(name, 0.0);
    auto t0 = std::chrono::steady_clock::now();
    auto finish = [&] {
      double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      for (auto& st : times_)
        if (st.stage == name) return void(st.seconds += s);
      times_.push_back({name, s});
    };
    if constexpr (std::is_void_v<decltype(f())>) {
      f();
      finish();
      if (progress_) progress_(name, 1.0);
    } else {
      auto r = f();
      finish();
      if (progress_) progress_(name, 1.0);
      return r;
    }
  }

  //! For the long stages' own fractions in between.
  const ProgressCallback& progress() const { return progress_; }

 private:
  std::vector<StageTime>& times_;
  const ProgressCallback& progress_;
  const CancelToken* cancel_;
};

// One connected component's output, in normalised units.
struct ComponentOutput {
  PolyMesh mesh;
  std::vector<double> planarity_before;
  std::vector<CurvatureClass> face_class;
  int singularities = 0;
  PipelineResult::Features features;
  CurvatureResult curvature;  //!< of the component's triangles (dupin only)
  PlanarizeReport planarize;  //!< empty unless the planarize stage ran
  double size_floor = 0;      //!< ParamReport's, with a size field
  int size_limited = 0;
};

ComponentOutput remesh_tpi(const TriMesh& m, const TriTopology& t, const PipelineOptions& opt,
                           StageTimer& stage, std::vector<std::string>& warnings) {
  ComponentOutput out;
  auto tpi = stage("tpi", [&] { return compute_tpi(m, t, opt.tpi); });
  if (!tpi.degenerate.empty()) {
    std::ostringstream w;
    w << "tpi: " << tpi.degenerate.size()
      << " dual vertices come from near-parallel tangent planes (regularised), first at triangle "
      << tpi.degenerate.front();
    warnings.push_back(w.str());
  }
  out.mesh = std::move(tpi.mesh);
  out.face_class.assign(out.mesh.num_faces(), CurvatureClass::Planar);
  return out;
}

// The stage's options with the cells' expected diameter (working units): from hex_size, or from
// the face target and the area (a hexagon of diameter D has area 3√3/8 · D²).
FeatureOptions feature_options(const FeatureOptions& opt, const TriMesh& m, const ParamOptions& param) {
  FeatureOptions out = opt;
  double area = 0;
  for (int f = 0; f < m.num_faces(); ++f) area += face_area(m, f);
  out.cell_size = param.hex_size > 0 ? param.hex_size
                  : param.target_faces > 0 ? std::sqrt(area / (0.6495 * param.target_faces)) : 0.0;
  return out;
}

// Each chain's vertex positions (the mesh's units).
std::vector<std::vector<Vec3>> chain_points(const TriMesh& m, const std::vector<std::vector<int>>& chains) {
  std::vector<std::vector<Vec3>> out;
  out.reserve(chains.size());
  for (const auto& chain : chains) {
    out.emplace_back();
    for (int v : chain) out.back().push_back(m.V[v]);
  }
  return out;
}

// Boundary alignment only means something on a mesh with a boundary; a layout alternative
// turns the field where its direction is free: components nothing aligns, and elliptic faces
// (variant 0 leaves the stage's options as given).
FieldOptions field_options(const PipelineOptions& opt, const TriTopology& t) {
  FieldOptions out = opt.field;
  out.align_boundary = opt.field.align_boundary && !t.boundary_loops.empty();
  if (opt.variant != 0) out.free_rotation_deg = out.elliptic_rotation_deg = variant_choices(opt.variant).rotation_deg;
  return out;
}

// The edges the parametrization holds on lattice lines: the curves the field was aligned to.
std::vector<uint8_t> lattice_line_edges(const TriTopology& t, const FeatureCurves& features, const FieldOptions& opt,
                                        const std::vector<uint8_t>& rows_across) {
  std::vector<uint8_t> line(t.num_edges(), 0);
  bool any = false;
  for (int e = 0; e < t.num_edges(); ++e) {
    const bool feature = opt.align_features && !features.is_feature_edge.empty() && features.is_feature_edge[e];
    // Rows that cross a boundary run at 30° cut its cells in zigzag: it goes through cell centres.
    const bool boundary = opt.align_boundary && t.edge_halfedges[e][1] < 0;
    const bool across = boundary && !feature && !rows_across.empty() && rows_across[e];
    line[e] = across ? kZigzagLine : (feature || boundary) ? kRowLine : 0;
    any = any || line[e];
  }
  if (!any) line.clear();
  return line;
}

// Planarization keeps the output vertices on feature curves on them and the corners fixed.
PlanarizeOptions with_features(const PlanarizeOptions& opt, const FeatureCurves& features, const TriMesh& m,
                               const TriTopology& t, const HexMesh& hex) {
  PlanarizeOptions out = opt;
  if (features.empty()) return out;
  out.feature_segments = features.edge_list(m, t);
  for (int v = 0; v < int(hex.vertex_info.size()); ++v) {
    if (hex.vertex_info[v].feature) out.feature_vertices.push_back(v);
    if (hex.vertex_info[v].feature_corner) out.fixed_vertices.push_back(v);
  }
  return out;
}

ComponentOutput remesh_dupin(const TriMesh& m, const TriTopology& t, const PipelineOptions& opt,
                             const ParamOptions& param_opt, const PlanarizeOptions& planarize_opt,
                             const FeatureOptions& feature_opt, StageTimer& stage, std::vector<std::string>& warnings,
                             const CancelToken* cancel) {
  const FeatureOptions features_opt = feature_options(feature_opt, m, param_opt);
  auto features = stage("features", [&] { return detect_feature_curves(m, t, features_opt); });
  if (features.too_dense) {
    std::ostringstream w;
    w << "features: the creases sharper than feature_angle (" << opt.features.angle_deg
      << " degrees) lie closer together than the cells (they would cut " << std::lround(100 * features.cut_fraction)
      << " % of them), so the surface was remeshed as a smooth one; raise feature_angle, lower hex_size, "
         "or set detect_features=false to silence this";
    warnings.push_back(w.str());
  }
  auto curvature = stage("curvature", [&] {
    return compute_curvature(m, t, opt.curvature, cancel, features.empty() ? nullptr : &features.is_feature_edge);
  });
  auto metric = stage("metric", [&] {
    return compute_metric(m, t, curvature, opt.metric, features.empty() ? nullptr : &features.is_feature_edge);
  });
  auto shape = stage("curvature_shape", [&] { return compute_curvature_shape(m, t, metric); });
  const ProgressCallback& progress = stage.progress();
  const FieldOptions field_opt = field_options(opt, t);
  const std::vector<uint8_t> rows_across = field_opt.align_boundary ? boundary_rows_across(m, t) : std::vector<uint8_t>{};
  auto field = stage("field", [&] {
    FieldConstraints constraints =
        edge_constraints(m, t, features.is_feature_edge, features.is_corner, field_opt, rows_across);
    add_guide_constraints(m, metric, field_opt, features_opt.cell_size, constraints);
    return compute_rosy_field(m, t, metric, shape, curvature.face_class, field_opt, cancel, progress, &constraints);
  });
  const std::vector<uint8_t> line_edges = lattice_line_edges(t, features, field_opt, rows_across);
  auto param = stage("param", [&] {
    return compute_seamless_param(m, t, metric, shape, field, param_opt, cancel, progress, &line_edges);
  });
  if (param.report.flipped_triangles > 0)
    warnings.push_back("param: " + std::to_string(param.report.flipped_triangles) +
                       " triangles have a flipped parametrization");
  ExtractOptions extract_opt = opt.extract;
  extract_opt.feature_tips = field_opt.align_features;
  extract_opt.boundary_tips = field_opt.align_boundary;
  auto hex = stage("extract", [&] { return extract_hex_mesh(m, t, curvature, param, extract_opt, cancel, progress, &features); });

  ComponentOutput out;
  out.size_floor = param.report.size_floor;
  out.size_limited = param.report.size_limited_faces;
  out.singularities = int(param.singularities.size());
  out.features = {features.num_feature_edges, int(features.chains.size()), features.num_corners, features.num_dropped,
                  features.too_dense};
  out.features.curves = chain_points(m, features.chains);
  PolyMesh shaped;
  if (opt.stop_after == StopAfter::Extract) {
    shaped = std::move(hex.mesh);  // only its face_info is read below
  } else {
    auto reshaped = stage("reshape", [&] { return reshape_hexes(m, hex, curvature, metric, opt.reshape, cancel); });
    shaped = std::move(reshaped.mesh);
  }
  if (opt.stop_after == StopAfter::Done) {
    const PlanarizeOptions popt = with_features(planarize_opt, features, m, t, hex);
    auto planar = stage("planarize", [&] { return planarize(shaped, m, popt, cancel, progress); });
    warnings.insert(warnings.end(), planar.report.warnings.begin(), planar.report.warnings.end());
    if (planarize_opt.solver == PlanarizeSolver::LocalGlobal && !planar.report.reached_target) {
      std::ostringstream w;
      w << "planarize: target " << opt.planarize.target_planarity << " % not reached (max "
        << planar.report.max_planarity_after << " % after " << planar.report.iterations << " iterations)";
      warnings.push_back(w.str());
    }
    out.planarity_before = std::move(planar.planarity_before);
    out.mesh = std::move(planar.mesh);
    out.planarize = std::move(planar.report);
  } else {
    out.mesh = std::move(shaped);
  }
  for (int f = 0; f < out.mesh.num_faces(); ++f) out.face_class.push_back(hex.face_info[f].curvature);
  out.curvature = std::move(curvature);
  return out;
}

// Faces of one component, re-indexed; `map` gets each vertex's index in it (-1: not in it).
TriMesh component_mesh(const TriMesh& m, const std::vector<int>& comp, int c, std::vector<int>& map) {
  TriMesh out;
  map.assign(m.num_vertices(), -1);
  for (int f = 0; f < m.num_faces(); ++f) {
    if (comp[f] != c) continue;
    std::array<int, 3> nf;
    for (int i = 0; i < 3; ++i) {
      int v = m.F[f][i];
      if (map[v] < 0) {
        map[v] = out.num_vertices();
        out.V.push_back(m.V[v]);
      }
      nf[i] = map[v];
    }
    out.F.push_back(nf);
  }
  return out;
}

// Calls f(c, mesh, topology, vertex map) for every connected component c of the validated input
// (the map: component_mesh's; empty for a single component, which is the input itself, not a copy).
template <class F>
void for_each_component(const ValidatedMesh& in, int count, F&& f) {
  if (count == 1) return f(0, in.mesh, in.topology, std::vector<int>{});
  std::vector<int> map;
  for (int c = 0; c < count; ++c) {
    const TriMesh part = component_mesh(in.mesh, in.component, c, map);
    const TriTopology topo = build_topology(part);
    f(c, part, topo, map);
  }
}

// The user's feature edges and polylines as vertex pairs of the validated input (working units);
// counts and the polylines' chains (model units) go to r.features.
std::vector<std::array<int, 2>> given_feature_edges(const ValidatedMesh& in, const Normalization& norm,
                                                    const PipelineOptions& opt, PipelineResult& r) {
  auto edges = map_input_edges(in.mesh, in.topology, in.source_vertex, in.welded_onto, opt.features.edges);
  std::vector<std::vector<Vec3>> unit = opt.feature_polylines;
  for (auto& line : unit)
    for (auto& p : line) p = norm.to_unit(p);
  const MappedPolylines lines = map_feature_polylines(in.mesh, in.topology, unit);
  edges.insert(edges.end(), lines.edges.begin(), lines.edges.end());
  std::set<std::array<int, 2>> distinct;
  for (auto [a, b] : edges) distinct.insert({std::min(a, b), std::max(a, b)});
  r.features.given_edges = int(distinct.size());
  r.features.given_polylines = int(lines.chains.size());
  for (const auto& chain : lines.chains) {
    r.features.given_chains.emplace_back();
    for (int v : chain) r.features.given_chains.back().push_back(norm.to_model(in.mesh.V[v]));
  }
  return {distinct.begin(), distinct.end()};
}

// The given edges within one component, in its vertex indices (`map` empty: the input itself).
std::vector<std::array<int, 2>> component_edges(const std::vector<std::array<int, 2>>& edges, const std::vector<int>& map) {
  if (map.empty()) return edges;
  std::vector<std::array<int, 2>> out;
  for (auto [a, b] : edges)
    if (map[a] >= 0 && map[b] >= 0) out.push_back({map[a], map[b]});
  return out;
}

// Maps the validated input to working units (bbox diagonal 1) in place: nothing after the
// validation reads the model-unit triangles.
Normalization normalize(TriMesh& m) {
  const Normalization norm = compute_normalization(m.V);
  for (auto& p : m.V) p = norm.to_unit(p);
  return norm;
}

// A hex size that is a large fraction of the model leaves a handful of faces, most of them
// clipped boundary cells: the result says so, with a size that fits (the clients' CLIs refuse
// such a size unless forced, by the same fraction).
constexpr double kLargeHexSizeFraction = 0.2;
void warn_large_hex_size(double hex_size, const Normalization& norm, std::vector<std::string>& warnings) {
  if (!(hex_size > kLargeHexSizeFraction * norm.scale)) return;
  std::ostringstream w;
  w << "hex_size " << hex_size << " is " << std::lround(100 * hex_size / norm.scale)
    << " % of the model's bounding-box diagonal (" << norm.scale
    << "): expect only a few faces, most of them boundary cells; try " << norm.scale / 20 << " or smaller";
  warnings.push_back(w.str());
}

// The global hex size in model units: hex_size, or the median of a size field (which is absolute,
// so it sets the size where hex_size does not).
double global_hex_size(const PipelineOptions& opt) {
  const auto& field = opt.guidance.size_field;
  if (opt.hex_size > 0 || field.empty()) return opt.hex_size;
  std::vector<double> sorted = field;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  return sorted[sorted.size() / 2];
}

// Stage "guidance": the size factor of each validated triangle (model units, before the
// normalisation); all ones when only size limits are set, empty without guidance.
std::vector<double> size_guidance(const ValidatedMesh& in, const PipelineOptions& opt, StageTimer& stage,
                                  PipelineResult& r) {
  const GuidanceOptions& g = opt.guidance;
  if (opt.method != Method::Dupin) return {};
  if (!g.has_field())
    return g.max_panel_diameter > 0 || g.min_panel_diameter > 0 ? std::vector<double>(in.mesh.num_faces(), 1.0)
                                                                 : std::vector<double>{};
  return stage("guidance", [&] {
    const GuidanceResult m = compute_size_multiplier(in.mesh, in.source_vertex, global_hex_size(opt), g);
    r.guidance.min_multiplier = m.min;
    r.guidance.max_multiplier = m.max;
    r.guidance.clamped_vertices = m.clamped;
    return face_multipliers(in.mesh, m.multiplier);
  });
}

// Component c's share of the per-face size factors (component_mesh keeps the face order).
std::vector<double> component_face_size(const std::vector<double>& size, const ValidatedMesh& in, int c,
                                        int num_components) {
  if (size.empty() || num_components == 1) return size;
  std::vector<double> out;
  for (size_t f = 0; f < size.size(); ++f)
    if (in.component[f] == c) out.push_back(size[f]);
  return out;
}

// One component's stage options in working units: the hex size and tolerance rescaled, its share
// of the face target (by triangle count) and of the output faces left.
struct ComponentOptions {
  ParamOptions param;
  PlanarizeOptions planarize;
  FeatureOptions features;  //!< edges: the given ones within the component (component_edges)
};
ComponentOptions component_options(const PipelineOptions& opt, const Normalization& norm, int component_faces,
                                   int input_faces, int output_faces_so_far) {
  ComponentOptions co{opt.param, opt.planarize, opt.features};
  co.param.hex_size = global_hex_size(opt) / norm.scale;
  co.param.max_hex_size = kPlannedDiameterMargin * opt.guidance.max_panel_diameter / norm.scale;
  co.param.min_hex_size = opt.guidance.min_panel_diameter / norm.scale;
  co.param.max_cells = std::max<long long>(1, opt.max_output_faces - output_faces_so_far);
  co.param.model_scale = norm.scale;
  const int auto_target = std::max(1, int(std::lround(0.4 * input_faces)));
  const int total_target = opt.target_faces > 0 ? opt.target_faces : auto_target;
  co.param.target_faces = std::max(1, int(std::lround(double(total_target) * component_faces / input_faces)));
  co.planarize.tolerance = opt.planarize.tolerance / norm.scale;  // model units → working units
  if (opt.variant != 0) {  // a layout alternative moves the lattice
    const VariantChoices variant = variant_choices(opt.variant);
    co.param.lattice_offset_a = variant.lattice_offset_a;
    co.param.lattice_offset_b = variant.lattice_offset_b;
    co.param.rounding_flip = variant.rounding_flip;
  }
  return co;
}

// Appends a component's output: its mesh to `merged`, its per-face data and counts to `r`.
void append_component(const ComponentOutput& out, PolyMesh& merged, PipelineResult& r) {
  const int offset = merged.num_vertices();
  merged.V.insert(merged.V.end(), out.mesh.V.begin(), out.mesh.V.end());
  for (auto f : out.mesh.F) {
    for (int& v : f) v += offset;
    merged.F.push_back(std::move(f));
  }
  r.planarity_before.insert(r.planarity_before.end(), out.planarity_before.begin(), out.planarity_before.end());
  r.face_class.insert(r.face_class.end(), out.face_class.begin(), out.face_class.end());
  r.num_singularities += out.singularities;
  r.features.edges += out.features.edges;
  r.features.chains += out.features.chains;
  r.features.corners += out.features.corners;
  r.features.dropped += out.features.dropped;
  r.features.too_dense = r.features.too_dense || out.features.too_dense;
  r.features.curves.insert(r.features.curves.end(), out.features.curves.begin(), out.features.curves.end());
  r.flatness.projection_iterations += out.planarize.projection_iterations;
  r.flatness.soft_iterations += out.planarize.iterations;
  r.flatness.cpu_seconds += out.planarize.cpu_seconds;
  r.flatness.exact_vertices += out.planarize.exact_vertices;
  r.flatness.exact_ill_conditioned += out.planarize.exact_ill_conditioned;
  r.flatness.exact_over_determined += out.planarize.exact_over_determined;
  r.guidance.floor = std::max(r.guidance.floor, out.size_floor);
  r.guidance.limited_faces += out.size_limited;
}

// Copies component c's curvature analysis to the input's triangles, curvatures in model units.
void copy_analysis(const CurvatureResult& curvature, const ValidatedMesh& in, int c, int num_components,
                   double scale, PipelineResult::Analysis& a) {
  if (curvature.face_class.empty()) return;  // method tpi
  const int nf = in.mesh.num_faces();
  if (a.face_class.empty()) {
    a.face_class.assign(nf, CurvatureClass::Planar);
    a.highly_curved.assign(nf, 0);
    a.k_min.assign(nf, 0.0);
    a.k_max.assign(nf, 0.0);
    a.d_min.assign(nf, Vec3::Zero());
    a.d_max.assign(nf, Vec3::Zero());
  }
  // component_mesh keeps the input's face order within a component
  for (int f = 0, k = 0; f < nf; ++f) {
    if (num_components > 1 && in.component[f] != c) continue;
    a.face_class[f] = curvature.face_class[k];
    a.highly_curved[f] = curvature.highly_curved[k];
    a.k_min[f] = curvature.k_min[k] / scale;
    a.k_max[f] = curvature.k_max[k] / scale;
    a.d_min[f] = curvature.d_min[k];
    a.d_max[f] = curvature.d_max[k];
    ++k;
  }
}

// The guide curves and their band in working units (the stages never see model units).
PipelineOptions with_working_guides(const PipelineOptions& opt, const Normalization& norm) {
  PipelineOptions out = opt;
  for (auto& line : out.field.guide_curves)
    for (auto& p : line) p = norm.to_unit(p);
  out.field.guide_radius = opt.field.guide_radius / norm.scale;
  return out;
}

// Stages 1–8 on every connected component of the input (working units), merged into one mesh.
// With several components, one that fails is skipped with a warning.
PolyMesh remesh_components(const ValidatedMesh& in, const Normalization& norm, const PipelineOptions& opt,
                           const std::vector<double>& face_size, StageTimer& stage, PipelineResult& r,
                           const CancelToken* cancel) {
  int num_components = 0;
  face_components(in.mesh, in.topology, &num_components);
  const auto given = given_feature_edges(in, norm, opt, r);
  PolyMesh merged;
  for_each_component(in, num_components, [&](int c, const TriMesh& part, const TriTopology& topo, const std::vector<int>& map) {
    ComponentOptions co = component_options(opt, norm, part.num_faces(), in.mesh.num_faces(), merged.num_faces());
    co.param.face_size = component_face_size(face_size, in, c, num_components);
    co.features.edges = component_edges(given, map);
    ComponentOutput out;
    try {
      out = opt.method == Method::Tpi
                ? remesh_tpi(part, topo, opt, stage, r.warnings)
                : remesh_dupin(part, topo, opt, co.param, co.planarize, co.features, stage, r.warnings, cancel);
    } catch (const Cancelled&) {
      throw;
    } catch (const Error& e) {
      if (num_components == 1) throw;
      r.warnings.push_back("component " + std::to_string(c) + " (" + std::to_string(part.num_faces()) +
                           " triangles) skipped: " + e.what());
      return;
    }
    for (auto& curve : out.features.curves)  // the component ran in working units
      for (auto& p : curve) p = norm.to_model(p);
    append_component(out, merged, r);
    copy_analysis(out.curvature, in, c, num_components, norm.scale, r.analysis);
  });
  if (merged.num_faces() == 0)
    throw TopologyError("pipeline: no output faces (input too small for the requested hex size?)");
  return merged;
}

// A face's flatness tolerance in model units: the absolute one, else the relative one times the
// face's diameter (model units).
double face_tolerance(const PlanarizeOptions& opt, double diameter) {
  return opt.tolerance > 0 ? opt.tolerance : opt.tolerance_relative * diameter;
}

// Per-face plane distances in model units and the summary against the flatness tolerance.
void measure_flatness(PipelineResult& r, const PlanarizeOptions& opt, double scale) {
  auto& fl = r.flatness;
  fl.tolerance = opt.tolerance;
  fl.tolerance_relative = opt.tolerance_relative;
  const auto& fp = r.statistics.face_planarity;
  const size_t n = fp.size();
  r.plane_distance.resize(n);
  r.plane_distance_relative.resize(n);
  r.within_tolerance.resize(n);
  for (size_t f = 0; f < n; ++f) {
    const double d = fp[f].plane_distance_abs * scale, diameter = fp[f].diameter * scale;
    r.plane_distance[f] = d;
    r.plane_distance_relative[f] = fp[f].plane_distance_relative;
    r.within_tolerance[f] = d <= face_tolerance(opt, diameter);
    fl.max = std::max(fl.max, d);
    fl.mean += d / double(n);
    fl.max_relative = std::max(fl.max_relative, fp[f].plane_distance_relative);
    fl.mean_relative += fp[f].plane_distance_relative / double(n);
    fl.faces_above += !r.within_tolerance[f];
  }
  fl.fraction_within = n ? 1.0 - double(fl.faces_above) / double(n) : 1.0;
}

// The output faces above the flatness tolerance, worst first by their ratio to the tolerance:
// index (of the returned mesh), plane distance and tolerance, both in model units. The worst
// kListedFaces only: on a large mesh left to the soft solver that is every face, and one warning
// of megabytes (the per-face within_tolerance flags name them all).
void warn_faces_above_tolerance(PipelineResult& r, const PlanarizeOptions& opt, double scale) {
  constexpr size_t kListedFaces = 1000;
  if (r.flatness.faces_above == 0) return;
  const auto& fp = r.statistics.face_planarity;
  struct Above {
    int face;
    double distance, tolerance;
  };
  std::vector<Above> above;
  for (size_t f = 0; f < r.within_tolerance.size(); ++f)
    if (!r.within_tolerance[f]) above.push_back({int(f), r.plane_distance[f], face_tolerance(opt, fp[f].diameter * scale)});
  std::stable_sort(above.begin(), above.end(), [](const Above& a, const Above& b) {
    return a.distance * b.tolerance > b.distance * a.tolerance;
  });
  std::ostringstream w;
  w << "planarize: " << above.size() << " face(s) above the flatness tolerance (";
  if (opt.tolerance > 0)
    w << opt.tolerance << " model units";
  else
    w << opt.tolerance_relative << " x each face's diameter";
  w << "); face: plane distance (model units, x tolerance), worst first:";
  w.precision(3);
  const size_t listed = std::min(above.size(), kListedFaces);
  for (size_t i = 0; i < listed; ++i)
    w << (i ? "," : "") << " " << above[i].face << ": " << above[i].distance << " ("
      << above[i].distance / std::max(above[i].tolerance, 1e-300) << ")";
  if (listed < above.size())
    w << "; and " << above.size() - listed << " more (each face's within_tolerance says which)";
  r.warnings.push_back(w.str());
}

// Boundary cells are one shape within the flatness tolerance (working units); with no interior
// hexagon a full cell is the lattice's nominal one, from hex_size or the face target (a hexagon of
// diameter D has area 3√3/8 · D²).
MeasureOptions measure_options(const PipelineOptions& opt, const TriMesh& unit, const Normalization& norm) {
  MeasureOptions mo;
  mo.distance = opt.compute_distance;
  mo.boundary_cells.tolerance = opt.planarize.tolerance / norm.scale;
  mo.boundary_cells.tolerance_relative = opt.planarize.tolerance_relative;
  double area = 0;
  for (int f = 0; f < unit.num_faces(); ++f) area += face_area(unit, f);
  const double hex = opt.hex_size / norm.scale;
  const int target = opt.target_faces > 0 ? opt.target_faces : std::max(1, int(std::lround(0.4 * unit.num_faces())));
  mo.boundary_cells.nominal_cell_area = hex > 0 ? 0.6495 * hex * hex : area / target;
  return mo;
}

// The per-face results read off the statistics, in model units.
void per_face_measures(PipelineResult& r, const PlanarizeOptions& opt, double scale) {
  r.face_type = r.statistics.face_type;
  r.statistics.boundary_cells.full_cell_area *= scale * scale;
  r.statistics.boundary_cells.shape_tolerance *= scale;
  for (auto& fp : r.statistics.face_planarity) r.planarity.push_back(fp.mean_percent);
  r.surface_distance = r.statistics.distance.face_max;
  measure_flatness(r, opt, scale);
  if (r.planarity_before.size() != r.planarity.size()) r.planarity_before = r.planarity;
}

// Panel diameters in model units against the size limits, with a warning naming the faces outside
// and the guidance's own (the output cap raised the factors).
void report_panel_sizes(PipelineResult& r, const GuidanceOptions& g, double scale) {
  std::vector<double> d;
  for (const auto& fp : r.statistics.face_planarity) d.push_back(fp.diameter * scale);
  r.panel_sizes = measure_panel_sizes(d, g.min_panel_diameter, g.max_panel_diameter);
  const PanelSizes& p = r.panel_sizes;
  if (p.worst_face >= 0) {
    std::ostringstream w;
    w << "panel size:";
    if (p.num_above > 0) w << " " << p.num_above << " faces above max_panel_diameter " << g.max_panel_diameter;
    if (p.num_above > 0 && p.num_below > 0) w << " and";
    if (p.num_below > 0) w << " " << p.num_below << " faces below min_panel_diameter " << g.min_panel_diameter;
    w << " (worst: face " << p.worst_face << ", diameter " << p.worst_diameter << "); see statistics.panel_size";
    r.warnings.push_back(w.str());
  }
  if (r.guidance.floor > 0) {
    std::ostringstream w;
    w << "guidance: size factors raised to at least " << r.guidance.floor
      << " so the output stays under max_output_faces";
    r.warnings.push_back(w.str());
  }
}

void to_model_units(PolyMesh& m, const Normalization& norm) {
  for (auto& p : m.V) p = norm.to_model(p);
}

}  // namespace

VariantChoices variant_choices(int variant) {
  if (variant == 0) return {};
  // R2: the inverses of the plastic number g (g³ = g + 1) and of g²; a third, independent turn
  // from the golden ratio.
  constexpr double kG = 1.32471795724474602596, kPhi = 1.61803398874989484820;
  auto frac = [](double x) { return x - std::floor(x); };
  const double n = variant;
  return {frac(n / kG), frac(n / (kG * kG)), 60 * frac(n / kPhi), (variant - 1) % kRoundingChoices};
}

void validate_options(const PipelineOptions& o) {
  auto request = [](std::string_view stage) { return OptionScope{stage, true}; };
  check_ranges(o, request("pipeline"));
  check_options(o.validate, request("validate"));
  check_options(o.guidance, request("guidance"));
  check_options(o.features, request("features"));
  check_options(o.curvature, request("curvature"));
  check_options(o.metric, request("metric"));
  check_options(o.field, request("field"));
  check_options(o.param, request("param"));
  check_options(o.extract, request("extract"));
  check_options(o.reshape, request("reshape"));
  check_options(o.planarize, request("planarize"));
  check_options(o.tpi, request("tpi"));
  check_options(o.fabricate, request("fabricate"));
}

PipelineResult run_pipeline(const PolyMesh& raw, const PipelineOptions& opt,
                            const ProgressCallback& progress, const CancelToken* cancel) {
  validate_options(opt);
  const ParallelScope threads(opt.threads);
  PipelineResult result;
  StageTimer stage(result.times, progress, cancel);

  // Stage 0, then stages 1-8 per component (remesh_dupin / remesh_tpi), then stage 9.
  check_vertex_count(opt.guidance, raw.num_vertices(), {"guidance", true});
  ValidatedMesh input = stage("validate", [&] { return validate_mesh(raw, opt.validate, cancel); });
  result.validation = input.report;
  const std::vector<double> face_size = size_guidance(input, opt, stage, result);
  const Normalization norm = normalize(input.mesh);
  warn_large_hex_size(global_hex_size(opt), norm, result.warnings);
  PolyMesh merged = remesh_components(input, norm, with_working_guides(opt, norm), face_size, stage, result, cancel);
  result.statistics = stage("measure", [&] {
    return measure_all(input.mesh, merged, measure_options(opt, input.mesh, norm), cancel, progress);
  });
  per_face_measures(result, opt.planarize, norm.scale);
  if (opt.method == Method::Dupin && opt.stop_after == StopAfter::Done) warn_faces_above_tolerance(result, opt.planarize, norm.scale);
  report_panel_sizes(result, opt.guidance, norm.scale);

  to_model_units(merged, norm);
  if (opt.fabrication) {
    result.fabrication = stage("fabricate", [&] { return fabricate(merged, opt.fabricate, cancel); });
    result.warnings.insert(result.warnings.end(), result.fabrication.warnings.begin(), result.fabrication.warnings.end());
  }
  result.mesh = std::move(merged);
  return result;
}

}  // namespace dupin
