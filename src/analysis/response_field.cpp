// The field stages of the response analysis: binning, the box mean, the one pass over the
// nodes, the (rho, z) map, the layers and the references on the deepest one.
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "analysis/response_stages.hpp"

namespace greenpack::response_stages {

namespace {

// Least-squares amplitude of basis g for data y with weights w, and the
// relative L2 error of amplitude a.
double fit_amplitude(const std::vector<double>& y, const std::vector<double>& g, const std::vector<double>& w) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < y.size(); ++i) num += w[i] * y[i] * g[i], den += w[i] * g[i] * g[i];
  return den > 0 ? num / den : 0.0;
}
double l2_error(const std::vector<double>& y, const std::vector<double>& ref, const std::vector<double>& w) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < y.size(); ++i) num += w[i] * (y[i] - ref[i]) * (y[i] - ref[i]), den += w[i] * ref[i] * ref[i];
  return den > 0 ? std::sqrt(num / den) : 0.0;
}

}  // namespace

Binning make_binning(const AnalysisInput& in, const AnalysisParams& p) {
  Binning B;
  const CgGrid& g = in.grid;
  B.n = g.n;
  B.L = g.length, B.h = g.spacing(), B.half = 0.5 * B.L;
  B.bw = p.profile_bin > 0 ? p.profile_bin : B.h;
  B.threads = p.threads > 0 ? p.threads : omp_get_max_threads();
  // angle bins centred on k * angle_bin, k = -K..K, one on the axis; the
  // outermost bins also take the few degrees left up to +-90
  B.K = std::max(1, int(std::floor(90.0 / p.angle_bin - 0.5 + 1e-9)));
  B.nangle = 2 * B.K + 1;
  B.axis_bin = B.K;
  B.nrho = int(std::ceil(B.half / B.bw)), B.nzb = int(std::ceil(B.half / B.bw)) + 1;
  B.nshell = int(std::ceil(B.half * std::sqrt(3.0) / p.shell_width));
  B.use_half = p.halves == "fold" ? -1 : (p.halves == "upper" ? 0 : 1);
  B.limit = p.scan_limit > 0 ? std::min(p.scan_limit, B.half) : B.half;
  return B;
}

// The uniform part: the mean over the box, summed in fixed blocks.
double box_mean(const AnalysisInput& in, const Binning& B) {
  const int n = B.n;
  std::vector<double> part(plane_blocks, 0.0);
#pragma omp parallel for schedule(static) num_threads(B.threads)
  for (int b = 0; b < plane_blocks; ++b) {
    std::vector<double> buf(static_cast<std::size_t>(n));
    for (int z = b * n / plane_blocks; z < (b + 1) * n / plane_blocks; ++z) {
      double acc = 0;
      for (int y = 0; y < n; ++y) {
        const double* s = in.sigma_zz.row(y, z, buf.data());
        for (int x = 0; x < n; ++x) acc += s[x];
      }
      part[b] += acc;
    }
  }
  double total = 0;
  for (double x : part) total += x;
  return total / double(in.grid.points());
}

// One pass over the nodes: the (rho, z) map per half and the angular scan's sums.
Histograms histogram_pass(const AnalysisInput& in, const AnalysisParams& p, const Binning& B) {
  const int n = B.n, nrho = B.nrho, nzb = B.nzb, nshell = B.nshell, nangle = B.nangle, K = B.K;
  const double L = B.L, h = B.h, bw = B.bw, sub = B.sub;
  std::vector<Histograms> blocks(plane_blocks, Histograms(nrho, nzb, nshell, nangle));
#pragma omp parallel for schedule(dynamic, 1) num_threads(B.threads)
  for (int b = 0; b < plane_blocks; ++b) {
    Histograms& H = blocks[b];
    std::vector<double> buf(static_cast<std::size_t>(n));
    for (int iz = b * n / plane_blocks; iz < (b + 1) * n / plane_blocks; ++iz) {
      const double dz = wrap_delta(iz * h - in.origin.z, L);
      const int hf = dz >= 0 ? 0 : 1;
      const double depth = std::fabs(dz);
      if (B.use_half >= 0 && hf != B.use_half) continue;
      for (int iy = 0; iy < n; ++iy) {
        const double dy = wrap_delta(iy * h - in.origin.y, L);
        const double* s = in.sigma_zz.row(iy, iz, buf.data());
        for (int ix = 0; ix < n; ++ix) {
          const double dx = wrap_delta(ix * h - in.origin.x, L);
          const double v = s[ix] - sub;
          const double rho = std::sqrt(dx * dx + dy * dy);
          // depth bins centred on multiples of bw: the node planes, which sit at
          // k h about a c0 on a node, never straddle a bin edge by round-off
          const int ir = int(rho / bw), izb = int(depth / bw + 0.5);
          if (ir < nrho && izb < nzb) {
            const std::size_t k = (std::size_t(hf) * nrho + ir) * nzb + izb;
            H.rz_sum[k] += v;
            H.rz_count[k] += 1;
          }
          const double r = std::sqrt(rho * rho + depth * depth);
          const int is = int(r / p.shell_width);
          if (is >= nshell || r == 0) continue;
          const double theta = std::atan2(rho, depth) * deg * (dx < 0 ? -1 : 1);
          const int ia = std::clamp(int(std::lround(theta / p.angle_bin)) + K, 0, nangle - 1);
          const std::size_t k = std::size_t(is) * nangle + ia;
          H.scan_sum[k] += v;
          H.scan_sq[k] += v * v;
          H.scan_count[k] += 1;
        }
      }
    }
  }
  Histograms H(nrho, nzb, nshell, nangle);
  for (const auto& b : blocks) H.add(b);
  return H;
}

// The (rho, z) map and the symmetry diagnostic (upper against lower half).
void rho_z_map(const Histograms& H, const Binning& B, AnalysisResult& res) {
  const int nrho = B.nrho, nzb = B.nzb, use_half = B.use_half;
  res.rz_nrho = nrho;
  res.rz_nz = nzb;
  res.rz_bin = B.bw;
  double dsq = 0, msq = 0;
  for (int ir = 0; ir < nrho; ++ir)
    for (int iz = 0; iz < nzb; ++iz) {
      const std::size_t ku = (std::size_t(0) * nrho + ir) * nzb + iz, kl = (std::size_t(1) * nrho + ir) * nzb + iz;
      const double cu = H.rz_count[ku], cl = H.rz_count[kl];
      const double count = use_half < 0 ? cu + cl : (use_half == 0 ? cu : cl);
      const double sum = use_half < 0 ? H.rz_sum[ku] + H.rz_sum[kl] : (use_half == 0 ? H.rz_sum[ku] : H.rz_sum[kl]);
      const double rho = (ir + 0.5) * B.bw, z = iz * B.bw;
      res.rz_rho.push_back(rho);
      res.rz_z.push_back(z);
      res.rz_count.push_back(count);
      res.rz_mean.push_back(count > 0 ? sum / count : std::nan(""));
      if (cu > 0 && cl > 0 && std::hypot(rho, z) <= B.limit) {
        const double mu = H.rz_sum[ku] / cu, ml = H.rz_sum[kl] / cl;
        dsq += (mu - ml) * (mu - ml);
        msq += 0.25 * (mu + ml) * (mu + ml);
      }
    }
  res.asymmetry = msq > 0 ? std::sqrt(dsq / msq) : 0.0;
}

// One layer: the xy map at depth z_l (linear interpolation between node planes), its
// circular profile, single or twin peak, FWHM.
LayerResult layer(const AnalysisInput& in, const AnalysisParams& p, const Binning& B, std::size_t l, double delta_b_over_z) {
  const int n = B.n, nrho = B.nrho, use_half = B.use_half;
  const double L = B.L, h = B.h, bw = B.bw, sub = B.sub;
  auto sample_z = [&](int ix, int iy, double z) {
    const double u = z / h;
    const double f = std::floor(u);
    const double t = u - f;
    const int z0 = int(((long(f) % n) + n) % n), z1 = (z0 + 1) % n;
    return (1 - t) * in.sigma_zz.at(ix, iy, z0) + t * in.sigma_zz.at(ix, iy, z1);
  };
  LayerResult lr;
  lr.name = p.layer_names[l];
  lr.depth = p.layer_depths[l] * B.half;
  const std::size_t cols = std::size_t(n) * n;
  lr.map_x.resize(cols);
  lr.map_y.resize(cols);
  lr.map.resize(cols);
  lr.map_upper.resize(cols);
  lr.map_lower.resize(cols);
  std::vector<double> psum(nrho, 0.0), psq(nrho, 0.0), pcount(nrho, 0.0);
  double ad = 0, am = 0;
  for (int iy = 0; iy < n; ++iy)
    for (int ix = 0; ix < n; ++ix) {
      const std::size_t c = std::size_t(iy) * n + ix;
      const double dx = wrap_delta(ix * h - in.origin.x, L), dy = wrap_delta(iy * h - in.origin.y, L);
      const double up = sample_z(ix, iy, in.origin.z + lr.depth) - sub, lo = sample_z(ix, iy, in.origin.z - lr.depth) - sub;
      const double v = use_half < 0 ? 0.5 * (up + lo) : (use_half == 0 ? up : lo);
      lr.map_x[c] = dx;
      lr.map_y[c] = dy;
      lr.map[c] = v;
      lr.map_upper[c] = up;
      lr.map_lower[c] = lo;
      ad += (up - lo) * (up - lo);
      am += 0.25 * (up + lo) * (up + lo);
      const int ir = int(std::hypot(dx, dy) / bw);
      if (ir < nrho) psum[ir] += v, psq[ir] += v * v, pcount[ir] += 1;
    }
  lr.asymmetry = am > 0 ? std::sqrt(ad / am) : 0.0;
  for (int ir = 0; ir < nrho; ++ir) {
    if (pcount[ir] == 0) continue;
    const double m = psum[ir] / pcount[ir];
    const double var = pcount[ir] > 1 ? std::max(0.0, (psq[ir] - pcount[ir] * m * m) / (pcount[ir] - 1)) : 0.0;
    lr.profile.x.push_back((ir + 0.5) * bw);
    lr.profile.mean.push_back(m);
    lr.profile.stderr_.push_back(std::sqrt(var / pcount[ir]));
    lr.profile.count.push_back(pcount[ir]);
  }
  const Profile& pr = lr.profile;
  std::size_t k = 0;
  for (std::size_t i = 0; i < pr.mean.size(); ++i)
    if (pr.mean[i] > pr.mean[k]) k = i;
  lr.peak_rho = pr.x[k];
  lr.peak_value = pr.mean[k];
  lr.axis_value = pr.mean[0];
  const double tol = std::max(p.tolerance_errors * std::hypot(pr.stderr_[k], pr.stderr_[0]),
                              p.tolerance_fraction * std::fabs(pr.mean[k]));
  lr.twin_peak = k > 0 && pr.mean[k] - pr.mean[0] > tol;
  if (!lr.twin_peak && pr.mean[0] > 0) {
    const double halfmax = 0.5 * pr.mean[0];
    for (std::size_t i = 1; i < pr.mean.size(); ++i)
      if (pr.mean[i] < halfmax) {
        const double t = (pr.mean[i - 1] - halfmax) / (pr.mean[i - 1] - pr.mean[i]);
        lr.fwhm = 2 * (pr.x[i - 1] + t * (pr.x[i] - pr.x[i - 1]));
        break;
      }
    lr.fwhm_ratio = lr.fwhm / (delta_b_over_z * lr.depth);
  }
  return lr;
}

// The references on the deepest layer: Boussinesq at F_app and fitted, the fitted centre of
// dilatation; and the response class there.
void bottom_references(const AnalysisInput& in, AnalysisResult& res) {
  const LayerResult& bottom = res.bottom_layer();
  res.response = bottom.twin_peak ? "twin-peak" : "single-peak";
  const Profile& pr = bottom.profile;
  std::vector<double> gb, gd, w = pr.count;
  for (double rho : pr.x) {
    gb.push_back(boussinesq_zz(1.0, rho, bottom.depth));
    gd.push_back(dilatation_zz(1.0, rho, bottom.depth));
  }
  auto scaled = [](const std::vector<double>& v, double a) {
    std::vector<double> o(v);
    for (double& x : o) x *= a;
    return o;
  };
  const double F = in.apparent_force;
  res.boussinesq.values = scaled(gb, F);
  res.boussinesq.amplitude_ratio = F > 0 ? pr.mean[0] / res.boussinesq.values[0] : 0.0;
  res.boussinesq.l2_error = F > 0 ? l2_error(pr.mean, res.boussinesq.values, w) : 0.0;
  res.boussinesq.fitted = fit_amplitude(pr.mean, gb, w);
  res.boussinesq.fitted_l2_error = l2_error(pr.mean, scaled(gb, res.boussinesq.fitted), w);
  res.dilatation.fitted = fit_amplitude(pr.mean, gd, w);
  res.dilatation.values = scaled(gd, res.dilatation.fitted);
  res.dilatation.fitted_l2_error = l2_error(pr.mean, res.dilatation.values, w);
  res.better_reference = res.dilatation.fitted_l2_error < res.boussinesq.fitted_l2_error ? "dilatation" : "boussinesq";
}

}  // namespace greenpack::response_stages
