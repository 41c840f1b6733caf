#pragma once
// Power laws of the sweep (docs/definitions.md, "Power-law fits"), by least squares in log-log:
//   y = C x^-a           (per F_app series: xi_mu or theta_mu against mu)
//   y = C F^g mu^-a      (jointly over all series)
// with the usual standard errors of the coefficients (residual variance
// times the diagonal of (X^T X)^-1, n - p degrees of freedom), and, through
// fit_mu_series / fit_mu_joint, the rules a series must meet and bootstrap errors.
#include <cstdint>
#include <string>
#include <vector>

namespace greenpack {

struct PowerLaw {
  double exponent = 0, exponent_error = 0;      // a in y ~ x^-a (the sign convention of the paper)
  double prefactor = 0, prefactor_log_error = 0; // C, and the standard error of ln C
  double force_exponent = 0, force_exponent_error = 0;  // g (joint fit only)
  int points = 0;
  double r_squared = 0;
  bool valid = false;  // at least p + 1 positive points (and, for fit_mu_*, the FitRules)
  // fit_mu_series / fit_mu_joint only:
  double mu_lo = 0, mu_hi = 0;                  // the friction window of the points used
  double bootstrap_error = 0, bootstrap_force_error = 0;  // standard deviation over the resamples
  int bootstrap_resamples = 0;                  // resamples that gave a fit
  std::string reason;                           // why the fit is not valid ("" when it is)
};

// Points with x <= 0 or y <= 0 are left out (mu = 0, isotropic xi = 0).
PowerLaw fit_power_law(const std::vector<double>& x, const std::vector<double>& y);
PowerLaw fit_joint_power_law(const std::vector<double>& mu, const std::vector<double>& force, const std::vector<double>& y);

// What a friction series must offer before its power law is reported (docs/definitions.md, "Power-law fits").
struct FitRules {
  int min_points = 4;          // at least this many usable points
  double min_mu_ratio = 3;     // spanning at least this ratio mu_hi / mu_lo
  int resamples = 1000;        // bootstrap resamples (pairs, with replacement)
  std::uint64_t seed = 20240601;  // fixed: the same data give the same bootstrap errors
};

// The least-squares fit with the rules checked and bootstrap errors beside the
// least-squares ones; points with mu <= 0 or y <= 0 (or not finite) are left out first.
PowerLaw fit_mu_series(const std::vector<double>& mu, const std::vector<double>& y, const FitRules& rules = {});
// y = C F^g mu^-a over several series; also needs two distinct forces.
PowerLaw fit_mu_joint(const std::vector<double>& mu, const std::vector<double>& force, const std::vector<double>& y,
                      const FitRules& rules = {});

}  // namespace greenpack
