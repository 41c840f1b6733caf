#pragma once
// The order in which the FFT coarse graining deposits its branches (cg/fft_stress.cpp): slabs
// along z that threads fill without races, and within a slab Morton order for cache reuse.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"

namespace greenpack {

// One branch as the deposit takes it: the contact's ends (xi, and xj = xi - the branch vector),
// the force on i with its state's sign applied (-f for the state that enters with sign -1: the
// negation is exact, so the field is bit for bit the signed deposit's), and its rank: ties of
// the deposit order go by it, so the field does not depend on the order the branches were made in.
struct DepositBranch {
  Vec3 xi, xj, force;
  std::uint64_t rank = 0;
};

// The rank of the contact (ID_I, ID_J) of state STATE (0 or 1) among the sorted lists of two
// states, the first state's first: ids below 2^31 (pair_rank refuses others), 1 + 31 + 31 bits.
constexpr std::int64_t rank_id_limit = std::int64_t(1) << 31;
inline bool rankable(std::int64_t id_i, std::int64_t id_j) { return id_i >= 0 && id_j >= 0 && id_i < rank_id_limit && id_j < rank_id_limit; }
inline std::uint64_t pair_rank(std::uint64_t state, std::int64_t id_i, std::int64_t id_j) {
  return state << 62 | std::uint64_t(id_i) << 31 | std::uint64_t(id_j);
}
inline std::int64_t rank_id_i(std::uint64_t rank) { return std::int64_t((rank >> 31) & (std::uint64_t(rank_id_limit) - 1)); }
inline std::int64_t rank_id_j(std::uint64_t rank) { return std::int64_t(rank & (std::uint64_t(rank_id_limit) - 1)); }

// j mod n in [0, n)
inline int wrap_index(long j, int n) {
  j %= n;
  return int(j < 0 ? j + n : j);
}

struct SlabOrder {
  int slabs = 1;                           // an even number >= 2, or 1
  std::vector<std::size_t> start, order;  // slab s deposits branches order[start[s] .. start[s + 1])
};

// Slabs of node planes for a grid of n points per side, spacing h, splines of order p: a branch
// is dealt to the slab of its lowest node plane and touches at most `extent` planes, so slabs
// thicker than that reach only into the next one; even slabs are then independent, and so are
// odd. Within a slab, branches in Morton order of their midpoint's 1 d tile, ties by rank.
// AT(k) gives branch k of COUNT (a DepositBranch, or anything with xi, xj and rank).
template <class At>
SlabOrder slab_order(std::size_t count, const At& at, int n, double h, int p) {
  std::vector<int> lowest(count);
  int extent = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const auto& c = at(k);
    const double z0 = std::floor(std::min(c.xi.z, c.xj.z) / h), z1 = std::floor(std::max(c.xi.z, c.xj.z) / h);
    lowest[k] = wrap_index(long(z0) - p / 2 + 1, n);
    extent = std::max(extent, int(z1 - z0) + p);
  }
  const int thick = extent + 1;
  int slabs = n / thick;
  if (slabs % 2) --slabs;
  if (slabs < 2) slabs = 1;
  std::vector<std::size_t> start(std::size_t(slabs) + 1, 0), order(count);
  auto slab_of = [&](std::size_t k) { return slabs == 1 ? 0 : std::min(lowest[k] / thick, slabs - 1); };
  for (std::size_t k = 0; k < count; ++k) ++start[std::size_t(slab_of(k)) + 1];
  for (int s = 0; s < slabs; ++s) start[std::size_t(s) + 1] += start[std::size_t(s)];
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < count; ++k) order[fill[std::size_t(slab_of(k))]++] = k;
  }
  lowest = {};
  // within a slab, branches in Morton order of their midpoint's 1 d tile, the
  // states interleaved: neighbouring branches reuse the grid rows in cache
  std::vector<std::uint64_t> key(count), rank(count);
  auto spread = [](std::uint64_t v) {  // 21 bits to every third bit
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
  };
  for (std::size_t k = 0; k < count; ++k) {
    const auto& c = at(k);
    const Vec3 m = (c.xi + c.xj) * 0.5;
    const auto t = [&](double x) { return std::uint64_t(wrap_index(long(std::floor(x)), 1 << 20)); };
    key[k] = spread(t(m.x)) | spread(t(m.y)) << 1 | spread(t(m.z)) << 2;
    rank[k] = c.rank;
  }
  for (int s = 0; s < slabs; ++s)
    std::sort(order.begin() + std::ptrdiff_t(start[std::size_t(s)]), order.begin() + std::ptrdiff_t(start[std::size_t(s) + 1]),
              [&](std::size_t a, std::size_t b) { return key[a] != key[b] ? key[a] < key[b] : rank[a] < rank[b]; });
  return {slabs, std::move(start), std::move(order)};
}

}  // namespace greenpack
