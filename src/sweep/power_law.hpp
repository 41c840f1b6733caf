#pragma once
// Power laws of the sweep (DESIGN.md section 7), by least squares in log-log:
//   y = C x^-a           (per F_app series: xi_mu or theta_mu against mu)
//   y = C F^g mu^-a      (jointly over all series)
// with the usual standard errors of the coefficients (residual variance
// times the diagonal of (X^T X)^-1, n - p degrees of freedom).
#include <vector>

namespace greenpack {

struct PowerLaw {
  double exponent = 0, exponent_error = 0;      // a in y ~ x^-a (the sign convention of the paper)
  double prefactor = 0, prefactor_log_error = 0; // C, and the standard error of ln C
  double force_exponent = 0, force_exponent_error = 0;  // g (joint fit only)
  int points = 0;
  double r_squared = 0;
  bool valid = false;  // at least p + 1 positive points
};

// Points with x <= 0 or y <= 0 are left out (mu = 0, isotropic xi = 0).
PowerLaw fit_power_law(const std::vector<double>& x, const std::vector<double>& y);
PowerLaw fit_joint_power_law(const std::vector<double>& mu, const std::vector<double>& force, const std::vector<double>& y);

}  // namespace greenpack
