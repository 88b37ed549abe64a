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
};

//! Names: sphere, ellipsoid, torus, cylinder, hyperbolic_paraboloid, monkey_saddle, roof,
//! schwarz_p, canopy, genus2. Throws InvalidInput for an unknown name.
TriMesh generate_shape(const std::string& name, const GeneratorOptions& opt = {});
std::vector<std::string> generator_names();

TriMesh make_sphere(double r, int resolution);             //!< icosphere, subdivision level ~ resolution
TriMesh make_ellipsoid(double a, double b, double c, int resolution);
TriMesh make_torus(double R, double r, int n_major, int n_minor);  //!< (R + r cos θ) around z
TriMesh make_cylinder(double r, double height, int n_around, int n_along);  //!< open, axis z
TriMesh make_hyperbolic_paraboloid(double half_width, int n);      //!< z = x·y on [-w, w]²
TriMesh make_monkey_saddle(double half_width, int n);               //!< z = x³ − 3xy²
TriMesh make_roof(double half_width, int n);        //!< height field with elliptic and hyperbolic regions
TriMesh make_schwarz_p(int n);                       //!< one cell of cos x + cos y + cos z = 0
TriMesh make_canopy(double half_width, int n);       //!< disk-topology wavy canopy
TriMesh make_genus2(int resolution);                 //!< closed genus-2 surface

}  // namespace dupin
