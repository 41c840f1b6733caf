// Response analysis on synthetic fields sampled on the grid: the Boussinesq
// field, the centre of dilatation, a cone that fades into an isotropic
// response at a known radius, the same with noise, an asymmetric field;
// thread-count independence.
#include <cmath>
#include <cstring>
#include <functional>

#include <filesystem>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "core/constants.hpp"
#include "analysis/response.hpp"
#include "helpers.hpp"
#include "packing/disorder.hpp"

using namespace greenpack;

namespace {


struct Synthetic {
  CgGrid grid{144, 28.26};
  Vec3 origin{14.13, 14.13, 14.13};  // the node (72, 72, 72)
  std::vector<double> v;
  // f(rho, depth, dx, dz)
  explicit Synthetic(const std::function<double(double, double, double, double)>& f) {
    v.resize(grid.points());
    const double h = grid.spacing(), L = grid.length;
    auto wrap = [&](double d) { return d - L * std::round(d / L); };
    for (int z = 0; z < grid.n; ++z)
      for (int y = 0; y < grid.n; ++y)
        for (int x = 0; x < grid.n; ++x) {
          const double dx = wrap(x * h - origin.x), dy = wrap(y * h - origin.y), dz = wrap(z * h - origin.z);
          v[grid.index(x, y, z)] = f(std::hypot(dx, dy), std::fabs(dz), dx, dz);
        }
  }
  AnalysisResult analyze(AnalysisParams p = {}, double force = 0.25) const {
    p.subtract_background = false;  // the synthetic fields have no uniform part to remove
    AnalysisInput in{grid, FieldView(grid, v.data()), origin, 2.0, force};
    return analyze_response(in, p);
  }
};

double boussinesq(double rho, double z) {
  const double r = std::hypot(rho, z);
  return r < 1 ? boussinesq_zz(0.25, 0, 1) : boussinesq_zz(0.25, rho, z);
}

// 1/r^2 times a cone at theta_c (width 6 degrees) inside r_fade, the
// isotropic cos^3(theta) outside
double cone(double rho, double z, double theta_c, double r_fade) {
  const double r = std::max(std::hypot(rho, z), 1.0);
  const double theta = std::atan2(rho, z) * 180 / pi;
  if (r < r_fade) return std::exp(-0.5 * std::pow((theta - theta_c) / 6.0, 2)) / (r * r);
  const double c = z / r;
  return c * c * c / (r * r);
}

}  // namespace

TEST(Analysis, ReferenceWidths) {
  EXPECT_NEAR(boussinesq_fwhm_over_z(), 1.1305, 5e-5);
  EXPECT_NEAR(dilatation_fwhm_over_z(), 1.0014, 5e-4);
  // the Boussinesq field integrates to F over a plane
  double s = 0;
  for (double rho = 0.0005; rho < 2000; rho += 0.001) s += boussinesq_zz(0.25, rho, 1.0) * 2 * pi * rho * 0.001;
  EXPECT_NEAR(s, 0.25, 1e-4);
}

TEST(Analysis, BoussinesqFieldIsSinglePeakAndIsotropic) {
  const AnalysisResult r = Synthetic([](double rho, double z, double, double) { return boussinesq(rho, z); }).analyze();
  for (const auto& l : r.layers) EXPECT_FALSE(l.twin_peak) << l.name;
  EXPECT_EQ(r.response, "single-peak");
  EXPECT_TRUE(r.isotropic);
  EXPECT_EQ(r.xi_mu, 0.0);
  EXPECT_EQ(r.theta_mu, 0.0);
  EXPECT_EQ(r.xi_half, 0.0);
  EXPECT_EQ(r.xi_cross, 0.0);
  EXPECT_EQ(r.theta_first, 0.0);
  EXPECT_FALSE(r.box_limited);
  const LayerResult& bottom = r.layers.back();
  EXPECT_NEAR(bottom.fwhm_ratio, 1.0, 0.01);
  EXPECT_NEAR(r.boussinesq.fitted, 0.25, 0.0025);
  EXPECT_NEAR(r.boussinesq.amplitude_ratio, 1.0, 0.01);
  EXPECT_LT(r.boussinesq.l2_error, 0.01);
  EXPECT_EQ(r.better_reference, "boussinesq");
  EXPECT_LT(r.asymmetry, 1e-12);
}

TEST(Analysis, CentreOfDilatationIsRecognised) {
  const AnalysisResult r = Synthetic([](double rho, double z, double, double) {
                             const double rr = std::max(std::hypot(rho, z), 1.0);
                             return 0.05 * (2 * z * z - rho * rho) / std::pow(rr, 5);
                           }).analyze();
  EXPECT_EQ(r.better_reference, "dilatation");
  EXPECT_NEAR(r.dilatation.fitted, 0.05, 0.0005);
  EXPECT_LT(r.dilatation.fitted_l2_error, 0.01);
  EXPECT_GT(r.boussinesq.fitted_l2_error, 0.05);
  EXPECT_NEAR(r.layers.back().fwhm_ratio * boussinesq_fwhm_over_z(), dilatation_fwhm_over_z(), 0.01);
}

TEST(Analysis, ConeFadingIntoIsotropyGivesThetaAndXi) {
  const AnalysisResult r =
      Synthetic([](double rho, double z, double, double) { return cone(rho, z, 30.0, 9.0); }).analyze();
  EXPECT_FALSE(r.isotropic);
  EXPECT_FALSE(r.spans_domain);
  EXPECT_NEAR(r.theta_mu, 30.0, 4.0);
  EXPECT_NEAR(r.theta_mu_left, -30.0, 4.0);
  EXPECT_NEAR(r.theta_mu_right, 30.0, 4.0);
  EXPECT_NEAR(r.xi_mu, 9.0, 0.5);
  EXPECT_EQ(r.layers.front().twin_peak, true);  // the top layer (z = 2.8 d) cuts the cone
  std::printf("  cone: theta_mu %.2f (left %.2f right %.2f), xi_mu %.2f\n", r.theta_mu, r.theta_mu_left, r.theta_mu_right, r.xi_mu);

  // a cone that never fades spans the domain
  const AnalysisResult s =
      Synthetic([](double rho, double z, double, double) { return cone(rho, z, 30.0, 1e9); }).analyze();
  EXPECT_TRUE(s.spans_domain);
  EXPECT_EQ(s.xi_mu, s.scan_limit);
  EXPECT_EQ(s.response, "twin-peak");
}

namespace {

// A field isotropic in angle (1/r^2, no direction stands out) except for anisotropic shells:
// zones = {r_in, r_out, theta_c, weight}: within [r_in, r_out) the profile has a bump of
// relative height `weight` (width 6 degrees) at theta_c on top of the flat part; weight < 0
// gives the pure cone of cone() there.
struct Zone {
  double r_in, r_out, theta_c, weight;
};
double zoned(double rho, double z, const std::vector<Zone>& zones) {
  const double r = std::max(std::hypot(rho, z), 1.0);
  const double theta = std::atan2(rho, z) * 180 / pi;
  for (const Zone& s : zones)
    if (r >= s.r_in && r < s.r_out) {
      const double bump = std::exp(-0.5 * std::pow((theta - s.theta_c) / 6.0, 2));
      return (s.weight < 0 ? bump : 1 + s.weight * bump) / (r * r);
    }
  const double c = z / r;
  return c * c * c / (r * r);
}

void expect_estimators_agree(const AnalysisResult& r, double within) {
  EXPECT_NEAR(r.xi_half, r.xi_mu, within);
  EXPECT_NEAR(r.xi_cross, r.xi_mu, within);
  EXPECT_FALSE(r.xi_half_disagrees);
  EXPECT_FALSE(r.xi_cross_disagrees);
}

}  // namespace

TEST(Analysis, ZoneStartingBeyondTheFirstLayerIsFound) {
  // r_min = R_c + 2 d = 4 d: the first scanned layer [4, 4.5) is isotropic, the cone starts at 4.5 d
  const AnalysisResult r =
      Synthetic([](double rho, double z, double, double) { return zoned(rho, z, {{4.5, 9.0, 30.0, -1}}); }).analyze();
  ASSERT_FALSE(r.shells.empty());
  const ShellResult* first = nullptr;
  for (const auto& s : r.shells)
    if (s.valid && !first) first = &s;
  ASSERT_NE(first, nullptr);
  EXPECT_NEAR(first->r, 4.25, 1e-12);
  EXPECT_FALSE(first->anisotropic);
  EXPECT_FALSE(r.isotropic);
  EXPECT_NEAR(r.xi_mu, 9.0, 0.5);
  EXPECT_NEAR(r.zone_start, 4.75, 1e-12);
  EXPECT_NEAR(r.theta_mu, 30.0, 4.0);
  EXPECT_NEAR(r.theta_first, 30.0, 4.0);
  EXPECT_NEAR(r.theta_first_r, 4.75, 1e-12);
  // box-limited by the measured rule: xi_mu from half the scan limit on; the angles from 0.95
  EXPECT_EQ(r.box_limited, r.xi_mu >= 0.5 * r.scan_limit) << r.xi_mu << " of " << r.scan_limit;
  EXPECT_FALSE(r.theta_box_limited);
  expect_estimators_agree(r, 0.5);
}

TEST(Analysis, ZoneIsTheRunAroundTheMostAnisotropicLayer) {
  // a weak zone (D/sigma ~ 0.1, peak at 20 degrees) at 4.5-5.5 d, a flat gap, the strong cone
  // (D/sigma ~ 1, 30 degrees) at 6.5-10 d: xi_mu ends the strong zone, theta_first is the weak one's
  const AnalysisResult r = Synthetic([](double rho, double z, double, double) {
                             return zoned(rho, z, {{4.5, 5.5, 20.0, 0.12}, {5.5, 6.5, 0.0, 0.0}, {6.5, 10.0, 30.0, -1}});
                           }).analyze();
  int weak = 0;
  for (const auto& s : r.shells)
    if (s.valid && s.r < 5.5) weak += s.anisotropic;
  EXPECT_EQ(weak, 2);
  EXPECT_NEAR(r.xi_mu, 10.0, 0.5);
  EXPECT_NEAR(r.zone_start, 6.75, 1e-12);
  EXPECT_NEAR(r.theta_mu, 30.0, 4.0);
  EXPECT_NEAR(r.theta_first, 20.0, 4.0);
  EXPECT_NEAR(r.theta_first_r, 4.75, 1e-12);
  expect_estimators_agree(r, 0.5);
}

TEST(Analysis, ZoneReachingTheScanLimitSpansTheDomainAndIsBoxLimited) {
  const AnalysisResult s =
      Synthetic([](double rho, double z, double, double) { return zoned(rho, z, {{4.5, 1e9, 30.0, -1}}); }).analyze();
  EXPECT_TRUE(s.spans_domain);
  EXPECT_TRUE(s.box_limited);
  EXPECT_EQ(s.xi_mu, s.scan_limit);
  EXPECT_TRUE(s.xi_half_spans && s.xi_cross_spans);
  // a finite xi at 0.9 of the scan limit is box-limited without spanning the domain
  const AnalysisResult b =
      Synthetic([](double rho, double z, double, double) { return cone(rho, z, 30.0, 12.75); }).analyze();
  EXPECT_FALSE(b.spans_domain);
  EXPECT_NEAR(b.xi_mu, 12.75, 0.5);
  EXPECT_GE(b.xi_mu, 0.8 * b.scan_limit);
  EXPECT_TRUE(b.box_limited);
  EXPECT_TRUE(b.xi_half_box_limited && b.xi_cross_box_limited);
  // and the flag follows the fraction
  AnalysisParams loose;
  loose.box_limited_fraction = 0.95;
  EXPECT_FALSE(Synthetic([](double rho, double z, double, double) { return cone(rho, z, 30.0, 12.75); }).analyze(loose).box_limited);
}

TEST(Analysis, ThreeEstimatorsAgreeOnACleanCone) {
  for (double fade : {7.0, 9.0, 11.0}) {
    const AnalysisResult r =
        Synthetic([fade](double rho, double z, double, double) { return cone(rho, z, 30.0, fade); }).analyze();
    EXPECT_NEAR(r.xi_mu, fade, 0.5) << fade;
    expect_estimators_agree(r, 0.5);
    std::printf("  cone to %.1f d: xi_mu %.3f, xi_half %.3f, xi_cross %.3f\n", fade, r.xi_mu, r.xi_half, r.xi_cross);
  }
}

TEST(Analysis, NoiseLeavesTheResultsWithinBounds) {
  Rng rng(7);
  std::vector<double> noise(CgGrid{144, 28.26}.points());
  for (double& x : noise) x = rng.uniform(-1, 1);
  std::size_t k = 0;
  // 10 % multiplicative noise node by node
  const AnalysisResult c = Synthetic([&](double rho, double z, double, double) {
                             return cone(rho, z, 30.0, 9.0) * (1 + 0.1 * noise[k++]);
                           }).analyze();
  EXPECT_NEAR(c.theta_mu, 30.0, 4.0);
  EXPECT_NEAR(c.xi_mu, 9.0, 0.5);
  // each estimator moves by at most one layer (0.5 d) from its clean value, at 10 % and at 60 %
  // node-by-node noise
  const AnalysisResult clean = Synthetic([](double rho, double z, double, double) { return cone(rho, z, 30.0, 9.0); }).analyze();
  for (double level : {0.1, 0.6}) {
    k = 0;
    const AnalysisResult n = Synthetic([&](double rho, double z, double, double) {
                               return cone(rho, z, 30.0, 9.0) * (1 + level * noise[k++]);
                             }).analyze();
    EXPECT_FALSE(n.isotropic) << level;
    EXPECT_LE(std::fabs(n.xi_mu - clean.xi_mu), 0.5) << level;
    EXPECT_LE(std::fabs(n.xi_half - clean.xi_half), 0.5) << level;
    EXPECT_LE(std::fabs(n.xi_cross - clean.xi_cross), 0.5) << level;
    EXPECT_LE(std::fabs(n.theta_first - clean.theta_first), 4.0) << level;
    std::printf("  cone, noise %.1f: xi_mu %.3f (clean %.3f), xi_half %.3f (%.3f), xi_cross %.3f (%.3f), theta_first %.2f (%.2f)\n",
                level, n.xi_mu, clean.xi_mu, n.xi_half, clean.xi_half, n.xi_cross, clean.xi_cross, n.theta_first, clean.theta_first);
  }
  {  // additive noise of 0.3 of the cone's peak at its fading radius
    k = 0;
    const double a = 0.3 / 81;
    const AnalysisResult n = Synthetic([&](double rho, double z, double, double) {
                               return cone(rho, z, 30.0, 9.0) + a * noise[k++];
                             }).analyze();
    EXPECT_LE(std::fabs(n.xi_mu - clean.xi_mu), 0.5);
    EXPECT_LE(std::fabs(n.xi_half - clean.xi_half), 0.5);
    EXPECT_LE(std::fabs(n.xi_cross - clean.xi_cross), 0.5);
    std::printf("  cone, additive noise: xi_mu %.3f, xi_half %.3f, xi_cross %.3f, theta_mu %.2f\n", n.xi_mu, n.xi_half, n.xi_cross,
                n.theta_mu);
  }
  k = 0;
  const AnalysisResult b = Synthetic([&](double rho, double z, double, double) {
                             return boussinesq(rho, z) * (1 + 0.1 * noise[k++]);
                           }).analyze();
  EXPECT_TRUE(b.isotropic);
  EXPECT_EQ(b.response, "single-peak");
  EXPECT_NEAR(b.boussinesq.fitted, 0.25, 0.0025);
  EXPECT_NEAR(b.layers.back().fwhm_ratio, 1.0, 0.02);
}

TEST(Analysis, AsymmetryIsReported) {
  const AnalysisResult r = Synthetic([](double rho, double z, double, double dz) {
                             return cone(rho, z, 30.0, 9.0) * (dz > 0 ? 1.3 : 1.0);
                           }).analyze();
  EXPECT_NEAR(r.asymmetry, 0.3 / 1.15, 0.01);  // (1.3 - 1) / mean(1.3, 1)
  EXPECT_GT(r.layers.back().asymmetry, 0.2);
  AnalysisParams upper;
  upper.halves = "upper";
  const AnalysisResult u = Synthetic([](double rho, double z, double, double dz) {
                             return cone(rho, z, 30.0, 9.0) * (dz > 0 ? 1.3 : 1.0);
                           }).analyze(upper);
  EXPECT_NEAR(u.layers.back().map[0] / r.layers.back().map[0], 1.3 / 1.15, 1e-9);
}

TEST(Analysis, IndependentOfThreadCount) {
  const Synthetic f([](double rho, double z, double, double) { return cone(rho, z, 24.0, 7.0); });
  AnalysisParams p1, p2;
  p1.threads = 1;
  p2.threads = 2;
  const AnalysisResult a = f.analyze(p1), b = f.analyze(p2);
  EXPECT_EQ(0, std::memcmp(&a.background, &b.background, sizeof(double)));
  EXPECT_EQ(a.xi_mu, b.xi_mu);
  EXPECT_EQ(a.theta_mu, b.theta_mu);
  EXPECT_EQ(0, std::memcmp(a.scan_mean.data(), b.scan_mean.data(), 8 * a.scan_mean.size()));
}

TEST(Analysis, BadParametersNameTheKey) {
  const Synthetic f([](double, double, double, double) { return 1.0; });
  AnalysisParams p;
  p.angle_bin = 50;
  EXPECT_THROW(f.analyze(p), Error);
  p = {};
  p.halves = "both";
  try {
    f.analyze(p);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("analysis.halves"), std::string::npos);
  }
}

// ------------------------------------------------------------ real small runs

namespace {

nlohmann::json run_point(const std::string& name, double mu, double force) {
  const std::string d = test::temp_dir("analysis_run") + "/" + name;
  const test::Cli r = test::run_cli("run --quiet -o " + d + " --overwrite --set packing.cells=12 --set contact.friction=" +
                                    std::to_string(mu) + " --set perturbation.force=" + std::to_string(force));
  EXPECT_EQ(r.rc, 0) << r.out;
  auto j = nlohmann::json::parse(test::slurp(d + "/run.json"));
  j["dir"] = d;
  return j;
}

}  // namespace

TEST(AnalysisRuns, FrictionlessIsTwinPeakAndHighFrictionSmallForceSinglePeak) {
  // N = 4 * 12^3 = 6912, the 13-particle cluster
  const auto a = run_point("mu0", 0.0, 0.25);
  EXPECT_EQ(a["response"], "twin-peak");
  EXPECT_GT(a["theta_mu"].get<double>(), 20.0);
  EXPECT_TRUE(a["analysis"]["spans_domain"].get<bool>());
  EXPECT_TRUE(a["fwhm_ratio"].is_null());
  const auto b = run_point("mu10", 10.0, 0.005);
  EXPECT_EQ(b["response"], "single-peak");
  // no twin-peak direction; at most one marginal anisotropic layer (the revised xi_mu counts a
  // single layer; at N = 6912 one at 5.25 d has D/tolerance = 1.0006), which xi_cross does not confirm
  EXPECT_LT(b["theta_mu"].get<double>(), 8.0);
  const auto& ba = b["analysis"];
  EXPECT_TRUE(b["xi_mu"].get<double>() == 0.0 || ba["zone_start"] == ba["zone_end"]) << ba.dump();
  EXPECT_TRUE(b["xi_mu"].get<double>() == 0.0 || ba["xi_estimators_disagree"].get<bool>()) << ba.dump();
  for (const char* k : {"xi_half", "xi_cross", "theta_first", "box_limited"}) EXPECT_TRUE(b.contains(k)) << k;
  EXPECT_GT(b["fwhm_ratio"].get<double>(), 0.5);
  for (const char* f : {"layer_bottom_map.csv", "layer_bottom_profile.csv", "rho_z_map.csv", "angular_scan.csv", "shells.csv",
                        "angular_profile_mean.csv", "bottom_references.csv"})
    EXPECT_TRUE(std::filesystem::exists(a["dir"].get<std::string>() + "/analysis/" + f)) << f;
  // the tables open in numpy with the header's columns
  const std::string out = test::run_shell("/usr/bin/python3 -c \"import numpy as np; t = np.genfromtxt('" + a["dir"].get<std::string>() +
                                           "/analysis/shells.csv', delimiter=',', names=True); "
                                           "print(t.dtype.names[:4], len(t))\" 2>&1").out;
  EXPECT_NE(out.find("('r', 'theta_left', 'theta_right', 'theta_max')"), std::string::npos) << out;

  // re-analysis with other settings needs no re-simulation
  const std::string d = a["dir"].get<std::string>();
  const test::Cli r = test::run_cli("analyze " + d + " --set analysis.layers=0.3,0.9x --set analysis.layer_names=near,far");
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("analysis.layers: '0.9x' is not a number"), std::string::npos) << r.out;
  const test::Cli q = test::run_cli("analyze " + d + " --set analysis.angle_bin=6 --set analysis.layers=0.3,0.9 "
                                    "--set analysis.layer_names=near,far");
  ASSERT_EQ(q.rc, 0) << q.out;
  const auto k = nlohmann::json::parse(test::slurp(d + "/run.json"));
  EXPECT_EQ(k["analysis_config"]["angle_bin"].get<double>(), 6.0);
  EXPECT_EQ(k["analysis"]["layers"].size(), 2u);
  EXPECT_EQ(k["analysis"]["layers"][1]["name"], "far");
  EXPECT_TRUE(std::filesystem::exists(d + "/analysis/layer_far_map.csv"));
  EXPECT_EQ(k["response"], "twin-peak");

  // greenpack cg rewriting the field with other components: run.json's record follows, and the
  // run is analysed again with the settings it was last analysed with (never left stale)
  const test::Cli c = test::run_cli("cg " + d + " --set cg.components=xz,zz --set cg.precision=float64");
  ASSERT_EQ(c.rc, 0) << c.out;
  const auto kc = nlohmann::json::parse(test::slurp(d + "/run.json"));
  EXPECT_EQ(kc["cg"]["components"], nlohmann::json({"xz", "zz"}));
  EXPECT_EQ(kc["analysis_config"]["angle_bin"].get<double>(), 6.0);
  EXPECT_EQ(kc["analysis"]["layers"][1]["name"], "far");
  EXPECT_EQ(kc["response"], "twin-peak");
  // analyze keeps the recorded settings it is not given: back to the defaults explicitly
  const test::Cli q2 = test::run_cli("analyze " + d + " --set analysis.angle_bin=4 --set analysis.layers=0.2,0.5,0.85 "
                                     "--set analysis.layer_names=top,middle,bottom");
  ASSERT_EQ(q2.rc, 0) << q2.out;
  const auto k2 = nlohmann::json::parse(test::slurp(d + "/run.json"));
  EXPECT_EQ(k2["response"], "twin-peak");
  EXPECT_NEAR(k2["theta_mu"].get<double>(), a["theta_mu"].get<double>(), 0.01);  // float64 file now, float32 before
  // keys of another stage are refused, not dropped
  const test::Cli w = test::run_cli("analyze " + d + " --set cg.width=2");
  EXPECT_EQ(w.rc, 2);
  EXPECT_NE(w.out.find("cg.width does not apply to greenpack analyze"), std::string::npos) << w.out;
  const test::Cli w2 = test::run_cli("cg " + d + " --set analysis.angle_bin=2");
  EXPECT_EQ(w2.rc, 2);
  EXPECT_NE(w2.out.find("analysis.angle_bin does not apply to greenpack cg"), std::string::npos) << w2.out;
  // of the integration keys only the thread count applies (and the help lists only it)
  const test::Cli w3 = test::run_cli("analyze " + d + " --set integration.dt=0.9");
  EXPECT_EQ(w3.rc, 2);
  EXPECT_NE(w3.out.find("integration.dt does not apply to greenpack analyze (it takes analysis.*, integration.threads keys)"), std::string::npos) << w3.out;
  for (const char* cmd : {"analyze --help", "cg --help"}) {
    const std::string h = test::run_cli(cmd).out;
    EXPECT_NE(h.find("integration.threads"), std::string::npos) << cmd;
    EXPECT_EQ(h.find("integration.dt"), std::string::npos) << cmd;
  }
  // a field without zz: the stale analysis is removed, not left beside it
  ASSERT_EQ(test::run_cli("cg " + d + " --set cg.components=xx").rc, 0);
  const auto k3 = nlohmann::json::parse(test::slurp(d + "/run.json"));
  EXPECT_TRUE(k3["analysis"].is_null());
  EXPECT_TRUE(k3["theta_mu"].is_null());
  EXPECT_FALSE(std::filesystem::exists(d + "/analysis"));
}

// The detector's systematics (analysis/xi_sensitivity.csv): xi read again with the tolerance
// fraction and r_min changed. A twin-peak bump of relative height w(r) = 0.5 exp(-(r - 4)/3) on
// a flat 1/r^2 profile has D / sigma(theta_max) = w / (1 + w), so the zone ends where that falls
// to the tolerance fraction f: xi_mu(f) = 4 + 3 ln((1 - f) / (2 f)), 10.75 d at f = 0.05. r_min
// moves none of it while the scan still starts inside the zone.
TEST(Analysis, SensitivityRowsFollowTheToleranceAsTheFieldSaysAndRepeatTheResultAtTheChosenSettings) {
  const Synthetic field([](double rho, double z, double, double) {
    const double r = std::max(std::hypot(rho, z), 1.0);
    const double theta = std::atan2(rho, z) * 180 / pi;
    const double w = 0.5 * std::exp(-(r - 4) / 3);
    return (1 + w * std::exp(-0.5 * std::pow((theta - 30) / 6.0, 2))) / (r * r);
  });
  const AnalysisResult r = field.analyze();
  ASSERT_EQ(r.sensitivity.size(), 11u);  // five tolerances, six r_min offsets
  int at_chosen = 0;
  for (const SensitivityRow& s : r.sensitivity) {
    if (s.tolerance_fraction == 0.05 && s.r_min_offset == 2) {
      ++at_chosen;
      EXPECT_EQ(s.xi_mu, r.xi_mu);
      EXPECT_EQ(s.xi_half, r.xi_half);
      EXPECT_EQ(s.xi_cross, r.xi_cross);
      EXPECT_EQ(s.theta_mu, r.theta_mu);
    }
    if (s.r_min_offset == 2) {
      const double f = s.tolerance_fraction;
      EXPECT_NEAR(s.xi_mu, 4 + 3 * std::log((1 - f) / (2 * f)), 0.75) << "tolerance fraction " << f;
    } else {
      EXPECT_EQ(s.tolerance_fraction, 0.05);
      EXPECT_NEAR(s.xi_mu, r.xi_mu, 0.5) << "r_min_offset " << s.r_min_offset;
    }
  }
  EXPECT_EQ(at_chosen, 2);  // once in each series
  std::printf("  xi_mu at f = 0.025 .. 0.1:");
  for (const SensitivityRow& s : r.sensitivity)
    if (s.r_min_offset == 2) std::printf(" %.2f", s.xi_mu);
  std::printf("\n");
}
