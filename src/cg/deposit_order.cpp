#include "cg/deposit_order.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace greenpack {

SlabOrder slab_order(const Branches& lines, int n, double h, int p) {
  std::vector<int> lowest(lines.size());
  int extent = 0;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const ContactRecord& c = *lines[k].first;
    const double z0 = std::floor(std::min(c.xi.z, c.xj.z) / h), z1 = std::floor(std::max(c.xi.z, c.xj.z) / h);
    lowest[k] = wrap_index(long(z0) - p / 2 + 1, n);
    extent = std::max(extent, int(z1 - z0) + p);
  }
  const int thick = extent + 1;
  int slabs = n / thick;
  if (slabs % 2) --slabs;
  if (slabs < 2) slabs = 1;
  std::vector<std::size_t> start(std::size_t(slabs) + 1, 0), order(lines.size());
  auto slab_of = [&](std::size_t k) { return slabs == 1 ? 0 : std::min(lowest[k] / thick, slabs - 1); };
  for (std::size_t k = 0; k < lines.size(); ++k) ++start[std::size_t(slab_of(k)) + 1];
  for (int s = 0; s < slabs; ++s) start[std::size_t(s) + 1] += start[std::size_t(s)];
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < lines.size(); ++k) order[fill[std::size_t(slab_of(k))]++] = k;
  }
  // within a slab, branches in Morton order of their midpoint's 1 d tile, the
  // states interleaved: neighbouring branches reuse the grid rows in cache
  std::vector<std::uint64_t> key(lines.size());
  auto spread = [](std::uint64_t v) {  // 21 bits to every third bit
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
  };
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const ContactRecord& c = *lines[k].first;
    const Vec3 m = (c.xi + c.xj) * 0.5;
    const auto t = [&](double x) { return std::uint64_t(wrap_index(long(std::floor(x)), 1 << 20)); };
    key[k] = spread(t(m.x)) | spread(t(m.y)) << 1 | spread(t(m.z)) << 2;
  }
  for (int s = 0; s < slabs; ++s)
    std::stable_sort(order.begin() + std::ptrdiff_t(start[std::size_t(s)]), order.begin() + std::ptrdiff_t(start[std::size_t(s) + 1]),
                     [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  return {slabs, std::move(start), std::move(order)};
}

}  // namespace greenpack
