#include "packing/fcc_wedge.hpp"

#include <algorithm>
#include <numeric>

namespace greenpack {

WedgeSetup fcc_wedge_setup(const FccLattice& l, std::int64_t c0_id, SymmetryKind kind, double tol) {
  const Vec3 c0 = l.position(c0_id);
  const WedgeGeometry geo(kind, l.box(), c0, tol);
  // the wedge spans u in [0, L/2] on each axis: the cells from c0's to half the box beyond it,
  // one more on each side for the sites on its faces (a block of at most the whole box, each cell once)
  const int n = l.cells, span = std::min(n, n / 2 + 3);
  const int c[3] = {int(c0_id / 4 % n), int(c0_id / 4 / n % n), int(c0_id / 4 / n / n)};
  auto cell = [&](int i) { return ((i % n) + n) % n; };
  std::vector<std::int64_t> ids;
  for (int dz = -1; dz < span - 1; ++dz)
    for (int dy = -1; dy < span - 1; ++dy)
      for (int dx = -1; dx < span - 1; ++dx)
        for (int b = 0; b < 4; ++b) {
          const std::int64_t id = l.site_id(cell(c[0] + dx), cell(c[1] + dy), cell(c[2] + dz), b);
          if (geo.outside(geo.offset(l.position(id))) <= tol) ids.push_back(id);
        }
  std::sort(ids.begin(), ids.end());
  Particles reps;
  for (std::int64_t id : ids) reps.push_back(l.position(id), l.radius, l.mass, id);
  return wedge_setup_from_representatives(reps, l.size(), geo, [&](Vec3 x) { return l.id_at(x, tol); });
}

}  // namespace greenpack
