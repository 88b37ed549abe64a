// The fabrication stage in order: panels, nodes and beams, panel types, cut sheets, statistics.
#include "fabricate/fabricate.h"

#include <algorithm>

namespace dupin {
namespace {

FabricationStatistics edge_statistics(const std::vector<Beam>& beams, double length_tolerance) {
  FabricationStatistics s;
  s.length_tolerance = length_tolerance;
  if (beams.empty()) return s;
  std::vector<double> L;
  for (const auto& b : beams) L.push_back(b.length);
  std::sort(L.begin(), L.end());
  s.edge_length_min = L.front();
  s.edge_length_max = L.back();
  const size_t n = L.size();
  s.edge_length_median = n % 2 ? L[n / 2] : 0.5 * (L[n / 2 - 1] + L[n / 2]);
  s.distinct_lengths = count_distinct(std::move(L), length_tolerance);
  return s;
}

}  // namespace

FabricationResult fabricate(const PolyMesh& m, const FabricateOptions& opt, const CancelToken* cancel) {
  check_options(opt);
  FabricationResult r;
  r.panels = compute_panels(m);
  check_cancel(cancel, "fabricate");
  NodesBeams nb = compute_nodes_beams(m, r.panels);
  r.nodes = std::move(nb.nodes);
  r.beams = std::move(nb.beams);
  const double congruence = opt.congruence_tolerance > 0 ? opt.congruence_tolerance : 1e-3 * mean_edge_length(m);
  r.types = cluster_panels(r.panels, congruence, cancel);
  r.sheets = layout_sheets(r.panels, opt, &r.warnings);
  r.statistics = edge_statistics(r.beams, opt.length_tolerance > 0 ? opt.length_tolerance : congruence);
  r.statistics.congruence_tolerance = congruence;
  r.statistics.panel_types = int(r.types.size());
  return r;
}

}  // namespace dupin
