#include "dem/cell_list.hpp"

#include <algorithm>
#include <cmath>

namespace greenpack {

void CellList::build(const std::vector<Vec3>& x, const Box& box, double cutoff) {
  cells_per_side = std::max(1, int(std::floor(box.length / cutoff)));
  cell_size = box.length / cells_per_side;
  const int nc = cells_per_side;
  const std::size_t ncell = std::size_t(nc) * nc * nc;
  const std::size_t n = x.size();
  cell_of.resize(n);
  start.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const int k = cell_of_position(x[i]);
    cell_of[i] = k;
    ++start[k + 1];
  }
  for (std::size_t k = 0; k < ncell; ++k) start[k + 1] += start[k];
  members.resize(n);
  fill_.assign(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) members[fill_[cell_of[i]]++] = std::int32_t(i);
}

int CellList::cell_of_position(Vec3 x) const {
  const double inv = 1.0 / cell_size;
  const int nc = cells_per_side;
  auto c = [&](double v) { return std::clamp(int(v * inv), 0, nc - 1); };
  return cell_index(c(x.x), c(x.y), c(x.z));
}

}  // namespace greenpack
