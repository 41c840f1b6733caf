// The scan stages of the response analysis: the angular scan's shells and peaks, the
// anisotropic zone and xi_mu, theta_mu, and the other two crossover lengths.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "analysis/response_stages.hpp"
#include "core/error.hpp"

namespace greenpack::response_stages {

namespace {

struct Peak {
  double theta = 0, value = 0, se = 0;
};

// The peak of y over bins [lo, hi] (inclusive), refined by a parabola through
// the peak bin and its neighbours; theta clamped to the side's range.
Peak side_peak(const double* y, const double* se, const std::vector<double>& centres, int lo, int hi, double bin,
               double theta_lo, double theta_hi) {
  int k = lo;
  for (int i = lo; i <= hi; ++i)
    if (y[i] > y[k]) k = i;
  Peak p{centres[k], y[k], se ? se[k] : 0.0};
  const int n = int(centres.size());
  if (k > 0 && k < n - 1) {
    const double a = y[k - 1], b = y[k], c = y[k + 1];
    const double den = a - 2 * b + c;
    if (den < 0) {
      const double delta = std::clamp(0.5 * (a - c) / den, -0.5, 0.5);
      p.theta = centres[k] + delta * bin;
      p.value = b - 0.25 * (a - c) * delta;
    }
  }
  p.theta = std::clamp(p.theta, theta_lo, theta_hi);
  return p;
}

// The two side peaks of one angular profile y (standard errors se, or none), the difference
// D between them and the axis, its tolerance and whether the layer is anisotropic.
void shell_peaks(const double* y, const double* se, const std::vector<double>& centres, const AnalysisParams& p,
                 const Binning& B, ShellResult& s) {
  const Peak left = side_peak(y, se, centres, 0, B.axis_bin, p.angle_bin, -90.0, 0.0);
  const Peak right = side_peak(y, se, centres, B.axis_bin, B.nangle - 1, p.angle_bin, 0.0, 90.0);
  s.theta_left = left.theta;
  s.theta_right = right.theta;
  s.theta_max = 0.5 * (std::fabs(left.theta) + right.theta);
  s.sigma_peak = 0.5 * (left.value + right.value);
  s.sigma_axis = y[B.axis_bin];
  s.difference = s.sigma_peak - s.sigma_axis;
  const double se_peak = se ? 0.5 * std::hypot(left.se, right.se) : 0.0;
  const double se_axis = se ? se[B.axis_bin] : 0.0;
  s.tolerance = std::max(p.tolerance_errors * std::hypot(se_peak, se_axis), p.tolerance_fraction * std::fabs(s.sigma_peak));
  s.anisotropic = s.theta_max > p.angle_bin && s.difference > s.tolerance;
}

}  // namespace

// The angular scan: per-shell means and errors, each valid shell's peaks and scores.
// Returns the valid shells, innermost first.
std::vector<ShellResult*> angular_scan(const AnalysisInput& in, const AnalysisParams& p, const Binning& B,
                                       const Histograms& H, AnalysisResult& res) {
  const int nangle = B.nangle;
  for (int ia = 0; ia < nangle; ++ia) res.angle_centres.push_back((ia - B.K) * p.angle_bin);
  for (int is = 0; is < B.nshell; ++is) res.shell_r.push_back((is + 0.5) * p.shell_width);
  res.scan_mean.assign(H.scan_sum.size(), std::nan(""));
  res.scan_stderr.assign(H.scan_sum.size(), std::nan(""));
  res.scan_count = H.scan_count;
  for (std::size_t k = 0; k < H.scan_sum.size(); ++k) {
    const double c = H.scan_count[k];
    if (c == 0) continue;
    const double m = H.scan_sum[k] / c;
    res.scan_mean[k] = m;
    res.scan_stderr[k] = c > 1 ? std::sqrt(std::max(0.0, (H.scan_sq[k] - c * m * m) / (c - 1)) / c) : 0.0;
  }
  res.r_min = in.source_radius + p.r_min_offset;
  for (int is = 0; is < B.nshell; ++is) {
    ShellResult s;
    s.r = res.shell_r[is];
    const double* y = res.scan_mean.data() + std::size_t(is) * nangle;
    const double* se = res.scan_stderr.data() + std::size_t(is) * nangle;
    s.valid = in_scan_window(s.r, res.r_min, p, B);
    for (int ia = 0; ia < nangle && s.valid; ++ia) s.valid = H.scan_count[std::size_t(is) * nangle + ia] > 0;
    if (s.valid) shell_peaks(y, se, res.angle_centres, p, B, s);
    res.shells.push_back(s);
  }
  // D / tolerance ranks the layers; D / sigma(r, theta_max) gives xi_half
  for (auto& s : res.shells) {
    if (!s.valid) continue;
    s.score = s.tolerance > 0 ? s.difference / s.tolerance : (s.difference > 0 ? 1e300 : 0.0);
    s.d_over_sigma = s.sigma_peak > 0 ? s.difference / s.sigma_peak : 0.0;
  }
  std::vector<ShellResult*> scan;
  for (auto& s : res.shells)
    if (s.valid) scan.push_back(&s);
  return scan;
}

// A scan with no layer has nothing to classify: "no anisotropic layer" would read as an isotropic
// response. Layers are read only where every angle bin holds a node, so a fine angle bin on a
// coarse grid can leave none; the first layer read (scan_start) says how many were left out.
void refuse_empty_scan(const std::vector<ShellResult*>& scan, const AnalysisParams& p, const Binning& B, AnalysisResult& res) {
  if (!scan.empty()) {
    res.scan_start = scan.front()->r;
    for (const ShellResult& s : res.shells)
      res.layers_without_nodes += in_scan_window(s.r, res.r_min, p, B) && !s.valid && s.r < res.scan_start;
    return;
  }
  char b[640];
  bool in_range = false;
  for (const ShellResult& s : res.shells) in_range = in_range || in_scan_window(s.r, res.r_min, p, B);
  if (!in_range) {
    std::snprintf(b, sizeof b,
                  "no layer scanned: no layer centre ((k + 1/2) analysis.shell_width, w = %g d) lies between r_min = %.4g d "
                  "(R_c + analysis.r_min_offset) and the scan limit %.4g d less half a layer; use a smaller "
                  "analysis.shell_width or analysis.r_min_offset, a larger box, or a smaller source",
                  p.shell_width, res.r_min, B.limit);
    throw NoResponseError(b, "no_layer_scanned");
  }
  std::snprintf(b, sizeof b,
                "no layer scanned: every layer of the angular scan from r_min = %.4g d to the scan limit %.4g d has an "
                "angle bin holding no grid node (analysis.angle_bin = %g degrees, analysis.shell_width = %g d, grid "
                "spacing %.4g d), so nothing can be classified; use a wider analysis.angle_bin or analysis.shell_width, "
                "or a finer cg.spacing",
                res.r_min, B.limit, p.angle_bin, p.shell_width, B.h);
  throw NoResponseError(b, "no_layer_scanned");
}

// The anisotropic zone: the run of consecutive anisotropic layers around the most
// anisotropic one; xi_mu at its outer end, theta_first at the first anisotropic layer.
Zone anisotropic_zone(const std::vector<ShellResult*>& scan, const AnalysisParams& p, const Binning& B,
                      AnalysisResult& res) {
  const std::size_t ns = scan.size();
  std::size_t best = ns;
  for (std::size_t k = 0; k < ns; ++k)
    if (scan[k]->anisotropic && (best == ns || scan[k]->score > scan[best]->score)) best = k;
  Zone z{best, best};
  if (best == ns) {
    res.isotropic = true;
    res.xi_mu = 0;
    return z;
  }
  while (z.lo > 0 && scan[z.lo - 1]->anisotropic) --z.lo;
  while (z.hi + 1 < ns && scan[z.hi + 1]->anisotropic) ++z.hi;
  for (std::size_t k = z.lo; k <= z.hi; ++k) scan[k]->in_zone = true;
  res.zone_start = scan[z.lo]->r;
  res.zone_end = scan[z.hi]->r;
  res.peak_score = scan[best]->score;
  res.peak_score_r = scan[best]->r;
  if (z.hi + 1 == ns) {
    res.spans_domain = true;
    res.xi_mu = B.limit;
  } else {
    const ShellResult &a = *scan[z.hi], &b = *scan[z.hi + 1];
    const double ga = a.difference - a.tolerance, gb = b.difference - b.tolerance;
    res.xi_mu = gb < 0 ? a.r + (b.r - a.r) * ga / (ga - gb) : b.r;
  }
  res.box_limited = res.xi_mu >= p.box_limited_fraction * B.limit;
  res.theta_box_limited = res.xi_mu >= p.theta_box_limited_fraction * B.limit;
  for (const ShellResult* s : scan)
    if (s->anisotropic) {
      res.theta_first = s->theta_max;
      res.theta_first_r = s->r;
      break;
    }
  return z;
}

// theta_mu: the peaks of the angular profile averaged over the zone; then sigma(r, theta_mu)
// on every scanned layer (linear interpolation between bin centres at theta_mu_left and
// theta_mu_right, the mean of the two sides) and whether it stands out from sigma(r, 0).
void theta_mu_stage(const std::vector<ShellResult*>& scan, Zone z, const AnalysisParams& p, const Binning& B,
                    AnalysisResult& res) {
  const int nangle = B.nangle, K = B.K;
  res.mean_angular_profile.assign(nangle, 0.0);
  if (res.isotropic) return;
  const double nz = double(z.hi - z.lo + 1);
  for (std::size_t k = z.lo; k <= z.hi; ++k) {
    const std::size_t is = std::size_t(std::round((scan[k]->r / p.shell_width) - 0.5));
    for (int ia = 0; ia < nangle; ++ia) res.mean_angular_profile[ia] += res.scan_mean[is * nangle + ia] / nz;
  }
  ShellResult m;
  shell_peaks(res.mean_angular_profile.data(), nullptr, res.angle_centres, p, B, m);
  res.theta_mu_left = m.theta_left;
  res.theta_mu_right = m.theta_right;
  res.theta_mu = m.theta_max;
  auto at_angle = [&](const double* y, double theta) {
    const double u = std::clamp(theta / p.angle_bin + K, 0.0, double(nangle - 1));
    const int i0 = std::min(int(std::floor(u)), nangle - 2);
    const double t = u - i0;
    return (1 - t) * y[i0] + t * y[i0 + 1];
  };
  for (ShellResult* s : scan) {
    const std::size_t is = std::size_t(std::round((s->r / p.shell_width) - 0.5));
    const double* y = res.scan_mean.data() + is * nangle;
    const double* se = res.scan_stderr.data() + is * nangle;
    s->sigma_theta_mu = 0.5 * (at_angle(y, res.theta_mu_left) + at_angle(y, res.theta_mu_right));
    const double se_mu = 0.5 * std::hypot(at_angle(se, res.theta_mu_left), at_angle(se, res.theta_mu_right));
    s->difference_theta_mu = s->sigma_theta_mu - y[B.axis_bin];
    s->tolerance_theta_mu = std::max(p.tolerance_errors * std::hypot(se_mu, se[B.axis_bin]),
                                     p.tolerance_fraction * std::fabs(s->sigma_theta_mu));
    s->distinct_theta_mu = s->difference_theta_mu > s->tolerance_theta_mu;
  }
}

// The two other crossover lengths, xi_half and xi_cross, their box flags and whether they
// disagree with xi_mu.
void crossover_estimators(const std::vector<ShellResult*>& scan, Zone z, const AnalysisParams& p, const Binning& B,
                          AnalysisResult& res) {
  if (res.isotropic) return;
  const std::size_t ns = scan.size(), lo = z.lo, hi = z.hi;
  const double limit = B.limit;
  auto boxed = [&](double xi, double fraction) { return xi >= fraction * limit; };
  // xi_half: from the zone's largest D / sigma outward to where it falls below half of it
  std::size_t q = lo;
  for (std::size_t k = lo; k <= hi; ++k)
    if (scan[k]->d_over_sigma > scan[q]->d_over_sigma) q = k;
  const double half_q = 0.5 * scan[q]->d_over_sigma;
  std::size_t k = q;
  while (k + 1 < ns && scan[k + 1]->d_over_sigma >= half_q) ++k;
  if (!(half_q > 0)) {
    res.xi_half = 0;  // sigma(r, theta_max) <= 0 throughout the zone: D / sigma says nothing
  } else if (k + 1 == ns) {
    res.xi_half = limit;
    res.xi_half_spans = true;
  } else {
    const double qa = scan[k]->d_over_sigma, qb = scan[k + 1]->d_over_sigma;
    res.xi_half = scan[k]->r + (scan[k + 1]->r - scan[k]->r) * (qa - half_q) / (qa - qb);
  }
  // xi_cross: the run of layers where sigma(r, theta_mu) stands out from sigma(r, 0) that holds
  // the zone's most distinct one, to its outer end; 0 if no layer of the zone stands out
  std::size_t c = ns;
  auto distinctness = [](const ShellResult* s) {
    return s->tolerance_theta_mu > 0 ? s->difference_theta_mu / s->tolerance_theta_mu : (s->difference_theta_mu > 0 ? 1e300 : 0.0);
  };
  for (std::size_t j = lo; j <= hi; ++j)
    if (scan[j]->distinct_theta_mu && (c == ns || distinctness(scan[j]) > distinctness(scan[c]))) c = j;
  if (c < ns) {
    while (c + 1 < ns && scan[c + 1]->distinct_theta_mu) ++c;
    if (c + 1 == ns) {
      res.xi_cross = limit;
      res.xi_cross_spans = true;
    } else {
      const ShellResult &a = *scan[c], &b = *scan[c + 1];
      const double ga = a.difference_theta_mu - a.tolerance_theta_mu, gb = b.difference_theta_mu - b.tolerance_theta_mu;
      res.xi_cross = a.r + (b.r - a.r) * ga / (ga - gb);
    }
  }
  res.xi_half_box_limited = boxed(res.xi_half, p.xi_half_box_limited_fraction);
  res.xi_cross_box_limited = boxed(res.xi_cross, p.xi_cross_box_limited_fraction);
  res.xi_half_disagrees = std::fabs(res.xi_half - res.xi_mu) > p.estimator_agreement;
  res.xi_cross_disagrees = std::fabs(res.xi_cross - res.xi_mu) > p.estimator_agreement;
}

}  // namespace greenpack::response_stages
