// Scaling protocol on real geometry: a shared mesh Loop-subdivided to sizes from 50k triangles up,
// per stage seconds and the process's peak RSS per size, the server's admission estimate against
// that peak, and the fitted growth exponent of every stage.
#pragma once
#include <filesystem>
#include <string>

namespace dupin::bench {

//! Prints the table for `mesh_name` (a file stem in `meshes`), at each Loop level whose mesh has
//! at most `max_triangles` triangles and at least 40k. Skips with a message when the mesh is absent.
void print_real_scaling(const std::filesystem::path& meshes, const std::string& mesh_name, long max_triangles);

}  // namespace dupin::bench
