#include "sweep/collapse.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace greenpack {

namespace {
bool usable(double x, double y) { return std::isfinite(x) && std::isfinite(y) && x > 0 && y > 0; }
}  // namespace

PowerLaw fit_collapse(const std::vector<double>& x, const std::vector<double>& y, const FitRules& rules) {
  PowerLaw f = fit_mu_series(x, y, rules);  // the same law in another variable: y = C x^-a
  // its reasons speak of mu; here the variable is x
  for (std::size_t k; (k = f.reason.find("mu = ")) != std::string::npos;) f.reason.replace(k, 5, "x = ");
  return f;
}

double collapse_scatter(const std::vector<double>& x, const std::vector<double>& y, const PowerLaw& fit) {
  if (!fit.valid) return std::numeric_limits<double>::quiet_NaN();
  double ss = 0;
  int n = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!usable(x[i], y[i]) || x[i] < fit.mu_lo || x[i] > fit.mu_hi) continue;
    const double r = std::log(y[i]) - (std::log(fit.prefactor) - fit.exponent * std::log(x[i]));
    ss += r * r;
    ++n;
  }
  return n > 2 ? std::sqrt(ss / double(n - 2)) : std::numeric_limits<double>::quiet_NaN();
}

std::vector<LocalExponent> local_exponents(const std::vector<double>& x, const std::vector<double>& y, double scatter,
                                           const CollapseRules& rules) {
  std::vector<std::pair<double, double>> pts;  // (ln x, ln y), by x
  for (std::size_t i = 0; i < x.size(); ++i)
    if (usable(x[i], y[i])) pts.emplace_back(std::log(x[i]), std::log(y[i]));
  std::sort(pts.begin(), pts.end());
  struct Group {
    double lx = 0, ly = 0;
    int n = 0;
  };
  std::vector<Group> groups;
  const double width = std::log(rules.x_group);
  for (std::size_t i = 0; i < pts.size();) {
    const double start = pts[i].first;
    Group g;
    for (; i < pts.size() && pts[i].first - start <= width; ++i) g.lx += pts[i].first, g.ly += pts[i].second, ++g.n;
    g.lx /= g.n, g.ly /= g.n;
    groups.push_back(g);
  }
  std::vector<LocalExponent> out;
  for (std::size_t k = 1; k < groups.size(); ++k) {
    const Group &a = groups[k - 1], &b = groups[k];
    const double dlx = b.lx - a.lx;
    LocalExponent e;
    e.x_lo = std::exp(a.lx), e.x_hi = std::exp(b.lx), e.x_mid = std::exp(0.5 * (a.lx + b.lx));
    e.exponent = -(b.ly - a.ly) / dlx;
    e.error = scatter * std::sqrt(1.0 / a.n + 1.0 / b.n) / dlx;
    e.points_lo = a.n, e.points_hi = b.n;
    out.push_back(e);
  }
  return out;
}

}  // namespace greenpack
