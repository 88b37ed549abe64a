// The pipeline driver (paper Fig. 7): reads top to bottom, one line per stage, each timed.
#include "pipeline.h"

#include <chrono>
#include <cmath>
#include <sstream>

#include "core/errors.h"

namespace dupin {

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

 private:
  std::vector<StageTime>& times_;
  const ProgressCallback& progress_;
  const CancelToken* cancel_;
};

// One connected component's output, in normalised units.
struct ComponentOutput {
  PolyMesh mesh;
  std::vector<double> planarity_before;
  std::vector<FaceType> face_type;
  std::vector<CurvatureClass> face_class;
  int singularities = 0;
  CurvatureResult curvature;  //!< of the component's triangles (dupin only)
  PlanarizeReport planarize;  //!< empty unless the planarize stage ran
};

FaceType type_from_degree(int degree, bool boundary, HexShape shape) {
  if (boundary) return FaceType::BoundaryCell;
  if (degree == 5) return FaceType::Pentagon;
  if (degree == 7) return FaceType::Heptagon;
  if (degree != 6) return FaceType::OtherPolygon;
  switch (shape) {
    case HexShape::Rectangular: return FaceType::HexRectangular;
    case HexShape::Concave: return FaceType::HexConcave;
    default: return FaceType::HexConvex;
  }
}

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
  for (int f = 0; f < out.mesh.num_faces(); ++f) {
    out.face_type.push_back(type_from_degree(int(out.mesh.F[f].size()), false, classify_hex_shape(out.mesh, f)));
    out.face_class.push_back(CurvatureClass::Planar);
  }
  return out;
}

ComponentOutput remesh_dupin(const TriMesh& m, const TriTopology& t, const PipelineOptions& opt,
                             const ParamOptions& param_opt, const PlanarizeOptions& planarize_opt, StageTimer& stage,
                             std::vector<std::string>& warnings, const CancelToken* cancel) {
  auto curvature = stage("curvature", [&] { return compute_curvature(m, t, opt.curvature, cancel); });
  auto metric = stage("metric", [&] { return compute_metric(m, t, curvature, opt.metric); });
  auto shape = stage("curvature_shape", [&] { return compute_curvature_shape(m, t, metric); });
  auto field = stage("field", [&] { return compute_rosy_field(m, t, metric, shape, curvature.face_class, opt.field, cancel); });
  auto param = stage("param", [&] { return compute_seamless_param(m, t, metric, shape, field, param_opt, cancel); });
  if (param.report.flipped_triangles > 0)
    warnings.push_back("param: " + std::to_string(param.report.flipped_triangles) +
                       " triangles have a flipped parametrization");
  auto hex = stage("extract", [&] { return extract_hex_mesh(m, t, curvature, param, opt.extract, cancel); });

  ComponentOutput out;
  out.singularities = int(param.singularities.size());
  out.curvature = curvature;
  PolyMesh shaped;
  std::vector<HexShape> shapes;
  if (opt.stop_after == StopAfter::Extract) {
    shaped = hex.mesh;
  } else {
    auto reshaped = stage("reshape", [&] { return reshape_hexes(m, hex, curvature, metric, opt.reshape, cancel); });
    shaped = std::move(reshaped.mesh);
  }
  if (opt.stop_after == StopAfter::Done) {
    auto planar = stage("planarize", [&] { return planarize(shaped, m, planarize_opt, cancel); });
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
  for (int f = 0; f < out.mesh.num_faces(); ++f) {
    const auto& info = hex.face_info[f];
    out.face_type.push_back(type_from_degree(int(out.mesh.F[f].size()), info.boundary,
                                             classify_hex_shape(out.mesh, f)));
    out.face_class.push_back(info.curvature);
  }
  return out;
}

// Faces of one component, re-indexed.
TriMesh component_mesh(const TriMesh& m, const std::vector<int>& comp, int c) {
  TriMesh out;
  std::vector<int> map(m.num_vertices(), -1);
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
    const double tol = opt.tolerance > 0 ? opt.tolerance : opt.tolerance_relative * diameter;
    r.within_tolerance[f] = d <= tol;
    fl.max = std::max(fl.max, d);
    fl.mean += d / double(n);
    fl.max_relative = std::max(fl.max_relative, fp[f].plane_distance_relative);
    fl.mean_relative += fp[f].plane_distance_relative / double(n);
    fl.faces_above += !r.within_tolerance[f];
  }
  fl.fraction_within = n ? 1.0 - double(fl.faces_above) / double(n) : 1.0;
}

}  // namespace

void validate_options(const PipelineOptions& o) {
  auto request = [](std::string_view stage) { return OptionScope{stage, true}; };
  check_ranges(o, request("pipeline"));
  check_options(o.validate, request("validate"));
  check_options(o.curvature, request("curvature"));
  check_options(o.metric, request("metric"));
  check_options(o.field, request("field"));
  check_options(o.param, request("param"));
  check_options(o.extract, request("extract"));
  check_options(o.reshape, request("reshape"));
  check_options(o.planarize, request("planarize"));
  check_options(o.tpi, request("tpi"));
}

PipelineResult run_pipeline(const PolyMesh& raw, const PipelineOptions& opt,
                            const ProgressCallback& progress, const CancelToken* cancel) {
  validate_options(opt);
  PipelineResult result;
  StageTimer stage(result.times, progress, cancel);

  auto input = stage("validate", [&] { return validate_mesh(raw, opt.validate, cancel); });
  result.validation = input.report;
  const Normalization norm = compute_normalization(input.mesh.V);
  TriMesh unit = input.mesh;
  for (auto& p : unit.V) p = norm.to_unit(p);

  int num_components = 0;
  face_components(unit, input.topology, &num_components);
  PolyMesh merged;
  for (int c = 0; c < num_components; ++c) {
    TriMesh part = num_components == 1 ? unit : component_mesh(unit, input.component, c);
    TriTopology topo = num_components == 1 ? input.topology : build_topology(part);
    ParamOptions param_opt = opt.param;
    param_opt.hex_size = opt.hex_size / norm.scale;
    param_opt.max_cells = std::max<long long>(1, opt.max_output_faces - merged.num_faces());
    param_opt.model_scale = norm.scale;
    const int auto_target = std::max(1, int(std::lround(0.4 * unit.num_faces())));
    const int total_target = opt.target_faces > 0 ? opt.target_faces : auto_target;
    param_opt.target_faces = std::max(1, int(std::lround(double(total_target) * part.num_faces() / unit.num_faces())));
    PlanarizeOptions planarize_opt = opt.planarize;
    planarize_opt.tolerance = opt.planarize.tolerance / norm.scale;  // model units → working units

    ComponentOutput out;
    try {
      out = opt.method == Method::Tpi
                ? remesh_tpi(part, topo, opt, stage, result.warnings)
                : remesh_dupin(part, topo, opt, param_opt, planarize_opt, stage, result.warnings, cancel);
    } catch (const Cancelled&) {
      throw;
    } catch (const Error& e) {
      if (num_components == 1) throw;
      result.warnings.push_back("component " + std::to_string(c) + " (" + std::to_string(part.num_faces()) +
                                " triangles) skipped: " + e.what());
      continue;
    }
    const int offset = merged.num_vertices();
    merged.V.insert(merged.V.end(), out.mesh.V.begin(), out.mesh.V.end());
    for (auto f : out.mesh.F) {
      for (int& v : f) v += offset;
      merged.F.push_back(std::move(f));
    }
    result.planarity_before.insert(result.planarity_before.end(), out.planarity_before.begin(), out.planarity_before.end());
    result.face_type.insert(result.face_type.end(), out.face_type.begin(), out.face_type.end());
    result.face_class.insert(result.face_class.end(), out.face_class.begin(), out.face_class.end());
    result.num_singularities += out.singularities;
    result.flatness.projection_iterations += out.planarize.projection_iterations;
    result.flatness.soft_iterations += out.planarize.iterations;
    result.flatness.exact_vertices += out.planarize.exact_vertices;
    result.flatness.exact_ill_conditioned += out.planarize.exact_ill_conditioned;
    result.flatness.exact_over_determined += out.planarize.exact_over_determined;
    if (!out.curvature.face_class.empty()) {
      auto& a = result.analysis;
      const int nf = unit.num_faces();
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
        if (num_components > 1 && input.component[f] != c) continue;
        a.face_class[f] = out.curvature.face_class[k];
        a.highly_curved[f] = out.curvature.highly_curved[k];
        a.k_min[f] = out.curvature.k_min[k] / norm.scale;
        a.k_max[f] = out.curvature.k_max[k] / norm.scale;
        a.d_min[f] = out.curvature.d_min[k];
        a.d_max[f] = out.curvature.d_max[k];
        ++k;
      }
    }
  }
  if (merged.num_faces() == 0)
    throw TopologyError("pipeline: no output faces (input too small for the requested hex size?)");

  result.statistics = stage("measure", [&] {
    MeshStatistics s;
    if (opt.compute_distance) {
      s = measure_all(unit, merged, cancel);
    } else {
      s.structure = measure_structure(merged);
      s.face_planarity = measure_planarity(merged);
      int planar = 0;
      for (auto& fp : s.face_planarity) {
        s.planarity_mean += fp.mean_percent / s.face_planarity.size();
        s.planarity_max = std::max(s.planarity_max, fp.mean_percent);
        s.plane_distance_max = std::max(s.plane_distance_max, fp.plane_distance);
        planar += fp.mean_percent <= 1.0;
      }
      s.fraction_planar = s.face_planarity.empty() ? 0.0 : double(planar) / s.face_planarity.size();
    }
    return s;
  });
  for (auto& fp : result.statistics.face_planarity) result.planarity.push_back(fp.mean_percent);
  result.surface_distance = result.statistics.distance.face_max;
  measure_flatness(result, opt.planarize, norm.scale);
  if (result.planarity_before.size() != result.planarity.size()) result.planarity_before = result.planarity;

  result.mesh = std::move(merged);
  for (auto& p : result.mesh.V) p = norm.to_model(p);
  return result;
}

}  // namespace dupin
