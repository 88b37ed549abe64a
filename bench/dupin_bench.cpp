// Benchmark harness: per mesh and per stage times and quality, dupin vs. the TPI baseline,
// printed as Markdown tables (bench/RESULTS.md is this program's output). Each run happens in a
// forked child so one mesh's failure or memory high-water mark does not affect the next.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <Eigen/Geometry>
#include <array>
#include <functional>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "api.h"
#include "bench_util.h"
#include "core/errors.h"
#include "core/parallel.h"
#include "generate/generators.h"
#include "io/mesh_io.h"
#include "pipeline.h"
#include "scaling_real.h"

using namespace dupin;
using bench::peak_rss_mb;
namespace fs = std::filesystem;

namespace {

struct Input {
  std::string name;
  PolyMesh mesh;
  double read_seconds = 0;  //!< parsing the file (0 for generated shapes)
};

double stage_seconds(const PipelineResult& r, std::initializer_list<const char*> names) {
  double s = 0;
  for (auto& t : r.times)
    for (auto n : names)
      if (t.stage == n) s += t.seconds;
  return s;
}

// User + system CPU time of the whole process (all threads), seconds.
double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Runs one pipeline in a child process; the child prints one table row (or an error row).
void run_row(const Input& in, const PipelineOptions& opt, const char* method) {
  std::fflush(stdout);
  pid_t pid = fork();
  if (pid == 0) {
    int ntri = 0;
    try {
      auto v = validate_mesh(in.mesh, opt.validate);
      ntri = v.mesh.num_faces();
      auto t0 = std::chrono::steady_clock::now();
      PipelineResult r = run_pipeline(in.mesh, opt);
      double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const auto& s = r.statistics;
      int hex = 0;
      auto it = s.structure.faces_by_degree.find(6);
      if (it != s.structure.faces_by_degree.end()) hex = it->second;
      int interior = 0, deg3 = 0;
      for (auto& [d, n] : s.structure.interior_vertices_by_degree) {
        interior += n;
        if (d == 3) deg3 += n;
      }
      std::printf("| %s | %s | %d | %d | %d | %d | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.4f | %.3f | %.1f | %.1f | %.1f | %.1f | %.4f | %.4f | %ld |\n",
                  in.name.c_str(), method, ntri, s.structure.num_faces, hex, s.structure.num_non_hex,
                  in.read_seconds, stage_seconds(r, {"validate"}), stage_seconds(r, {"curvature", "metric", "curvature_shape"}),
                  stage_seconds(r, {"field", "param"}), stage_seconds(r, {"extract", "reshape", "tpi"}),
                  stage_seconds(r, {"planarize"}), stage_seconds(r, {"measure"}), total, s.planarity_mean, s.planarity_max,
                  100.0 * s.fraction_planar, 100.0 * hex / std::max(1, s.structure.num_faces),
                  100.0 * (s.structure.num_interior_faces - s.structure.num_interior_non_hex) /
                      std::max(1, s.structure.num_interior_faces),
                  100.0 * deg3 / std::max(1, interior), s.distance.max, s.distance.mean, peak_rss_mb());
    } catch (const std::exception& e) {
      std::string msg = e.what();
      std::replace(msg.begin(), msg.end(), '|', '/');
      if (msg.size() > 90) msg = msg.substr(0, 90) + "...";
      std::printf("| %s | %s | %d | failed: %s ||||||||||||||||||\n", in.name.c_str(), method, ntri, msg.c_str());
    }
    std::fflush(stdout);
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status))
    std::printf("| %s | %s | | crashed (signal %d) ||||||||||||||||||\n", in.name.c_str(), method,
                WIFSIGNALED(status) ? WTERMSIG(status) : -1);
}


template <class F>
auto timed(double& ms, F&& f) {
  auto t0 = std::chrono::steady_clock::now();
  auto r = f();
  ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

// Per-stage table: each stage called directly, with the numbers its issue asks for.
void run_stage_row(const Input& in) {
  std::fflush(stdout);
  pid_t pid = fork();
  if (pid == 0) {
    try {
      PipelineOptions opt;
      auto v = validate_mesh(in.mesh, opt.validate);
      TriMesh m = v.mesh;
      auto norm = compute_normalization(m.V);
      for (auto& p : m.V) p = norm.to_unit(p);
      const TriTopology& t = v.topology;
      int ncomp = 0;
      face_components(m, t, &ncomp);
      if (ncomp != 1) throw InvalidInput("stage table needs one component (" + std::to_string(ncomp) + ")");
      double ms_c, ms_m, ms_s, ms_f, ms_p, ms_e, ms_r, ms_pl, ms_q;
      auto c = timed(ms_c, [&] { return compute_curvature(m, t, opt.curvature); });
      auto metric = timed(ms_m, [&] { return compute_metric(m, t, c, opt.metric); });
      auto shape = timed(ms_s, [&] { return compute_curvature_shape(m, t, metric); });
      int cls[4] = {0, 0, 0, 0};
      for (auto k : c.face_class) cls[int(k)]++;
      auto field = timed(ms_f, [&] { return compute_rosy_field(m, t, metric, shape, opt.field); });
      ParamOptions po = opt.param;
      po.target_faces = std::max(1, int(std::lround(0.4 * m.num_faces())));
      auto param = timed(ms_p, [&] { return compute_seamless_param(m, t, metric, shape, field, po); });
      ExtractOptions clip_opt = opt.extract, arrangement_opt = opt.extract;  // the same faces both ways
      clip_opt.overlay = ExtractOverlay::Clipping;
      arrangement_opt.overlay = ExtractOverlay::Arrangement;
      double ms_ec;
      auto hex = timed(ms_ec, [&] { return extract_hex_mesh(m, t, c, param, clip_opt); });
      timed(ms_e, [&] { return extract_hex_mesh(m, t, c, param, arrangement_opt); });
      auto shaped = timed(ms_r, [&] { return reshape_hexes(m, hex, c, metric, opt.reshape); });
      auto plane = timed(ms_pl, [&] { return planarize(shaped.mesh, m, opt.planarize); });
      PlanarizeOptions qo = opt.planarize;
      qo.method = PlanarizeMethod::QuadRuns;  // Liu's 4-runs: a variant of the soft solver
      qo.solver = PlanarizeSolver::LocalGlobal;
      auto quad = timed(ms_q, [&] { return planarize(shaped.mesh, m, qo); });
      const double n = std::max(1, m.num_faces()) / 100.0;
      std::printf("| %s | %d | %.1f | %.1f | %.1f | %.0f/%.0f/%.0f/%.0f | %.1f | %.1f | %d | %d | %d | %.1f | %.1f | %.1f | %d/%d/%d | %.0f | %d | %.3f | %.0f | %d | %.3f |\n",
                  in.name.c_str(), m.num_faces(), ms_c, ms_m, ms_s, cls[0] / n, cls[1] / n, cls[2] / n, cls[3] / n,
                  ms_f, ms_p, param.report.rounding_iterations, int(param.singularities.size()),
                  param.report.flipped_triangles, ms_e, ms_ec, ms_r, shaped.report.convex, shaped.report.rectangular,
                  shaped.report.concave, ms_pl, plane.report.projection_iterations, plane.report.max_planarity_after, ms_q,
                  quad.report.iterations, quad.report.max_planarity_after);
    } catch (const std::exception& e) {
      std::string msg = e.what();
      std::replace(msg.begin(), msg.end(), '|', '/');
      std::printf("| %s | failed: %.90s |||||||||||||||||||||\n", in.name.c_str(), msg.c_str());
    }
    std::fflush(stdout);
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status)) std::printf("| %s | crashed |||||||||||||||||||||\n", in.name.c_str());
}

// An exception's message as a table cell: its '|' would split the cell.
std::string cell_text(const std::exception& e) {
  std::string msg = e.what();
  std::replace(msg.begin(), msg.end(), '|', '/');
  return msg;
}

// One row of a table as a child process ran it: the printed row, its total seconds (negative
// when the run failed) and the output's face count (0 when the row does not say).
struct RowRun {
  std::string text;
  double total = -1, faces = 0;
};

// Planarization, old vs. new from one run: the soft local/global solver alone (stopped at the
// paper's 1 % measure) and guided projection (flat to the default tolerance, 1e-4 of each face's
// diameter), each as a whole pipeline in its own child process. The row and its t_total.
RowRun planarize_row(const Input& in, PlanarizeSolver solver) {
  const char* name = solver == PlanarizeSolver::LocalGlobal ? "local/global (old)" : "guided projection (new)";
  char row[1024];
  try {
    PipelineOptions opt;
    opt.planarize.solver = solver;
    auto v = validate_mesh(in.mesh, opt.validate);
    auto t0 = std::chrono::steady_clock::now();
    const double cpu0 = process_cpu_seconds();
    PipelineResult r = run_pipeline(in.mesh, opt);
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double total_cpu = process_cpu_seconds() - cpu0;
    const auto& s = r.statistics;
    std::snprintf(row, sizeof row, "| %s | %s | %d | %d | %d | %d | %.3f | %.3f | %.3f | %.3f | %.4f | %.4f | %.2e | %.2e | %.4f | %.4f | %.1f | %ld |\n",
                  in.name.c_str(), name, v.mesh.num_faces(), s.structure.num_faces, r.flatness.soft_iterations,
                  r.flatness.projection_iterations, stage_seconds(r, {"planarize"}), r.flatness.cpu_seconds, total,
                  total_cpu, s.planarity_max, s.planarity_mean, r.flatness.max_relative, r.flatness.mean_relative,
                  s.distance.max, s.distance.mean, 100.0 * r.flatness.fraction_within, peak_rss_mb());
    return {row, total, double(s.structure.num_faces)};
  } catch (const std::exception& e) {
    std::snprintf(row, sizeof row, "| %s | %s | failed: %.90s ||||||||||||||||\n", in.name.c_str(), name, cell_text(e).c_str());
    return {row};
  }
}

// One run of `row` in a fresh child process, so a crash or a leak of one mesh cannot touch the
// next; an empty text when the child died.
RowRun child_row(const std::function<RowRun()>& row) {
  int fd[2];
  if (pipe(fd) != 0) return {};
  std::fflush(stdout);
  pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    const RowRun run = row();
    const std::string message = std::to_string(run.total) + "\t" + std::to_string(run.faces) + "\t" + run.text;
    if (write(fd[1], message.data(), message.size()) < 0) _exit(1);
    _exit(0);
  }
  close(fd[1]);
  std::string message;
  char buffer[4096];
  for (ssize_t n; (n = read(fd[0], buffer, sizeof buffer)) > 0;) message.append(buffer, size_t(n));
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  const size_t tab = message.find('\t'), tab2 = tab == std::string::npos ? tab : message.find('\t', tab + 1);
  if (!WIFEXITED(status) || tab2 == std::string::npos) return {};
  return {message.substr(tab2 + 1), std::atof(message.c_str()), std::atof(message.c_str() + tab + 1)};
}

// The fastest of `repeats` rounds over all `rows`, each run in its own child process: the rows
// of one table take turns (round 1 runs every row once, then round 2, ...), so a spell of load on
// the machine (its speed varies by tens of percent within minutes) slows every row of a round
// alike instead of the rows it happens to meet; the fastest run of a row is the code's speed.
// Prints the rows in order (`crashed[i]` for a row no run printed) and returns each one's fastest
// run (a failed one when no run succeeded).
std::vector<RowRun> fastest_rows(const std::vector<std::function<RowRun()>>& rows, const std::vector<std::string>& crashed,
                                 int repeats) {
  std::vector<RowRun> best(rows.size());
  for (int k = 0; k < std::max(1, repeats); ++k)
    for (size_t i = 0; i < rows.size(); ++i) {
      RowRun run = child_row(rows[i]);
      if (run.text.empty()) continue;
      if (best[i].text.empty() || (run.total >= 0 && (best[i].total < 0 || run.total < best[i].total))) best[i] = std::move(run);
    }
  for (size_t i = 0; i < rows.size(); ++i) std::fputs(best[i].text.empty() ? crashed[i].c_str() : best[i].text.c_str(), stdout);
  std::fflush(stdout);
  return best;
}

void print_planarize_table(const std::vector<Input>& inputs, int repeats) {
  std::printf("\n### Planarization: soft local/global (old) vs. guided projection (new), whole pipeline%s\n\n",
              repeats > 1 ? (" (fastest of " + std::to_string(repeats) + " interleaved rounds)").c_str() : "");
  std::printf("| mesh | solver | #tri | #faces | soft its | GP its | t_planarize | cpu_planarize | t_total | cpu_total | paper max %% | paper mean %% | plane dist max (× diameter) | plane dist mean | Hausdorff %% | mean dist %% | faces within 1e-4 %% | peak MB |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  std::vector<std::function<RowRun()>> rows;
  std::vector<std::string> crashed;
  for (const auto& in : inputs)
    for (PlanarizeSolver solver : {PlanarizeSolver::LocalGlobal, PlanarizeSolver::GuidedProjection}) {
      rows.push_back([&in, solver] { return planarize_row(in, solver); });
      crashed.push_back("| " + in.name + " | | crashed |||||||||||||||\n");
    }
  fastest_rows(rows, crashed, repeats);
}

// The fabrication stage on top of the default pipeline: its time against the rest, and the
// panel types at 1e-3 and 5e-3 model units (1 mm and 5 mm for a model in metres).
void run_fabrication_row(const Input& in) {
  std::fflush(stdout);
  pid_t pid = fork();
  if (pid == 0) {
    try {
      PipelineOptions opt;
      opt.fabrication = true;
      opt.fabricate.congruence_tolerance = 1e-3;
      PipelineResult r = run_pipeline(in.mesh, opt);
      const double t_fab = stage_seconds(r, {"fabricate"});
      double total = 0;
      for (const auto& t : r.times) total += t.seconds;
      std::vector<Panel> panels = r.fabrication.panels;
      const size_t types5 = cluster_panels(panels, 5e-3).size();
      const auto& f = r.fabrication.statistics;
      std::printf("| %s | %.4g | %d | %d | %.3f | %.3f | %.1f | %d | %zu | %zu | %d | %.4g | %.4g | %d |\n", in.name.c_str(),
                  bbox_diagonal(r.mesh.V), r.mesh.num_faces(), int(r.fabrication.beams.size()), total - t_fab, t_fab,
                  100.0 * t_fab / std::max(1e-9, total - t_fab), f.panel_types, types5,
                  r.fabrication.types.empty() ? 0 : std::max_element(r.fabrication.types.begin(), r.fabrication.types.end(),
                                                                       [](auto& a, auto& b) { return a.panels.size() < b.panels.size(); })->panels.size(),
                  f.distinct_lengths, f.edge_length_min, f.edge_length_max, r.fabrication.sheets.num_sheets);
    } catch (const std::exception& e) {
      std::string msg = e.what();
      std::replace(msg.begin(), msg.end(), '|', '/');
      std::printf("| %s | failed: %.90s ||||||||||||\n", in.name.c_str(), msg.c_str());
    }
    std::fflush(stdout);
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status)) std::printf("| %s | crashed ||||||||||||\n", in.name.c_str());
}

void print_fabrication_table(const std::vector<Input>& inputs) {
  std::printf("\n### Fabrication stage (times in seconds; tolerances in model units)\n\n");
  std::printf("| mesh | bbox diagonal | #faces | #beams | t_pipeline | t_fabricate | fabricate / pipeline %% | types at 1e-3 | types at 5e-3 | largest type (1e-3) | distinct lengths (1e-3) | edge min | edge max | sheets |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& in : inputs) run_fabrication_row(in);
}

// Real meshes made bigger by Loop subdivision (same smooth shape, ×4 triangles per level), for
// the rows the shared meshes are too small for.
std::vector<Input> subdivided_inputs(const std::vector<Input>& real) {
  std::vector<Input> out;
  const std::pair<const char*, int> wanted[] = {{"Interior_welded", 2}, {"dome", 1}};
  for (const auto& [name, levels] : wanted)
    for (const auto& in : real) {
      if (in.name != name) continue;
      try {
        auto v = validate_mesh(in.mesh, {});
        out.push_back({in.name + " (Loop x" + std::to_string(levels) + ")", to_poly_mesh(loop_subdivide(v.mesh, levels))});
      } catch (const std::exception& e) {
        std::fprintf(stderr, "bench: subdividing %s failed: %s\n", name, e.what());
      }
    }
  return out;
}

void print_stage_header() {
  std::printf("\n### Stages (ms; classes planar/elliptic/parabolic/hyperbolic %%; planarization: guided projection vs. the soft solver on Liu quad runs)\n\n");
  std::printf("| mesh | #tri | curvature | metric | shape | classes %% | field | param | rounding its | #sing | #flips | extract (Arrangement_2) | extract (clipping) | reshape | convex/rect/concave | planarize (GP) | GP its | max %% | quad-runs (soft) | its | max %% |\n");
  std::printf("|---|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|\n");
}

void print_header() {
  std::printf("| mesh | method | #tri | #faces | #hex | #non-hex | t_read | t_validate | t_curv+metric | t_field+param | t_extract+reshape | t_planarize | t_measure | t_total | planarity mean %% | planarity max %% | faces ≤1 %% | hex %% | interior hex %% | deg-3 %% | Hausdorff %% | mean dist %% | peak MB |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
}

std::vector<Input> generated_inputs() {
  std::vector<Input> in;
  auto add = [&](const std::string& name, TriMesh m) { in.push_back({name, to_poly_mesh(m)}); };
  GeneratorOptions g;
  for (auto& name : generator_names()) {
    try {
      add("gen:" + name, generate_shape(name, g));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench: generator %s failed: %s\n", name.c_str(), e.what());
    }
  }
  return in;
}

std::vector<Input> shared_inputs(const fs::path& dir) {
  std::vector<Input> in;
  if (!fs::is_directory(dir)) {
    std::printf("\n(skipping the real meshes: %s not found)\n", dir.string().c_str());
    return in;
  }
  std::vector<fs::path> files;
  for (auto& e : fs::directory_iterator(dir)) {
    auto ext = e.path().extension().string();
    if (ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (auto& f : files) {
    try {
      auto t0 = std::chrono::steady_clock::now();
      PolyMesh m = read_mesh(f.string());
      double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      in.push_back({f.stem().string(), std::move(m), t});
    } catch (const std::exception& e) {
      std::printf("| %s | read failed: %s |\n", f.stem().string().c_str(), e.what());
    }
  }
  return in;
}

void scaling(const std::string& shape) {
  std::printf("\n### Scaling (%s)\n\n", shape.c_str());
  std::printf("| #tri | t_curv+metric | t_field+param | t_extract+reshape | t_planarize | t_total | peak MB |\n|---:|---:|---:|---:|---:|---:|---:|\n");
  std::vector<double> sizes, totals;
  for (int target : {2000, 5000, 20000, 50000, 100000, 200000}) {
    GeneratorOptions g;
    // Resolution for roughly `target` triangles (each generator documents #tri ≈ c·resolution²).
    TriMesh probe = generate_shape(shape, g);
    g.resolution = std::max(4, int(std::lround(g.resolution * std::sqrt(double(target) / probe.num_faces()))));
    TriMesh m = generate_shape(shape, g);
    int fds[2];
    if (pipe(fds) != 0) return;
    std::fflush(stdout);
    pid_t pid = fork();
    if (pid == 0) {
      close(fds[0]);
      double total = -1;
      char line[512] = "";
      try {
        PipelineOptions opt;
        opt.compute_distance = false;
        auto t0 = std::chrono::steady_clock::now();
        PipelineResult r = run_pipeline(to_poly_mesh(m), opt);
        total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::snprintf(line, sizeof line, "| %d | %.3f | %.3f | %.3f | %.3f | %.3f | %ld |\n", m.num_faces(),
                      stage_seconds(r, {"curvature", "metric", "curvature_shape"}), stage_seconds(r, {"field", "param"}),
                      stage_seconds(r, {"extract", "reshape"}), stage_seconds(r, {"planarize"}), total, peak_rss_mb());
      } catch (const std::exception& e) {
        std::snprintf(line, sizeof line, "| %d | failed: %.80s ||||||\n", m.num_faces(), e.what());
      }
      std::fputs(line, stdout);
      std::fflush(stdout);
      if (write(fds[1], &total, sizeof total) < 0) _exit(1);
      _exit(0);
    }
    close(fds[1]);
    double total = -1;
    if (read(fds[0], &total, sizeof total) != sizeof total) total = -1;
    close(fds[0]);
    waitpid(pid, nullptr, 0);
    if (total > 0) sizes.push_back(m.num_faces()), totals.push_back(total);
  }
  if (sizes.size() >= 2) std::printf("\nfitted growth: time ∝ n^%.2f\n", bench::growth_exponent(sizes, totals));
}

// One table row printed by a forked child, so a crash or a leak of one mesh cannot touch the
// next: `row` prints the row's cells after "| name | label"; an exception prints "failed".
void run_row(const std::string& name, const char* label, const std::function<void()>& row) {
  std::fflush(stdout);
  pid_t pid = fork();
  if (pid == 0) {
    try {
      row();
    } catch (const std::exception& e) {
      std::string msg = e.what();
      std::replace(msg.begin(), msg.end(), '|', '/');
      std::printf("| %s | %s | failed: %.90s |\n", name.c_str(), label, msg.c_str());
    }
    std::fflush(stdout);
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status)) std::printf("| %s | %s | crashed |\n", name.c_str(), label);
}

// A whole pipeline on `in` and its wall time (seconds).
std::pair<PipelineResult, double> timed_run(const Input& in, const PipelineOptions& opt) {
  auto t0 = std::chrono::steady_clock::now();
  PipelineResult r = run_pipeline(in.mesh, opt);
  return {std::move(r), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()};
}

// Hexagons among all faces, among the interior ones, and degree-3 nodes among the interior
// ones, percent.
double hex_percent(const MeshStatistics& s) {
  const auto hex = s.structure.faces_by_degree.count(6) ? s.structure.faces_by_degree.at(6) : 0;
  return 100.0 * hex / std::max(1, s.structure.num_faces);
}
double interior_hex_percent(const MeshStatistics& s) {
  return 100.0 * (s.structure.num_interior_faces - s.structure.num_interior_non_hex) / std::max(1, s.structure.num_interior_faces);
}
double degree3_percent(const MeshStatistics& s) {
  int interior = 0, deg3 = 0;
  for (auto& [d, n] : s.structure.interior_vertices_by_degree) interior += n, deg3 += d == 3 ? n : 0;
  return 100.0 * deg3 / std::max(1, interior);
}

// The generated shapes with creases: the folded plate at three angles, the open box, the cube,
// the L roof, the capped cylinder.
std::vector<Input> creased_shapes() {
  std::vector<Input> out;
  for (double angle : {30.0, 60.0, 90.0})
    out.push_back({"gen:folded_plate " + std::to_string(int(angle)) + "°", to_poly_mesh(make_folded_plate(1, 40, angle))});
  out.push_back({"gen:box 2x1x1 (open)", to_poly_mesh(make_box(2, 1, 1, 24, true))});
  out.push_back({"gen:cube", to_poly_mesh(make_box(1, 1, 1, 24, false))});
  out.push_back({"gen:l_roof", to_poly_mesh(make_l_roof(1, 24))});
  out.push_back({"gen:capped_cylinder", to_poly_mesh(generate_shape("capped_cylinder", {}))});
  return out;
}

// Feature curves on and off, from one run: the generated creased shapes (folded plate at three
// angles, box, cube, L roof, capped cylinder) and every other input, each row a whole pipeline in its own process.
void run_features_row(const Input& in, bool features) {
  run_row(in.name, features ? "on" : "off", [&] {
    PipelineOptions opt;
    opt.features.detect = features;
    const auto [r, total] = timed_run(in, opt);
    const auto& s = r.statistics;
    std::printf("| %s | %s | %d | %d | %d | %.1f | %.1f | %d | %.4f | %.4f | %.1f | %.3f |\n", in.name.c_str(),
                features ? "on" : "off", r.features.edges, r.features.chains, s.structure.num_faces, hex_percent(s),
                degree3_percent(s), r.num_singularities, s.distance.max, s.distance.mean, 100.0 * r.flatness.fraction_within,
                total);
  });
}

void print_features_table(const std::vector<Input>& inputs) {
  std::vector<Input> all = creased_shapes();
  for (const auto& in : inputs)
    if (in.name.rfind("gen:folded_plate", 0) != 0 && in.name != "gen:box" && in.name != "gen:cube" && in.name != "gen:l_roof" &&
        in.name != "gen:capped_cylinder")
      all.push_back(in);
  std::printf("\n### Feature curves on vs. off (distances in %% of the bbox diagonal)\n\n");
  std::printf("| mesh | features | crease edges | chains | #faces | hex %% | deg-3 %% | #sing | Hausdorff %% | mean dist %% | faces within tolerance %% | t_total |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& in : all) {
    run_features_row(in, true);
    run_features_row(in, false);
  }
}

// Rows of cells along the curves (align_features on the creased shapes, align_boundary on the
// open ones) against the plain run, one run, each row a whole pipeline in its own process.
enum class Alignment { Plain, Features, Boundary };

void run_alignment_row(const Input& in, Alignment mode) {
  static const char* kNames[] = {"plain", "align_features", "align_boundary"};
  run_row(in.name, kNames[int(mode)], [&] {
    PipelineOptions opt;
    opt.field.align_features = mode == Alignment::Features;
    opt.field.align_boundary = mode == Alignment::Boundary;
    const auto [r, total] = timed_run(in, opt);
    const auto& s = r.statistics;
    const auto& b = s.boundary_cells;
    std::printf("| %s | %s | %d | %.1f | %.1f | %d | %d | %.2f | %.2f | %d | %d | %.4f | %.1f | %.3f |\n", in.name.c_str(),
                kNames[int(mode)], s.structure.num_faces, hex_percent(s), degree3_percent(s), r.num_singularities, b.count,
                b.fraction_min, b.fraction_median, b.below_40_percent, b.distinct_shapes, s.distance.max,
                100.0 * r.flatness.fraction_within, total);
  });
}

void print_alignment_table(const std::vector<Input>& inputs) {
  const std::vector<Input> creased = creased_shapes();
  std::printf("\n### Rows along creases and boundaries vs. plain (distances in %% of the bbox diagonal; boundary-cell "
              "area as a fraction of the median interior hexagon)\n\n");
  std::printf("| mesh | run | #faces | hex %% | deg-3 %% | #sing | boundary cells | min area | median area | below 40 %% | "
              "distinct shapes | Hausdorff %% | faces within tolerance %% | t_total |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& in : creased) {
    run_alignment_row(in, Alignment::Plain);
    run_alignment_row(in, Alignment::Features);
  }
  std::vector<Input> open{{"gen:disk", to_poly_mesh(make_disk(1, 16))}, {"gen:annulus", to_poly_mesh(make_annulus(0.5, 1, 16))},
                           {"gen:plate 2x1", to_poly_mesh(make_plate(2, 1, 32))}};
  for (const auto& in : inputs)
    if (in.name.rfind("gen:", 0) != 0) open.push_back(in);
  for (const auto& in : open) {
    run_alignment_row(in, Alignment::Plain);
    run_alignment_row(in, Alignment::Boundary);
  }
}

// Each control of the guidance against the plain run: an attractor at the bbox centre (radius 0.3
// × diagonal, factor 0.5), a guide curve along the bbox's long diagonal (band 0.1 × diagonal),
// an orientation along X, a size multiplier halving the cells on the half x < centre, a panel
// limit at the plain layout's 90th-percentile face diameter (that run is not timed), a layout
// alternative (seed 1).
enum class Guide { Plain, Attractor, GuideCurve, Orientation, SizeField, PanelLimit, Variant };
constexpr Guide kGuides[] = {Guide::Plain, Guide::Attractor, Guide::GuideCurve, Guide::Orientation,
                             Guide::SizeField, Guide::PanelLimit, Guide::Variant};
const char* const kGuideNames[] = {"plain", "attractor", "guide curve", "orientation", "size field", "panel limit", "variant seed 1"};

PipelineOptions guidance_options(const Input& in, Guide mode) {
  PipelineOptions opt;
  Vec3 lo = in.mesh.V.front(), hi = lo;
  for (const Vec3& p : in.mesh.V) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Vec3 centre = 0.5 * (lo + hi);
  if (mode == Guide::Attractor) opt.guidance.attractors = {{.points = {centre}, .radius = 0.3 * (hi - lo).norm(), .factor = 0.5}};
  if (mode == Guide::GuideCurve) {
    opt.field.guide_curves = {{lo, hi}};
    opt.field.guide_radius = 0.1 * (hi - lo).norm();
  }
  if (mode == Guide::Orientation) opt.field.orientation = Vec3(1, 0, 0);
  if (mode == Guide::SizeField)
    for (const Vec3& p : in.mesh.V) opt.guidance.size_multiplier.push_back(p.x() < centre.x() ? 0.5 : 1.0);
  if (mode == Guide::PanelLimit)  // a cap on the plain layout's largest tenth of faces
    opt.guidance.max_panel_diameter = run_pipeline(in.mesh, PipelineOptions{}).panel_sizes.p90;
  if (mode == Guide::Variant) opt.variant = 1;
  return opt;
}

RowRun guidance_row(const Input& in, Guide mode) {
  const char* name = kGuideNames[int(mode)];
  char row[1024];
  try {
    const auto [r, total] = timed_run(in, guidance_options(in, mode));
    const auto& st = r.statistics.structure;
    std::snprintf(row, sizeof row, "| %s | %s | %d | %.1f | %.1f | %.1f | %d | %.1f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f |\n",
                  in.name.c_str(), name, st.num_faces, hex_percent(r.statistics), interior_hex_percent(r.statistics),
                  degree3_percent(r.statistics), r.num_singularities, 100.0 * r.flatness.fraction_within, stage_seconds(r, {"validate", "guidance"}),
                  stage_seconds(r, {"features", "curvature", "metric", "curvature_shape"}), stage_seconds(r, {"field"}),
                  stage_seconds(r, {"param"}), stage_seconds(r, {"extract", "reshape"}), stage_seconds(r, {"planarize"}),
                  stage_seconds(r, {"measure"}), total);
    return {row, total, double(st.num_faces)};
  } catch (const std::exception& e) {
    std::snprintf(row, sizeof row, "| %s | %s | failed: %.90s |\n", in.name.c_str(), name, cell_text(e).c_str());
    return {row};
  }
}

// Every control on every mesh, then per control its time summed over the meshes against the
// plain runs' and its largest rise on one mesh (rows whose runs failed are left out of both).
void print_guidance_table(const std::vector<Input>& inputs, int repeats) {
  std::printf("\n### Guidance: plain vs. each control (attractor at the bbox centre, radius 0.3 x diagonal, factor 0.5; a guide "
              "curve along the bbox diagonal, band 0.1 x diagonal; orientation along X; size multiplier 0.5 on the half x < "
              "centre; max_panel_diameter at the plain layout's 90th-percentile face diameter; variant seed 1; seconds%s)\n\n",
              repeats > 1 ? (", fastest of " + std::to_string(repeats) + " interleaved rounds").c_str() : "");
  if (inputs.empty()) {
    std::printf("(no shared meshes: nothing to compare)\n");
    return;
  }
  std::printf("| mesh | run | #faces | hex %% | interior hex %% | deg-3 %% | #sing | faces within tolerance %% | t_validate+guidance | "
              "t_curv+metric | t_field | t_param | t_extract+reshape | t_planarize | t_measure | t_total |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  constexpr int kModes = int(std::size(kGuides));
  std::vector<std::function<RowRun()>> rows;
  std::vector<std::string> crashed;
  for (const auto& in : inputs)
    for (Guide mode : kGuides) {
      rows.push_back([&in, mode] { return guidance_row(in, mode); });
      crashed.push_back("| " + in.name + " | " + kGuideNames[int(mode)] + " | crashed |\n");
    }
  const std::vector<RowRun> fastest = fastest_rows(rows, crashed, repeats);
  std::vector<std::array<double, kModes>> totals(inputs.size()), faces(inputs.size());
  for (size_t i = 0; i < inputs.size(); ++i)
    for (int k = 0; k < kModes; ++k) {
      totals[i][size_t(k)] = fastest[i * kModes + size_t(k)].total;
      faces[i][size_t(k)] = fastest[i * kModes + size_t(k)].faces;
    }
  // Controls that ask for smaller cells make more faces, each of which costs its share: the
  // seconds per output face compare the work, not the output's size.
  std::printf("\n| control | plain s (summed) | control s (summed) | overhead %% | largest rise on one mesh %% | mesh | "
              "overhead per output face %% | largest per-face rise %% | mesh |\n");
  std::printf("|---|---:|---:|---:|---:|---|---:|---:|---|\n");
  for (int k = 1; k < kModes; ++k) {
    double plain = 0, control = 0, plain_faces = 0, control_faces = 0, worst = -1e300, worst_face = -1e300;
    std::string worst_mesh, worst_face_mesh;
    for (size_t i = 0; i < totals.size(); ++i) {
      const size_t c = size_t(k);
      if (!(totals[i][0] > 0 && totals[i][c] > 0 && faces[i][0] > 0 && faces[i][c] > 0)) continue;
      plain += totals[i][0], control += totals[i][c], plain_faces += faces[i][0], control_faces += faces[i][c];
      const double rise = 100 * (totals[i][c] / totals[i][0] - 1);
      const double per_face = 100 * ((totals[i][c] / faces[i][c]) / (totals[i][0] / faces[i][0]) - 1);
      if (rise > worst) worst = rise, worst_mesh = inputs[i].name;
      if (per_face > worst_face) worst_face = per_face, worst_face_mesh = inputs[i].name;
    }
    if (plain > 0)
      std::printf("| %s | %.3f | %.3f | %+.1f | %+.1f | %s | %+.1f | %+.1f | %s |\n", kGuideNames[k], plain, control,
                  100 * (control / plain - 1), worst, worst_mesh.c_str(),
                  100 * ((control / control_faces) / (plain / plain_faces) - 1), worst_face, worst_face_mesh.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  fs::path meshes = fs::path(DUPIN_SOURCE_DIR) / ".." / "shared" / "data" / "meshes";
  bool do_scaling = false, only_generated = false, only_real = false, stages = true, only_planarize = false;
  bool only_fabrication = false, only_features = false, only_guidance = false, only_alignment = false;
  std::string scaling_shape = "roof", scaling_mesh;
  long scaling_max_triangles = 1100000;
  int repeats = 1;
  int threads = 1;  // one core unless asked: the tables' timings stay comparable across sessions
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--meshes") && i + 1 < argc) meshes = argv[++i];
    else if (!std::strcmp(argv[i], "--scaling")) do_scaling = true;
    else if (!std::strcmp(argv[i], "--scaling-shape") && i + 1 < argc) scaling_shape = argv[++i], do_scaling = true;
    else if (!std::strcmp(argv[i], "--scaling-real")) scaling_mesh = "Interior_welded";
    else if (!std::strcmp(argv[i], "--scaling-mesh") && i + 1 < argc) scaling_mesh = argv[++i];
    else if (!std::strcmp(argv[i], "--max-triangles") && i + 1 < argc) scaling_max_triangles = std::atol(argv[++i]);
    else if (!std::strcmp(argv[i], "--generated")) only_generated = true;
    else if (!std::strcmp(argv[i], "--real")) only_real = true;
    else if (!std::strcmp(argv[i], "--no-stages")) stages = false;
    else if (!std::strcmp(argv[i], "--planarize")) only_planarize = true;
    else if (!std::strcmp(argv[i], "--fabrication")) only_fabrication = true;
    else if (!std::strcmp(argv[i], "--features")) only_features = true;
    else if (!std::strcmp(argv[i], "--alignment")) only_alignment = true;
    else if (!std::strcmp(argv[i], "--guidance")) only_guidance = true;
    else if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) repeats = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) threads = std::max(1, std::atoi(argv[++i]));
    else {
      std::fprintf(stderr, "usage: dupin-bench [--meshes DIR] [--generated|--real] [--no-stages] [--planarize] [--fabrication] [--features] [--alignment] [--guidance] [--repeats N] [--threads N] [--scaling] [--scaling-shape NAME] [--scaling-real] [--scaling-mesh NAME] [--max-triangles N]\n");
      return 2;
    }
  }
  set_parallel_cores(threads);
  if (threads > 1) std::printf("Every run on %d threads (core/parallel.h).\n", threads);
  if (!scaling_mesh.empty()) {  // the real-geometry scaling protocol alone
    bench::print_real_scaling(meshes, scaling_mesh, scaling_max_triangles);
    return 0;
  }
  if (only_guidance) {  // the shared meshes only: generated shapes are the tests'
    print_guidance_table(shared_inputs(meshes), repeats);
    return 0;
  }
  std::vector<Input> inputs, bigger;
  if (!only_real) inputs = generated_inputs();
  if (!only_generated) {
    auto real = shared_inputs(meshes);
    inputs.insert(inputs.end(), real.begin(), real.end());
    bigger = subdivided_inputs(real);
  }
  std::vector<Input> planarize_inputs = inputs;
  planarize_inputs.insert(planarize_inputs.end(), bigger.begin(), bigger.end());
  if (only_planarize) {
    print_planarize_table(planarize_inputs, repeats);
    return 0;
  }
  if (only_fabrication) {
    print_fabrication_table(inputs);
    return 0;
  }
  if (only_alignment) {
    print_alignment_table(inputs);
    return 0;
  }
  if (only_features) {
    print_features_table(inputs);
    return 0;
  }
  std::printf("\n### dupin vs. TPI (times in seconds, distances in %% of the bbox diagonal)\n\n");
  print_header();
  for (auto& in : inputs) {
    PipelineOptions dupin_opt, tpi_opt;
    tpi_opt.method = Method::Tpi;
    run_row(in, dupin_opt, "dupin");
    run_row(in, tpi_opt, "tpi");
  }
  print_planarize_table(planarize_inputs, repeats);
  print_fabrication_table(inputs);
  print_features_table(inputs);
  if (stages) {
    print_stage_header();
    for (auto& in : inputs) run_stage_row(in);
  }
  if (do_scaling) scaling(scaling_shape);
  return 0;
}
