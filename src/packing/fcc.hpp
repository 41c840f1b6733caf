#pragma once
// Face-centred cubic packings: n x n x n conventional cells, N = 4 n^3,
// cubic axes along x, y, z, at a target packing fraction.
#include <cstdint>

#include "core/box.hpp"
#include "core/particles.hpp"
#include "core/vec3.hpp"

namespace greenpack {

struct Packing {
  Particles particles;
  Box box;
};

// Lattice constant of FCC at packing fraction phi for diameter d:
// phi = 4 (pi/6) d^3 / a^3.
double fcc_lattice_constant(double phi, double diameter = 1.0);

// The perfect FCC lattice described, not listed: site id = 4 ((iz n + iy) n + ix) + b for cell
// (ix, iy, iz) and basis b of (0,0,0) (1/2,1/2,0) (1/2,0,1/2) (0,1/2,1/2), at (i + basis) a. A
// symmetry-reduced run generates from it only the sites it simulates.
struct FccLattice {
  int cells = 1;
  double a = 1;               // lattice constant (d)
  double radius = 0.5, mass = 0;
  std::size_t size() const { return 4 * std::size_t(cells) * std::size_t(cells) * std::size_t(cells); }
  Box box() const { return Box{cells * a}; }
  std::int64_t site_id(int ix, int iy, int iz, int b) const { return 4 * ((std::int64_t(iz) * cells + iy) * cells + ix) + b; }
  Vec3 site(int ix, int iy, int iz, int b) const;
  Vec3 position(std::int64_t id) const;
  // The id of the site at x (any periodic image), or -1 when no site lies within tol of x.
  std::int64_t id_at(Vec3 x, double tol) const;
};
FccLattice fcc_lattice(int cells, double phi, double diameter = 1.0, double density = unit_density);

// Perfect FCC of equal spheres (diameter d, mass from density) at phi: every site of fcc_lattice.
Packing make_fcc(int cells, double phi, double diameter = 1.0, double density = unit_density);
Packing make_fcc(const FccLattice& l);

double packing_fraction(const Particles& p, const Box& box);

}  // namespace greenpack
