#pragma once
// The collapse on x = mu / F_app (F_app measured): at small forces the response depends on mu
// and F_app almost only through x (docs/definitions.md, "The scaling variable x"). Pure
// arithmetic on the points' values; sweep/summary.cpp chooses the points and records the fits.
//   - the power law y = C x^-a over every usable point of the sweep inside the F_app window,
//     by fit_mu_series (least squares in log-log, bootstrap errors);
//   - the local exponent -d ln y / d ln x between neighbouring x values: points within a factor
//     x_group of each other form one x value (its mean ln x and ln y), and the exponent between
//     two neighbours is -(ln y2 - ln y1) / (ln x2 - ln x1), with the error
//     s sqrt(1/n1 + 1/n2) / (ln x2 - ln x1), s the scatter of ln y about the collapse's fit
//     (the points' own spread about a common curve: the measure of how well x collapses them).
#include <vector>

#include "sweep/power_law.hpp"

namespace greenpack {

struct CollapseRules {
  double force_max = 0.05;  // the F_app window of the collapse: F_app <= this (it breaks from 0.1 on)
  double x_group = 1.05;    // points whose x agree within this factor are one x value
};

struct LocalExponent {
  double x_lo = 0, x_hi = 0, x_mid = 0;  // the two x values (group means) and their geometric mean
  double exponent = 0, error = 0;        // -d ln y / d ln x and its error (NaN when s is unknown)
  int points_lo = 0, points_hi = 0;      // points in each x value
};

// y = C x^-a over the points given (x > 0, y > 0 finite; others are left out by fit_mu_series)
PowerLaw fit_collapse(const std::vector<double>& x, const std::vector<double>& y, const FitRules& rules);

// The local exponents between neighbouring x values; SCATTER is s above (NaN: unknown).
std::vector<LocalExponent> local_exponents(const std::vector<double>& x, const std::vector<double>& y, double scatter,
                                           const CollapseRules& rules);

// The residual scatter of ln y about a valid fit's line (NaN for an invalid fit or fewer than 3 points).
double collapse_scatter(const std::vector<double>& x, const std::vector<double>& y, const PowerLaw& fit);

}  // namespace greenpack
