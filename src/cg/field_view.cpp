#include "cg/field_view.hpp"

#include <algorithm>
#include <cmath>

namespace greenpack {

FieldView::FieldView(const CgGrid& grid, const double* data, const FieldLayout& layout, StressComponent c)
    : grid_(grid), data_(data), layout_(layout), component_(c) {
  if (!layout_.octant) return;
  const int n = grid.n, half = n / 2;
  m_ = std::size_t(FieldLayout::side(n));
  for (int a = 0; a < 3; ++a) {
    fold_[a].resize(std::size_t(n));
    sign_[a].resize(std::size_t(n));
    const bool odd = odd_in_axis(c, a);
    for (int i = 0; i < n; ++i) {
      const int v = ((i - layout_.centre[a]) % n + n) % n;
      const bool mirrored = v > half;
      fold_[a][std::size_t(i)] = mirrored ? n - v : v;
      // an odd component vanishes on the mirror planes themselves (its octant value there is round-off)
      sign_[a][std::size_t(i)] = !odd ? 1 : (v == 0 || v == half ? 0 : (mirrored ? -1 : 1));
    }
  }
}

const double* FieldView::row(int iy, int iz, double* buf) const {
  const int n = grid_.n;
  if (!layout_.octant) return data_ + (std::size_t(iz) * n + iy) * n;
  const int s = sign_[1][iy] * sign_[2][iz];
  const double* r = data_ + m_ * (std::size_t(fold_[1][iy]) + m_ * std::size_t(fold_[2][iz]));
  for (int ix = 0; ix < n; ++ix) buf[ix] = double(s * sign_[0][ix]) * r[fold_[0][ix]];
  return buf;
}

FieldStats field_stats(const FieldView& f) {
  const CgGrid& g = f.grid();
  const double* v = f.data();
  if (!f.octant()) {
    const std::size_t np = g.points();
    double lo = v[0], hi = v[0], sum = 0;
    for (std::size_t i = 0; i < np; ++i) lo = std::min(lo, v[i]), hi = std::max(hi, v[i]), sum += v[i];
    return {lo, hi, sum / double(np)};
  }
  // An octant node on an axis's mirror planes (v = 0, n/2) stands for 1 node, else for 2. An
  // even component has the same value at them all; an odd one +-value (0 on its mirror planes),
  // so its mean is 0 and its range symmetric.
  const int n = g.n, m = FieldLayout::side(n), half = n / 2;
  bool odd[3], any_odd = false;
  for (int a = 0; a < 3; ++a) any_odd = any_odd || (odd[a] = odd_in_axis(f.component(), a));
  auto weight = [&](int c) { return c == 0 || c == half ? 1.0 : 2.0; };
  double lo = INFINITY, hi = -INFINITY, sum = 0;
  for (int z = 0; z < m; ++z)
    for (int y = 0; y < m; ++y) {
      const double wyz = weight(y) * weight(z);
      const double* r = v + std::size_t(m) * (std::size_t(y) + std::size_t(m) * std::size_t(z));
      for (int x = 0; x < m; ++x) {
        if (!any_odd) {
          lo = std::min(lo, r[x]), hi = std::max(hi, r[x]), sum += weight(x) * wyz * r[x];
          continue;
        }
        const int c[3] = {x, y, z};
        bool plane = false;
        for (int a = 0; a < 3; ++a) plane = plane || (odd[a] && (c[a] == 0 || c[a] == half));
        const double mag = plane ? 0.0 : std::fabs(r[x]);
        lo = std::min(lo, -mag), hi = std::max(hi, mag);
      }
    }
  return {lo, hi, any_odd ? 0.0 : sum / double(g.points())};
}

}  // namespace greenpack
