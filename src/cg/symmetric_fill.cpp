#include "cg/symmetric_fill.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace greenpack {

std::optional<GridWedge> grid_wedge(const CgGrid& grid, const WedgeGeometry& wedge) {
  if (wedge.group.kind == SymmetryKind::full) return std::nullopt;
  GridWedge w;
  w.permute = wedge.group.kind == SymmetryKind::cubic;
  w.n = grid.n;
  const double c[3] = {wedge.c0.x, wedge.c0.y, wedge.c0.z};
  for (int a = 0; a < 3; ++a) {
    const double t = 2 * c[a] / grid.spacing();
    const double r = std::round(t);
    if (std::fabs(t - r) > 1e-6) return std::nullopt;
    w.twice_centre[a] = int(((long(r) % (2 * grid.n)) + 2 * grid.n) % (2 * grid.n));
  }
  // a permutation maps the node lattice onto itself only if c0 sits alike on every axis
  if (w.permute && ((w.twice_centre[0] - w.twice_centre[1]) % 2 || (w.twice_centre[1] - w.twice_centre[2]) % 2))
    return std::nullopt;
  return w;
}

bool components_closed(const std::vector<StressComponent>& comps, SymmetryKind kind) {
  if (kind != SymmetryKind::cubic) return true;
  auto has = [&](StressComponent c) { return std::find(comps.begin(), comps.end(), c) != comps.end(); };
  using S = StressComponent;
  const int diag = has(S::xx) + has(S::yy) + has(S::zz), off = has(S::xy) + has(S::yz) + has(S::xz);
  return (diag == 0 || diag == 3) && (off == 0 || off == 3);
}

std::vector<StressComponent> component_closure(const std::vector<StressComponent>& comps, SymmetryKind kind) {
  std::vector<StressComponent> out = comps;
  if (kind != SymmetryKind::cubic) return out;
  auto has = [&](StressComponent c) { return std::find(out.begin(), out.end(), c) != out.end(); };
  using S = StressComponent;
  for (const auto& set : {std::vector<S>{S::xx, S::yy, S::zz}, std::vector<S>{S::xy, S::yz, S::xz}}) {
    bool any = false;
    for (S c : set) any = any || has(c);
    if (any)
      for (S c : set)
        if (!has(c)) out.push_back(c);
  }
  return out;
}

namespace {

StressComponent component_of(int a, int b) {
  if (a > b) std::swap(a, b);
  static const StressComponent table[3][3] = {{StressComponent::xx, StressComponent::xy, StressComponent::xz},
                                              {StressComponent::xy, StressComponent::yy, StressComponent::yz},
                                              {StressComponent::xz, StressComponent::yz, StressComponent::zz}};
  return table[a][b];
}

std::pair<int, int> axes_of(StressComponent c) {
  switch (c) {
    case StressComponent::xx: return {0, 0};
    case StressComponent::yy: return {1, 1};
    case StressComponent::zz: return {2, 2};
    case StressComponent::xy: return {0, 1};
    case StressComponent::yz: return {1, 2};
    case StressComponent::xz: return {0, 2};
  }
  return {0, 0};
}


// Per permutation p (p[a]: the representative's axis that axis a takes), listed by the code
// p0 * 9 + p1 * 3 + p2: for each target component, the index of its source component.
std::vector<std::vector<int>> permutation_sources(const std::vector<StressComponent>& comps) {
  const std::size_t nc = comps.size();
  std::vector<int> index_of(6, -1);
  for (std::size_t k = 0; k < nc; ++k) index_of[std::size_t(comps[k])] = int(k);
  std::vector<std::vector<int>> source(27);
  for (int p0 = 0; p0 < 3; ++p0)
    for (int p1 = 0; p1 < 3; ++p1)
      for (int p2 = 0; p2 < 3; ++p2) {
        if (p0 == p1 || p1 == p2 || p0 == p2) continue;
        const int p[3] = {p0, p1, p2};
        auto& s = source[std::size_t(p0 * 9 + p1 * 3 + p2)];
        for (std::size_t k = 0; k < nc; ++k) {
          const auto [a, b] = axes_of(comps[k]);
          s.push_back(index_of[std::size_t(component_of(p[a], p[b]))]);
        }
      }
  return source;
}

// rank of each axis by its offset, descending, ties by axis: p[a] is where axis a's offset
// goes in the representative
void rank_axes(const int m[3], int p[3]) {
  p[0] = (m[1] > m[0]) + (m[2] > m[0]);
  p[1] = (m[0] >= m[1]) + (m[2] > m[1]);
  p[2] = (m[0] >= m[2]) + (m[1] >= m[2]);
}

}  // namespace

void fill_from_wedge(const GridWedge& w, const std::vector<StressComponent>& comps, const std::vector<double*>& grids,
                     std::size_t row, std::size_t plane, int threads) {
  const int n = w.n;
  // per axis and node index: |m| and the sign of m, m = 2 i - T folded into (-n, n]
  std::vector<int> mag[3], sgn[3];
  for (int a = 0; a < 3; ++a) {
    mag[a].resize(std::size_t(n));
    sgn[a].resize(std::size_t(n));
    for (int i = 0; i < n; ++i) {
      int m = ((2 * i - w.twice_centre[a]) % (2 * n) + 2 * n) % (2 * n);
      if (m > n) m -= 2 * n;
      mag[a][std::size_t(i)] = std::abs(m);
      sgn[a][std::size_t(i)] = m < 0 ? -1 : 1;
    }
  }
  // the node index on axis a of the offset |m| (same parity as T_a)
  auto node_of = [&](int a, int m) { return ((m + w.twice_centre[a]) / 2) % n; };
  const std::size_t nc = comps.size();
  const std::vector<std::vector<int>> source = permutation_sources(comps);
  // per component k: the axes (a, b) whose signs it takes
  std::vector<int> ca(nc), cb(nc);
  for (std::size_t k = 0; k < nc; ++k) std::tie(ca[k], cb[k]) = axes_of(comps[k]);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y) {
      const int mz = mag[2][std::size_t(z)], my = mag[1][std::size_t(y)];
      for (int x = 0; x < n; ++x) {
        const int m[3] = {mag[0][std::size_t(x)], my, mz};
        // representative offsets r (descending when permuting) and p[a]: the
        // position of axis a's |m| in r, so m_a = s_a r_{p[a]}
        int p[3] = {0, 1, 2};
        if (w.permute) rank_axes(m, p);
        int r[3];
        for (int a = 0; a < 3; ++a) r[p[a]] = m[a];
        const int rx = node_of(0, r[0]), ry = node_of(1, r[1]), rz = node_of(2, r[2]);
        if (rx == x && ry == y && rz == z) continue;  // a representative
        const int s[3] = {sgn[0][std::size_t(x)], sgn[1][std::size_t(y)], sgn[2][std::size_t(z)]};
        const std::size_t to = std::size_t(z) * plane + std::size_t(y) * row + std::size_t(x);
        const std::size_t from = std::size_t(rz) * plane + std::size_t(ry) * row + std::size_t(rx);
        const int* src = source[std::size_t(p[0] * 9 + p[1] * 3 + p[2])].data();
        for (std::size_t k = 0; k < nc; ++k)
          grids[k][to] = double(s[ca[k]] * s[cb[k]]) * grids[std::size_t(src[k])][from];
      }
    }
}

std::optional<FieldLayout> octant_layout(const GridWedge& w) {
  FieldLayout l;
  l.octant = true;
  for (int a = 0; a < 3; ++a) {
    if (w.twice_centre[a] % 2) return std::nullopt;
    l.centre[a] = w.twice_centre[a] / 2;
  }
  if (w.n < 8 || w.n % 2) return std::nullopt;  // (the sine series needs interior nodes)
  return l;
}

void fill_octant_from_wedge(const std::vector<StressComponent>& comps, std::vector<AlignedVector<double>>& grids, int m,
                            int threads) {
  const std::size_t nc = comps.size(), plane = std::size_t(m) * m;
  const std::vector<std::vector<int>> source = permutation_sources(comps);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int z = 0; z < m; ++z)
    for (int y = 0; y < m; ++y)
      for (int x = 0; x < m; ++x) {
        if (x >= y && y >= z) continue;  // the closed wedge: deposited
        const int v[3] = {x, y, z};
        int p[3], r[3];
        rank_axes(v, p);
        for (int a = 0; a < 3; ++a) r[p[a]] = v[a];
        const std::size_t to = std::size_t(z) * plane + std::size_t(y) * m + std::size_t(x);
        const std::size_t from = std::size_t(r[2]) * plane + std::size_t(r[1]) * m + std::size_t(r[0]);
        const int* src = source[std::size_t(p[0] * 9 + p[1] * 3 + p[2])].data();
        for (std::size_t k = 0; k < nc; ++k) grids[k][to] = grids[std::size_t(src[k])][from];
      }
}

}  // namespace greenpack
