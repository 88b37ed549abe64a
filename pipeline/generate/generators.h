// Test and demo meshes with known curvature. Each shape documents its parametrisation so tests
// compare against closed forms.
#pragma once
#include <string>
#include <vector>

#include "core/mesh.h"

namespace dupin {

struct GeneratorOptions {
  int resolution = 32;   //!< subdivisions along the main parameter (shape-specific meaning)
  double radius = 1.0;   //!< sphere / cylinder radius, torus tube radius r
  double major_radius = 3.0;  //!< torus R
  double height = 2.0;   //!< cylinder height, patch extents
  double scale = 1.0;    //!< patch half-width for saddles / roofs
  double angle = 60.0;   //!< folded_plate: angle between the two sides' normals at the crease; dome: half-angle of the cap (degrees)
};

//! Names: sphere, ellipsoid, torus, cylinder, capped_cylinder, hyperbolic_paraboloid, monkey_saddle, roof,
//! schwarz_p, canopy, genus2, folded_plate, box, cube, l_roof, disk, annulus, dome, plate. Throws InvalidInput for an unknown name, resolution outside
//! [1, 4096], a non-positive size, or a torus with radius ≥ major_radius. How the options map:
//!   sphere     make_sphere(radius, resolution)
//!   ellipsoid  make_ellipsoid(radius, 0.8·radius, 0.6·radius, resolution)
//!   torus      make_torus(major_radius, radius, resolution, round(resolution·r/(R·√3/2)))
//!   cylinder   make_cylinder(radius, height, resolution, rows so triangles are near-equilateral)
//!   capped_cylinder  make_capped_cylinder(radius, height, resolution, rows and cap rings likewise)
//!   hyperbolic_paraboloid, monkey_saddle, roof, canopy: (scale, resolution)
//!   schwarz_p, genus2: (resolution)
//!   folded_plate  make_folded_plate(scale, resolution, angle)
//!   box           make_box(2·scale, scale, scale, resolution, open top)
//!   cube          make_box(scale, scale, scale, resolution, closed)
//!   l_roof        make_l_roof(scale, resolution)
//!   disk          make_disk(radius, resolution)
//!   annulus       make_annulus(radius / 2, radius, resolution)
//!   dome          make_dome(radius, resolution, angle), angle in (0, 90]
//!   plate         make_plate(2·scale, scale, resolution)
//! All meshes are manifold, welded, consistently oriented (CCW seen from the side the normal
//! points to: outward for closed shapes, +z for height fields), with near-equilateral triangles
//! and valence 6 almost everywhere (so their TPI duals are hexagon-dominant).
TriMesh generate_shape(const std::string& name, const GeneratorOptions& opt = {});
std::vector<std::string> generator_names();

//! Geodesic icosphere |p| = r: every icosahedron face split into k² triangles and projected,
//! frequency k = max(1, resolution / 4); 20k² faces, 10k² + 2 vertices, χ = 2.
//! (resolution 32 → k = 8 → 1280 faces.) Curvature 1/r everywhere.
TriMesh make_sphere(double r, int resolution);
//! Same icosphere scaled: p = (a·x, b·y, c·z) with |(x,y,z)| = 1, i.e. x²/a² + y²/b² + z²/c² = 1.
TriMesh make_ellipsoid(double a, double b, double c, int resolution);
//! p(φ, θ) = ((R + r cos θ) cos φ, (R + r cos θ) sin φ, r sin θ), θ = 0 on the outer equator;
//! n_major vertices around φ, n_minor rings around θ (rounded up to even, ≥ 4), odd rings shifted
//! by half a φ-step. Outward normal (cos θ cos φ, cos θ sin φ, sin θ); K = cos θ / (r (R + r cos θ)).
//! χ = 0, no boundary.
TriMesh make_torus(double R, double r, int n_major, int n_minor);
//! Open cylinder p(φ, z) = (r cos φ, r sin φ, z), z ∈ [−height/2, height/2], n_around vertices per
//! ring, n_along + 1 rings (odd rings shifted half a step). Outward normal, χ = 0, two boundary loops.
TriMesh make_cylinder(double r, double height, int n_around, int n_along);
//! Closed cylinder: make_cylinder's side and two flat disk caps z = ±height/2, ρ ≤ r, each of
//! n_rings concentric rings (ring k at radius r·k/n_rings with about n_around·k/n_rings vertices,
//! the outermost the side's end ring itself) around a centre vertex. Watertight, outward normals
//! (±z on the caps), χ = 2; a 90° crease along each rim.
TriMesh make_capped_cylinder(double r, double height, int n_around, int n_along, int n_rings);
//! Height fields on [−w, w]² sampled on a triangular lattice (n cells along x, round(2n/√3) rows
//! along y, odd rows shifted half a cell): normal points to +z, χ = 1, one boundary loop.
//! z = x·y (K = −1/(1 + x² + y²)²).
TriMesh make_hyperbolic_paraboloid(double half_width, int n);
//! z = x³ − 3xy² (K = −36(x² + y²)/(1 + |∇z|²)², zero only at the origin).
TriMesh make_monkey_saddle(double half_width, int n);
//! z = (w/4)(cos(πx/w) + cos(πy/w)): sign K = sign(cos(πx/w) cos(πy/w)), so elliptic at the
//! centre dome and the four corner bowls, hyperbolic in the four edge-middle regions.
TriMesh make_roof(double half_width, int n);
//! Cell [−π, π]³ of Schwarz P, cos x + cos y + cos z = 0: eight mirrored copies of the octant
//! patch in [0, π]³, each meshed as a polar disk (max(2, n/4) rings) over the plane ⟂ (1,1,1)
//! and lifted onto the surface along (1,1,1). Normal (sin x, sin y, sin z)·sign (away from the
//! cell centre in the +++ octant). Sphere with six holes on the cube faces: χ = −4, six boundary loops.
TriMesh make_schwarz_p(int n);
//! Disk ρ ≤ w in max(1, n/2) concentric rings (6k vertices on ring k), with s = ρ/w, α the polar
//! angle: z = w·(0.3 (1 − s²) + 0.1 s⁵ cos 5α) (a polynomial in x, y: smooth). Normal +z, χ = 1,
//! one boundary loop.
TriMesh make_canopy(double half_width, int n);
//! Flat disk ρ ≤ r in the plane z = 0, the polar rings of make_canopy (max(1, n/2) rings, 6k
//! vertices on ring k). Normal +z, χ = 1, one boundary loop; every curvature 0.
TriMesh make_disk(double r, int n);
//! Flat annulus in z = 0: the rings of make_disk(r_outer, n) (at least 2) from the one nearest
//! r_inner outward (at least one ring dropped, at least one kept). Normal +z, χ = 0, two boundary loops.
TriMesh make_annulus(double r_inner, double r_outer, int n);
//! Spherical cap of radius r and half-angle `half_angle_deg` (its rim on z = 0, apex on +z): the
//! polar rings of make_disk at polar angle θ = ρ·half_angle. Outward normal, χ = 1, one boundary
//! loop, both principal curvatures 1/r.
TriMesh make_dome(double r, int n, double half_angle_deg);
//! Closed genus-2 surface: hull of a 5×3×1 voxel slab with two holes (x ∈ [−2.5, 2.5],
//! y ∈ [−1.5, 1.5], z ∈ [−0.5, 0.5] before smoothing), Loop-subdivided
//! clamp(round(log2(resolution/4)), 1, 6) times (resolution 32 → 3 levels, 6400 faces), then bent
//! by z += 0.1·(x² + y²) so no region is flat. No closed-form curvature; outward normal, χ = −2.
TriMesh make_genus2(int resolution);

//! Shapes with creases (feature curves), on square grids of spacing 2w/n split into right
//! triangles, so every crease runs along mesh edges:
//! z = tan(angle/2)·|x| + 0.15·y²/w on [−w, w]²: one straight crease on x = 0 where the normals
//! of the two sides differ by `angle` (the y² term curves both sides a little). χ = 1.
TriMesh make_folded_plate(double half_width, int n, double angle_deg);
//! The flat rectangle [−a/2, a/2]×[−b/2, b/2] in z = 0 (+z up), n cells along a, round(n·b/a)
//! along b: straight boundary sides with 90° corners. χ = 1.
TriMesh make_plate(double a, double b, int n);
//! The box [0, a]×[0, b]×[0, c], outward normals, 90° creases on its 12 (open: 8) edges; `open`
//! leaves out the top (z = c): χ = 1 with one boundary loop, else χ = 2. Grid spacing
//! min(a, b, c)/n, rounded so every side is a whole number of cells.
TriMesh make_box(double a, double b, double c, int n, bool open);
//! L-shaped roof over [0, 2w]² minus [w, 2w]²: two gabled wings of slope 0.5 whose ridges cross
//! over the corner square, where valley creases run along its diagonals. χ = 1.
TriMesh make_l_roof(double w, int n);

//! `levels` rounds of Loop subdivision (×4 triangles each): Warren's β inside, the cubic
//! B-spline rule on boundary loops. Turns a real mesh into a bigger one of the same smooth shape
//! (the scaling benchmarks). Throws TopologyError on a non-manifold mesh.
TriMesh loop_subdivide(const TriMesh& m, int levels = 1);

}  // namespace dupin
