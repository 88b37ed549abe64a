// Remeshes an OpenMesh mesh with dupin: OpenMesh in, planar hex-dominant OpenMesh out.
// The input here is a generated torus standing in for a mesh the caller already has.
// usage: remesh_openmesh [output.obj]
#include <OpenMesh/Core/IO/MeshIO.hh>  // before any OpenMesh mesh header, as OpenMesh requires

#include <dupin/generate/generators.h>
#include <dupin/io/openmesh.h>
#include <dupin/pipeline.h>

#include <cstdio>
#include <exception>

// Double-precision points, so no coordinate is rounded on the way in or out.
using OmMesh = OpenMesh::PolyMesh_ArrayKernelT<OpenMesh::DefaultTraitsDouble>;

int main(int argc, char** argv) try {
  const dupin::TriMesh torus = dupin::generate_shape("torus", {.resolution = 32});
  const OmMesh input = dupin::to_openmesh<OmMesh>(dupin::to_poly_mesh(torus));

  const dupin::PipelineResult r = dupin::run_pipeline(dupin::from_openmesh(input));
  const OmMesh output = dupin::to_openmesh<OmMesh>(r.mesh);

  const auto& s = r.statistics.structure;
  std::printf("input: %zu vertices, %zu triangles\n", input.n_vertices(), input.n_faces());
  std::printf("output: %zu vertices, %zu faces (%d hexagons), euler %d\n", output.n_vertices(),
              output.n_faces(), s.num_faces - s.num_non_hex, s.euler_characteristic);
  std::printf("largest vertex-to-plane distance %.3g of a face's diameter, Hausdorff %.3f %% of the bbox diagonal\n",
              r.flatness.max_relative, r.statistics.distance.max);
  if (argc > 1 && !OpenMesh::IO::write_mesh(output, argv[1])) {
    std::fprintf(stderr, "remesh_openmesh: cannot write %s\n", argv[1]);
    return 1;
  }
  // A torus keeps χ = 0 and comes out mostly hexagons; anything else means a broken install.
  return s.euler_characteristic == 0 && 2 * s.num_non_hex < s.num_faces ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "remesh_openmesh: %s\n", e.what());
  return 1;
}
