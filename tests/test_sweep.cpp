// Sweep: power-law fits on synthetic data recover the exponents and their
// standard errors; a sweep killed with kill -9 resumes with identical results
// and without redoing finished points.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "core/constants.hpp"
#include "helpers.hpp"
#include "core/decimal.hpp"
#include "packing/disorder.hpp"
#include "sweep/guess.hpp"
#include "sweep/power_law.hpp"
#include "records/run_record.hpp"
#include "sweep/summary.hpp"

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
      const double g = std::sqrt(-2 * std::log(u1)) * std::cos(2 * pi * u2);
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

namespace {

// y = C mu^-a with log-normal noise of sigma s
std::vector<double> noisy_power_law(const std::vector<double>& mu, double C, double a, double s, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> y;
  for (double m : mu) {
    const double u1 = rng.uniform(1e-12, 1), u2 = rng.uniform(0, 1);
    const double g = std::sqrt(-2 * std::log(u1)) * std::cos(2 * pi * u2);
    y.push_back(C * std::pow(m, -a) * std::exp(s * g));
  }
  return y;
}

}  // namespace

TEST(PowerLaw, SeriesFitRecoversTheExponentWithBootstrapErrors) {
  const std::vector<double> mu{0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1};
  const std::vector<double> y = noisy_power_law(mu, 4.0, 0.5, 0.1, 3);
  const PowerLaw f = fit_mu_series(mu, y);
  ASSERT_TRUE(f.valid) << f.reason;
  EXPECT_EQ(f.points, 8);
  EXPECT_EQ(f.mu_lo, 0.005);
  EXPECT_EQ(f.mu_hi, 1.0);
  EXPECT_NEAR(f.exponent, 0.5, 3 * f.exponent_error);
  EXPECT_GT(f.bootstrap_error, 0.0);
  EXPECT_NEAR(f.exponent, 0.5, 3 * f.bootstrap_error);
  EXPECT_GT(f.bootstrap_error / f.exponent_error, 0.4);  // the two error estimates describe the same scatter
  EXPECT_LT(f.bootstrap_error / f.exponent_error, 2.5);
  EXPECT_GT(f.bootstrap_resamples, 990);
  // deterministic: the same data give the same bootstrap error
  EXPECT_EQ(fit_mu_series(mu, y).bootstrap_error, f.bootstrap_error);
  // and over many noisy series the bootstrap error matches the scatter of the exponent
  double sum = 0, sum2 = 0, mean_bse = 0;
  const int trials = 100;
  FitRules quick;
  quick.resamples = 200;
  for (int t = 0; t < trials; ++t) {
    const PowerLaw g = fit_mu_series(mu, noisy_power_law(mu, 4.0, 0.5, 0.1, 100 + t), quick);
    sum += g.exponent, sum2 += g.exponent * g.exponent, mean_bse += g.bootstrap_error / trials;
  }
  const double mean = sum / trials, sd = std::sqrt(sum2 / trials - mean * mean);
  EXPECT_NEAR(mean, 0.5, 3 * sd / std::sqrt(double(trials)));
  EXPECT_NEAR(mean_bse / sd, 1.0, 0.35);  // the pairs bootstrap on 8 points runs a little low
  std::printf("  exponent %.4f +- %.4f (LS) +- %.4f (bootstrap); over %d series: sd %.4f, mean bootstrap error %.4f\n", f.exponent,
              f.exponent_error, f.bootstrap_error, trials, sd, mean_bse);
}

TEST(PowerLaw, SeriesFitNeedsFourPointsOverAFrictionRatioOfThree) {
  const PowerLaw three = fit_mu_series({0.01, 0.1, 1}, {10, 3, 1});
  EXPECT_FALSE(three.valid);
  EXPECT_NE(three.reason.find("3 usable points, at least 4 needed"), std::string::npos) << three.reason;
  // mu = 0 and xi = 0 (isotropic) do not count
  EXPECT_FALSE(fit_mu_series({0, 0.01, 0.1, 0.5, 1}, {20, 10, 3, 0, 1}).valid);
  const PowerLaw narrow = fit_mu_series({0.1, 0.15, 0.2, 0.25}, {3, 2.6, 2.2, 2});
  EXPECT_FALSE(narrow.valid);
  EXPECT_NE(narrow.reason.find("a ratio of 2.5 < 3"), std::string::npos) << narrow.reason;
  EXPECT_EQ(narrow.mu_lo, 0.1);
  EXPECT_EQ(narrow.mu_hi, 0.25);
  EXPECT_TRUE(fit_mu_series({0.1, 0.15, 0.2, 0.3}, {3, 2.6, 2.2, 2}).valid);  // ratio exactly 3
  // the joint fit also needs two forces
  const PowerLaw one_force = fit_mu_joint({0.01, 0.1, 0.5, 1}, {0.1, 0.1, 0.1, 0.1}, {10, 3, 1.4, 1});
  EXPECT_FALSE(one_force.valid);
  EXPECT_NE(one_force.reason.find("one F_app"), std::string::npos) << one_force.reason;
}

namespace {

// A finished point's run.json, a complete record with the values the summary reads.
void fake_point(const std::string& root, double mu, double F, double xi, bool box_limited, double theta, double particles = 32000) {
  char name[64];
  std::snprintf(name, sizeof name, "mu_%g_F_%g", mu, F);
  const std::string d = root + "/points/" + name;
  std::filesystem::create_directories(d);
  AnalysisRecord a;
  a.response = "twin-peak";
  a.xi_mu = xi, a.box_limited = box_limited, a.xi_half = 0.98 * xi, a.xi_half_box_limited = box_limited;
  a.xi_cross = 1.02 * xi, a.xi_cross_box_limited = box_limited, a.theta_mu = theta, a.theta_first = 1.1 * theta;
  a.ell_mu = 0.1, a.isotropic = xi == 0;
  RunRecord j;
  j.version = "test";
  j.config = {{"perturbation", {{"force", F}}}};
  j.friction = mu, j.box_length = 28.26, j.apparent_force = F, j.swelling = 0.01, j.converged = true, j.calibrated = true;
  j.particles = (long long)particles, j.timings = {{"total_s", 1.0}}, j.analysis = a;
  write_run_record(d, j);
}

}  // namespace

TEST(Summary, FitsLeaveOutBoxLimitedPointsAndRecordTheirWindow) {
  const std::string root = test::temp_dir("summary") + "/s";
  std::filesystem::remove_all(root);
  // F = 0.05: five points on xi = 3 mu^-0.5, theta = 20 mu^-0.3, and two box-limited points off the law
  for (double m : {0.01, 0.02, 0.05, 0.1, 0.2}) fake_point(root, m, 0.05, 3 * std::pow(m, -0.5), false, 20 * std::pow(m, -0.3));
  fake_point(root, 0.002, 0.05, 13.0, true, 20 * std::pow(0.002, -0.3) * 2);
  fake_point(root, 0.005, 0.05, 13.5, true, 20 * std::pow(0.005, -0.3) * 2);
  fake_point(root, 0.0, 0.05, 14.0, true, 40);  // mu = 0 never enters a fit
  // F = 0.25: three usable points only
  for (double m : {0.01, 0.1, 1.0}) fake_point(root, m, 0.25, 2 * std::pow(m, -0.5), false, 10);
  const nlohmann::json s = summarize_sweep(root).to_json();
  ASSERT_EQ(s["points"].size(), 11u);
  const auto& per = s["fits"]["per_force"];
  ASSERT_EQ(per.size(), 2u);
  for (const char* e : {"xi_mu", "xi_half", "xi_cross"}) {
    const auto& f = per[0][e];
    ASSERT_TRUE(f["valid"].get<bool>()) << e << f.dump();
    EXPECT_NEAR(f["exponent"].get<double>(), 0.5, 1e-9) << e;
    EXPECT_EQ(f["points"], 5) << e;
    EXPECT_EQ(f["mu_lo"], 0.01);
    EXPECT_EQ(f["mu_hi"], 0.2);
    EXPECT_LT(f["bootstrap_error"].get<double>(), 1e-6);  // exact data: round-off only
  }
  EXPECT_NEAR(per[0]["theta_mu"]["exponent"].get<double>(), 0.3, 1e-9);
  EXPECT_NEAR(per[0]["theta_first"]["exponent"].get<double>(), 0.3, 1e-9);
  EXPECT_EQ(per[0]["theta_mu"]["points"], 5);  // the angles of box-limited points are left out too
  for (const char* e : {"xi_mu", "theta_mu"}) {
    EXPECT_FALSE(per[1][e]["valid"].get<bool>());
    EXPECT_NE(per[1][e]["reason"].get<std::string>().find("3 usable points"), std::string::npos);
  }
  const auto& joint = s["fits"]["xi_mu_joint"];
  ASSERT_TRUE(joint["valid"].get<bool>()) << joint.dump();
  EXPECT_EQ(joint["points"], 8);
  EXPECT_NEAR(joint["exponent"].get<double>(), 0.5, 1e-9);
  EXPECT_GT(joint["force_exponent_bootstrap_error"].get<double>(), -1.0);
  // which points each fit used
  for (const auto& p : s["points"]) {
    const bool boxed = p["box_limited"].get<bool>();
    const bool f05 = p["force_target"] == 0.05;
    EXPECT_EQ(p["in_fit"]["xi_mu"].get<bool>(), f05 && !boxed && p["friction"] > 0.0) << p.dump();
    EXPECT_EQ(p["in_fit"]["xi_mu_joint"].get<bool>(), !boxed && p["friction"] > 0.0) << p.dump();
  }
  // the table carries the new columns; fits.txt prints every fit with its window
  const std::string csv = test::slurp(root + "/summary.csv");
  for (const char* c : {"box_limited", "xi_half", "xi_cross", "theta_first", "xi_estimators_disagree"})
    EXPECT_NE(csv.find(c), std::string::npos) << c;
  const std::string txt = test::slurp(root + "/fits.txt");
  EXPECT_NE(txt.find("xi_mu, F_app = 0.05:"), std::string::npos) << txt;
  EXPECT_NE(txt.find("alpha = 0.500"), std::string::npos) << txt;
  EXPECT_NE(txt.find("5 points, mu in [0.01, 0.2]"), std::string::npos) << txt;
  EXPECT_NE(txt.find("no fit (3 usable points, at least 4 needed)"), std::string::npos) << txt;
}

// The headline exponents: xi_cross's alpha and theta_mu's beta, each with the other estimators
// refitted over the headline's own window (a point the headline leaves out does not move them)
// and the spread between them; per F_app series, against x, in summary.json and fits.txt.
TEST(Summary, HeadlineIsXiCrossAndThetaMuWithTheOthersOverTheirWindow) {
  const std::string root = test::temp_dir("summary_headline") + "/s";
  std::filesystem::remove_all(root);
  auto set = [&](double mu, const nlohmann::json& analysis) {
    char dir[64];
    std::snprintf(dir, sizeof dir, "mu_%g_F_%g", mu, 0.05);
    const std::string name = root + "/points/" + dir + "/run.json";
    auto j = nlohmann::json::parse(test::slurp(name));
    j["analysis"].update(analysis);
    std::ofstream(name) << j.dump();
  };
  for (double m : {0.005, 0.01, 0.02, 0.05, 0.1, 0.2}) {
    fake_point(root, m, 0.05, 3 * std::pow(m, -0.6), false, 20 * std::pow(m, -0.3));
    set(m, {{"xi_half", 3 * std::pow(m, -0.4)}, {"xi_cross", 3 * std::pow(m, -0.5)}, {"theta_first", 20 * std::pow(m, -0.35)}});
  }
  // mu = 0.005: xi_cross box-limited, while the others there are admitted and far off their laws
  set(0.005, {{"xi_cross_box_limited", true}, {"xi_mu", 1000.0}, {"xi_half", 1000.0}});
  const nlohmann::json s = summarize_sweep(root).to_json();
  for (const nlohmann::json* h : {&s["fits"]["per_force"][0]["headline"], &s["fits"]["collapse"]["headline"]}) {
    const auto& a = (*h)["alpha"];
    EXPECT_EQ(a["estimator"], "xi_cross");
    ASSERT_TRUE(a["fit"]["valid"].get<bool>()) << a.dump();
    EXPECT_NEAR(a["fit"]["exponent"].get<double>(), 0.5, 1e-9);
    EXPECT_EQ(a["fit"]["points"], 5);
    EXPECT_NEAR(a["systematics"]["xi_mu"]["exponent"].get<double>(), 0.6, 1e-9) << a.dump();
    EXPECT_NEAR(a["systematics"]["xi_half"]["exponent"].get<double>(), 0.4, 1e-9);
    EXPECT_EQ(a["systematics"]["xi_mu"]["points"], 5);
    EXPECT_NEAR(a["spread"].get<double>(), 0.1, 1e-9);
    EXPECT_EQ(a["particles_lo"], 32000);
    const auto& b = (*h)["beta"];
    EXPECT_EQ(b["estimator"], "theta_mu");
    EXPECT_NEAR(b["fit"]["exponent"].get<double>(), 0.3, 1e-9);
    EXPECT_EQ(b["fit"]["points"], 6);  // the angles go by xi_mu's box flag, not xi_cross's
    EXPECT_NEAR(b["beside"]["theta_first"]["exponent"].get<double>(), 0.35, 1e-9);  // refitted, but not in the spread
    EXPECT_TRUE(b["systematics"].empty());
    EXPECT_TRUE(b["spread"].is_null());
  }
  // without the restriction to the window, xi_mu's fit differs (the point at mu = 0.005 enters)
  EXPECT_GT(std::abs(s["fits"]["per_force"][0]["xi_mu"]["exponent"].get<double>() - 0.6), 0.1);
  const SweepSummary back = SweepSummary::from_json(s, "test");
  EXPECT_NEAR(back.collapse.headline.at("alpha").spread, 0.1, 1e-9);
  EXPECT_EQ(back.per_force[0].headline.at("beta").beside.at("theta_first").points, 6);
  const std::string txt = test::slurp(root + "/fits.txt");
  EXPECT_NE(txt.find("headline alpha against x (xi_cross) = 0.500 +- 0.000 (stat) +- 0.100 (estimators: xi_half 0.400 xi_mu 0.600), 5 points, x in [0.2, 4], N = 32000"),
            std::string::npos) << txt;
  EXPECT_NE(txt.find("headline beta at F_app = 0.05 (theta_mu) = 0.300 +- 0.000 (stat) (beside, not in the spread: theta_first 0.350), 6 points"),
            std::string::npos) << txt;
}

// greenpack combine: one summary from two sweeps, the larger box's point where both have one,
// the fits over the union; the output is refused when it is an input, a sweep, or someone's files.
TEST(Summary, CombineKeepsTheLargerBoxAndFitsTheUnion) {
  const std::string base = test::temp_dir("summary_combine");
  std::filesystem::remove_all(base);
  const std::string small = base + "/small", large = base + "/large", out = base + "/both";
  // the small box: mu = 0.01 and 0.02 box-limited; the large box has them on the law, and 0.05 too
  for (double m : {0.05, 0.1, 0.2}) fake_point(small, m, 0.05, 3 * std::pow(m, -0.5), false, 20 * std::pow(m, -0.3));
  for (double m : {0.01, 0.02}) fake_point(small, m, 0.05, 22.0, true, 30);
  for (double m : {0.01, 0.02, 0.05}) fake_point(large, m, 0.05, 3 * std::pow(m, -0.5), false, 20 * std::pow(m, -0.3), 256000);
  summarize_sweep(small);
  summarize_sweep(large);
  const test::Cli c = test::run_cli("combine " + small + " " + large + " -o " + out);
  ASSERT_EQ(c.rc, 0) << c.out;
  const auto s = nlohmann::json::parse(test::slurp(out + "/summary.json"));
  ASSERT_EQ(s["points"].size(), 5u);
  std::map<double, std::string> dir;
  for (const auto& p : s["points"]) dir[p["friction"].get<double>()] = p["dir"];
  EXPECT_EQ(dir[0.01], "large/mu_0.01_F_0.05");
  EXPECT_EQ(dir[0.05], "large/mu_0.05_F_0.05");
  EXPECT_EQ(dir[0.2], "small/mu_0.2_F_0.05");
  const auto& f = s["fits"]["per_force"][0]["xi_mu"];
  ASSERT_TRUE(f["valid"].get<bool>()) << f.dump();
  EXPECT_EQ(f["points"], 5);  // neither sweep alone has a fit over mu = 0.01 .. 0.2
  EXPECT_NEAR(f["exponent"].get<double>(), 0.5, 1e-9);
  EXPECT_EQ(f["mu_lo"], 0.01);
  for (const char* file : {"summary.csv", "fits.txt", "local_exponents.csv", "combined.json"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + file)) << file;
  const auto rec = nlohmann::json::parse(test::slurp(out + "/combined.json"));
  EXPECT_EQ(rec["inputs"][0]["points_kept"], 2);
  EXPECT_EQ(rec["inputs"][1]["points_kept"], 3);
  EXPECT_EQ(test::run_cli("combine " + small + " " + large + " -o " + out).rc, 0);  // an earlier combine's output is remade
  // refusals, each naming what is wrong, before anything is written
  const test::Cli self = test::run_cli("combine " + small + " " + out + " -o " + out);
  EXPECT_EQ(self.rc, 2);
  EXPECT_NE(self.out.find("is also an input"), std::string::npos) << self.out;
  const test::Cli sweep = test::run_cli("combine " + small + " -o " + large);
  EXPECT_EQ(sweep.rc, 2);
  EXPECT_NE(sweep.out.find("holds points"), std::string::npos) << sweep.out;
  std::filesystem::create_directories(base + "/mine");
  std::ofstream(base + "/mine/notes.txt") << "keep me";
  const test::Cli foreign = test::run_cli("combine " + small + " -o " + base + "/mine");
  EXPECT_EQ(foreign.rc, 2);
  EXPECT_NE(foreign.out.find("no combined.json"), std::string::npos) << foreign.out;
  EXPECT_EQ(test::slurp(base + "/mine/notes.txt"), "keep me");
  std::filesystem::create_directories(base + "/other/small");
  std::filesystem::copy_file(small + "/summary.json", base + "/other/small/summary.json");
  const test::Cli same = test::run_cli("combine " + small + " " + base + "/other/small -o " + base + "/x");
  EXPECT_EQ(same.rc, 2);
  EXPECT_NE(same.out.find("have the same name"), std::string::npos) << same.out;
  EXPECT_FALSE(std::filesystem::exists(base + "/x"));
  const test::Cli none = test::run_cli("combine " + base + "/mine -o " + base + "/y");
  EXPECT_EQ(none.rc, 2);
  EXPECT_NE(none.out.find("summary.json"), std::string::npos) << none.out;
  EXPECT_FALSE(std::filesystem::exists(base + "/y"));
  // inputs of different physics (here a kept summary's sweep.toml naming another contact law, or
  // another perturbation) are refused, naming the key; the same law written out is not a difference
  std::filesystem::create_directories(base + "/hertz");
  std::filesystem::copy_file(large + "/summary.json", base + "/hertz/summary.json");
  std::ofstream(small + "/sweep.toml") << "[packing]\nphi = 0.742\n";  // the defaults: swelling, hooke
  for (const auto& [toml, refused] : {std::pair{"[contact]\nlaw = \"hertz\"\n", "contact.law (hooke against hertz)"},
                                      {"[perturbation]\nkind = \"point_force\"\n", "perturbation.kind (swelling against point_force)"},
                                      {"[contact]\nlaw = \"hooke\"\n", ""}}) {
    std::ofstream(base + "/hertz/sweep.toml") << toml;
    std::filesystem::remove_all(base + "/z");
    const test::Cli mixed = test::run_cli("combine " + small + " " + base + "/hertz -o " + base + "/z");
    if (std::string(refused).empty()) {
      EXPECT_EQ(mixed.rc, 0) << mixed.out;
      continue;
    }
    EXPECT_EQ(mixed.rc, 2) << mixed.out;
    EXPECT_NE(mixed.out.find(refused), std::string::npos) << mixed.out;
    EXPECT_FALSE(std::filesystem::exists(base + "/z"));
  }
}

// The collapse window goes by the F_app a point was calibrated to: a point of target 0.05 that
// landed on 0.0504 (within the calibration's tolerance) is in, one of target 0.1 is out.
TEST(Summary, CollapseWindowGoesByTheTargetForce) {
  const std::string root = test::temp_dir("summary_window") + "/s";
  std::filesystem::remove_all(root);
  for (double m : {0.01, 0.02, 0.05, 0.1}) fake_point(root, m, 0.05, 3 * std::pow(m, -0.5), false, 20);
  fake_point(root, 0.2, 0.1, 3 * std::pow(2.0, -0.5), false, 20);
  const std::string f = root + "/points/mu_0.02_F_0.05/run.json";
  auto j = nlohmann::json::parse(test::slurp(f));
  j["apparent_force"] = 0.0504;
  std::ofstream(f) << j.dump();
  const nlohmann::json s = summarize_sweep(root).to_json();
  for (const auto& p : s["points"]) EXPECT_EQ(p["in_collapse_window"].get<bool>(), p["force_target"] == 0.05) << p.dump();
  EXPECT_EQ(s["fits"]["collapse"]["fits"]["xi_mu"]["points"], 4);
}

// The angles are admitted by their own box flag (theta_box_limited), not by xi_mu's: a point whose
// xi_mu is box-limited but whose angle is not enters the theta fit and not the xi_mu fit.
TEST(Summary, AnglesGoByTheirOwnBoxFlag) {
  const std::string root = test::temp_dir("summary_theta_flag") + "/s";
  std::filesystem::remove_all(root);
  for (double m : {0.01, 0.02, 0.05, 0.1, 0.2}) fake_point(root, m, 0.05, 3 * std::pow(m, -0.5), false, 20 * std::pow(m, -0.3));
  fake_point(root, 0.005, 0.05, 3 * std::pow(0.005, -0.5), true, 20 * std::pow(0.005, -0.3));
  const std::string f = root + "/points/mu_0.005_F_0.05/run.json";
  auto j = nlohmann::json::parse(test::slurp(f));
  j["analysis"]["theta_box_limited"] = false;
  std::ofstream(f) << j.dump();
  const nlohmann::json s = summarize_sweep(root).to_json();
  EXPECT_EQ(s["fits"]["per_force"][0]["xi_mu"]["points"], 5);
  EXPECT_EQ(s["fits"]["per_force"][0]["theta_mu"]["points"], 6);
  EXPECT_EQ(s["fits"]["per_force"][0]["theta_first"]["points"], 6);
  // a run.json without the flag (an older run) falls back to box_limited
  for (const auto& p : s["points"])
    if (p["friction"] != 0.005) EXPECT_EQ(p["theta_box_limited"], p["box_limited"]) << p.dump();
  EXPECT_NE(test::slurp(root + "/summary.csv").find("theta_box_limited"), std::string::npos);
}

// R_s has its own box flag: recorded by the analysis, or, for a run.json from before it, R_s
// against the default fraction (0.86) of the scan limit; the collapse's R_s fit leaves flagged
// points out, and summary.csv carries the column.
TEST(Summary, SlidingRadiusGoesByItsOwnBoxFlag) {
  const std::string root = test::temp_dir("summary_rs_flag") + "/s";
  std::filesystem::remove_all(root);
  const std::vector<double> mus = {0.005, 0.01, 0.02, 0.05, 0.1, 0.2};
  for (double m : mus) fake_point(root, m, 0.05, 3 * std::pow(m, -0.5), false, 20);
  auto edit = [&](double m, const std::function<void(nlohmann::json&)>& f) {
    char name[64];
    std::snprintf(name, sizeof name, "mu_%g_F_0.05", m);
    const std::string file = root + "/points/" + name + "/run.json";
    auto j = nlohmann::json::parse(test::slurp(file));
    f(j);
    std::ofstream(file) << j.dump();
  };
  // scan limit 14.13 d: 0.86 of it is 12.15 d
  for (double m : mus) edit(m, [&](nlohmann::json& j) { j["R_s"] = 2 * std::pow(m / 0.05, -0.5); j["analysis"]["scan_limit"] = 14.13; });
  edit(0.005, [](nlohmann::json& j) { j["analysis"]["R_s_box_limited"] = true; });   // recorded: 6.3 d, flagged anyway
  edit(0.01, [](nlohmann::json& j) { j["R_s"] = 12.2; });                            // no flag recorded: derived, past 0.86
  edit(0.02, [](nlohmann::json& j) { j["R_s"] = 12.1; });                            // derived, below it
  const nlohmann::json s = summarize_sweep(root).to_json();
  std::map<double, nlohmann::json> flag;
  for (const auto& p : s["points"]) flag[p["friction"].get<double>()] = p["R_s_box_limited"];
  EXPECT_EQ(flag[0.005], true);
  EXPECT_EQ(flag[0.01], true);
  EXPECT_EQ(flag[0.02], false);
  EXPECT_EQ(flag[0.1], false);
  EXPECT_EQ(s["fits"]["collapse"]["fits"]["R_s"]["points"], 4);
  EXPECT_NE(test::slurp(root + "/summary.csv").find("R_s_box_limited"), std::string::npos);
}

TEST(Summary, CarriesTheSlidingRecordOfEachPoint) {
  const std::string root = test::temp_dir("summary_sliding") + "/s";
  std::filesystem::remove_all(root);
  fake_point(root, 0.05, 0.25, 9.0, false, 20);  // slid
  fake_point(root, 10, 0.25, 0.0, false, 0);     // nothing slid: R_s null
  auto add = [&](const char* name, const nlohmann::json& rec) {
    const std::string f = root + "/points/" + name + "/run.json";
    auto j = nlohmann::json::parse(test::slurp(f));
    j.update(rec);
    std::ofstream(f) << j.dump();
  };
  add("mu_0.05_F_0.25", {{"slid_contacts", 1234}, {"opened_contacts", 56}, {"closed_contacts", 7}, {"R_s", 11.5}, {"R_s50", 6.25}});
  add("mu_10_F_0.25", {{"slid_contacts", 0}, {"opened_contacts", 3}, {"closed_contacts", 2}, {"R_s", nullptr}, {"R_s50", nullptr},
                       {"full_shell_radial_force", 1.01}});
  {  // the dilatation reference's L2 error rides along
    const std::string f = root + "/points/mu_10_F_0.25/run.json";
    auto j = nlohmann::json::parse(test::slurp(f));
    j["analysis"]["dilatation_reference"] = {{"l2_error", 0.0725}};
    std::ofstream(f) << j.dump();
  }
  const nlohmann::json s = summarize_sweep(root).to_json();
  ASSERT_EQ(s["points"].size(), 2u);
  std::map<double, nlohmann::json> by_mu;
  for (const auto& p : s["points"]) by_mu[p["friction"].get<double>()] = p;
  EXPECT_EQ(by_mu[0.05]["slid_contacts"], 1234);
  EXPECT_TRUE(by_mu[0.05]["slid_contacts"].is_number_integer());
  EXPECT_EQ(by_mu[0.05]["opened_contacts"], 56);
  EXPECT_EQ(by_mu[0.05]["closed_contacts"], 7);
  EXPECT_EQ(by_mu[0.05]["R_s"], 11.5);
  EXPECT_EQ(by_mu[0.05]["R_s50"], 6.25);
  EXPECT_EQ(by_mu[10.0]["slid_contacts"], 0);
  EXPECT_TRUE(by_mu[10.0]["R_s"].is_null());
  EXPECT_EQ(by_mu[10.0]["dilatation_l2"], 0.0725);
  EXPECT_EQ(by_mu[10.0]["full_shell_radial_force"], 1.01);
  EXPECT_TRUE(by_mu[0.05]["dilatation_l2"].is_null());
  // summary.csv: the named columns, NaN where a point has no value
  std::istringstream in(test::slurp(root + "/summary.csv"));
  std::string header, line;
  std::getline(in, header);  // the first line is the header: what the table is lives in csv-metadata.json
  std::vector<std::string> names, cells;
  for (std::istringstream h(header); std::getline(h, line, ',');) names.push_back(line);
  std::map<double, std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::map<std::string, std::string> row;
    std::istringstream r(line);
    for (const auto& n : names) std::getline(r, row[n], ',');
    rows[std::stod(row["friction"])] = row;
  }
  for (const char* k : {"slid_contacts", "opened_contacts", "closed_contacts", "R_s", "R_s50"})
    ASSERT_NE(std::find(names.begin(), names.end(), k), names.end()) << k << " in " << header;
  EXPECT_EQ(std::stod(rows[0.05]["slid_contacts"]), 1234);
  EXPECT_EQ(std::stod(rows[0.05]["R_s"]), 11.5);
  EXPECT_EQ(std::stod(rows[0.05]["R_s50"]), 6.25);
  EXPECT_EQ(std::stod(rows[10]["slid_contacts"]), 0);
  EXPECT_EQ(rows[10]["R_s"], "nan");
  // numpy reads the table as it is (genfromtxt, names=True), and every value equals summary.json's
  // (null as NaN, true/false as 1/0, twin_peak as response == "twin-peak"); the CSVW metadata beside it describes it and lists its columns
  const std::string script = root + "/check_csv.py";
  std::ofstream(script) << R"(import sys, json, math, numpy as np
d = sys.argv[1]
a = np.atleast_1d(np.genfromtxt(d + '/summary.csv', delimiter=',', names=True))
pts = sorted(json.load(open(d + '/summary.json'))['points'], key=lambda p: (p['force_target'], p['friction']))
bad = []
for name in a.dtype.names:
    for k, p in enumerate(pts):
        v, w = float(a[name][k]), p.get(name)
        if name == 'twin_peak':  # the JSON names the response
            w = None if p.get('response') is None else p['response'] == 'twin-peak'
        w = float('nan') if w is None else float(w)
        if not (v == w or (math.isnan(v) and math.isnan(w))): bad.append((name, k, v, w))
meta = json.load(open(d + '/csv-metadata.json'))
t = [t for t in meta['tables'] if t['url'] == 'summary.csv'][0]
print('rows', len(a), 'columns', len(a.dtype.names), 'mismatches', bad)
print('metadata', [c['name'] for c in t['tableSchema']['columns']] == list(a.dtype.names), 'described', 'lengths in d' in t['dc:description'])
)";
  const test::Cli py = test::run_shell("/usr/bin/python3 " + script + " " + root);
  ASSERT_EQ(py.rc, 0) << py.out;
  EXPECT_NE(py.out.find("rows 2 columns " + std::to_string(names.size()) + " mismatches []"), std::string::npos) << py.out;
  EXPECT_NE(py.out.find("metadata True described True"), std::string::npos) << py.out;
}

// ------------------------------------------------------------ the sweep runner

namespace {

const std::string tiny_sweep =
    " --quiet --set packing.cells=8 --set perturbation.cluster_radius=1.2 --set sweep.friction=0,0.1,1"
    " --set sweep.force=0.01,0.05";

std::vector<std::string> point_dirs(const std::string& root) {
  std::vector<std::string> v;
  for (const auto& e : std::filesystem::directory_iterator(root + "/points")) v.push_back(e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}

// summary.csv without its wall-time column
std::string summary_without_times(const std::string& root) {
  std::istringstream in(test::slurp(root + "/summary.csv"));
  std::string out, line;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

// A fresh directory for a sweep under `base`.
std::string fresh(const std::string& base, const std::string& name) {
  const std::string d = base + "/" + name;
  std::filesystem::remove_all(d);
  return d;
}

// Two sweeps of the same grid hold the same points with the same fields and summary.
void expect_same_sweep(const std::string& a, const std::string& b) {
  EXPECT_EQ(point_dirs(a), point_dirs(b));
  for (const auto& d : point_dirs(a))
    EXPECT_EQ(test::slurp(a + "/points/" + d + "/response.npy"), test::slurp(b + "/points/" + d + "/response.npy")) << d;
  EXPECT_EQ(summary_without_times(a), summary_without_times(b));
}

}  // namespace

TEST(Sweep, KilledSweepResumesWithIdenticalResultsAndNoRepeatedWork) {
  const std::string base = test::temp_dir("sweep");
  const std::string a = fresh(base, "whole"), b = fresh(base, "killed");
  const test::Cli whole = test::run_cli("sweep -o " + a + tiny_sweep);
  ASSERT_EQ(whole.rc, 0) << whole.out;
  ASSERT_EQ(point_dirs(a).size(), 6u);

  // start the same sweep, kill -9 it once some but not all points are finished
  const std::string cmd = std::string(GREENPACK_CLI) + " sweep -o " + b + tiny_sweep + " > " + base + "/killed.log 2>&1 & echo $!";
  const long pid = std::stol(test::run_shell(cmd).out);
  auto finished = [&] {
    std::vector<std::string> f;
    if (std::filesystem::exists(b + "/points"))
      for (const auto& d : point_dirs(b))
        if (std::filesystem::exists(b + "/points/" + d + "/run.json")) f.push_back(d);
    return f;
  };
  for (int k = 0; k < 6000 && finished().size() < 2; ++k) usleep(10000);
  ASSERT_EQ(kill(pid_t(pid), SIGKILL), 0);
  usleep(300000);  // the running point dies with the sweep (PR_SET_PDEATHSIG)
  const auto before = finished();
  ASSERT_GE(before.size(), 2u);
  ASSERT_LT(before.size(), 6u) << "the sweep finished before it could be killed";
  std::map<std::string, std::string> kept;
  for (const auto& d : before) kept[d] = test::slurp(b + "/points/" + d + "/run.json");
  usleep(500000);
  EXPECT_EQ(finished().size(), before.size()) << "a point went on running after its sweep was killed";

  const test::Cli resumed = test::run_cli("sweep -o " + b + tiny_sweep);
  ASSERT_EQ(resumed.rc, 0) << resumed.out;
  EXPECT_NE(resumed.out.find(std::to_string(before.size()) + " finished, " + std::to_string(6 - before.size()) + " to run"),
            std::string::npos) << resumed.out;
  for (const auto& [d, json] : kept) EXPECT_EQ(json, test::slurp(b + "/points/" + d + "/run.json")) << d << " was redone";
  // every point, resumed or not, equals the uninterrupted sweep's
  expect_same_sweep(a, b);
  // a finished sweep has nothing left to do
  const test::Cli again = test::run_cli("sweep -o " + b + tiny_sweep);
  EXPECT_NE(again.out.find("6 finished, 0 to run"), std::string::npos) << again.out;
}

TEST(Sweep, PerPointLinesFollowQuietAndProgress) {
  // the per-point lines are progress: shown with --progress, not with --quiet (nor, by default,
  // when stderr is not a terminal, as here); the plan line is shown either way
  const std::string base = test::temp_dir("sweep_progress");
  const std::string args = " --set packing.cells=6 --set perturbation.cluster_radius=1.2 --set sweep.friction=0.1 --set sweep.force=0.05";
  const test::Cli shown = test::run_cli("sweep --progress -o " + fresh(base, "p") + args);
  ASSERT_EQ(shown.rc, 0) << shown.out;
  EXPECT_NE(shown.out.find("greenpack sweep: 1/1 done (0 failed)"), std::string::npos) << shown.out;
  const test::Cli quiet = test::run_cli("sweep --quiet -o " + fresh(base, "q") + args);
  ASSERT_EQ(quiet.rc, 0) << quiet.out;
  EXPECT_EQ(quiet.out.find(" done ("), std::string::npos) << quiet.out;
  EXPECT_NE(quiet.out.find("1 points, 0 finished, 1 to run"), std::string::npos) << quiet.out;
}

TEST(Sweep, BadListsAreClearErrors) {
  const std::string d = test::temp_dir("sweep_bad");
  const test::Cli r = test::run_cli("sweep -o " + d + " --set sweep.friction=0,x");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("sweep.friction: 'x' is not a non-negative finite number"), std::string::npos) << r.out;
  const test::Cli f = test::run_cli("sweep -o " + d + " --set sweep.force=0");
  EXPECT_NE(f.out.find("sweep.force: '0' is not a positive finite number"), std::string::npos) << f.out;
  const test::Cli j = test::run_cli("sweep -o " + d + " --jobs 0");
  EXPECT_NE(j.out.find("--jobs must be >= 1"), std::string::npos) << j.out;
}

TEST(Sweep, ListEntriesAreCheckedAsThePointKeysTheyBecome) {
  // an entry is named with its list, against the range of the key it becomes in its point
  const std::string d = test::temp_dir("sweep_lists");
  const std::string args = " --dry-run -o " + d + "/s --set packing.cells=6 --set sweep.force=0.001";
  for (const char* list : {"20000", "0.05,20000"}) {
    const test::Cli r = test::run_cli("sweep" + args + " --set sweep.friction=" + list);
    EXPECT_EQ(r.rc, 2) << list << ": " << r.out;
    EXPECT_NE(r.out.find("sweep.friction: the entry '20000' is out of range: each entry is one point's contact.friction, "
                         "which allows a number in [0, 10000]"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("--set contact.friction"), std::string::npos) << r.out;  // a key the user never gave
  }
  // a subnormal number is a number in range, as it is for contact.friction itself; one below every double is refused, saying so
  const test::Cli sub = test::run_cli("sweep" + args + " --set sweep.friction=1e-320,0.05");
  EXPECT_EQ(sub.rc, 0) << sub.out;
  EXPECT_NE(sub.out.find("2 points (2 frictions x 1 forces)"), std::string::npos) << sub.out;
  EXPECT_EQ(test::run_cli("run --dry-run -o " + d + "/r --set packing.cells=6 --set contact.friction=1e-320").rc, 0);
  const test::Cli tiny = test::run_cli("sweep" + args + " --set sweep.friction=1e-400");
  EXPECT_EQ(tiny.rc, 2) << tiny.out;
  EXPECT_NE(tiny.out.find("sweep.friction: '1e-400' is below the smallest positive double"), std::string::npos) << tiny.out;
  // sweep.force likewise: a subnormal F_app is a positive number; 0 is refused, saying why
  const test::Cli fsub = test::run_cli("sweep --dry-run -o " + d + "/s --set packing.cells=6 --set sweep.friction=0.05 --set sweep.force=1e-320");
  EXPECT_EQ(fsub.rc, 0) << fsub.out;
  const test::Cli f0 = test::run_cli("sweep --dry-run -o " + d + "/s --set packing.cells=6 --set sweep.friction=0.05 --set sweep.force=0.001,0");
  EXPECT_EQ(f0.rc, 2) << f0.out;
  EXPECT_NE(f0.out.find("sweep.force: '0' is not a positive finite number (each entry is one point's perturbation.force"),
            std::string::npos) << f0.out;
  EXPECT_FALSE(std::filesystem::exists(d + "/s"));
}

TEST(Sweep, APointWhoseRunJsonCannotBeReadIsSetAsideAndRunAgain) {
  // a point's run.json cut short (or not a run record): the sweep moves the directory to stale/,
  // says which file and why, and runs the point again -- with or without --fresh; nothing is deleted
  namespace fs = std::filesystem;
  const std::string base = test::temp_dir("sweep_damaged");
  const std::string d = fresh(base, "s");
  // keys the sweep sets per point, given to it too: each point still gets every key once
  const std::string args = " --quiet -o " + d + " --set packing.cells=6 --set perturbation.cluster_radius=1.2 --set sweep.friction=0.1"
                           " --set sweep.force=0.01,0.05 --set contact.friction=0.3 --set integration.threads=1"
                           " --set perturbation.swelling_guess=0.02";
  const test::Cli first = test::run_cli("sweep" + args);
  ASSERT_EQ(first.rc, 0) << first.out;
  EXPECT_NE(first.out.find("--set contact.friction=0.3 is not passed to the points"), std::string::npos) << first.out;
  const std::string lo = d + "/points/mu_0.1_F_0.01", hi = d + "/points/mu_0.1_F_0.05";
  const auto lo_json = nlohmann::json::parse(test::slurp(lo + "/run.json")), hi_json = nlohmann::json::parse(test::slurp(hi + "/run.json"));
  EXPECT_EQ(lo_json["config"]["contact"]["friction"].get<double>(), 0.1);
  EXPECT_EQ(lo_json["config"]["perturbation"]["swelling_guess"].get<double>(), 0.02);  // no finished point below: the user's
  EXPECT_NE(hi_json["config"]["perturbation"]["swelling_guess"].get<double>(), 0.02);  // the sweep's guess from the point below
  const std::string lo_npy = test::slurp(lo + "/response.npy"), hi_npy = test::slurp(hi + "/response.npy");
  ASSERT_TRUE(fs::is_directory(hi + "/analysis"));

  // cut short: set aside and run again
  const std::string cut = test::slurp(hi + "/run.json").substr(0, 100);
  std::ofstream(hi + "/run.json", std::ios::binary | std::ios::trunc) << cut;
  const test::Cli again = test::run_cli("sweep" + args);
  ASSERT_EQ(again.rc, 0) << again.out;
  EXPECT_NE(again.out.find("warning: " + hi + "/run.json: cannot be read: not valid JSON"), std::string::npos) << again.out;
  EXPECT_NE(again.out.find("set aside the point's directory in " + d + "/stale/mu_0.1_F_0.05."), std::string::npos) << again.out;
  EXPECT_NE(again.out.find("2 points, 1 finished, 1 to run"), std::string::npos) << again.out;
  ASSERT_TRUE(fs::is_directory(d + "/stale"));
  std::vector<std::string> aside;
  for (const auto& e : fs::directory_iterator(d + "/stale")) aside.push_back(e.path().string());
  ASSERT_EQ(aside.size(), 1u);
  EXPECT_EQ(test::slurp(aside[0] + "/run.json"), cut);  // kept as it was
  EXPECT_EQ(test::slurp(aside[0] + "/response.npy"), hi_npy);
  EXPECT_TRUE(fs::is_directory(aside[0] + "/analysis"));
  EXPECT_EQ(test::slurp(hi + "/response.npy"), hi_npy);  // the rerun is the same point
  EXPECT_EQ(nlohmann::json::parse(test::slurp(hi + "/run.json"))["point_hash"], hi_json["point_hash"]);
  EXPECT_EQ(nlohmann::json::parse(test::slurp(d + "/summary.json"))["points"].size(), 2u);
  // run --overwrite on the damaged directory says why it cannot tell the run's files, and leaves it
  const test::Cli over = test::run_cli("run -o " + aside[0] + " --overwrite --quiet --set packing.cells=6");
  EXPECT_EQ(over.rc, 2) << over.out;
  EXPECT_NE(over.out.find("holds a run.json that cannot be read"), std::string::npos) << over.out;
  EXPECT_EQ(test::slurp(aside[0] + "/run.json"), cut);

  // valid JSON that is no run record (of this schema, without its keys), rerun with --fresh: the same
  std::ofstream(lo + "/run.json", std::ios::binary | std::ios::trunc) << "{\"schema\": 1, \"converged\": true}";
  const test::Cli fresh_run = test::run_cli("sweep" + args + " --fresh");
  ASSERT_EQ(fresh_run.rc, 0) << fresh_run.out;
  EXPECT_NE(fresh_run.out.find("warning: " + lo + "/run.json"), std::string::npos) << fresh_run.out;
  EXPECT_NE(fresh_run.out.find("set aside the point's directory in " + d + "/stale/mu_0.1_F_0.01."), std::string::npos) << fresh_run.out;
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(d + "/stale")) n += test::slurp(e.path().string() + "/run.json") == "{\"schema\": 1, \"converged\": true}";
  EXPECT_EQ(n, 1u);
  EXPECT_EQ(test::slurp(lo + "/response.npy"), lo_npy);
  const test::Cli done = test::run_cli("sweep" + args);
  EXPECT_EQ(done.rc, 0) << done.out;
  EXPECT_NE(done.out.find("2 points, 2 finished, 0 to run"), std::string::npos) << done.out;
}

TEST(Sweep, MpirunRanksShareThePointsWithTheSameResults) {
  // OpenMPI (Debian openmpi-bin): two ranks, each runs the points of every other friction (3
  // frictions: 4 and 2 points, so each point's first guess is that of the plain sweep); rank 0 summarises
  const std::string base = test::temp_dir("sweep_mpi");
  const std::string a = fresh(base, "plain"), b = fresh(base, "mpi");
  const test::Cli plain = test::run_cli("sweep -o " + a + tiny_sweep);
  ASSERT_EQ(plain.rc, 0) << plain.out;
  const std::string cmd = "mpirun --allow-run-as-root --oversubscribe -np 2 " + std::string(GREENPACK_CLI) + " sweep -o " + b +
                          tiny_sweep + " 2>&1";
  const test::Cli mpi = test::run_shell(cmd);
  const std::string& out = mpi.out;
  ASSERT_EQ(mpi.rc, 0) << out;
  EXPECT_NE(out.find("rank 0/2: 6 points, 0 finished, 4 to run"), std::string::npos) << out;
  EXPECT_NE(out.find("rank 1/2: 6 points, 0 finished, 2 to run"), std::string::npos) << out;
  EXPECT_NE(out.find("6 of 6 points of this grid finished; 6 points in the summary"), std::string::npos) << out;
  expect_same_sweep(a, b);
}

TEST(Sweep, PointsShareTheCompressedPackingWithIdenticalResults) {
  // packing.protocol = compress: the first point compresses and keeps the packing, the
  // second (same packing, contact and integration keys) loads it
  const std::string base = test::temp_dir("sweep_cache");
  std::filesystem::remove_all(base + "/s");
  const std::string keys = " --set packing.cells=6 --set packing.protocol=compress --set packing.compression_stages=2 --set packing.jitter=0.02"
                           " --set perturbation.cluster_radius=1.2 --set contact.friction=0.1";
  const test::Cli s = test::run_cli("sweep --quiet -o " + base + "/s" + keys + " --set sweep.friction=0.1 --set sweep.force=0.01,0.02");
  ASSERT_EQ(s.rc, 0) << s.out;
  const auto a = nlohmann::json::parse(test::slurp(base + "/s/points/mu_0.1_F_0.01/run.json"));
  const auto b = nlohmann::json::parse(test::slurp(base + "/s/points/mu_0.1_F_0.02/run.json"));
  EXPECT_NE(a["packing_source"], b["packing_source"]);  // one computed, one from the cache (jobs run in order)
  EXPECT_TRUE(a["packing_source"] == "cache" || b["packing_source"] == "cache");
  // the same point computed from scratch, without a cache, from the same first iterate (the
  // sweep's guess from the finished point), is identical
  const std::string guess = shortest_decimal(b["config"]["perturbation"]["swelling_guess"].get<double>());
  EXPECT_GT(b["config"]["perturbation"]["swelling_guess"].get<double>(), 0.0);
  const test::Cli r = test::run_cli("run --quiet -o " + base + "/alone --overwrite" + keys + " --set perturbation.force=0.02" +
                                    " --set perturbation.swelling_guess=" + guess);
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(test::slurp(base + "/alone/run.json"))["packing_source"], "computed");
  EXPECT_EQ(test::slurp(base + "/alone/response.npy"), test::slurp(base + "/s/points/mu_0.1_F_0.02/response.npy"));
  EXPECT_EQ(test::slurp(base + "/alone/final.contacts"), test::slurp(base + "/s/points/mu_0.1_F_0.02/final.contacts"));
}

// ------------------------------------------------------------ the calibration's first guess

TEST(SwellingGuess, RatioWithOnePointPowerLawWithTwo) {
  EXPECT_EQ(swelling_guess({}, 0.2), 0.0);
  EXPECT_DOUBLE_EQ(swelling_guess({{0.1, 0.02}}, 0.3), 0.06);
  // s = 0.1 F^0.8 exactly: interpolated and extrapolated on the power law
  auto s = [](double f) { return 0.1 * std::pow(f, 0.8); };
  const std::vector<CalibratedPoint> pts{{0.1, s(0.1)}, {0.4, s(0.4)}, {1.6, s(1.6)}};
  for (double t : {0.2, 0.8, 3.2, 0.05}) EXPECT_NEAR(swelling_guess(pts, t), s(t), 1e-12 * s(t)) << t;
  EXPECT_EQ(swelling_guess({{0.1, -1}, {0, 0.1}}, 0.2), 0.0);  // nothing usable
}

// A 3-force sweep at one friction: each later point starts from the finished ones and needs fewer
// full relaxations than the same point run alone from perturbation.swelling; the point hash is the
// same and the calibrated F_app is within force_tolerance of the target either way.
TEST(Sweep, LaterPointsStartFromTheFinishedOnesAndNeedFewerRelaxations) {
  namespace fs = std::filesystem;
  const std::string base = test::temp_dir("sweep_guess");
  const std::string sw = fresh(base, "sweep");
  const std::string common = " --quiet --set packing.cells=6 --set perturbation.cluster_radius=1.2";
  const test::Cli r = test::run_cli("sweep -o " + sw + common + " --set sweep.friction=0.1 --set sweep.force=0.1,0.2,0.4");
  ASSERT_EQ(r.rc, 0) << r.out;
  const auto summary = test::slurp(sw + "/summary.csv");
  EXPECT_NE(summary.find(",relaxations,wall_s"), std::string::npos) << summary;
  const double tol = 0.02;
  for (const char* F : {"0.1", "0.2", "0.4"}) {
    const double target = std::stod(F);
    const auto j = nlohmann::json::parse(test::slurp(sw + "/points/mu_0.1_F_" + std::string(F) + "/run.json"));
    const std::string alone = fresh(base, std::string("alone_") + F);
    const test::Cli a = test::run_cli("run -o " + alone + common + " --set contact.friction=0.1 --set perturbation.force=" + F);
    ASSERT_EQ(a.rc, 0) << a.out;
    const auto ja = nlohmann::json::parse(test::slurp(alone + "/run.json"));
    EXPECT_EQ(j["point_hash"], ja["point_hash"]) << F;
    EXPECT_EQ(j["relaxations"].get<int>(), int(j["calibration"].size()));
    EXPECT_TRUE(j["calibrated"].get<bool>());
    EXPECT_LE(std::fabs(j["apparent_force"].get<double>() - target), tol * target) << F;
    EXPECT_LE(std::fabs(ja["apparent_force"].get<double>() - target), tol * target) << F;
    std::printf("F_app = %s: relaxations %d with the sweep's guess (s0 = %.6g), %d alone (s0 = %.6g)\n", F,
                j["relaxations"].get<int>(), j["swelling_guess"]["swelling"].get<double>(), ja["relaxations"].get<int>(),
                ja["swelling_guess"]["swelling"].get<double>());
    if (target == 0.1) {  // the first point has nothing to start from
      EXPECT_EQ(j["swelling_guess"]["source"], "perturbation.swelling");
      EXPECT_EQ(j["relaxations"], ja["relaxations"]);
    } else {
      EXPECT_EQ(j["swelling_guess"]["source"], "perturbation.swelling_guess");
      EXPECT_LT(j["relaxations"].get<int>(), ja["relaxations"].get<int>()) << F;
    }
  }
}

TEST(Sweep, GuessesAndResultsDoNotDependOnJobs) {
  // points of one friction wait for those below them: --jobs 3 gives the --jobs 1 fields bit for bit
  const std::string base = test::temp_dir("sweep_guess_jobs");
  const std::string common = " --quiet --set packing.cells=6 --set perturbation.cluster_radius=1.2 --set sweep.friction=0.1,1 "
                             "--set sweep.force=0.1,0.2,0.4";
  const std::string a = fresh(base, "j1"), b = fresh(base, "j3");
  ASSERT_EQ(test::run_cli("sweep -o " + a + common + " --jobs 1").rc, 0);
  ASSERT_EQ(test::run_cli("sweep -o " + b + common + " --jobs 3").rc, 0);
  for (const char* p : {"mu_0.1_F_0.2", "mu_0.1_F_0.4", "mu_1_F_0.4"}) {
    const auto ja = nlohmann::json::parse(test::slurp(a + "/points/" + p + "/run.json"));
    const auto jb = nlohmann::json::parse(test::slurp(b + "/points/" + p + "/run.json"));
    EXPECT_EQ(ja["swelling_guess"], jb["swelling_guess"]) << p;
    EXPECT_EQ(ja["swelling"], jb["swelling"]) << p;
    EXPECT_EQ(test::slurp(a + "/points/" + p + "/response.npy"), test::slurp(b + "/points/" + p + "/response.npy")) << p;
  }
}

// scripts/results.py: every marked table of the docs remade from the summaries under results/.
// On the small committed set (two tiny sweeps at two box sizes): --check finds the stale tables
// and changes nothing, update remakes them with the summaries' values and leaves the text between
// them alone, and a second --check passes.
TEST(Sweep, ResultsTablesAreRemadeFromTheCommittedSummaries) {
  const std::string root = test::temp_dir("results_tables") + "/r";
  std::filesystem::remove_all(root);
  std::filesystem::copy(std::string(GREENPACK_SOURCE_DIR) + "/tests/data/results_small", root, std::filesystem::copy_options::recursive);
  const std::string script = "/usr/bin/python3 " + std::string(GREENPACK_SOURCE_DIR) + "/scripts/results.py";
  const std::string before = test::slurp(root + "/docs/results.md");
  const test::Cli stale = test::run_shell(script + " update --check --root " + root + " 2>&1");
  EXPECT_EQ(stale.rc, 1) << stale.out;
  EXPECT_NE(stale.out.find("results.md: grid small"), std::string::npos) << stale.out;
  EXPECT_EQ(test::slurp(root + "/docs/results.md"), before);
  const test::Cli up = test::run_shell(script + " update --root " + root + " 2>&1");
  ASSERT_EQ(up.rc, 0) << up.out;
  const std::string doc = test::slurp(root + "/docs/results.md");
  EXPECT_EQ(doc.find("stale"), std::string::npos);
  EXPECT_NE(doc.find("Between the tables, text stays as it is."), std::string::npos);
  // the grid's cells are the summary's values: mu = 0.2 at F_app = 0.05, its R_s to 2 decimals
  const auto s = nlohmann::json::parse(test::slurp(root + "/results/small/summary.json"));
  for (const auto& p : s["points"]) {
    if (p["friction"] != 0.2 || p["force_target"] != 0.05) continue;
    char cell[64];
    std::snprintf(cell, sizeof cell, "| 0.05 | 0.2 | %.4g |", p["apparent_force"].get<double>());
    EXPECT_NE(doc.find(cell), std::string::npos) << cell << "\n" << doc;
    std::snprintf(cell, sizeof cell, "| %.2f | ", p["R_s"].get<double>());
    EXPECT_NE(doc.find(cell), std::string::npos) << cell;
  }
  EXPECT_NE(doc.find("ξ_μ (N = 864) | (N = 2048)"), std::string::npos) << doc;  // the two boxes side by side
  EXPECT_NE(doc.find("| 0.1 | 0.2 | "), std::string::npos) << doc;                // the pairs both sets hold
  EXPECT_NE(doc.find("| estimator | box limit f (applied) |"), std::string::npos) << doc;
  EXPECT_NE(doc.find("| F_app | μ whose ξ_μ spans the domain |"), std::string::npos) << doc;
  EXPECT_NE(doc.find("F_rad / F_app"), std::string::npos) << doc;
  const test::Cli again = test::run_shell(script + " update --check --root " + root + " 2>&1");
  EXPECT_EQ(again.rc, 0) << again.out;
  // a table naming a set that is not there is an error naming the file, not a silent blank
  std::ofstream(root + "/docs/more.md") << "<!-- results: grid nowhere -->\n<!-- /results -->\n";
  const test::Cli missing = test::run_shell(script + " update --root " + root + " 2>&1");
  EXPECT_NE(missing.rc, 0);
  EXPECT_NE(missing.out.find("nowhere/summary.json"), std::string::npos) << missing.out;
}

// The docs of this repository agree with its results/: every marked table is what results.py makes.
TEST(Sweep, DocsTablesAgreeWithResults) {
  const test::Cli c = test::run_shell("/usr/bin/python3 " + std::string(GREENPACK_SOURCE_DIR) + "/scripts/results.py update --check --root " +
                                      std::string(GREENPACK_SOURCE_DIR) + " 2>&1");
  EXPECT_EQ(c.rc, 0) << c.out;
}
