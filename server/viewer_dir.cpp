// The web viewer's default folder: relative to the executable, then the source tree.
#include "viewer_dir.h"

#include <filesystem>
#include <system_error>

#ifndef DUPIN_SOURCE_VIEWER_DIR
#define DUPIN_SOURCE_VIEWER_DIR ""
#endif

namespace dupin::server {

namespace fs = std::filesystem;

std::vector<ViewerDirCandidate> viewer_dir_candidates(const std::string& exe, const std::string& source_dist) {
  std::vector<ViewerDirCandidate> c;
  if (!exe.empty())
    c.push_back({(fs::path(exe).parent_path() / kViewerDirFromExecutable).lexically_normal().string(),
                 "next to the executable"});
  if (!source_dist.empty()) c.push_back({fs::path(source_dist).lexically_normal().string(), "in the source tree"});
  return c;
}

std::vector<ViewerDirCandidate> default_viewer_dir_candidates() {
  std::error_code ec;
  // The real file, not a symlink to it: an installed binary is often linked from elsewhere.
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return viewer_dir_candidates(ec ? std::string() : exe.string(), DUPIN_SOURCE_VIEWER_DIR);
}

std::string first_viewer_dir(const std::vector<ViewerDirCandidate>& candidates) {
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::is_directory(c.path, ec)) return c.path;
  }
  return {};
}

std::string describe_viewer_dir(const std::string& dir, const std::string& set_by,
                                const std::vector<ViewerDirCandidate>& candidates) {
  if (dir.empty()) {
    if (!set_by.empty()) return "viewer: off (" + set_by + " is empty)";
    if (candidates.empty()) return "viewer: off (no folder to look in; set DUPIN_VIEWER_DIR)";
    std::string looked;
    for (size_t i = 0; i < candidates.size(); ++i)
      looked += (i == 0 ? "" : i + 1 == candidates.size() ? " or " : ", ") + candidates[i].path;
    return "viewer: off (no built viewer at " + looked +
           "; build it with `cd clients/viewer && npm ci && npm run build`, or set DUPIN_VIEWER_DIR)";
  }
  std::string why = set_by;
  for (const auto& c : candidates)
    if (why.empty() && c.path == dir) why = c.where;
  if (why.empty()) why = "default";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return "viewer: off (" + dir + ", " + why + ", is not a folder)";
  return "viewer: /viewer/ served from " + dir + " (" + why + ")";
}

}  // namespace dupin::server
