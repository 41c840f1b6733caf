#pragma once
// Where a field's node values are stored, and one component read at any node.
//
// A field with the three mirrors through a grid node c (u_a -> -u_a about c0 = c h:
// the response of a symmetry-reduced run, cubic or octant, whose c0 is a node) is
// held on its octant only: the nodes v_a = (i_a - c_a) mod n in [0, n/2] per axis,
// side m = n/2 + 1, 1/8 of the grid (the periodic box puts a second mirror at
// v_a = n/2). Node i reads octant node fold(v), fold(v) = v for v <= n/2 and n - v
// past it; a component odd in axis a (xy, yz, xz) changes sign once per axis of its
// own in which the node was mirrored, and is zero on that axis's mirror planes.
#include <array>
#include <cstddef>
#include <vector>

#include "cg/components.hpp"
#include "cg/grid.hpp"

namespace greenpack {

struct FieldLayout {
  bool octant = false;
  std::array<int, 3> centre{0, 0, 0};  // c, in nodes (octant only)
  static int side(int n) { return n / 2 + 1; }
  std::size_t stored_points(int n) const {
    const std::size_t s = octant ? std::size_t(side(n)) : std::size_t(n);
    return s * s * s;
  }
};

// Whether component C is odd under the mirror of axis A (0 x, 1 y, 2 z).
inline bool odd_in_axis(StressComponent c, int a) {
  switch (c) {
    case StressComponent::xy: return a != 2;
    case StressComponent::yz: return a != 0;
    case StressComponent::xz: return a != 1;
    default: return false;
  }
}

// One component of a field, read at node (ix, iy, iz) of the whole periodic grid.
class FieldView {
 public:
  FieldView() = default;
  // a whole grid, x fastest
  FieldView(const CgGrid& grid, const double* whole) : FieldView(grid, whole, FieldLayout{}, StressComponent::zz) {}
  FieldView(const CgGrid& grid, const double* data, const FieldLayout& layout, StressComponent c);

  const CgGrid& grid() const { return grid_; }
  bool octant() const { return layout_.octant; }
  const FieldLayout& layout() const { return layout_; }
  const double* data() const { return data_; }
  StressComponent component() const { return component_; }

  double at(int ix, int iy, int iz) const {
    if (!layout_.octant) return data_[grid_.index(ix, iy, iz)];
    return double(sign_[0][ix] * sign_[1][iy] * sign_[2][iz]) *
           data_[std::size_t(fold_[0][ix]) + m_ * (std::size_t(fold_[1][iy]) + m_ * std::size_t(fold_[2][iz]))];
  }
  // the row (iy, iz), x = 0 .. n-1: in the field itself, or copied into BUF (n values)
  const double* row(int iy, int iz, double* buf) const;

 private:
  CgGrid grid_;
  const double* data_ = nullptr;
  FieldLayout layout_;
  StressComponent component_ = StressComponent::zz;
  std::size_t m_ = 0;
  std::vector<int> fold_[3], sign_[3];  // per axis and node: the octant coordinate, and +-1 (0 on an odd axis's mirror planes)
};

// The smallest, largest and mean value over every node of the grid (an octant's nodes
// weighted by the nodes they stand for).
struct FieldStats {
  double min = 0, max = 0, mean = 0;
};
FieldStats field_stats(const FieldView& f);

}  // namespace greenpack
