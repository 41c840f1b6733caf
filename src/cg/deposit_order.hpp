#pragma once
// The order in which the FFT coarse graining deposits its branches (cg/fft_stress.cpp): slabs
// along z that threads fill without races, and within a slab Morton order for cache reuse.
#include <cstddef>
#include <utility>
#include <vector>

#include "dem/contact_forces.hpp"

namespace greenpack {

// every branch to deposit with the sign of its state
using Branches = std::vector<std::pair<const ContactRecord*, double>>;

// j mod n in [0, n)
inline int wrap_index(long j, int n) {
  j %= n;
  return int(j < 0 ? j + n : j);
}

struct SlabOrder {
  int slabs = 1;                           // an even number >= 2, or 1
  std::vector<std::size_t> start, order;  // slab s deposits lines[order[start[s] .. start[s + 1])]
};

// Slabs of node planes for a grid of n points per side, spacing h, splines of order p: a branch
// is dealt to the slab of its lowest node plane and touches at most `extent` planes, so slabs
// thicker than that reach only into the next one; even slabs are then independent, and so are
// odd. Within a slab, branches in Morton order of their midpoint's 1 d tile.
SlabOrder slab_order(const Branches& lines, int n, double h, int p);

}  // namespace greenpack
