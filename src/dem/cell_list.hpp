#pragma once
// Binning of particles into cubic cells of side >= a cutoff (counting sort).
#include <cstdint>
#include <vector>

#include "core/box.hpp"
#include "core/vec3.hpp"

namespace greenpack {

struct CellList {
  int cells_per_side = 1;
  double cell_size = 0;
  std::vector<std::int32_t> start;    // cells^3 + 1 offsets into members
  std::vector<std::int32_t> members;  // particle indices, by cell, ascending index within a cell
  std::vector<std::int32_t> cell_of;  // cell of each particle

  // positions must lie in [0, L) (callers wrap first).
  void build(const std::vector<Vec3>& x, const Box& box, double cutoff);
  int cell_index(int cx, int cy, int cz) const {
    return (cz * cells_per_side + cy) * cells_per_side + cx;
  }
  // Cell of a position in [0, L) (clamped at the faces).
  int cell_of_position(Vec3 x) const;
  // Calls fn(member) for every member of the 27 cells around `cell` (periodic;
  // needs cells_per_side >= 3 so that no cell is visited twice).
  template <class Fn>
  void for_each_near(int cell, Fn&& fn) const {
    const int nc = cells_per_side;
    const int cx = cell % nc, cy = (cell / nc) % nc, cz = cell / (nc * nc);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int k = cell_index((cx + dx + nc) % nc, (cy + dy + nc) % nc, (cz + dz + nc) % nc);
          for (std::int32_t m = start[k]; m < start[k + 1]; ++m) fn(members[m]);
        }
  }

 private:
  std::vector<std::int32_t> fill_;  // scratch, kept so rebuilds do not allocate
};

}  // namespace greenpack
