// The collapse on x = mu / F_app (sweep/collapse.hpp): the power law in x, the local exponents
// between neighbouring x values and their errors, and the summary's record of them.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "records/summary_record.hpp"
#include "sweep/collapse.hpp"

using namespace greenpack;

// Two F_app series on one curve y = 3 x^-0.5: the collapse's fit finds the exponent and the
// prefactor exactly, the scatter is zero, and points at the same x (within 5 %) are one x value.
TEST(Collapse, PointsOnOneCurveGiveItsExponentEverywhere) {
  std::vector<double> x, y;
  for (double F : {0.001, 0.0025})
    for (double mu : {0.0005, 0.001, 0.002, 0.005, 0.01}) x.push_back(mu / F), y.push_back(3 * std::pow(mu / F, -0.5));
  const PowerLaw f = fit_collapse(x, y, FitRules{});
  ASSERT_TRUE(f.valid) << f.reason;
  EXPECT_NEAR(f.exponent, 0.5, 1e-12);
  EXPECT_NEAR(f.prefactor, 3.0, 1e-12);
  EXPECT_NEAR(collapse_scatter(x, y, f), 0.0, 1e-12);
  const std::vector<LocalExponent> l = local_exponents(x, y, 0.1, CollapseRules{});
  // x: 0.5, 1, 2, 5, 10 at F = 0.001 and 0.2, 0.4, 0.8, 2, 4 at F = 0.0025: nine values, x = 2 twice
  for (const auto& e : l) {
    EXPECT_NEAR(e.exponent, 0.5, 1e-12);
    EXPECT_NEAR(e.x_mid, std::sqrt(e.x_lo * e.x_hi), 1e-12);
    EXPECT_NEAR(e.error, 0.1 * std::sqrt(1.0 / e.points_lo + 1.0 / e.points_hi) / std::log(e.x_hi / e.x_lo), 1e-12);
  }
  ASSERT_EQ(l.size(), 8u);  // nine distinct x values
  int twice = 0;
  for (const auto& e : l) twice += e.points_hi == 2;
  EXPECT_EQ(twice, 1);  // x = 2 from both series, one value of two points
}

// A curve whose exponent changes with x: the local exponents follow it, the fit averages it.
TEST(Collapse, LocalExponentsFollowAnExponentThatDrifts) {
  std::vector<double> x, y;
  for (int k = 0; k <= 20; ++k) {
    const double v = std::pow(10.0, -1 + 0.1 * k);  // 0.1 .. 10
    x.push_back(v);
    y.push_back(std::exp(-0.5 * std::log(v) - 0.1 * std::log(v) * std::log(v)));  // local exponent 0.5 + 0.2 ln x
  }
  const auto l = local_exponents(x, y, NAN, CollapseRules{});
  ASSERT_EQ(l.size(), 20u);
  for (const auto& e : l) {
    EXPECT_NEAR(e.exponent, 0.5 + 0.2 * std::log(e.x_mid), 1e-9);
    EXPECT_TRUE(std::isnan(e.error));  // no scatter known: no error claimed
  }
}

// Noisy points: the scatter is that of ln y about the fit (n - 2 degrees of freedom).
TEST(Collapse, ScatterIsTheResidualOfLnYAboutTheFit) {
  std::vector<double> x, y;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0, 0.05);
  for (int k = 0; k < 200; ++k) {
    const double v = std::pow(10.0, -1 + 2.0 * k / 199);
    x.push_back(v), y.push_back(2 * std::pow(v, -0.4) * std::exp(noise(rng)));
  }
  const PowerLaw f = fit_collapse(x, y, FitRules{});
  ASSERT_TRUE(f.valid);
  EXPECT_NEAR(f.exponent, 0.4, 0.01);
  EXPECT_NEAR(collapse_scatter(x, y, f), 0.05, 0.006);
}

// summary.json keeps the collapse: its fits, windows, scatter and local exponents read back.
TEST(Collapse, SummaryRecordKeepsTheCollapse) {
  SweepSummary s;
  SummaryPoint p;
  p.dir = "mu_0.01_F_0.01";
  p.friction = 0.01, p.apparent_force = 0.0101, p.mu_over_force = 0.01 / 0.0101, p.in_collapse_window = true;
  s.points.push_back(p);
  s.collapse.force_max = 0.05, s.collapse.x_group = 1.05;
  FitRecord f;
  f.valid = true, f.points = 5, f.mu_lo = 0.2, f.mu_hi = 2, f.exponent = 0.45, f.exponent_error = 0.02, f.bootstrap_error = 0.03,
  f.bootstrap_resamples = 1000, f.prefactor = 12, f.r_squared = 0.99;
  s.collapse.fits["xi_mu"] = f;
  s.collapse.windows["theta_mu x in [0.1, 1)"] = f;
  s.collapse.scatter["xi_mu"] = 0.031;
  s.collapse.local["xi_mu"] = {{0.2, 0.4, std::sqrt(0.08), 0.52, 0.04, 1, 2}};
  const SweepSummary r = SweepSummary::from_json(s.to_json(), "test");
  EXPECT_EQ(r.points[0].mu_over_force, p.mu_over_force);
  EXPECT_EQ(r.points[0].in_collapse_window, std::optional<bool>(true));
  EXPECT_EQ(r.collapse.force_max, 0.05);
  EXPECT_EQ(r.collapse.fits.at("xi_mu").exponent, 0.45);
  EXPECT_EQ(r.collapse.windows.at("theta_mu x in [0.1, 1)").points, 5);
  EXPECT_EQ(r.collapse.scatter.at("xi_mu"), 0.031);
  ASSERT_EQ(r.collapse.local.at("xi_mu").size(), 1u);
  EXPECT_EQ(r.collapse.local.at("xi_mu")[0].exponent, 0.52);
  EXPECT_EQ(r.collapse.local.at("xi_mu")[0].points_hi, 2);
  EXPECT_EQ(r.points[0].column("mu_over_force"), p.mu_over_force);
  EXPECT_EQ(r.points[0].column("in_collapse_window"), 1.0);
  // a summary.json from before the two fields were added still reads: no x, no window flag
  nlohmann::json old = s.to_json();
  old["points"][0].erase("mu_over_force");
  old["points"][0].erase("in_collapse_window");
  const SweepSummary o = SweepSummary::from_json(old, "test");
  EXPECT_TRUE(std::isnan(o.points[0].mu_over_force));
  EXPECT_FALSE(o.points[0].in_collapse_window.has_value());
  // while a field that was always there is still required
  nlohmann::json broken = s.to_json();
  broken["points"][0].erase("apparent_force");
  EXPECT_THROW(SweepSummary::from_json(broken, "test"), Error);
}
