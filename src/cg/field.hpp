#pragma once
// A coarse-grained stress field on the periodic grid: one array per chosen
// component, each x fastest (CgGrid::index).
#include <string>
#include <vector>

#include "cg/components.hpp"
#include "cg/grid.hpp"
#include "core/aligned.hpp"

namespace greenpack {

struct StressField {
  CgGrid grid;
  double width = 1.0;                        // Gaussian w
  std::vector<StressComponent> components;
  std::vector<AlignedVector<double>> data;   // data[c][grid.index(ix, iy, iz)]

  const AlignedVector<double>& operator[](StressComponent c) const {
    for (std::size_t k = 0; k < components.size(); ++k)
      if (components[k] == c) return data[k];
    throw Error("stress field has no component " + component_name(c));
  }
};

}  // namespace greenpack
