#include "analysis/response.hpp"

#include <algorithm>
#include <cmath>

#include "analysis/response_stages.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"

namespace greenpack {

const LayerResult& AnalysisResult::bottom_layer() const {
  if (layers.empty()) throw Error("the analysis has no layers (analysis.layers is empty)");
  return *std::max_element(layers.begin(), layers.end(), [](const LayerResult& a, const LayerResult& b) { return a.depth < b.depth; });
}

void validate(const AnalysisParams& p) {
  if (p.layer_depths.empty() || p.layer_depths.size() != p.layer_names.size())
    throw Error("analysis.layers: give one depth per layer name");
  for (double f : p.layer_depths)
    if (!(f > 0 && f < 1)) throw Error("analysis.layers: depths are fractions of L/2 in (0, 1), got " + std::to_string(f));
  if (p.halves != "fold" && p.halves != "upper" && p.halves != "lower")
    throw Error("analysis.halves: '" + p.halves + "' is not one of fold, upper, lower");
  if (!(p.angle_bin > 0 && p.angle_bin <= 15))
    throw Error("analysis.angle_bin must be in (0, 15] degrees (at least five bins on each side of the axis, between which a peak is found)");
  if (!(p.shell_width > 0)) throw Error("analysis.shell_width must be > 0");
  if (!(p.profile_bin >= 0)) throw Error("analysis.profile_bin must be >= 0");
  if (!(p.tolerance_errors >= 0) || !(p.tolerance_fraction >= 0))
    throw Error("analysis.tolerance_errors and analysis.tolerance_fraction must be >= 0");
  for (double f : {p.box_limited_fraction, p.xi_half_box_limited_fraction, p.xi_cross_box_limited_fraction, p.theta_box_limited_fraction,
                   p.R_s_box_limited_fraction})
    if (!(f > 0 && f <= 1)) throw Error("the box_limited fractions must be in (0, 1]");
  if (!(p.estimator_agreement >= 0)) throw Error("the estimator agreement must be >= 0 d");
}

namespace {

// FWHM of f(u) = shape(u) / shape(0), u = rho / z, by bisection on [0, umax].
template <class F>
double half_width(F shape) {
  double lo = 0, hi = 5;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (shape(mid) > 0.5 * shape(0.0) ? lo : hi) = mid;
  }
  return 2 * lo;
}

}  // namespace

double boussinesq_zz(double force, double rho, double z) {
  const double r2 = rho * rho + z * z;
  return 3 * force * z * z * z / (2 * pi * r2 * r2 * std::sqrt(r2));
}
double dilatation_zz(double amplitude, double rho, double z) {
  const double r2 = rho * rho + z * z;
  return amplitude * (2 * z * z - rho * rho) / (r2 * r2 * std::sqrt(r2));
}
double boussinesq_fwhm_over_z() { return 2 * std::sqrt(std::pow(2.0, 0.4) - 1); }
double dilatation_fwhm_over_z() {
  return half_width([](double u) { return dilatation_zz(1, u, 1); });
}

// The stages in order (response_stages.hpp); each reads what the ones before it filled in.
AnalysisResult analyze_response(const AnalysisInput& in, const AnalysisParams& p) {
  using namespace response_stages;
  validate(p);
  Binning B = make_binning(in, p);
  AnalysisResult res;
  res.delta_b_over_z = boussinesq_fwhm_over_z();
  res.background = box_mean(in, B);
  B.sub = p.subtract_background ? res.background : 0.0;
  const Histograms H = histogram_pass(in, p, B);
  res.scan_limit = B.limit;
  if (std::isfinite(in.sliding_radius)) res.R_s_box_limited = sliding_radius_box_limited(in.sliding_radius, B.limit, p);
  rho_z_map(H, B, res);
  for (std::size_t l = 0; l < p.layer_depths.size(); ++l) res.layers.push_back(layer(in, p, B, l, res.delta_b_over_z));
  bottom_references(in, res);
  const std::vector<ShellResult*> scan = angular_scan(in, p, B, H, res);
  refuse_empty_scan(scan, p, B, res);
  const Zone zone = anisotropic_zone(scan, p, B, res);
  theta_mu_stage(scan, zone, p, B, res);
  crossover_estimators(scan, zone, p, B, res);
  // the detector's settings varied about the chosen ones, on the same histograms: no second pass over the field
  auto reread = [&](const AnalysisParams& q) {
    AnalysisResult t;
    const std::vector<ShellResult*> s = angular_scan(in, q, B, H, t);
    const Zone z = anisotropic_zone(s, q, B, t);
    theta_mu_stage(s, z, q, B, t);
    crossover_estimators(s, z, q, B, t);
    res.sensitivity.push_back({q.tolerance_fraction, q.r_min_offset, t.xi_mu, t.xi_half, t.xi_cross, t.theta_mu});
  };
  for (double f : {0.5, 0.75, 1.0, 1.5, 2.0}) {
    AnalysisParams q = p;
    q.tolerance_fraction = f * p.tolerance_fraction;
    reread(q);
  }
  for (double dr : {-1.0, -0.5, 0.0, 1.0, 2.0, 3.0}) {
    AnalysisParams q = p;
    q.r_min_offset = p.r_min_offset + dr;
    if (q.r_min_offset >= 0) reread(q);
  }
  return res;
}

}  // namespace greenpack
