// The parameter-free dilatation reference (docs/definitions.md, "Dilatation reference"; issue 10
// item 3): the FFT field against its closed form far from the source, its
// trace and cubic symmetry, the strength from F_hemi(R) R, and a no-slip
// greenpack run against it.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/constants.hpp"
#include "analysis/dilatation_reference.hpp"
#include "analysis/response.hpp"
#include "helpers.hpp"

using namespace greenpack;

namespace {


double wrapd(double d, double L) { return d - L * std::round(d / L); }

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  nlohmann::json j;
  in >> j;
  return j;
}

}  // namespace

// Far from the source (4 w <= r <= L/6) the periodic, Gaussian-smoothed field
// is the infinite-medium closed form sigma_zz = 2 G A (3 cos^2 theta - 1) / r^3
// plus the uniform periodic offset -16 pi G A / (3 V). What is left:
//  - the Gaussian: smoothing leaves a harmonic field unchanged up to terms
//    ~ exp(-r^2 / w^2) <= exp(-16) = 1e-7;
//  - the images beyond the uniform part: C (r / L)^5 relative (the cubic lattice
//    sums of degree 4), (1/6)^5 = 1.3e-4 times C at r = L/6;
//  - Nyquist modes left out: exp(-(pi / h)^2 w^2 / 4) = exp(-17.5) = 2.5e-8 here.
// Measured: the error is C (r/L)^5 with C = 37.5 on r in [4, 6] and 37.9 on
// [6, 8] (the image term, nothing else), at most 4.8e-3 at r = 8; asserted:
// C < 50 on both halves and 6e-3 overall. The offset itself is
// 8 pi r^3 / (3 V) = 0.039 of 2GA/r^3 at r = L/6: leaving it out fails (0.041).
TEST(Dilatation, FftReferenceMatchesClosedFormFarFromSource) {
  const CgGrid g{128, 48.0};  // h = 0.375
  const Vec3 c0{24.1, 23.8, 24.3};  // off the nodes: the phase factor matters
  const double G = 1.4, A = 1e-3, w = 1.0, L = g.length;
  const std::vector<double> zz = dilatation_reference(g, c0, w, G, A, StressComponent::zz, 2);
  ASSERT_EQ(zz.size(), g.points());
  const double off = periodic_offset(G, A, L);
  EXPECT_NEAR(off, -16 * pi * G * A / (3 * L * L * L), 1e-20);
  double worst = 0, worst_no_offset = 0, worst_r = 0, c_inner = 0, c_outer = 0;
  std::size_t used = 0;
  const double h = g.spacing();
  for (int iz = 0; iz < g.n; ++iz)
    for (int iy = 0; iy < g.n; ++iy)
      for (int ix = 0; ix < g.n; ++ix) {
        const double dx = wrapd(ix * h - c0.x, L), dy = wrapd(iy * h - c0.y, L), dz = wrapd(iz * h - c0.z, L);
        const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
        if (r < 4 * w || r > L / 6) continue;
        const double closed = dilatation_zz(2 * G * A, std::hypot(dx, dy), dz);
        const double scale = 2 * G * A / (r * r * r);
        const double v = zz[g.index(ix, iy, iz)];
        const double e = std::fabs(v - closed - off) / scale, q = std::pow(r / L, 5);
        if (e > worst) worst_r = r;
        worst = std::max(worst, e);
        (r < 6 ? c_inner : c_outer) = std::max(r < 6 ? c_inner : c_outer, e / q);
        worst_no_offset = std::max(worst_no_offset, std::fabs(v - closed) / scale);
        ++used;
      }
  EXPECT_GT(used, 10000u);
  // the images beyond the uniform part: error <= C (r / L)^5 with one C over the range
  EXPECT_LT(c_inner, 50.0) << "r in [4, 6]";
  EXPECT_LT(c_outer, 50.0) << "r in [6, 8]";
  EXPECT_LT(worst, 6e-3) << "largest error against the closed form + periodic offset, relative to 2GA/r^3";
  EXPECT_GT(worst_no_offset, 0.03) << "without the periodic offset the comparison must fail";
  std::printf("[ measured ] closed form + offset: max error %.3g of 2GA/r^3 at r = %.2f (without the offset: %.3g); "
              "error / (r/L)^5 at most %.3g (r < 6) and %.3g (r >= 6)\n",
              worst, worst_r, worst_no_offset, c_inner, c_outer);
}

// The trace is exact everywhere (near the source too): 16 pi G A (phi(x - c0) - 1/V);
// the reference has zero mean; the cubic axes are equivalent (xx and yy are zz
// with the axes permuted, for c0 on a node).
TEST(Dilatation, TraceAndIsotropy) {
  const CgGrid g{64, 24.0};  // h = 0.375
  const Vec3 c0{12.0, 12.0, 12.0};  // node 32
  const double G = 2.0, A = 3e-4, w = 1.0, L = g.length, V = L * L * L, h = g.spacing();
  const auto xx = dilatation_reference(g, c0, w, G, A, StressComponent::xx, 2);
  const auto yy = dilatation_reference(g, c0, w, G, A, StressComponent::yy, 2);
  const auto zz = dilatation_reference(g, c0, w, G, A, StressComponent::zz, 2);
  const double peak = 16 * pi * G * A / (std::pow(pi, 1.5) * w * w * w);
  double trace_err = 0, perm_err = 0, sum = 0, big = 0;
  for (int iz = 0; iz < g.n; ++iz)
    for (int iy = 0; iy < g.n; ++iy)
      for (int ix = 0; ix < g.n; ++ix) {
        const double dx = wrapd(ix * h - c0.x, L), dy = wrapd(iy * h - c0.y, L), dz = wrapd(iz * h - c0.z, L);
        const double phi = std::exp(-(dx * dx + dy * dy + dz * dz) / (w * w)) / (std::pow(pi, 1.5) * w * w * w);
        const std::size_t k = g.index(ix, iy, iz);
        trace_err = std::max(trace_err, std::fabs(xx[k] + yy[k] + zz[k] - 16 * pi * G * A * (phi - 1 / V)));
        perm_err = std::max(perm_err, std::fabs(xx[k] - zz[g.index(iz, iy, ix)]));
        perm_err = std::max(perm_err, std::fabs(yy[k] - zz[g.index(ix, iz, iy)]));
        sum += zz[k];
        big = std::max(big, std::fabs(zz[k]));
      }
  EXPECT_LT(trace_err, 1e-7 * peak);  // the Nyquist modes left out: exp(-(pi/h)^2 w^2/4) = 2.5e-8
  EXPECT_LT(perm_err, 1e-12 * big);
  EXPECT_LT(std::fabs(sum) / double(g.points()), 1e-14 * big);
  // the axis: sigma_zz > 0 along z (compression, 3 cos^2 - 1 = 2), < 0 across (-1)
  EXPECT_GT(zz[g.index(32, 32, 32 + 16)], 0);
  EXPECT_LT(zz[g.index(32 + 16, 32, 32)], 0);
  // off-diagonal: symmetric under x <-> y, odd in x
  const auto xy = dilatation_reference(g, c0, w, G, A, StressComponent::xy, 2);
  EXPECT_NEAR(xy[g.index(40, 36, 32)], xy[g.index(36, 40, 32)], 1e-12 * big);
  EXPECT_NEAR(xy[g.index(40, 36, 32)], -xy[g.index(24, 36, 32)], 1e-12 * big);
}

// The octant's reference (a symmetry-reduced run's layout, cg/field_view.hpp), from the
// cosine and sine series, against the whole grid's complex transform at every node: every
// component, c0 on a node off the box centre (the fold wraps), 1/8 of the values stored.
TEST(Dilatation, OctantReferenceEqualsTheWholeGrid) {
  const CgGrid g{48, 18.0};  // h = 0.375
  FieldLayout octant;
  octant.octant = true;
  octant.centre = {30, 20, 31};
  const Vec3 c0{30 * g.spacing(), 20 * g.spacing(), 31 * g.spacing()};
  const double G = 1.7, A = 2e-4, w = 1.0;
  for (StressComponent c : all_components()) {
    const auto whole = dilatation_reference(g, c0, w, G, A, c, 2);
    const auto part = dilatation_reference(g, c0, w, G, A, c, 2, octant);
    ASSERT_EQ(part.size(), std::size_t(25 * 25 * 25));
    const FieldView a(g, whole.data()), b(g, part.data(), octant, c);
    double d = 0, m = 0;
    for (int z = 0; z < g.n; ++z)
      for (int y = 0; y < g.n; ++y)
        for (int x = 0; x < g.n; ++x) d = std::max(d, std::fabs(a.at(x, y, z) - b.at(x, y, z))), m = std::max(m, std::fabs(a.at(x, y, z)));
    EXPECT_GT(m, 0) << component_name(c);
    EXPECT_LT(d, 1e-12 * m) << component_name(c);
    const FieldStats sa = field_stats(a), sb = field_stats(b);
    EXPECT_NEAR(sa.min, sb.min, 1e-12 * m) << component_name(c);
    EXPECT_NEAR(sa.max, sb.max, 1e-12 * m) << component_name(c);
    EXPECT_NEAR(sa.mean, sb.mean, 1e-14 * m) << component_name(c);
  }
}

// A from F_hemi(R) R: exact on the continuum forces of the periodic source; G of FCC; A from s.
TEST(Dilatation, StrengthAndModulus) {
  const double G = 1.3, A = 2e-5, L = 20;
  std::vector<double> R, F;
  for (double r = 2; r <= 4 + 1e-9; r += 0.1) R.push_back(r), F.push_back(4 * pi * G * A / r * hemisphere_periodic_factor(r, L));
  EXPECT_NEAR(strength_from_hemisphere(R, F, G, L), A, 1e-12 * A);
  EXPECT_GT(std::fabs(strength_from_hemisphere(R, F, G, 0) / A - 1), 1e-3);  // the correction matters
  EXPECT_TRUE(std::isnan(strength_from_hemisphere({}, {}, G, L)));
  // 2G = 2 k l^2 / V_p with l = a / sqrt 2, V_p = a^3 / 4
  const double a = 1.41325, l = a / std::sqrt(2.0), vp = a * a * a / 4;
  EXPECT_NEAR(2 * fcc_shear_modulus(1.0, a), 2 * l * l / vp, 1e-14);
  EXPECT_NEAR(fcc_shear_modulus(2.0, a), 4.0 / a, 1e-14);
  EXPECT_NEAR(dilatation_strength_from_swelling(1e-3, 13, 1.0, a), 1e-3 * 13 * vp / (4 * pi * l), 1e-18);
}

// The reference's profile at the deepest layer (bottom_references.csv's dilatation_reference, Fig. 7),
// and its (rho, z) map (Fig. 20), are averaged on the measured bins the way the field's are: a measured field that is the
// reference itself gives the same profile, with the box mean subtracted or, plus a uniform part,
// kept (analysis.background = keep: the reference then carries the measured mean).
TEST(Dilatation, BottomProfileOfTheReferenceIsAveragedAsTheLayers) {
  const CgGrid g{48, 24.0};
  const Vec3 c0{12, 12, 12};  // a node
  const double G = 1.3, A = 2e-5, w = 1.0, L = g.length;
  const std::vector<double> ref = dilatation_reference(g, c0, w, G, A, StressComponent::zz, 2);
  for (const bool keep : {false, true}) {
    std::vector<double> field = ref;
    const double uniform = keep ? 3e-7 : 0.0;
    for (double& v : field) v += uniform;
    AnalysisInput in{g, FieldView(g, field.data()), c0, 1.0, 1e-3};
    in.width = w;
    in.shear_modulus = G;
    for (double r = 2; r <= 4 + 1e-9; r += 0.25)
      in.hemisphere_radius.push_back(r), in.hemisphere_force.push_back(4 * pi * G * A / r * hemisphere_periodic_factor(r, L));
    AnalysisParams p;
    p.subtract_background = !keep;
    const AnalysisResult res = analyze_response(in, p);
    const DilatationResult dref = analyze_dilatation(in, res, p);
    ASSERT_TRUE(dref.available) << dref.note;
    EXPECT_NEAR(dref.strength, A, 1e-9 * A);
    const Profile& measured = res.bottom_layer().profile;
    ASSERT_EQ(dref.bottom_profile.size(), measured.mean.size());
    ASSERT_GT(measured.mean.size(), 3u);
    double scale = 0;
    for (double v : measured.mean) scale = std::max(scale, std::fabs(v));
    ASSERT_GT(scale, 0);
    for (std::size_t k = 0; k < measured.mean.size(); ++k)
      EXPECT_NEAR(dref.bottom_profile[k], measured.mean[k], 1e-12 * scale) << "keep " << keep << ", bin " << k;
    // and its (rho, z) map (rho_z_map.csv's dilatation_reference, Fig. 20) on the measured map's bins: the residual is zero
    ASSERT_EQ(dref.rho_z_map.size(), res.rz_mean.size());
    std::size_t finite = 0;
    for (std::size_t k = 0; k < res.rz_mean.size(); ++k) {
      if (!std::isfinite(res.rz_mean[k])) {
        EXPECT_FALSE(std::isfinite(dref.rho_z_map[k])) << k;  // the same empty bins
        continue;
      }
      ++finite;
      EXPECT_NEAR(dref.rho_z_map[k], res.rz_mean[k], 1e-12 * scale) << "keep " << keep << ", (rho, z) bin " << k;
    }
    EXPECT_GT(finite, 100u);
  }
}

// A no-slip greenpack run (mu = 10, s = 1e-5: nothing slides or opens) against
// the reference, every shell beyond R_c + 2 d, and F_hemi(R) R over the F_app
// window. Measured (N = 4 000, 10^3 cells, R_c = 1 d, 13 particles, grid 72^3):
// shell L2 errors 0.073-0.079 (overall 0.077); the least-squares scale of the
// reference 1.059 (shape error left 0.046); A / A_swelling = 0.93; F_hemi R
// within -8.7 % / +9.3 % of its mean (relative std 4.2 %), the log-log slope of
// F_hemi(R) -0.89 (-0.94 expected with the periodic factor); F_rad / F_hemi = 4.08.
// The bounds sit a little above these.
TEST(Dilatation, NoSlipRunMatchesTheReference) {
  const std::string d = test::temp_dir("dilatation_noslip");
  const test::Cli r = test::run_cli("run -o " + d +
                                    " --quiet --set packing.cells=10 --set perturbation.cluster_radius=1.2"
                                    " --set perturbation.swelling=1e-5 --set contact.friction=10");
  ASSERT_EQ(r.rc, 0) << r.out;
  const nlohmann::json j = read_json(d + "/run.json");
  ASSERT_EQ(j["slid_contacts"].get<int>(), 0) << "the premise: nothing slides";
  ASSERT_EQ(j["opened_contacts"].get<int>(), 0);
  const nlohmann::json& dil = j["analysis"]["dilatation_reference"];
  ASSERT_TRUE(dil["available"].get<bool>()) << dil.dump();
  const double a = j["box_length"].get<double>() / 10;
  EXPECT_NEAR(dil["shear_modulus"].get<double>(), 2.0 / a, 1e-12);
  // (b) every shell beyond R_c + 2 d
  const auto shell_r = dil["shell_r"].get<std::vector<double>>();
  const auto l2 = dil["shell_l2"].get<std::vector<double>>();
  ASSERT_GE(l2.size(), 6u);
  EXPECT_GE(shell_r.front() - 0.25, j["cluster_radius"].get<double>() + 2 - 1e-9);
  for (std::size_t k = 0; k < l2.size(); ++k) EXPECT_LT(l2[k], 0.10) << "shell r = " << shell_r[k];
  EXPECT_LT(dil["l2_error"].get<double>(), 0.10);
  EXPECT_NEAR(dil["diagnostic_fitted_scale"].get<double>(), 1.0, 0.1);
  EXPECT_NEAR(dil["strength_over_swelling_strength"].get<double>(), 1.0, 0.12);
  // the shells.csv column holds the same numbers
  {
    std::ifstream in(d + "/analysis/shells.csv");
    std::string line, header;
    while (std::getline(in, line) && line.rfind("#", 0) == 0) {
    }
    header = line;
    std::size_t col = 0, pos = 0;
    const std::string name = "dilatation_l2";
    const std::size_t at = header.find(name);
    ASSERT_NE(at, std::string::npos) << header;
    for (std::size_t p = 0; p < at; ++p)
      if (header[p] == ',') ++col;
    std::size_t row = 0;
    while (std::getline(in, line)) {
      std::size_t c = 0;
      for (pos = 0; c < col; ++pos)
        if (line[pos] == ',') ++c;
      ASSERT_LT(row, l2.size());
      EXPECT_NEAR(std::stod(line.substr(pos)), l2[row], 1e-12 * l2[row]);
      ++row;
    }
    EXPECT_EQ(row, l2.size());
  }
  // (c) F_hemi(R) R constant over the F_app window
  const auto R = j["hemisphere_force"]["radius"].get<std::vector<double>>();
  const auto F = j["hemisphere_force"]["force"].get<std::vector<double>>();
  const auto Frad = j["hemisphere_force"]["full_shell_radial_force"].get<std::vector<double>>();
  ASSERT_EQ(R.size(), F.size());
  ASSERT_EQ(R.size(), Frad.size());
  double mean = 0;
  for (std::size_t k = 0; k < R.size(); ++k) mean += F[k] * R[k] / double(R.size());
  EXPECT_NEAR(dil["hemisphere_force_times_radius"].get<double>(), mean, 1e-12 * mean);
  double mx = 0, my = 0, sxy = 0, sxx = 0, worst = 0;
  for (std::size_t k = 0; k < R.size(); ++k) {
    worst = std::max(worst, std::fabs(F[k] * R[k] / mean - 1));
    mx += std::log(R[k]) / double(R.size()), my += std::log(F[k]) / double(R.size());
  }
  for (std::size_t k = 0; k < R.size(); ++k)
    sxy += (std::log(R[k]) - mx) * (std::log(F[k]) - my), sxx += (std::log(R[k]) - mx) * (std::log(R[k]) - mx);
  EXPECT_LT(worst, 0.12) << "F_hemi(R) R within 12 % of its mean at every R";
  EXPECT_LT(dil["hemisphere_force_times_radius_rel_std"].get<double>(), 0.06);
  EXPECT_NEAR(sxy / sxx, -1.0, 0.15) << "F_hemi ~ 1/R";
  // full-shell convention: F_rad = 4 F_hemi for a centre of dilatation
  EXPECT_NEAR(j["full_shell_radial_force"].get<double>() / j["apparent_force"].get<double>(), 4.0, 0.25);
  EXPECT_NEAR(dil["full_shell_over_apparent_force"].get<double>(),
              j["full_shell_radial_force"].get<double>() / j["apparent_force"].get<double>(), 1e-12);
  // greenpack analyze recomputes the same reference from the run directory
  const test::Cli an = test::run_cli("analyze " + d);
  ASSERT_EQ(an.rc, 0) << an.out;
  const nlohmann::json k = read_json(d + "/run.json")["analysis"]["dilatation_reference"];
  EXPECT_NEAR(k["l2_error"].get<double>(), dil["l2_error"].get<double>(), 1e-6 * dil["l2_error"].get<double>());
  EXPECT_NEAR(k["strength"].get<double>(), dil["strength"].get<double>(), 1e-12 * dil["strength"].get<double>());
  std::ifstream hf(d + "/analysis/hemisphere_force.csv");
  EXPECT_TRUE(hf.good());
  // the bound can fail: the same point with sliding (mu = 0.05, s = 1e-3; measured
  // 744 slid, shell L2 0.10-0.27) exceeds it
  const std::string ds = test::temp_dir("dilatation_sliding");
  const test::Cli rs = test::run_cli("run -o " + ds +
                                     " --quiet --set packing.cells=10 --set perturbation.cluster_radius=1.2"
                                     " --set perturbation.swelling=1e-3 --set contact.friction=0.05");
  ASSERT_EQ(rs.rc, 0) << rs.out;
  const nlohmann::json js = read_json(ds + "/run.json");
  EXPECT_GT(js["slid_contacts"].get<int>(), 0);
  EXPECT_GT(js["analysis"]["dilatation_reference"]["max_shell_l2"].get<double>(), 0.15);
}
