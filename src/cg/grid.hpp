#pragma once
// The periodic coarse-graining grid: n points per side of the cubic box,
// node (ix, iy, iz) at (ix, iy, iz) * spacing, spacing = L / n. Fields are
// stored x fastest: index ix + n * (iy + n * iz) (numpy: Fortran order, shape
// (n, n, n); VTK ImageData order).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>

#include "core/box.hpp"
#include "core/error.hpp"

namespace greenpack {

// Smallest even m >= n whose prime factors are 2, 3, 5 and 7: sizes FFTW
// transforms fastest.
inline int fft_friendly_size(int n) {
  for (int m = std::max(n, 2);; ++m) {
    if (m % 2) continue;
    int r = m;
    for (int f : {2, 3, 5, 7})
      while (r % f == 0) r /= f;
    if (r == 1) return m;
  }
}

struct CgGrid {
  int n = 0;            // points per side
  double length = 0;    // box side L
  double spacing() const { return length / n; }
  std::size_t points() const { return std::size_t(n) * n * n; }
  std::size_t index(int ix, int iy, int iz) const { return std::size_t(ix) + std::size_t(n) * (iy + std::size_t(n) * iz); }
  Vec3 node(int ix, int iy, int iz) const { return {ix * spacing(), iy * spacing(), iz * spacing()}; }
};

// The grid of at most `max_spacing` between nodes, rounded up to an FFT-friendly size.
inline CgGrid make_grid(const Box& box, double max_spacing) {
  if (!(max_spacing > 0)) throw Error("cg.spacing must be > 0 (got " + std::to_string(max_spacing) + ")");
  const double want = std::ceil(box.length / max_spacing - 1e-9);
  if (want > 4096) throw Error("cg.spacing " + std::to_string(max_spacing) + " needs " + std::to_string(int(want)) +
                               " points per side; at most 4096 are allowed");
  return {fft_friendly_size(int(want)), box.length};
}

}  // namespace greenpack
