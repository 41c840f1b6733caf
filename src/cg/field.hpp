#pragma once
// A coarse-grained stress field on the periodic grid: one array per chosen
// component. Stored whole (x fastest, CgGrid::index) or, for a field with the
// three mirrors through a node (a symmetry-reduced run's), as its octant only
// (FieldLayout); read it at any node through view().
#include <string>
#include <vector>

#include "cg/components.hpp"
#include "cg/field_view.hpp"
#include "cg/grid.hpp"
#include "core/aligned.hpp"

namespace greenpack {

struct StressField {
  CgGrid grid;
  double width = 1.0;                        // Gaussian w
  std::vector<StressComponent> components;
  std::vector<AlignedVector<double>> data;   // data[c]: the whole grid, or the octant (layout)
  FieldLayout layout;

  std::size_t index_of(StressComponent c) const {
    for (std::size_t k = 0; k < components.size(); ++k)
      if (components[k] == c) return k;
    throw Error("stress field has no component " + component_name(c));
  }
  // the stored values of component C (see layout)
  const AlignedVector<double>& operator[](StressComponent c) const { return data[index_of(c)]; }
  // component C at every node of the grid, whatever the layout
  FieldView view(StressComponent c) const { return FieldView(grid, data[index_of(c)].data(), layout, c); }
  // the node values stored per component: n^3, or (n/2 + 1)^3 for an octant
  std::size_t stored_points() const { return layout.stored_points(grid.n); }
};

}  // namespace greenpack
