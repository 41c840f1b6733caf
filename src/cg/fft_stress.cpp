#include "cg/fft_stress.hpp"
#include "cg/deposit_order.hpp"
#include "core/constants.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <array>
#include <optional>

#include <fftw3.h>
#include <omp.h>

#include "cg/bspline.hpp"
#include "cg/quadrature.hpp"
#include "cg/symmetric_fill.hpp"

namespace greenpack {

namespace {

// In-place r2c storage of one component: rows padded to 2 (n/2 + 1) reals,
// planes padded to a multiple of 8 reals so every plane keeps the 64-byte
// alignment of the first (FFTW's new-array execute needs equal alignment).
struct PaddedLayout {
  std::size_t row, plane, total;
  explicit PaddedLayout(int n)
      : row(std::size_t(n) + 2), plane((std::size_t(n) * row + 7) / 8 * 8), total(plane * std::size_t(n)) {}
};

// Where the deposit lands. The whole grid, in the padded r2c layout: a row of
// the local box wraps at n; rows of up to `narrow` nodes that do not wrap are
// updated at that fixed width (the extra nodes get + 0 within the same padded
// row, which no other thread touches) so the loops have no scalar tails.
struct WholeGridSink {
  static constexpr int narrow = 16;
  int n;
  PaddedLayout lay;
  std::vector<AlignedVector<double>>& grids;

  void add_row(long x_lo, long y_node, long z_node, int side, const double* row, const double* moment, std::size_t nc) const {
    const int x0 = wrap_index(x_lo, n), y = wrap_index(y_node, n), z = wrap_index(z_node, n);
    const bool fixed = side <= narrow && x0 + narrow <= int(lay.row);
    const int split = std::min(side, n - x0);  // nodes before the row wraps
    const std::size_t off = std::size_t(z) * lay.plane + std::size_t(y) * lay.row;
    for (std::size_t k = 0; k < nc; ++k) {
      double* g = grids[k].data() + off;
      const double m = moment[k];
      if (fixed) {
        double* gx = g + x0;
#pragma omp simd
        for (int a = 0; a < narrow; ++a) gx[a] += m * row[a];
      } else {
        for (int a = 0; a < split; ++a) g[x0 + a] += m * row[a];
        for (int a = split; a < side; ++a) g[a - split] += m * row[a];
      }
    }
  }
};

// The octant of a field with the three mirrors through node c (cg/field_view.hpp): only
// the nodes with v_a = (i_a - c_a) mod n <= n/2 are kept, the rest of the deposit is dropped
// (those nodes read their mirror images).
struct OctantSink {
  int n;
  std::array<int, 3> centre;
  std::vector<AlignedVector<double>>& grids;

  void add_row(long x_lo, long y_node, long z_node, int side, const double* row, const double* moment, std::size_t nc) const {
    const int half = n / 2, m = half + 1;
    const int vz = wrap_index(z_node - centre[2], n), vy = wrap_index(y_node - centre[1], n);
    if (vz > half || vy > half) return;
    const std::size_t off = std::size_t(m) * (std::size_t(vy) + std::size_t(m) * std::size_t(vz));
    const int vx0 = wrap_index(x_lo - centre[0], n);
    for (std::size_t k = 0; k < nc; ++k) {
      double* g = grids[k].data() + off;
      const double mk = moment[k];
      for (int a = 0, vx = vx0; a < side; ++a, vx = vx + 1 == n ? 0 : vx + 1)
        if (vx <= half) g[vx] += mk * row[a];
    }
  }
};

// The deposition of one branch's Gauss-Legendre points, all chosen
// components. Each point's weight is a tensor product wx (x) wy (x) wz, so a
// branch is gathered first into rows of a small local box,
//   row(y, z)[x] = sum_q wq wz_q(z) wy_q(y) wx_q(x),
// and each grid row is then updated once per component (Sink::add_row): no
// overlapping read-modify-writes from neighbouring points, contiguous x rows
// that vectorise. The spline order is a template parameter so all loops unroll.
template <int P, class Sink>
struct Depositor {
  static constexpr int max_box = 32;  // local box side, in nodes
  static constexpr int max_q = 32;
  static constexpr int narrow = WholeGridSink::narrow;
  double inv_h;
  const QuadratureRule& rule;
  const std::vector<StressComponent>& comps;
  const Sink& sink;

  void deposit(const DepositBranch& c) const {
    const Vec3 b = c.xi - c.xj;  // the branch runs from xi to xj = xi - b
    double moment[6];
    for (std::size_t k = 0; k < comps.size(); ++k) moment[k] = contact_moment(c.force, b, comps[k]);
    segment(c.xi, b, 0.0, 1.0, moment);
  }

  // the part s in [s0, s0 + ds] of the branch xi - s b
  void segment(Vec3 xi, Vec3 b, double s0, double ds, const double* moment) const {
    const int nq = int(rule.s.size());
    long first[3][max_q];
    double w[3][max_q][P];
    long lo[3], hi[3];
    for (int q = 0; q < nq; ++q) {
      const Vec3 x = xi - b * (s0 + ds * rule.s[q]);
      const double u[3] = {x.x * inv_h, x.y * inv_h, x.z * inv_h};
      for (int d = 0; d < 3; ++d) {
        const double fl = std::floor(u[d]);
        bspline_weights(u[d] - fl, P, w[d][q]);
        first[d][q] = long(fl) - P / 2 + 1;
        lo[d] = q ? std::min(lo[d], first[d][q]) : first[d][q];
        hi[d] = q ? std::max(hi[d], first[d][q]) : first[d][q];
      }
    }
    int side[3];
    for (int d = 0; d < 3; ++d) side[d] = int(hi[d] - lo[d]) + P;
    if (side[0] > max_box || side[1] > max_box || side[2] > max_box) {  // a long branch: halve it
      segment(xi, b, s0, 0.5 * ds, moment);
      segment(xi, b, s0 + 0.5 * ds, 0.5 * ds, moment);
      return;
    }
    // x weights of each point spread over the local box's x range (zero past it)
    const int width = side[0] <= narrow ? narrow : side[0];
    alignas(64) double wx[max_q][max_box];
    for (int q = 0; q < nq; ++q) {
      for (int a = 0; a < max_box; ++a) wx[q][a] = 0.0;
      for (int a = 0; a < P; ++a) wx[q][first[0][q] - lo[0] + a] = w[0][q][a];
    }
    alignas(64) double row[max_box];
    for (int cz = 0; cz < side[2]; ++cz) {
      for (int cy = 0; cy < side[1]; ++cy) {
        bool any = false;
        for (int a = 0; a < max_box; ++a) row[a] = 0.0;
        for (int q = 0; q < nq; ++q) {
          const long az = lo[2] + cz - first[2][q], ay = lo[1] + cy - first[1][q];
          if (az < 0 || az >= P || ay < 0 || ay >= P) continue;
          const double cq = ds * rule.weight[q] * w[2][q][az] * w[1][q][ay];
          any = true;
          if (width == narrow) {
#pragma omp simd
            for (int a = 0; a < narrow; ++a) row[a] += cq * wx[q][a];
          } else {
            for (int a = 0; a < width; ++a) row[a] += cq * wx[q][a];
          }
        }
        if (any) sink.add_row(lo[0], lo[1] + cy, lo[2] + cz, side[0], row, moment, comps.size());
      }
    }
  }
};

template <int P, class Sink, class At>
void deposit_all(double h, const Sink& sink, const QuadratureRule& rule, const std::vector<StressComponent>& comps, const At& at,
                 const SlabOrder& so, int nt) {
  const Depositor<P, Sink> dep{1.0 / h, rule, comps, sink};
  for (int phase = 0; phase < 2; ++phase) {
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
    for (int s = phase; s < so.slabs; s += 2)
      for (std::size_t m = so.start[s]; m < so.start[s + 1]; ++m) dep.deposit(at(so.order[m]));
    if (so.slabs == 1) break;
  }
}

// the deposit of branch AT(k) for each k of SO, with splines of order P
template <class Sink, class At>
void deposit_with(int p, double h, const Sink& sink, const QuadratureRule& rule, const std::vector<StressComponent>& comps,
                  const At& at, const SlabOrder& so, int nt) {
  switch (p) {
    case 2: deposit_all<2>(h, sink, rule, comps, at, so, nt); break;
    case 4: deposit_all<4>(h, sink, rule, comps, at, so, nt); break;
    case 6: deposit_all<6>(h, sink, rule, comps, at, so, nt); break;
    case 8: deposit_all<8>(h, sink, rule, comps, at, so, nt); break;
    default: deposit_all<10>(h, sink, rule, comps, at, so, nt); break;
  }
}

}  // namespace

std::mutex& fftw_planner_mutex() {
  static std::mutex m;  // the FFTW planner is not thread-safe
  return m;
}

int auto_line_points(double longest_branch, double width) {
  return std::clamp(std::max(5, int(std::ceil(3.0 + 1.5 * longest_branch / width))), 1, 32);
}

namespace {

// phi^(k) / window(k) along one axis at k = 2 pi m / L, for the index m = 0 .. n-1 of an
// n-point transform (m > n/2 standing for m - n): the 3D factor is the product over the axes
// (so the smoothing is separable, and the octant's cosine and sine transforms apply it too).
std::vector<double> axis_multiplier(int n, const Box& box, const FftParams& params) {
  std::vector<double> g1(static_cast<std::size_t>(n));
  for (int m = 0; m < n; ++m) {
    const int ms = m <= n / 2 ? m : m - n;
    const double k = 2 * pi * ms / box.length;
    g1[std::size_t(m)] = std::exp(-k * k * params.width * params.width / 4) / bspline_window(ms, n, params.spline_order);
  }
  return g1;
}

// The deposited grids smoothed in Fourier space: each multiplied by the Gaussian's transform over
// the B-spline window (the deconvolution of the deposit), and the padding dropped.
void smooth_in_fourier(std::vector<AlignedVector<double>>& grids, const CgGrid& grid, const Box& box, const PaddedLayout& lay,
                       const FftParams& params, int nt) {
  const int n = grid.n;
  const std::vector<double> g1 = axis_multiplier(n, box, params);
  const double inv_volume = 1.0 / box.volume();

  fftw_plan plane_fwd, plane_bwd, col_fwd, col_bwd;
  {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    double* a = grids[0].data();
    auto* ac = reinterpret_cast<fftw_complex*>(a);
    const int dims[2] = {n, n}, rembed[2] = {n, int(lay.row)}, cembed[2] = {n, int(lay.row / 2)};
    plane_fwd = fftw_plan_many_dft_r2c(2, dims, 1, a, rembed, 1, int(lay.plane), ac, cembed, 1, int(lay.plane / 2),
                                       FFTW_ESTIMATE);
    plane_bwd = fftw_plan_many_dft_c2r(2, dims, 1, ac, cembed, 1, int(lay.plane / 2), a, rembed, 1, int(lay.plane),
                                       FFTW_ESTIMATE);
    const int len[1] = {n}, embed[1] = {n};
    const int cols = int(lay.row / 2);
    col_fwd = fftw_plan_many_dft(1, len, cols, ac, embed, int(lay.plane / 2), 1, ac, embed, int(lay.plane / 2), 1,
                                 FFTW_FORWARD, FFTW_ESTIMATE | FFTW_UNALIGNED);
    col_bwd = fftw_plan_many_dft(1, len, cols, ac, embed, int(lay.plane / 2), 1, ac, embed, int(lay.plane / 2), 1,
                                 FFTW_BACKWARD, FFTW_ESTIMATE | FFTW_UNALIGNED);
    if (!plane_fwd || !plane_bwd || !col_fwd || !col_bwd) throw Error("FFTW could not plan the coarse-graining transforms");
  }

  for (auto& grid_c : grids) {
    double* a = grid_c.data();
    auto* ac = reinterpret_cast<fftw_complex*>(a);
#pragma omp parallel for schedule(static) num_threads(nt)
    for (int z = 0; z < n; ++z) {
      double* plane = a + std::size_t(z) * lay.plane;
      fftw_execute_dft_r2c(plane_fwd, plane, reinterpret_cast<fftw_complex*>(plane));
    }
#pragma omp parallel for schedule(static) num_threads(nt)
    for (int ky = 0; ky < n; ++ky) {
      fftw_complex* col = ac + std::size_t(ky) * (lay.row / 2);
      fftw_execute_dft(col_fwd, col, col);
      for (int kz = 0; kz < n; ++kz) {
        fftw_complex* v = col + std::size_t(kz) * (lay.plane / 2);
        const double gyz = g1[ky] * g1[kz];
        for (int kx = 0; kx <= n / 2; ++kx) {
          const double f = g1[kx] * gyz * inv_volume;
          v[kx][0] *= f;
          v[kx][1] *= f;
        }
      }
      fftw_execute_dft(col_bwd, col, col);
    }
#pragma omp parallel for schedule(static) num_threads(nt)
    for (int z = 0; z < n; ++z) {
      double* plane = a + std::size_t(z) * lay.plane;
      fftw_execute_dft_c2r(plane_bwd, reinterpret_cast<fftw_complex*>(plane), plane);
    }
    // drop the padding: rows move down in order, never over unread data
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        std::memmove(a + (std::size_t(z) * n + y) * n, a + std::size_t(z) * lay.plane + std::size_t(y) * lay.row,
                     sizeof(double) * std::size_t(n));
    grid_c.resize(grid.points());
  }
  {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    for (fftw_plan pl : {plane_fwd, plane_bwd, col_fwd, col_bwd}) fftw_destroy_plan(pl);
  }
}


// The octant grids (cg/field_view.hpp) smoothed alike. A field even about the mirror planes
// v = 0 and v = n/2 of an axis has the cosine series of its octant line, an odd one the sine
// series of its interior (v = 1 .. n/2 - 1; zero on the planes): FFTW's REDFT00 and RODFT00.
// Their index j is the frequency j (sine: j + 1), and each is its own inverse with the same
// factor n as the complex transform, so multiplying by the same per-axis factor over V gives
// the whole grid's smoothed field on the octant, at 1/8 of its memory and time.
void smooth_octant(std::vector<AlignedVector<double>>& grids, const std::vector<StressComponent>& comps, const CgGrid& grid,
                   const Box& box, const FftParams& params, int nt) {
  const int n = grid.n, m = FieldLayout::side(n);
  const std::size_t plane = std::size_t(m) * m;
  const std::vector<double> g1 = axis_multiplier(n, box, params);
  const double inv_volume = 1.0 / box.volume();
  for (std::size_t c = 0; c < grids.size(); ++c) {
    bool odd[3];
    int len[3], off[3];
    fftw_r2r_kind kind[3];
    for (int a = 0; a < 3; ++a) {
      odd[a] = odd_in_axis(comps[c], a);
      len[a] = odd[a] ? m - 2 : m;
      off[a] = odd[a] ? 1 : 0;
      kind[a] = odd[a] ? FFTW_RODFT00 : FFTW_REDFT00;
    }
    double* a = grids[c].data();
    double* first = a + std::size_t(off[2]) * plane + std::size_t(off[1]) * m + std::size_t(off[0]);
    fftw_plan planes, cols;
    {
      std::lock_guard<std::mutex> lock(fftw_planner_mutex());
      const int dims[2] = {len[1], len[0]}, embed[2] = {m, m};
      const fftw_r2r_kind pk[2] = {kind[1], kind[0]};
      planes = fftw_plan_many_r2r(2, dims, 1, first, embed, 1, 0, first, embed, 1, 0, pk, FFTW_ESTIMATE | FFTW_UNALIGNED);
      const int zlen[1] = {len[2]}, zembed[1] = {int(m)};
      cols = fftw_plan_many_r2r(1, zlen, len[0], first, zembed, int(plane), 1, first, zembed, int(plane), 1, &kind[2],
                                FFTW_ESTIMATE | FFTW_UNALIGNED);
      if (!planes || !cols) throw Error("FFTW could not plan the coarse-graining transforms of the octant");
    }
    auto all_planes = [&] {
#pragma omp parallel for schedule(static) num_threads(nt)
      for (int z = 0; z < len[2]; ++z) {
        double* pl = first + std::size_t(z) * plane;
        fftw_execute_r2r(planes, pl, pl);
      }
    };
    all_planes();
#pragma omp parallel for schedule(static) num_threads(nt)
    for (int y = 0; y < len[1]; ++y) {
      double* col = first + std::size_t(y) * m;
      fftw_execute_r2r(cols, col, col);
      const double gy = g1[std::size_t(y + off[1])];
      for (int z = 0; z < len[2]; ++z) {
        double* v = col + std::size_t(z) * plane;
        const double gyz = gy * g1[std::size_t(z + off[2])] * inv_volume;
        for (int x = 0; x < len[0]; ++x) v[x] *= g1[std::size_t(x + off[0])] * gyz;
      }
      fftw_execute_r2r(cols, col, col);
    }
    all_planes();
    {
      std::lock_guard<std::mutex> lock(fftw_planner_mutex());
      fftw_destroy_plan(planes);
      fftw_destroy_plan(cols);
    }
    // an odd component is zero on its mirror planes (what it held there was the deposit's round-off)
    if (odd[0] || odd[1] || odd[2]) {
#pragma omp parallel for schedule(static) num_threads(nt)
      for (int z = 0; z < m; ++z)
        for (int y = 0; y < m; ++y)
          for (int x = 0; x < m; ++x) {
            const int v[3] = {x, y, z};
            bool plane_node = false;
            for (int q = 0; q < 3; ++q) plane_node = plane_node || (odd[q] && (v[q] == 0 || v[q] == m - 1));
            if (plane_node) a[std::size_t(z) * plane + std::size_t(y) * m + std::size_t(x)] = 0.0;
          }
    }
  }
}

}  // namespace

// A node takes weight from points within p/2 nodes per axis.
WedgeReach wedge_reach(const FftParams& params, const Box& box) {
  return {params.symmetry, std::sqrt(3.0) * 0.5 * params.spline_order * make_grid(box, params.spacing).spacing() + 1e-6};
}

// The wedge's distance function is 1-Lipschitz, so a branch whose nearer end lies farther than
// the reach plus half its length contributes nothing to a node of the closed wedge. (The
// offsets fold at L/4 beyond the wedge: in boxes too small for that to be safe every branch is
// deposited, which the fill does not mind.)
bool deposits_wedge_only(const FftParams& params, const Box& box, const std::vector<StressComponent>& components, double longest) {
  return params.symmetry && components_closed(components, params.symmetry->group.kind) &&
         wedge_reach(params, box).reach + longest < 0.25 * box.length;
}

bool WedgeReach::operator()(Vec3 xi, Vec3 xj) const {
  const double near = std::min(wedge->outside(wedge->offset(xi)), wedge->outside(wedge->offset(xj)));
  return !(near > reach + 0.5 * norm(xi - xj));
}

namespace {

void check_fft_params(const std::vector<StressComponent>& components, const FftParams& params) {
  if (!(params.width > 0)) throw Error("cg.width must be > 0 (got " + std::to_string(params.width) + ")");
  if (params.spline_order < 2 || params.spline_order > max_spline_order || params.spline_order % 2)
    throw Error("cg.spline_order must be even, 2.." + std::to_string(max_spline_order) + " (got " +
                std::to_string(params.spline_order) + ")");
  if (components.empty() || components.size() > 6) throw Error("cg.components must name 1 to 6 components");
}

// The field of the COUNT branches AT(k) (each a DepositBranch), LONGEST the longest branch of
// all the states': deposited (on the octant, filled from the wedge, where the group allows),
// smoothed.
template <class At>
StressField field_of_branches(std::size_t count, const At& at, double longest, const Box& box,
                              const std::vector<StressComponent>& components, const FftParams& params, double t_start,
                              FftTimings* timings) {
  const QuadratureRule rule = gauss_legendre(params.line_points > 0 ? params.line_points
                                                                    : auto_line_points(longest, params.width));
  const CgGrid grid = make_grid(box, params.spacing);
  const int n = grid.n, p = params.spline_order;
  if (n < p) throw Error("cg grid of " + std::to_string(n) + " points per side is smaller than cg.spline_order");
  const double h = grid.spacing();
  const int nt = params.threads > 0 ? params.threads : omp_get_max_threads();
  const PaddedLayout lay(n);

  // the group's fill, where it applies (see FftParams::symmetry)
  std::optional<GridWedge> fill;
  if (params.symmetry && components_closed(components, params.symmetry->group.kind))
    fill = grid_wedge(grid, *params.symmetry);
  const SlabOrder so = slab_order(count, at, n, h, p);
  std::optional<FieldLayout> octant;
  if (fill && !params.keep_whole_grid) octant = octant_layout(*fill);
  std::vector<AlignedVector<double>> grids(components.size());
  if (octant) {
    // the octant only: deposited (what falls outside it is dropped), filled from the wedge, smoothed
    const std::size_t stored = octant->stored_points(n);
    for (auto& g : grids) g.assign(stored, 0.0);
    deposit_with(p, h, OctantSink{n, octant->centre, grids}, rule, components, at, so, nt);
    if (fill->permute) fill_octant_from_wedge(components, grids, FieldLayout::side(n), nt);
  } else {
    for (auto& g : grids) {
      g.resize(lay.total);  // uninitialised: zeroed below by all threads (first touch of ~1 GB)
      double* a = g.data();
#pragma omp parallel for schedule(static) num_threads(nt)
      for (int z = 0; z < n; ++z) std::memset(a + std::size_t(z) * lay.plane, 0, lay.plane * sizeof(double));
    }
    deposit_with(p, h, WholeGridSink{n, lay, grids}, rule, components, at, so, nt);
    if (fill) {
      std::vector<double*> ptr;
      for (auto& g : grids) ptr.push_back(g.data());
      fill_from_wedge(*fill, components, ptr, lay.row, lay.plane, nt);
    }
  }
  const double t_deposited = omp_get_wtime();
  if (octant)
    smooth_octant(grids, components, grid, box, params, nt);
  else
    smooth_in_fourier(grids, grid, box, lay, params, nt);
  if (timings)
    *timings = {t_deposited - t_start, omp_get_wtime() - t_deposited, int(rule.s.size()), so.slabs, fill.has_value(), count};
  StressField field;
  field.grid = grid;
  field.width = params.width;
  field.components = components;
  field.data = std::move(grids);
  if (octant) field.layout = *octant;
  return field;
}

}  // namespace

StressField fft_stress(const std::vector<SignedContacts>& states, const Box& box,
                       const std::vector<StressComponent>& components, const FftParams& params,
                       FftTimings* timings) {
  const double t_start = omp_get_wtime();
  check_fft_params(components, params);
  double longest = params.longest_branch;
  for (const auto& st : states) {
    if (st.sign != 1.0 && st.sign != -1.0)  // (the sign goes onto the force: exact for +-1 only)
      throw Error("fft_stress: a state's sign must be +1 or -1 (got " + std::to_string(st.sign) + ")");
    for (const auto& c : *st.contacts) longest = std::max(longest, norm(c.xi - c.xj));
  }
  // every branch of every state, in order, with its sign; with the fill only
  // those that reach the wedge (deposits_wedge_only)
  std::optional<WedgeReach> select;
  if (deposits_wedge_only(params, box, components, longest)) select = wedge_reach(params, box);
  std::vector<std::pair<const ContactRecord*, double>> lines;
  for (const auto& st : states)
    for (const auto& c : *st.contacts)
      if (!select || (*select)(c.xi, c.xj)) lines.push_back({&c, st.sign});
  // ties of the deposit order in the order given
  auto at = [&](std::size_t k) {
    const ContactRecord& c = *lines[k].first;
    return DepositBranch{c.xi, c.xj, c.force * lines[k].second, std::uint64_t(k)};
  };
  return field_of_branches(lines.size(), at, longest, box, components, params, t_start, timings);
}

StressField fft_stress(std::vector<DepositBranch> branches, const Box& box, const std::vector<StressComponent>& components,
                       const FftParams& params, FftTimings* timings) {
  const double t_start = omp_get_wtime();
  check_fft_params(components, params);
  double longest = params.longest_branch;
  for (const auto& b : branches) longest = std::max(longest, norm(b.xi - b.xj));
  if (deposits_wedge_only(params, box, components, longest)) {
    const WedgeReach select = wedge_reach(params, box);
    std::erase_if(branches, [&](const DepositBranch& b) { return !select(b.xi, b.xj); });
  }
  auto at = [&](std::size_t k) -> const DepositBranch& { return branches[k]; };
  return field_of_branches(branches.size(), at, longest, box, components, params, t_start, timings);
}

}  // namespace greenpack
