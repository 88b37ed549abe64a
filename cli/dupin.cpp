// dupin command line: generate test shapes, remesh, measure, and inspect intermediate stages.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "api.h"
#include "core/errors.h"
#include "features/given_curves.h"
#include "generate/generators.h"
#include "io/mesh_io.h"
#include "io/sheets.h"
#include "pipeline.h"

using namespace dupin;

namespace {

constexpr int kOk = 0, kUsage = 2, kInvalidInput = 3, kFailure = 4;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The mesh formats read and written, by extension.
constexpr const char* kFormats = ".obj .off .ply .stl .drc .json";

// Positional arguments and --key value pairs ("--flag" alone means "true").
struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> flags;
  bool has(const std::string& k) const { return flags.count(k) > 0; }
  std::string get(const std::string& k, const std::string& def = "") const {
    auto it = flags.find(k);
    return it == flags.end() ? def : it->second;
  }
};

Args parse_args(int argc, char** argv, int first) {
  Args a;
  for (int i = first; i < argc; ++i) {
    std::string s = argv[i];
    if (s == "-o") s = "--output";
    if (s.rfind("--", 0) == 0 && s.size() > 2) {
      std::string key = s.substr(2);
      for (auto& c : key)
        if (c == '-') c = '_';
      auto eq = key.find('=');
      std::string value = "true";
      if (eq != std::string::npos) {
        value = key.substr(eq + 1);
        key = key.substr(0, eq);
      } else if (i + 1 < argc && std::strncmp(argv[i + 1], "--", 2) != 0 && std::strcmp(argv[i + 1], "-o") != 0) {
        value = argv[++i];
      }
      // --attractor may be repeated: its values are kept in order, ';'-separated
      if (key == "attractor" && a.has(key)) value = a.flags[key] + ";" + value;
      a.flags[key] = value;
    } else {
      a.positional.push_back(s);
    }
  }
  return a;
}

void print_usage(std::FILE* out) {
  std::fprintf(out,
               "dupin %s: planar hex-dominant remeshing (Dupin meshing)\n\n"
               "usage:\n"
               "  dupin remesh IN -o OUT [--report report.json] [--method dupin|tpi] [options]\n"
               "               [--panels panels.json] [--cut-sheets sheets.svg|sheets.dxf]  (fabrication stage)\n"
               "               [--attractor x,y,z,radius,factor]...  (smaller cells near a point, linear falloff; repeatable)\n"
               "               [--threads N]  (threads of the run: 0 = every core, the default; 1 = serial; same output)\n"
               "  dupin generate SHAPE [--resolution N] [--radius R] [--major-radius R] [--height H] [--scale S] [--angle DEG] -o OUT\n"
               "  dupin measure INPUT_TRI OUTPUT_POLY [--json]\n"
               "  dupin analyze IN -o OUT.ply [--directions DIRS.obj] [--features-out FEATURES.obj]\n"
               "  dupin param IN -o OUT.obj\n"
               "  dupin info            (every option as JSON)\n\n"
               "formats: %s (by extension)\n"
               "exit codes: 0 ok, 2 bad usage (an unknown command, option or file extension; an option's value\n"
               "            out of its range), 3 invalid input (the mesh), 4 pipeline failure\n\n"
               "remesh options (default, range):\n",
               DUPIN_VERSION, kFormats);
  for (const auto& s : api::option_specs()) {
    std::string name = s.name;
    for (auto& c : name)
      if (c == '_') c = '-';
    std::string range;
    if (s.type == "number" || s.type == "integer") {
      // Integer options' bounds as integers ([1, 100000000], not [1.0, 1e+08]).
      auto bound = [&](double x) {
        return s.type == "integer" && std::isfinite(x) ? std::to_string(std::llround(x)) : format_number(x);
      };
      range += s.min_exclusive ? '(' : '[';
      range += bound(s.min) + ", " + bound(s.max);
      range += s.max_exclusive ? ')' : ']';
    }
    for (auto& c : s.choices) range += (range.empty() ? "" : "|") + c;
    std::fprintf(out, "  --%-22s %s (default %s%s%s)\n", name.c_str(), s.description.c_str(),
                 s.default_value.dump().c_str(), range.empty() ? "" : ", ", range.c_str());
  }
  std::fprintf(out, "\ngenerator shapes:");
  for (auto& n : generator_names()) std::fprintf(out, " %s", n.c_str());
  std::fprintf(out, "\n");
}

// A request-parameter error ("params.<name>", e.g. "params: fairness_weight must be in [0, 1000000]
// (got -1)") in the command line's terms: the option as typed, the value given, and the rule.
UsageError option_error(const InvalidInput& e, const Args& a) {
  const std::string field = e.field().substr(std::string("params.").size());
  const std::string name = field.substr(0, field.find('['));
  std::string flag = name;
  for (auto& c : flag)
    if (c == '_') c = '-';
  std::string why = e.what();
  if (const auto colon = why.find(": "); colon != std::string::npos && why.find(' ') > colon) why.erase(0, colon + 2);
  if (why.rfind(name + " ", 0) == 0) why.erase(0, name.size() + 1);  // the option is named in front
  std::string given = a.has(name) ? " " + a.get(name) : "";
  const bool element = field != name && why.find(field) == std::string::npos;  // which list item
  return UsageError("bad value for --" + flag + given + (element ? " (" + field + ")" : "") + ": " + why);
}

// The input's format must be one the readers know by its extension: a typo or an unrelated file
// is refused before it is parsed as something else.
std::string require_mesh_path(const std::string& path, const char* what) {
  if (format_from_extension(path) == MeshFormat::Unknown)
    throw UsageError(std::string(what) + " '" + path + "': unknown mesh format (supported: " + kFormats + ")");
  return path;
}

// `--attractor x,y,z,radius,factor` (repeatable, linear falloff) → the "attractors" parameter.
nlohmann::json attractors_from_flag(const std::string& value) {
  nlohmann::json list = nlohmann::json::array();
  std::stringstream all(value);
  for (std::string one; std::getline(all, one, ';');) {
    std::vector<double> x;
    std::stringstream ss(one);
    for (std::string item; std::getline(ss, item, ',');) {
      double d = 0;
      if (!api::parse_decimal(item, &d)) throw UsageError("bad value for --attractor " + one + ": '" + item + "' is not a number");
      x.push_back(d);
    }
    if (x.size() != 5) throw UsageError("bad value for --attractor " + one + ": expected x,y,z,radius,factor");
    list.push_back({{"points", {{x[0], x[1], x[2]}}}, {"radius", x[3]}, {"factor", x[4]}, {"falloff", "linear"}});
  }
  return list;
}

// Every --flag that names a pipeline option goes into the params object.
PipelineOptions options_from_flags(const Args& a, const std::vector<std::string>& own) {
  nlohmann::json params = nlohmann::json::object();
  for (auto& [k, v] : a.flags) {
    bool is_own = false;
    for (auto& o : own) is_own |= o == k;
    if (is_own) continue;
    if (k == "attractor") {
      params["attractors"] = attractors_from_flag(v);
      continue;
    }
    bool known = false;
    for (auto& s : api::option_specs()) known |= s.name == k;
    if (!known) throw UsageError("unknown option --" + k + " (see dupin --help)");
    params[k] = v;  // strings, as in a query string: options_from_json coerces (and range-checks) them
  }
  return api::options_from_json(params);
}

std::string require_output(const Args& a) {
  if (!a.has("output")) throw UsageError("missing -o OUT");
  return require_mesh_path(a.get("output"), "output");
}

int cmd_generate(const Args& a) {
  if (a.positional.size() != 1) throw UsageError("generate: expected one SHAPE");
  GeneratorOptions g;
  if (a.has("resolution")) g.resolution = std::stoi(a.get("resolution"));
  if (a.has("radius")) g.radius = std::stod(a.get("radius"));
  if (a.has("major_radius")) g.major_radius = std::stod(a.get("major_radius"));
  if (a.has("height")) g.height = std::stod(a.get("height"));
  if (a.has("scale")) g.scale = std::stod(a.get("scale"));
  if (a.has("angle")) g.angle = std::stod(a.get("angle"));
  TriMesh m = generate_shape(a.positional[0], g);
  write_mesh(require_output(a), to_poly_mesh(m));
  std::fprintf(stderr, "generate: %s with %d vertices, %d triangles\n", a.positional[0].c_str(),
               m.num_vertices(), m.num_faces());
  return kOk;
}

// Boundary cells against a full cell (the interior hexagons' median area, measure.h) and their shapes.
void print_boundary_cells(const BoundaryCellStats& b) {
  if (b.count == 0) return;
  std::printf("boundary cells %d", b.count);
  if (b.full_cell_source == FullCellSource::None)
    std::printf(" (no full cell to compare with: no interior hexagon)");
  else
    std::printf(" (area / %s full cell: min %.2f, p10 %.2f, median %.2f; %d below 40 %%)",
                b.full_cell_source == FullCellSource::Nominal ? "nominal" : "median interior", b.fraction_min,
                b.fraction_p10, b.fraction_median, b.below_40_percent);
  std::printf(", %d distinct shapes (congruent within %.3g, mirror images included)\n", b.distinct_shapes,
              b.shape_tolerance);
}

// The summary; every distance carries its unit (model units, or percent of the bbox diagonal).
void print_statistics(const PipelineResult& r, bool flatness) {
  const auto& s = r.statistics;
  std::printf("faces %d (", s.structure.num_faces);
  for (int t = 0; t < kNumFaceTypes; ++t)
    std::printf("%s%d %s", t ? ", " : "", s.structure.faces_by_type[t], to_string(FaceType(t)));
  std::printf("; non-hex %d), vertices %d, singularities %d\n", s.structure.num_non_hex, s.structure.num_vertices,
              r.num_singularities);
  if (r.features.edges > 0 || r.features.dropped > 0)
    std::printf("features: %d crease edges in %d chains, %d corners (%d detected edges dropped%s)\n", r.features.edges,
                r.features.chains, r.features.corners, r.features.dropped, r.features.too_dense ? ": denser than the cells" : "");
  print_boundary_cells(s.boundary_cells);
  std::printf("faces by degree:");
  for (auto& [d, n] : s.structure.faces_by_degree) std::printf(" %d:%d", d, n);
  std::printf("\ninterior vertices by degree:");
  for (auto& [d, n] : s.structure.interior_vertices_by_degree) std::printf(" %d:%d", d, n);
  std::printf("\nplanarity %% mean %.4f max %.4f, faces <= 1%%: %.1f%%\n", s.planarity_mean, s.planarity_max,
              100.0 * s.fraction_planar);
  std::printf("distance to the input: mean %.4f %% rms %.4f %% max (Hausdorff) %.4f %% of the bbox diagonal\n",
              s.distance.mean, s.distance.rms, s.distance.max);
  if (flatness) {
    const auto& fl = r.flatness;
    std::printf("flatness: max plane distance %.4g model units (%.4g of its face's diameter), mean %.4g model units; ",
                fl.max, fl.max_relative, fl.mean);
    if (fl.tolerance > 0)
      std::printf("tolerance %.4g model units", fl.tolerance);
    else
      std::printf("tolerance %.4g of each face's diameter", fl.tolerance_relative);
    std::printf(", %d of %d faces above it\n", fl.faces_above, s.structure.num_faces);
  }
  std::printf("euler %d, boundary loops %d, manifold %s\n", s.structure.euler_characteristic,
              s.structure.boundary_loops, s.structure.manifold ? "yes" : "no");
  double total = 0;
  std::printf("times (s):");
  for (auto& t : r.times) {
    std::printf(" %s %.3f", t.stage.c_str(), t.seconds);
    total += t.seconds;
  }
  std::printf(" | total %.3f\n", total);
  for (auto& w : r.warnings) std::printf("warning: %s\n", w.c_str());
}

// --panels / --cut-sheets turn the fabrication stage on; a sheet file's extension is checked
// before the pipeline runs.
bool fabrication_requested(const Args& a) {
  for (const char* k : {"panels", "cut_sheets"})
    if (a.has(k) && (a.get(k).empty() || a.get(k) == "true")) throw UsageError(std::string("--") + k + " needs a file name");
  if (a.has("cut_sheets") && sheet_format_from_path(a.get("cut_sheets")) == SheetFormat::Unknown)
    throw UsageError("--cut-sheets " + a.get("cut_sheets") + ": the file must end in .svg or .dxf");
  return a.has("panels") || a.has("cut_sheets");
}

void write_fabrication(const Args& a, const PipelineResult& r) {
  if (a.has("panels")) {
    std::ofstream out(a.get("panels"));
    out << api::fabrication_to_json(r).dump() << "\n";
    if (!out) throw IOError("cannot write panels " + a.get("panels"));
  }
  if (a.has("cut_sheets")) write_sheets(a.get("cut_sheets"), r.fabrication.sheets);
  if (!a.has("panels") && !a.has("cut_sheets")) return;
  const auto& s = r.fabrication.statistics;
  std::printf("fabrication: %zu panels of %d types (tolerance %g), %zu beams of %d lengths (%g to %g), %d sheets\n",
              r.fabrication.panels.size(), s.panel_types, s.congruence_tolerance, r.fabrication.beams.size(),
              s.distinct_lengths, s.edge_length_min, s.edge_length_max, r.fabrication.sheets.num_sheets);
}

// --threads N: the threads one run may use (0 = every free core, 1 = serial).
int threads_flag(const std::string& v) {
  char* end = nullptr;
  const long n = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || n < 0 || n > 1024) throw UsageError("--threads " + v + ": expected 0 to 1024");
  return int(n);
}

int cmd_remesh(const Args& a) {
  if (a.positional.size() != 1) throw UsageError("remesh: expected one input mesh");
  const std::string out = require_output(a);
  PipelineOptions opt = options_from_flags(a, {"output", "report", "quiet", "panels", "cut_sheets", "threads"});
  opt.fabrication = fabrication_requested(a);
  if (a.has("threads")) opt.threads = threads_flag(a.get("threads"));
  const bool quiet = a.has("quiet");
  PolyMesh raw = read_mesh(require_mesh_path(a.positional[0], "input"));
  auto progress = [quiet](const std::string& stage, double f) {
    if (!quiet && f == 0.0) std::fprintf(stderr, "dupin: %s...\n", stage.c_str());
  };
  PipelineResult r = run_pipeline(raw, opt, progress);
  FaceAttributes attr;
  attr.planarity = r.planarity;
  write_mesh(out, r.mesh, attr);
  if (a.has("report")) {
    std::ofstream rep(a.get("report"));
    rep << api::result_to_json(r, false, true, false).dump(2) << "\n";
    if (!rep) throw IOError("cannot write report " + a.get("report"));
  }
  write_fabrication(a, r);
  print_statistics(r, true);
  return kOk;
}

TriMesh read_triangles(const std::string& path, ValidatedMesh* keep = nullptr) {
  auto v = validate_mesh(read_mesh(require_mesh_path(path, "input")));
  TriMesh m = v.mesh;
  if (keep) *keep = std::move(v);
  return m;
}

// Reads, validates and normalises to unit bbox diagonal, as the pipeline does.
TriMesh read_unit_mesh(const std::string& path, ValidatedMesh& v, Normalization& norm) {
  read_triangles(path, &v);
  norm = compute_normalization(v.mesh.V);
  TriMesh unit = v.mesh;
  for (auto& p : unit.V) p = norm.to_unit(p);
  return unit;
}

int cmd_measure(const Args& a) {
  if (a.positional.size() != 2) throw UsageError("measure: expected INPUT_TRI OUTPUT_POLY");
  TriMesh in = read_triangles(a.positional[0]);
  PolyMesh out = read_mesh(require_mesh_path(a.positional[1], "input"));
  // Distances are relative to the input's bbox diagonal, so measure in normalised units.
  auto norm = compute_normalization(in.V);
  for (auto& p : in.V) p = norm.to_unit(p);
  for (auto& p : out.V) p = norm.to_unit(p);
  MeshStatistics s = measure_all(in, out);
  s.boundary_cells.full_cell_area *= norm.scale * norm.scale;  // back to model units
  s.boundary_cells.shape_tolerance *= norm.scale;
  if (a.has("json")) {
    std::printf("%s\n", api::statistics_to_json(s, a.has("per_face")).dump(2).c_str());
  } else {
    PipelineResult r;
    r.statistics = s;
    print_statistics(r, false);
  }
  return kOk;
}

// The feature curves the features stage follows (creases by --feature-angle unless
// --detect-features false, and the --feature-edges and --feature-polylines given); `mapped`
// receives how many polylines were mapped. Detection here has no cell size, so it skips the
// stage's "creases denser than the cells" check.
FeatureCurves analysis_features(const PipelineOptions& opt, const ValidatedMesh& v, const TriMesh& unit,
                                const Normalization& norm, size_t* mapped_count) {
  FeatureOptions fo = opt.features;
  fo.edges = map_input_edges(unit, v.topology, v.source_vertex, v.welded_onto, opt.features.edges);
  std::vector<std::vector<Vec3>> lines = opt.feature_polylines;
  for (auto& line : lines)
    for (auto& p : line) p = norm.to_unit(p);
  const MappedPolylines mapped = map_feature_polylines(unit, v.topology, lines);
  fo.edges.insert(fo.edges.end(), mapped.edges.begin(), mapped.edges.end());
  *mapped_count = mapped.chains.size();
  return detect_feature_curves(unit, v.topology, fo);
}

// The feature curves as OBJ polylines in model units: one `l` per chain.
void write_feature_chains(const std::string& path, const FeatureCurves& fc, size_t mapped_count,
                          const ValidatedMesh& v) {
  std::vector<std::vector<Vec3>> chains;
  for (const auto& chain : fc.chains) {
    chains.emplace_back();
    for (int k : chain) chains.back().push_back(v.mesh.V[k]);
  }
  write_polylines_obj(path, chains);
  std::printf("features: %d edges in %zu chains (%d detected, %d given; %zu polylines mapped), %d corners -> %s\n",
              fc.num_feature_edges, fc.chains.size(), fc.num_detected, fc.num_given, mapped_count,
              fc.num_corners, path.c_str());
}

int cmd_analyze(const Args& a) {
  if (a.positional.size() != 1) throw UsageError("analyze: expected one input mesh");
  const std::string out = require_output(a);
  PipelineOptions opt = options_from_flags(a, {"output", "directions", "features_out"});
  if (a.has("features_out") && (a.get("features_out").empty() || a.get("features_out") == "true"))
    throw UsageError("--features-out needs a file name");
  ValidatedMesh v;
  Normalization norm;
  TriMesh unit = read_unit_mesh(a.positional[0], v, norm);
  // Classes and metric as the pipeline computes them: per side of every crease.
  size_t mapped_count = 0;
  const FeatureCurves fc = analysis_features(opt, v, unit, norm, &mapped_count);
  const std::vector<uint8_t>* creases = fc.empty() ? nullptr : &fc.is_feature_edge;
  auto c = compute_curvature(unit, v.topology, opt.curvature, nullptr, creases);
  auto metric = compute_metric(unit, v.topology, c, opt.metric, creases);
  FaceAttributes attr;
  attr.color = class_colors(c);
  write_mesh(out, to_poly_mesh(v.mesh), attr);
  if (a.has("directions")) {
    auto segs = direction_segments(unit, c, 0.5 * mean_edge_length(unit));
    for (auto& [s, e] : segs) {
      s = norm.to_model(s);
      e = norm.to_model(e);
    }
    write_lines_obj(a.get("directions"), segs);
  }
  if (a.has("features_out")) write_feature_chains(a.get("features_out"), fc, mapped_count, v);
  int count[4] = {0, 0, 0, 0}, curved = 0;
  for (size_t f = 0; f < c.face_class.size(); ++f) {
    count[int(c.face_class[f])]++;
    curved += c.highly_curved[f];
  }
  const double n = std::max<size_t>(1, c.face_class.size());
  std::printf("faces %zu: planar %.1f%% elliptic %.1f%% parabolic %.1f%% hyperbolic %.1f%%, highly curved %.1f%%\n",
              c.face_class.size(), 100 * count[0] / n, 100 * count[1] / n, 100 * count[2] / n, 100 * count[3] / n,
              100 * curved / n);
  std::printf("guiding direction: %s (parabolic vote d_max %.3g vs d_min %.3g), kappa %.4g (normalised units)\n",
              metric.guide_is_dmax ? "d_max" : "d_min", metric.vote_dmax, metric.vote_dmin, metric.kappa);
  return kOk;
}

int cmd_param(const Args& a) {
  if (a.positional.size() != 1) throw UsageError("param: expected one input mesh");
  const std::string out = require_output(a);
  PipelineOptions opt = options_from_flags(a, {"output"});
  ValidatedMesh v;
  Normalization norm;
  TriMesh unit = read_unit_mesh(a.positional[0], v, norm);
  auto c = compute_curvature(unit, v.topology, opt.curvature);
  auto metric = compute_metric(unit, v.topology, c, opt.metric);
  auto shape = compute_curvature_shape(unit, v.topology, metric);
  auto field = compute_rosy_field(unit, v.topology, metric, shape, c.face_class, opt.field);
  ParamOptions po = opt.param;
  po.hex_size = opt.hex_size / norm.scale;
  po.target_faces = opt.target_faces > 0 ? opt.target_faces : std::max(1, int(0.4 * unit.num_faces()));
  auto param = compute_seamless_param(unit, v.topology, metric, shape, field, po);
  write_obj_with_uv(out, v.mesh, param.uv);
  std::printf("singularities %zu, flipped triangles %d, rounding iterations %d, h %.4g, seam residual %.3g\n",
              param.singularities.size(), param.report.flipped_triangles, param.report.rounding_iterations,
              param.report.h, param.report.seam_residual);
  return kOk;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "help")) {
    print_usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? kUsage : kOk;
  }
  const std::string cmd = argv[1];
  const Args a = parse_args(argc, argv, 2);
  try {
    if (a.has("help")) {
      print_usage(stdout);
      return kOk;
    }
    if (cmd == "remesh") return cmd_remesh(a);
    if (cmd == "generate") return cmd_generate(a);
    if (cmd == "measure") return cmd_measure(a);
    if (cmd == "analyze") return cmd_analyze(a);
    if (cmd == "param") return cmd_param(a);
    if (cmd == "info") {
      std::printf("%s\n", api::describe_options().dump(2).c_str());
      return kOk;
    }
    throw UsageError("unknown command '" + cmd + "'");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "dupin: %s\n", e.what());
    return kUsage;
  } catch (const InvalidInput& e) {
    if (e.field().rfind("params.", 0) == 0) {  // an option's value: bad usage, in the option's terms
      std::fprintf(stderr, "dupin: %s\n", option_error(e, a).what());
      return kUsage;
    }
    std::fprintf(stderr, "dupin: invalid input: %s%s%s\n", e.what(), e.field().empty() ? "" : " at ", e.field().c_str());
    return kInvalidInput;
  } catch (const IOError& e) {
    std::fprintf(stderr, "dupin: %s\n", e.what());
    return kInvalidInput;
  } catch (const TooLarge& e) {
    std::fprintf(stderr, "dupin: input too large: %s\n", e.what());
    return kInvalidInput;
  } catch (const TopologyError& e) {
    std::fprintf(stderr, "dupin: invalid input: %s\n", e.what());
    return kInvalidInput;
  } catch (const Error& e) {
    std::fprintf(stderr, "dupin: pipeline failed: %s\n", e.what());
    return kFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dupin: %s\n", e.what());
    return kFailure;
  }
}
