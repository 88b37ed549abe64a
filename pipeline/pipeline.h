// The dupin pipeline driver (paper Fig. 7): stages 0–9 in order, each timed, with progress and
// cancellation. The CLI and the server call only this.
#pragma once
#include <string>
#include <vector>

#include "core/cancel.h"
#include "core/mesh.h"
#include "core/option_range.h"
#include "features/features.h"
#include "curvature/metric.h"
#include "extract/extract.h"
#include "fabricate/fabricate.h"
#include "field/field.h"
#include "guidance/guidance.h"
#include "io/validate.h"
#include "measure/measure.h"
#include "param/param.h"
#include "planarize/planarize.h"
#include "reshape/reshape.h"
#include "tpi/tpi.h"

namespace dupin {

enum class Method : uint8_t { Dupin = 0, Tpi = 1 };

enum class StopAfter : uint8_t { Done = 0, Extract, Reshape };

//! Every user-facing option. Defaults are the paper's; ranges are in each stage's table next to its
//! options struct, the driver's own below; `describe_options()` lists them.
struct PipelineOptions {
  Method method = Method::Dupin;
  double hex_size = 0;      //!< hex diameter in model units where flat; 0 → target_faces
  int target_faces = 0;     //!< wanted #hexagons; 0 → automatic (about 0.4 × #triangles, as in the paper's Table 1)
  int max_output_faces = 2'000'000;  //!< refuse (422) before the parametrization when the estimate is above (the server sets it)
  bool deterministic = true;  //!< stable orders and fixed seeds everywhere
  //! Threads this run may use (core/parallel.h): 0 = every core that other runs leave free,
  //! 1 = this thread alone. The output is the same bits whatever the number.
  int threads = 0;
  StopAfter stop_after = StopAfter::Done;
  bool compute_distance = true;  //!< sample the output/input distance (stage 9)
  bool fabrication = false;      //!< run the fabrication stage after stage 9 (PipelineResult::fabrication)
  //! Layout alternative (request parameter variant_seed): changes only the choices the method
  //! leaves free, by the seed's point of a low-discrepancy sequence (variant_choices): the
  //! lattice's translation in the parametrization where no singularity pins it
  //! (ParamOptions::lattice_offset_a/_b) and the field's direction in components no face aligns
  //! (FieldOptions::free_rotation_deg; a given orientation aligns them), the turn of the hexagons
  //! on elliptic faces where it costs no singularity (FieldOptions::elliptic_rotation_deg, the
  //! same angle); where singularities pin the lattice, one integer unknown of the rounding that is
  //! nearly a half-integer goes the other way (ParamOptions::rounding_flip), which moves the cells
  //! around a singularity or a cut.
  //! 0 = the plain layout, bit for bit. The field and the rounding have no random choice to seed.
  int variant = 0;
  ValidateOptions validate;
  GuidanceOptions guidance;  //!< size field, attractors, panel size limits (method dupin)
  //! features.edges are pairs of input vertex indices (into the raw mesh): the driver maps them
  //! through the validation's welds and the component split (features/given_curves.h).
  FeatureOptions features;
  //! Feature curves as polylines of points near the surface (model units), each mapped to a
  //! chain of mesh edges the output follows like a crease (map_feature_polylines).
  std::vector<std::vector<Vec3>> feature_polylines;
  CurvatureOptions curvature;
  MetricOptions metric;
  FieldOptions field;
  ParamOptions param;
  ExtractOptions extract;
  ReshapeOptions reshape;
  PlanarizeOptions planarize;
  TpiOptions tpi;
  FabricateOptions fabricate;
};

//! Largest layout-alternative seed (PipelineOptions::variant): the sequence stays well spread in
//! double precision far beyond it.
inline constexpr int kMaxVariantSeed = 1'000'000'000;

//! What layout alternative `variant` changes (PipelineOptions::variant): the lattice's translation
//! in lattice steps along a and b, the R2 sequence's point n (fractional parts of n/g and n/g²,
//! g³ = g + 1), the free field's and the elliptic faces' turn, 60° times the fractional part of
//! n/φ (golden ratio), and which rounding goes the other way. All zero (no flip) for variant 0.
struct VariantChoices {
  double lattice_offset_a = 0, lattice_offset_b = 0;  //!< in [0, 1)
  double rotation_deg = 0;                            //!< in [0, 60)
  //! ParamOptions::rounding_flip: (n − 1) mod kRoundingChoices, so seeds 1 … 8 flip the eight
  //! integer unknowns nearest a half-integer in turn; −1 for variant 0.
  int rounding_flip = -1;
};
inline constexpr int kRoundingChoices = 8;
VariantChoices variant_choices(int variant);

//! Valid values of the driver's own numeric options (core/option_range.h), by request-parameter name.
inline constexpr OptionRange<PipelineOptions> kPipelineOptionRanges[] = {
    {"hex_size", &PipelineOptions::hex_size, Range::closed(0, 1e12)},
    {"target_faces", &PipelineOptions::target_faces, Range::closed(0, 1e6)},
    {"max_output_faces", &PipelineOptions::max_output_faces, Range::at_least(1), OptionUse::Internal},
    {"threads", &PipelineOptions::threads, Range::closed(0, 1024), OptionUse::Internal},
    {"variant_seed", &PipelineOptions::variant, Range::closed(0, kMaxVariantSeed)},
};
template <>
constexpr std::span<const OptionRange<PipelineOptions>> option_ranges<PipelineOptions>() {
  return kPipelineOptionRanges;
}

struct StageTime {
  std::string stage;
  double seconds = 0;
};

struct PipelineResult {
  PolyMesh mesh;                          //!< in model units
  std::vector<double> planarity_before;   //!< #F paper planarity (%) before planarization
  std::vector<double> planarity;          //!< #F after
  //! #F each face's max distance to the input surface, % of its bbox diagonal (empty when
  //! compute_distance is off)
  std::vector<double> surface_distance;
  //! #F largest distance of a face's vertex from its best-fit plane, model units (what Rhino's
  //! IsPlanar(tol) compares with tol), and the same over the face's diameter
  std::vector<double> plane_distance, plane_distance_relative;
  std::vector<uint8_t> within_tolerance;  //!< #F 1 when plane_distance is within the flatness tolerance
  //! Flatness summary against the requested tolerance (planarize stage), model units.
  struct Flatness {
    double tolerance = 0;           //!< absolute tolerance asked for (model units), 0: relative
    double tolerance_relative = 0;  //!< relative tolerance (fraction of each face's diameter)
    double max = 0, mean = 0;       //!< plane distance, model units
    double max_relative = 0, mean_relative = 0;
    int faces_above = 0;            //!< faces above their tolerance (listed in warnings)
    double fraction_within = 0;     //!< of all faces
    int projection_iterations = 0;  //!< guided-projection steps (summed over components)
    int soft_iterations = 0;        //!< local/global steps (warm start, or the whole stage), summed
    double cpu_seconds = 0;         //!< the stage's CPU time on its thread, summed (robust under load)
    //! exact_planes: vertices put on their planes' intersection, and those left in place
    int exact_vertices = 0, exact_ill_conditioned = 0, exact_over_determined = 0;
  } flatness;
  std::vector<FaceType> face_type;        //!< #F (classify_faces), the types statistics.structure counts
  std::vector<CurvatureClass> face_class; //!< #F curvature class at the face's cell
  MeshStatistics statistics;              //!< measured against the validated input
  ValidationReport validation;
  std::vector<StageTime> times;
  std::vector<std::string> warnings;
  int num_singularities = 0;
  //! Feature curves the output follows (features stage), summed over components.
  struct Features {
    int edges = 0, chains = 0, corners = 0;
    int dropped = 0;       //!< detected edges dropped as noise or as denser than the cells
    bool too_dense = false;
    //! Mesh edges named by features.edges and the feature_polylines' chains (each once), and the
    //! number of polylines mapped.
    int given_edges = 0, given_polylines = 0;
    //! Each polyline's chain as points of the validated input (model units), for drawing.
    std::vector<std::vector<Vec3>> given_chains{};
    //! Every chain the output follows (detected and given, all components) as points of the
    //! validated input, model units; a closed chain repeats its first point.
    std::vector<std::vector<Vec3>> curves{};
  } features;
  //! Curvature analysis of the input (stage 1), per validated input triangle, model units;
  //! empty for method tpi. Same data as `dupin analyze`.
  struct Analysis {
    std::vector<CurvatureClass> face_class;
    std::vector<uint8_t> highly_curved;
    std::vector<double> k_min, k_max;  //!< 1 / model length
    std::vector<Vec3> d_min, d_max;    //!< unit, tangent
  } analysis;
  //! Panels, nodes, beams, panel types and cut sheets of `mesh`, model units; empty unless
  //! PipelineOptions::fabrication.
  FabricationResult fabrication;
  //! Panel diameters (model units) and the faces outside max/min_panel_diameter.
  PanelSizes panel_sizes;
  //! The size guidance's factor range over the input's vertices (1, 1 without a field), and the
  //! floor the output cap raised it to (0 when it did not bind).
  struct Guidance {
    double min_multiplier = 1, max_multiplier = 1, floor = 0;
    int clamped_vertices = 0, limited_faces = 0;
  } guidance;
};

//! Checks every option against its stage's table and rules before any work. Throws InvalidInput
//! naming a request parameter "params.<name>" ("params.a": "metric: a must be in [0.01, 100]
//! (got 1000)"), any other option "<stage>.<name>".
void validate_options(const PipelineOptions& opt);

//! Full pipeline on a raw polygon soup in model units.
PipelineResult run_pipeline(const PolyMesh& raw, const PipelineOptions& opt = {},
                            const ProgressCallback& progress = {}, const CancelToken* cancel = nullptr);

}  // namespace dupin
