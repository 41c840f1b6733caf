#include "packing/fcc.hpp"
#include "core/constants.hpp"

#include <cmath>

#include "core/error.hpp"

namespace greenpack {

double fcc_lattice_constant(double phi, double diameter) {
  return diameter * std::cbrt(2.0 * pi / (3.0 * phi));
}

namespace {
constexpr double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
}

FccLattice fcc_lattice(int cells, double phi, double diameter, double density) {
  if (cells < 1) throw Error("packing.cells must be >= 1");
  if (!(phi > 0 && phi < 1)) throw Error("packing.phi must lie in (0, 1)");
  FccLattice l;
  l.cells = cells;
  l.a = fcc_lattice_constant(phi, diameter);
  l.radius = 0.5 * diameter;
  l.mass = sphere_mass(l.radius, density);
  return l;
}

Vec3 FccLattice::site(int ix, int iy, int iz, int b) const {
  return {(ix + basis[b][0]) * a, (iy + basis[b][1]) * a, (iz + basis[b][2]) * a};
}

Vec3 FccLattice::position(std::int64_t id) const {
  const int b = int(id % 4);
  std::int64_t c = id / 4;
  const int ix = int(c % cells);
  c /= cells;
  return site(ix, int(c % cells), int(c / cells), b);
}

std::int64_t FccLattice::id_at(Vec3 x, double tol) const {
  // the sites lie on the half-spacing grid, at the nodes with an even count of odd coordinates
  const std::int64_t m = 2 * std::int64_t(cells);
  std::int64_t h[3];
  const double c[3] = {x.x, x.y, x.z};
  for (int k = 0; k < 3; ++k) {
    const double t = std::round(2 * c[k] / a);
    if (std::fabs(c[k] - 0.5 * a * t) > tol) return -1;
    h[k] = ((std::int64_t(t) % m) + m) % m;
  }
  const int odd = int(h[0] % 2) + int(h[1] % 2) + int(h[2] % 2);
  if (odd % 2) return -1;  // an octahedral hole's node, not a site
  const int b = odd == 0 ? 0 : h[2] % 2 == 0 ? 1 : h[1] % 2 == 0 ? 2 : 3;
  return site_id(int(h[0] / 2), int(h[1] / 2), int(h[2] / 2), b);
}

Packing make_fcc(int cells, double phi, double diameter, double density) { return make_fcc(fcc_lattice(cells, phi, diameter, density)); }

Packing make_fcc(const FccLattice& l) {
  const int cells = l.cells;
  Packing out;
  out.box = l.box();
  std::int64_t id = 0;
  for (int iz = 0; iz < cells; ++iz)
    for (int iy = 0; iy < cells; ++iy)
      for (int ix = 0; ix < cells; ++ix)
        for (int b = 0; b < 4; ++b) out.particles.push_back(l.site(ix, iy, iz, b), l.radius, l.mass, id++);
  return out;
}

double packing_fraction(const Particles& p, const Box& box) {
  double v = 0;
  for (double r : p.radius) v += sphere_volume(r);
  return v / box.volume();
}

}  // namespace greenpack
