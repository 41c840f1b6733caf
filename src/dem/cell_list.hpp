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

 private:
  std::vector<std::int32_t> fill_;  // scratch, kept so rebuilds do not allocate
};

}  // namespace greenpack
