// Panel types: outlines congruent within a tolerance, rotations and mirror images included
// (docs/fabrication.md "Panel types"); the test itself is measure/congruence.h.
#include <algorithm>

#include "fabricate/fabricate.h"
#include "measure/congruence.h"

namespace dupin {

std::vector<PanelType> cluster_panels(std::vector<Panel>& panels, double tolerance, const CancelToken* cancel) {
  std::vector<std::vector<Vec2>> outlines;
  outlines.reserve(panels.size());
  for (const Panel& p : panels) outlines.push_back(p.outline);
  const std::vector<int> cls = group_congruent(outlines, tolerance, cancel, "fabricate");
  std::vector<PanelType> types;
  for (size_t k = 0; k < panels.size(); ++k) {
    Panel& p = panels[k];
    if (cls[k] == int(types.size())) types.push_back({cls[k], p.id, {}});
    types[cls[k]].panels.push_back(p.id);
    p.type = cls[k];
  }
  return types;
}

int count_distinct(std::vector<double> lengths, double tolerance) {
  std::sort(lengths.begin(), lengths.end());
  int groups = 0;
  double first = 0;
  for (double x : lengths)
    if (groups == 0 || x - first > tolerance) {
      ++groups;
      first = x;
    }
  return groups;
}

}  // namespace dupin
