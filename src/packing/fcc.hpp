#pragma once
// Face-centred cubic packings: n x n x n conventional cells, N = 4 n^3,
// cubic axes along x, y, z, at a target packing fraction.
#include <cstdint>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace greenpack {

struct Packing {
  Particles particles;
  Box box;
};

// Lattice constant of FCC at packing fraction phi for diameter d:
// phi = 4 (pi/6) d^3 / a^3.
double fcc_lattice_constant(double phi, double diameter = 1.0);

// Perfect FCC of equal spheres (diameter d, mass from density) at phi.
Packing make_fcc(int cells, double phi, double diameter = 1.0, double density = unit_density);

double packing_fraction(const Particles& p, const Box& box);

}  // namespace greenpack
