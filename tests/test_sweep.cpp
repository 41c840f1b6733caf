// Sweep analysis: power-law fits on synthetic data recover the exponents and
// their standard errors.
#include <cmath>

#include <gtest/gtest.h>

#include "packing/disorder.hpp"
#include "sweep/power_law.hpp"

using namespace greenpack;

TEST(PowerLaw, ExactDataGivesTheExponentWithZeroError) {
  std::vector<double> mu{0.01, 0.02, 0.05, 0.1, 0.5, 1, 10}, xi;
  for (double m : mu) xi.push_back(3.0 * std::pow(m, -0.5));
  const PowerLaw f = fit_power_law(mu, xi);
  ASSERT_TRUE(f.valid);
  EXPECT_NEAR(f.exponent, 0.5, 1e-12);
  EXPECT_NEAR(f.prefactor, 3.0, 1e-12);
  EXPECT_LT(f.exponent_error, 1e-12);
  EXPECT_NEAR(f.r_squared, 1.0, 1e-12);
  // mu = 0 and isotropic points (xi = 0) are left out
  mu.push_back(0);
  xi.push_back(5);
  mu.push_back(0.3);
  xi.push_back(0);
  EXPECT_EQ(fit_power_law(mu, xi).points, 7);
}

TEST(PowerLaw, NoisyDataRecoversExponentAndErrorEstimate) {
  // log-normal noise of sigma 0.1: the fitted exponents scatter about the truth by
  // about their reported standard error
  Rng rng(11);
  const int trials = 400;
  double sum = 0, sum2 = 0, mean_se = 0;
  for (int t = 0; t < trials; ++t) {
    std::vector<double> mu, y;
    for (int k = 0; k < 12; ++k) {
      const double m = 0.01 * std::pow(10.0, 3.0 * k / 11);
      // Box-Muller from two uniforms
      const double u1 = rng.uniform(1e-12, 1), u2 = rng.uniform(0, 1);
      const double g = std::sqrt(-2 * std::log(u1)) * std::cos(2 * 3.14159265358979323846 * u2);
      mu.push_back(m);
      y.push_back(0.8 * std::pow(m, -0.37) * std::exp(0.1 * g));
    }
    const PowerLaw f = fit_power_law(mu, y);
    sum += f.exponent;
    sum2 += f.exponent * f.exponent;
    mean_se += f.exponent_error / trials;
  }
  const double mean = sum / trials, sd = std::sqrt(sum2 / trials - mean * mean);
  EXPECT_NEAR(mean, 0.37, 3 * sd / std::sqrt(double(trials)));
  EXPECT_NEAR(mean_se / sd, 1.0, 0.15);
}

TEST(PowerLaw, JointFitRecoversBothExponents) {
  std::vector<double> mu, F, xi;
  Rng rng(5);
  for (double f : {0.001, 0.01, 0.1, 0.25})
    for (double m : {0.01, 0.05, 0.2, 1.0, 5.0}) {
      mu.push_back(m);
      F.push_back(f);
      xi.push_back(2.0 * std::pow(f, 0.3) * std::pow(m, -0.5) * (1 + 0.01 * rng.uniform(-1, 1)));
    }
  const PowerLaw j = fit_joint_power_law(mu, F, xi);
  ASSERT_TRUE(j.valid);
  EXPECT_EQ(j.points, 20);
  EXPECT_NEAR(j.exponent, 0.5, 0.01);
  EXPECT_NEAR(j.force_exponent, 0.3, 0.01);
  EXPECT_NEAR(j.prefactor, 2.0, 0.05);
  EXPECT_GT(j.exponent_error, 0.0);
  EXPECT_LT(j.exponent_error, 0.01);
}

TEST(PowerLaw, TooFewPointsIsNotAFit) {
  EXPECT_FALSE(fit_power_law({0.1, 1.0}, {1.0, 2.0}).valid);
  EXPECT_FALSE(fit_joint_power_law({0.1, 1.0, 2.0}, {1, 1, 2}, {1.0, 2.0, 3.0}).valid);
}
