#include "analysis/dilatation_reference.hpp"
#include "core/constants.hpp"

#include <fftw3.h>
#include <omp.h>

#include <cmath>
#include <algorithm>
#include <cstring>
#include <mutex>

#include "analysis/response_stages.hpp"
#include "cg/fft_stress.hpp"
#include "core/error.hpp"

namespace greenpack {
namespace {


double wrap_delta(double d, double L) { return d - L * std::round(d / L); }

}  // namespace

double fcc_shear_modulus(double kn, double a) {
  const double l = a / std::sqrt(2.0), vp = a * a * a / 4;
  return kn * l * l / vp;  // = 2 kn / a
}

double dilatation_strength_from_swelling(double s, std::size_t cluster_size, double diameter, double a) {
  const double l = a / std::sqrt(2.0), vp = a * a * a / 4;
  return s * diameter * double(cluster_size) * vp / (4 * pi * l);
}

double hemisphere_periodic_factor(double R, double L) { return L > 0 ? 1 + 2 * pi * R * R * R / (3 * L * L * L) : 1.0; }

double strength_from_hemisphere(const std::vector<double>& radius, const std::vector<double>& force, double G, double L) {
  if (radius.empty() || radius.size() != force.size() || !(G > 0)) return NAN;
  double fr = 0, fac = 0;
  for (std::size_t i = 0; i < radius.size(); ++i) {
    fr += force[i] * radius[i];
    fac += hemisphere_periodic_factor(radius[i], L);
  }
  return fr / (4 * pi * G * fac);
}

double periodic_offset(double G, double A, double L) { return -16 * pi * G * A / (3 * L * L * L); }

namespace {

// The octant's reference: the same sum over k, whose terms f(k) are even in each k_a (odd in
// the component's own axes off the diagonal), taken as the 3D cosine/sine series of the octant.
// x - c0 = v h on the octant's nodes, so there is no phase; each odd axis brings a factor i.
std::vector<double> octant_reference(const CgGrid& grid, double w, double amp, StressComponent c) {
  const int n = grid.n, m = FieldLayout::side(n);
  const std::size_t plane = std::size_t(m) * m;
  std::vector<double> a(plane * std::size_t(m), 0.0);
  static const int ia[6] = {0, 1, 2, 0, 1, 0}, ib[6] = {0, 1, 2, 1, 2, 2};
  const int ci = ia[int(c)], cj = ib[int(c)];
  const bool diag = ci == cj;
  bool odd[3];
  int len[3], off[3];
  fftw_r2r_kind kind[3];
  for (int q = 0; q < 3; ++q) {
    odd[q] = odd_in_axis(c, q);
    len[q] = odd[q] ? m - 2 : m;
    off[q] = odd[q] ? 1 : 0;
    kind[q] = odd[q] ? FFTW_RODFT00 : FFTW_REDFT00;
  }
  const double L = grid.length, sign = diag ? 1.0 : -1.0;  // i^2 for the two odd axes
  for (int z = 0; z < len[2]; ++z)
    for (int y = 0; y < len[1]; ++y)
      for (int x = 0; x < len[0]; ++x) {
        const int kx = x + off[0], ky = y + off[1], kz = z + off[2];
        if ((kx == 0 && ky == 0 && kz == 0) || kx == n / 2 || ky == n / 2 || kz == n / 2) continue;  // the mean, Nyquist
        const double k[3] = {2 * pi * kx / L, 2 * pi * ky / L, 2 * pi * kz / L};
        const double k2 = k[0] * k[0] + k[1] * k[1] + k[2] * k[2];
        const double t = (diag ? 1.0 : 0.0) - k[ci] * k[cj] / k2;
        a[std::size_t(z) * plane + std::size_t(y) * m + std::size_t(x)] = sign * amp * std::exp(-k2 * w * w / 4) * t;
      }
  {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    const int dims[3] = {len[2], len[1], len[0]}, embed[3] = {m, m, m};
    const fftw_r2r_kind k3[3] = {kind[2], kind[1], kind[0]};
    fftw_plan plan = fftw_plan_many_r2r(3, dims, 1, a.data(), embed, 1, 0, a.data(), embed, 1, 0, k3, FFTW_ESTIMATE);
    if (!plan) throw Error("FFTW could not plan the dilatation reference transform of the octant");
    fftw_execute(plan);
    fftw_destroy_plan(plan);
  }
  // the transform's values sit at the octant's interior along odd axes: move them there
  if (!diag) {
    std::vector<double> b(a.size(), 0.0);
    for (int z = 0; z < len[2]; ++z)
      for (int y = 0; y < len[1]; ++y)
        for (int x = 0; x < len[0]; ++x)
          b[std::size_t(z + off[2]) * plane + std::size_t(y + off[1]) * m + std::size_t(x + off[0])] =
              a[std::size_t(z) * plane + std::size_t(y) * m + std::size_t(x)];
    a.swap(b);
  }
  return a;
}

}  // namespace

namespace {

// A periodic zero-mean field on the whole grid from its Fourier coefficients: SPECTRAL(k, k2, g)
// gives the coefficient with the Gaussian's factor g, before the source's phase, real or (IMAGINARY)
// i times the value returned; the mean and the Nyquist modes are left out. One inverse FFT.
template <bool Imaginary, class Spectral>
std::vector<double> periodic_field(const CgGrid& grid, Vec3 c0, double w, int threads, const char* what, Spectral spectral) {
  const int n = grid.n;
  const int nt = threads > 0 ? threads : omp_get_max_threads();
  const int nc = n / 2 + 1;  // complex points along x
  const std::size_t row = 2 * std::size_t(nc);  // padded real row
  std::vector<double> a(std::size_t(n) * n * row, 0.0);
  auto* ac = reinterpret_cast<fftw_complex*>(a.data());
  fftw_plan plan;
  {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    plan = fftw_plan_dft_c2r_3d(n, n, n, ac, a.data(), FFTW_ESTIMATE);
    if (!plan) throw Error(std::string("FFTW could not plan the ") + what + " transform");
  }
  const double L = grid.length;
  const bool even = n % 2 == 0;
#pragma omp parallel for schedule(static) num_threads(nt)
  for (int z = 0; z < n; ++z) {
    const int mz = z <= n / 2 ? z : z - n;
    for (int y = 0; y < n; ++y) {
      const int my = y <= n / 2 ? y : y - n;
      fftw_complex* v = ac + (std::size_t(z) * n + y) * nc;
      for (int x = 0; x < nc; ++x) {
        const int mx = x;
        if ((mx == 0 && my == 0 && mz == 0) ||
            (even && (mx == n / 2 || y == n / 2 || z == n / 2))) {  // the mean, and the Nyquist modes
          v[x][0] = v[x][1] = 0;
          continue;
        }
        const double k[3] = {2 * pi * mx / L, 2 * pi * my / L, 2 * pi * mz / L};
        const double k2 = k[0] * k[0] + k[1] * k[1] + k[2] * k[2];
        const double f = spectral(k, k2, std::exp(-k2 * w * w / 4));
        const double ph = -(k[0] * c0.x + k[1] * c0.y + k[2] * c0.z);
        if constexpr (Imaginary) {  // i f e^{i ph}
          v[x][0] = -(f * std::sin(ph));
          v[x][1] = f * std::cos(ph);
        } else {
          v[x][0] = f * std::cos(ph);
          v[x][1] = f * std::sin(ph);
        }
      }
    }
  }
  fftw_execute(plan);
  {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    fftw_destroy_plan(plan);
  }
  // drop the padding: rows move down in order, never over unread data
  for (std::size_t r = 0; r < std::size_t(n) * n; ++r)
    std::memmove(a.data() + r * n, a.data() + r * row, sizeof(double) * std::size_t(n));
  a.resize(grid.points());
  return a;
}

// the component's tensor indices
constexpr int tensor_i[6] = {0, 1, 2, 0, 1, 0}, tensor_j[6] = {0, 1, 2, 1, 2, 2};

}  // namespace

std::vector<double> dilatation_reference(const CgGrid& grid, Vec3 c0, double w, double G, double A, StressComponent c,
                                         int threads, const FieldLayout& layout) {
  if (grid.n < 2) throw Error("dilatation reference: the grid needs at least 2 points per side");
  const double L = grid.length, V = L * L * L;
  if (layout.octant) return octant_reference(grid, w, 8 * pi * G * A / V, c);
  const double amp = 8 * pi * G * A / V;
  const int ci = tensor_i[int(c)], cj = tensor_j[int(c)];
  const double diag = ci == cj ? 1.0 : 0.0;
  return periodic_field<false>(grid, c0, w, threads, "dilatation reference", [&](const double* k, double k2, double g) {
    return amp * g * (diag - k[ci] * k[cj] / k2);  // (amp g) t: the order the reference always had
  });
}

std::vector<double> point_force_reference(const CgGrid& grid, Vec3 c0, double w, double force, StressComponent c, int threads) {
  if (grid.n < 2) throw Error("point-force reference: the grid needs at least 2 points per side");
  const double V = grid.length * grid.length * grid.length;
  const int ci = tensor_i[int(c)], cj = tensor_j[int(c)];
  // sigma^cp_ij(k) = -i (F/V) (k_i delta_jz + k_j delta_iz - k_i k_j k_z / k^2) / k^2
  return periodic_field<true>(grid, c0, w, threads, "point-force reference", [&](const double* k, double k2, double g) {
    const double t = (k[ci] * (cj == 2) + k[cj] * (ci == 2) - k[ci] * k[cj] * k[2] / k2) / k2;
    return -(force / V) * g * t;
  });
}

ShellComparison compare_by_shell(const FieldView& m, const FieldView& ref, Vec3 c0, const std::vector<double>& centres, double sw,
                                 int threads) {
  const CgGrid& grid = m.grid();
  if (ref.grid().n != grid.n || ref.grid().length != grid.length)
    throw Error("dilatation comparison: the reference is not on the measured field's grid");
  const int n = grid.n, nt = threads > 0 ? threads : omp_get_max_threads();
  const double h = grid.spacing(), L = grid.length;
  ShellComparison out;
  out.r = centres;
  // the measured mean, summed per plane in a fixed order
  std::vector<double> plane(n, 0.0);
#pragma omp parallel for schedule(static) num_threads(nt)
  for (int z = 0; z < n; ++z) {
    std::vector<double> buf(static_cast<std::size_t>(n));
    double acc = 0;
    for (int y = 0; y < n; ++y) {
      const double* r = m.row(y, z, buf.data());
      for (int x = 0; x < n; ++x) acc += r[x];
    }
    plane[z] = acc;
  }
  double total = 0;
  for (double x : plane) total += x;
  out.measured_mean = total / double(grid.points());
  // shell index -> position in centres
  int max_index = -1;
  std::vector<int> index_of;
  for (std::size_t k = 0; k < centres.size(); ++k) {
    const int is = int(std::lround(centres[k] / sw - 0.5));
    if (is < 0) throw Error("dilatation comparison: a shell centre below shell_width / 2");
    if (is > max_index) index_of.resize(std::size_t(is) + 1, -1), max_index = is;
    index_of[is] = int(k);
  }
  const std::size_t ns = centres.size();
  std::vector<double> err(std::size_t(n) * ns, 0.0), norm2(std::size_t(n) * ns, 0.0), cross(std::size_t(n) * ns, 0.0),
      mm(std::size_t(n) * ns, 0.0);
#pragma omp parallel for schedule(static) num_threads(nt)
  for (int iz = 0; iz < n; ++iz) {
    const double dz = wrap_delta(iz * h - c0.z, L);
    std::vector<double> mbuf(static_cast<std::size_t>(n)), rbuf(static_cast<std::size_t>(n));
    for (int iy = 0; iy < n; ++iy) {
      const double dy = wrap_delta(iy * h - c0.y, L);
      const double* mrow = m.row(iy, iz, mbuf.data());
      const double* rrow = ref.row(iy, iz, rbuf.data());
      for (int ix = 0; ix < n; ++ix) {
        const double dx = wrap_delta(ix * h - c0.x, L);
        const int is = int(std::sqrt(dx * dx + dy * dy + dz * dz) / sw);
        if (is > max_index || index_of[is] < 0) continue;
        const std::size_t k = std::size_t(iz) * ns + std::size_t(index_of[is]);
        const double v = mrow[ix] - out.measured_mean, d = v - rrow[ix];
        err[k] += d * d;
        norm2[k] += rrow[ix] * rrow[ix];
        cross[k] += v * rrow[ix];
        mm[k] += v * v;
      }
    }
  }
  double et = 0, nt2 = 0, ct = 0, mt = 0;
  for (std::size_t k = 0; k < ns; ++k) {
    double e = 0, q = 0;
    for (int z = 0; z < n; ++z) {
      const std::size_t i = std::size_t(z) * ns + k;
      e += err[i], q += norm2[i], ct += cross[i], mt += mm[i];
    }
    et += e, nt2 += q;
    const double l2 = q > 0 ? std::sqrt(e / q) : NAN;
    out.l2.push_back(l2);
    out.mean_l2 += l2;
    out.max_l2 = std::max(out.max_l2, l2);
  }
  out.mean_l2 = ns ? out.mean_l2 / double(ns) : NAN;
  out.overall_l2 = nt2 > 0 ? std::sqrt(et / nt2) : NAN;
  out.fitted_scale = nt2 > 0 ? ct / nt2 : NAN;
  out.fitted_l2 = nt2 > 0 && ct != 0 ? std::sqrt(std::max(0.0, mt - ct * ct / nt2) / (ct * ct / nt2)) : NAN;
  return out;
}

DilatationResult analyze_dilatation(const AnalysisInput& in, const AnalysisResult& res, const AnalysisParams& p) {
  DilatationResult out;
  out.note = in.reference_note;
  out.shear_modulus = in.shear_modulus;
  out.strength_from_swelling = in.strength_from_swelling;
  out.radius = in.hemisphere_radius;
  out.hemisphere_force = in.hemisphere_force;
  out.radial_force = in.radial_force;
  const std::size_t m = out.radius.size();
  if (m == 0 || out.hemisphere_force.size() != m) {
    if (out.note.empty()) out.note = "no hemisphere forces recorded";
    return out;
  }
  double lo = INFINITY, hi = -INFINITY, sum = 0, sq = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const double fr = out.hemisphere_force[i] * out.radius[i];
    out.force_times_radius.push_back(fr);
    lo = std::min(lo, fr), hi = std::max(hi, fr), sum += fr;
  }
  out.mean_force_times_radius = sum / double(m);
  for (double fr : out.force_times_radius) sq += (fr - out.mean_force_times_radius) * (fr - out.mean_force_times_radius);
  out.force_times_radius_spread = (hi - lo) / std::fabs(out.mean_force_times_radius);
  out.force_times_radius_rel_std = std::sqrt(sq / double(m)) / std::fabs(out.mean_force_times_radius);
  if (out.radial_force.size() == m) {
    double s = 0;
    for (double f : out.radial_force) s += f;
    out.mean_radial_force = s / double(m);
  }
  double fac = 0;
  for (double R : out.radius) fac += hemisphere_periodic_factor(R, in.grid.length);
  out.periodic_factor = fac / double(m);
  const bool point = in.point_force > 0;
  if (!(point || in.shear_modulus > 0) || !(in.width > 0)) {
    if (out.note.empty()) out.note = "no shear modulus or Gaussian width given";
    return out;
  }
  std::vector<double> centres;
  for (const auto& s : res.shells)
    if (s.valid) centres.push_back(s.r);
  // on the measured field's layout (an octant's reference is 1/8 of the whole grid's)
  const FieldLayout& layout = in.sigma_zz.layout();
  if (point && layout.octant) throw Error("the point-force reference is made on the whole grid: a point force runs on the full box");
  if (!point) out.strength = strength_from_hemisphere(out.radius, out.hemisphere_force, in.shear_modulus, in.grid.length);
  const std::vector<double> ref =
      point ? point_force_reference(in.grid, in.origin, in.width, in.point_force, StressComponent::zz, p.threads)
            : dilatation_reference(in.grid, in.origin, in.width, in.shear_modulus, out.strength, StressComponent::zz, p.threads,
                                   layout);
  const FieldView ref_view(in.grid, ref.data(), layout, StressComponent::zz);
  out.shells = compare_by_shell(in.sigma_zz, ref_view, in.origin, centres, p.shell_width, p.threads);
  {  // its profile at the deepest layer, averaged as the layers are; the reference has zero mean,
     // so where the measured profiles keep the box mean (analysis.background = keep) it is added
    AnalysisInput ri = in;
    ri.sigma_zz = ref_view;
    response_stages::Binning B = response_stages::make_binning(ri, p);
    B.sub = p.subtract_background ? 0.0 : -res.background;
    const std::size_t deepest = std::size_t(std::max_element(p.layer_depths.begin(), p.layer_depths.end()) - p.layer_depths.begin());
    out.bottom_profile = response_stages::layer(ri, p, B, deepest, 1.0).profile.mean;
    AnalysisResult map;  // the (rho, z) bins of the measured map, filled from the reference
    response_stages::rho_z_map(response_stages::histogram_pass(ri, p, B), B, map);
    out.rho_z_map = std::move(map.rz_mean);
  }
  out.available = true;
  return out;
}

}  // namespace greenpack
