// Where dupin-server finds the web viewer it serves at /viewer/ when no folder is configured:
// next to the executable (installed or container layout), else the source tree's build output.
#pragma once
#include <string>
#include <vector>

namespace dupin::server {

//! The viewer's folder relative to the executable's folder, as `cmake --install` and the Docker
//! image lay it out (<prefix>/bin/dupin-server, <prefix>/share/dupin/viewer).
inline constexpr const char* kViewerDirFromExecutable = "../share/dupin/viewer";

//! One folder the default looks at, and how the startup line names it.
struct ViewerDirCandidate {
  std::string path;   //!< absolute, lexically normal
  std::string where;  //!< "next to the executable", "in the source tree"
};

//! The folders looked at, in order: <exe's folder>/../share/dupin/viewer (when `exe` is known,
//! i.e. not ""), then `source_dist` (when not "").
std::vector<ViewerDirCandidate> viewer_dir_candidates(const std::string& exe, const std::string& source_dist);

//! viewer_dir_candidates() of this process (/proc/self/exe) and this build's clients/viewer/dist.
std::vector<ViewerDirCandidate> default_viewer_dir_candidates();

//! The first candidate that is a folder; "" (viewer off) when none is.
std::string first_viewer_dir(const std::vector<ViewerDirCandidate>& candidates);

//! The startup line: where /viewer/ is served from, or that it is off and why. `dir` is the
//! configured folder, `set_by` the flag or variable that set it ("" = the default, found among
//! `candidates`).
std::string describe_viewer_dir(const std::string& dir, const std::string& set_by,
                                const std::vector<ViewerDirCandidate>& candidates);

}  // namespace dupin::server
