#include "sweep/power_law.hpp"

#include <cmath>

namespace greenpack {

namespace {

// Ordinary least squares y = X b for p = 2 or 3 columns (the first is 1), by
// the normal equations solved with Gauss-Jordan; returns b, the standard
// errors and R^2.
struct Ols {
  std::vector<double> b, se;
  double r2 = 0;
  bool ok = false;
};

Ols ols(const std::vector<std::vector<double>>& X, const std::vector<double>& y) {
  const std::size_t n = y.size(), p = X.empty() ? 0 : X[0].size();
  Ols o;
  if (n <= p) return o;
  std::vector<std::vector<double>> A(p, std::vector<double>(2 * p, 0.0));
  std::vector<double> Xty(p, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t a = 0; a < p; ++a) {
      Xty[a] += X[i][a] * y[i];
      for (std::size_t c = 0; c < p; ++c) A[a][c] += X[i][a] * X[i][c];
    }
  for (std::size_t a = 0; a < p; ++a) A[a][p + a] = 1;
  for (std::size_t c = 0; c < p; ++c) {  // invert X^T X
    std::size_t piv = c;
    for (std::size_t r = c + 1; r < p; ++r)
      if (std::fabs(A[r][c]) > std::fabs(A[piv][c])) piv = r;
    if (std::fabs(A[piv][c]) < 1e-300) return o;
    std::swap(A[c], A[piv]);
    const double d = A[c][c];
    for (double& v : A[c]) v /= d;
    for (std::size_t r = 0; r < p; ++r)
      if (r != c) {
        const double f = A[r][c];
        for (std::size_t k = 0; k < 2 * p; ++k) A[r][k] -= f * A[c][k];
      }
  }
  o.b.assign(p, 0.0);
  for (std::size_t a = 0; a < p; ++a)
    for (std::size_t c = 0; c < p; ++c) o.b[a] += A[a][p + c] * Xty[c];
  double ssr = 0, mean = 0, sst = 0;
  for (double v : y) mean += v / double(n);
  for (std::size_t i = 0; i < n; ++i) {
    double fit = 0;
    for (std::size_t a = 0; a < p; ++a) fit += X[i][a] * o.b[a];
    ssr += (y[i] - fit) * (y[i] - fit);
    sst += (y[i] - mean) * (y[i] - mean);
  }
  const double s2 = ssr / double(n - p);
  o.se.resize(p);
  for (std::size_t a = 0; a < p; ++a) o.se[a] = std::sqrt(std::max(0.0, s2 * A[a][p + a]));
  o.r2 = sst > 0 ? 1 - ssr / sst : 1.0;
  o.ok = true;
  return o;
}

// The fit of ln y on columns (1, [ln F,] ln mu): the last column's coefficient is -a.
PowerLaw log_log_fit(const std::vector<std::vector<double>>& X, const std::vector<double>& ly) {
  PowerLaw f;
  f.points = int(ly.size());
  const Ols o = ols(X, ly);
  if (!o.ok) return f;
  const std::size_t last = o.b.size() - 1;
  f.valid = true;
  f.prefactor = std::exp(o.b[0]);
  f.prefactor_log_error = o.se[0];
  f.exponent = -o.b[last];
  f.exponent_error = o.se[last];
  if (last == 2) f.force_exponent = o.b[1], f.force_exponent_error = o.se[1];
  f.r_squared = o.r2;
  return f;
}

}  // namespace

PowerLaw fit_power_law(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<std::vector<double>> X;
  std::vector<double> ly;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i)
    if (x[i] > 0 && y[i] > 0) X.push_back({1.0, std::log(x[i])}), ly.push_back(std::log(y[i]));
  return log_log_fit(X, ly);
}

PowerLaw fit_joint_power_law(const std::vector<double>& mu, const std::vector<double>& force, const std::vector<double>& y) {
  std::vector<std::vector<double>> X;
  std::vector<double> ly;
  for (std::size_t i = 0; i < mu.size(); ++i)
    if (mu[i] > 0 && force[i] > 0 && y[i] > 0)
      X.push_back({1.0, std::log(force[i]), std::log(mu[i])}), ly.push_back(std::log(y[i]));
  return log_log_fit(X, ly);
}

}  // namespace greenpack
