#include "pipeline/analysis_step.hpp"
#include "core/constants.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <sstream>

#include "analysis/dilatation_reference.hpp"
#include "core/decimal.hpp"
#include "core/error.hpp"
#include "dem/contact_law.hpp"
#include "io/csv.hpp"

namespace greenpack {

namespace {

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

AnalysisParams analysis_settings(const Config& cfg) {
  AnalysisParams p;
  p.layer_depths = parse_numbers(cfg.analysis.layers, "analysis.layers",
                                 "a number (give fractions of L/2, e.g. \"0.2 0.5 0.85\")");
  p.layer_names = split_list(cfg.analysis.layer_names);
  // each name becomes part of a file name (analysis/layer_<name>_map.csv): any text but a path
  for (std::size_t k = 0; k < p.layer_names.size(); ++k) {
    const std::string& n = p.layer_names[k];
    if (n.find('/') != std::string::npos || n == "." || n == "..")
      throw Error("analysis.layer_names: '" + n + "' cannot name a file (analysis/layer_<name>_map.csv); a name may hold no '/'");
    if (std::find(p.layer_names.begin(), p.layer_names.begin() + std::ptrdiff_t(k), n) != p.layer_names.begin() + std::ptrdiff_t(k))
      throw Error("analysis.layer_names: '" + n + "' is given twice (each layer writes its own files)");
  }
  if (p.layer_names.size() != p.layer_depths.size())
    throw Error("analysis.layer_names: " + std::to_string(p.layer_names.size()) + " names for " +
                std::to_string(p.layer_depths.size()) + " analysis.layers");
  p.halves = cfg.analysis.halves;
  p.subtract_background = cfg.analysis.background == "subtract";
  p.profile_bin = cfg.analysis.profile_bin;
  p.angle_bin = cfg.analysis.angle_bin;
  p.shell_width = cfg.analysis.shell_width;
  p.r_min_offset = cfg.analysis.r_min_offset;
  p.scan_limit = cfg.analysis.scan_limit;
  p.tolerance_errors = cfg.analysis.tolerance_errors;
  p.tolerance_fraction = cfg.analysis.tolerance_fraction;
  p.threads = int(cfg.integration.threads);
  validate(p);  // before any work
  return p;
}

void check_room_to_scan(double r_c, double box_length, const AnalysisParams& p, const std::string& source) {
  if (!(std::isfinite(r_c) && r_c >= 0)) throw Error(source + ": the source radius must be a finite number >= 0");
  const double limit = p.scan_limit > 0 ? std::min(p.scan_limit, 0.5 * box_length) : 0.5 * box_length;
  if (r_c + p.r_min_offset + p.shell_width > limit)
    throw Error(source + " with analysis.r_min_offset = " + shortest_decimal(p.r_min_offset) + ", analysis.shell_width = " +
                shortest_decimal(p.shell_width) + " and the scan limit " + shortest_decimal(limit) + " d (analysis.scan_limit, at most L/2; L = " +
                shortest_decimal(box_length) + " d): the scan from r_min = R_c + r_min_offset = " + shortest_decimal(r_c + p.r_min_offset) +
                " d holds no layer (allowed: R_c + r_min_offset + shell_width <= the scan limit: a larger box, a smaller source, "
                "or other analysis settings)");
}

void set_reference_inputs(AnalysisInput& in, const nlohmann::json& config, double box_length, double swelling,
                          std::size_t cluster_size, double width, const std::vector<double>& radius,
                          const std::vector<double>& hemisphere_force, const std::vector<double>& radial_force) {
  in.width = width;
  in.hemisphere_radius = radius;
  in.hemisphere_force = hemisphere_force;
  in.radial_force = radial_force;
  auto number = [&](const char* sec, const char* key, double fallback) {
    if (config.is_object() && config.contains(sec) && config[sec].is_object() && config[sec].contains(key) &&
        config[sec][key].is_number())
      return config[sec][key].get<double>();
    return fallback;
  };
  auto text = [&](const char* sec, const char* key, const char* fallback) {
    if (config.is_object() && config.contains(sec) && config[sec].is_object()) return config[sec].value(key, std::string(fallback));
    return std::string(fallback);
  };
  const Config defaults;
  const double cells = number("packing", "cells", double(defaults.packing.cells));
  const double kn = number("contact", "kn", defaults.contact.kn);
  const double kt = number("contact", "kt_over_kn", defaults.contact.kt_over_kn);
  const double a = box_length / cells;
  in.strength_from_swelling = dilatation_strength_from_swelling(swelling, cluster_size, 1.0, a);
  // the law's tangent stiffnesses at the lattice's background overlap (unit diameters: delta_0 =
  // 1 - a/sqrt 2, R_eff = 1/4); the lattice is isotropic (lambda = 0) only where they are equal,
  // and either reference (dilatation or point force) is the isotropic continuum's
  ContactParams law;
  const std::string law_name = text("contact", "law", "hooke");
  if (!contact_law_from_name(law_name, &law.law)) law.law = ContactLaw::hooke;
  law.kn = kn;
  law.kt = kt * kn;
  const double delta0 = 1.0 - a / std::sqrt(2.0), reff = 0.25;
  const auto [kn_tangent, kt_tangent] = with_contact_law(law, [&](auto l) {
    using S = typename decltype(l)::scaling;
    return std::pair{S::normal_stiffness(law, delta0, reff), S::tangential_stiffness(law, delta0, reff)};
  });
  if (!(std::fabs(kt_tangent - kn_tangent) <= 1e-12 * kn_tangent)) {
    in.shear_modulus = 0;
    in.reference_note = law.law == ContactLaw::hooke
                            ? "contact.kt_over_kn != 1: the FCC lattice is not isotropic, no lambda = 0 reference"
                            : std::string("contact.law = ") + law_name + ": the tangent stiffnesses at the background overlap differ (kt/kn = " +
                                  std::to_string(kt_tangent / kn_tangent) + "; Hertz needs contact.kt_over_kn = 1.5 for 1), so the FCC lattice is "
                                  "elastically cubic, not isotropic: no lambda = 0 reference";
    return;
  }
  if (text("perturbation", "kind", "swelling") == "point_force") {
    // the periodic Kelvin solution of the force itself: with lambda = 0 it needs no G
    in.point_force = number("perturbation", "force", 0);
    in.reference_note = "perturbation.kind = point_force: the reference is the periodic point-force (Kelvin) solution of the "
                        "lambda = 0 continuum, parameter-free";
    return;
  }
  in.shear_modulus = fcc_shear_modulus(kn_tangent, a);
  if (number("packing", "jitter", 0) != 0 || number("packing", "polydispersity", 0) != 0 || number("packing", "vacancies", 0) != 0)
    in.reference_note = "disordered packing: G is the perfect lattice's";
}

namespace {

// The analysis tables of one run: CSV files in RUN_DIR/analysis/, each listed in `files`.
struct AnalysisTables {
  std::filesystem::path dir;
  std::string background;  // how the background was treated, for each table's comment
  nlohmann::json files = nlohmann::json::array();
  void csv(const std::string& name, const std::string& what, const std::vector<CsvColumn>& cols) {
    write_csv((dir / name).string(), what + background + "; lengths in d, stress sigma_zz in k/d, angles in degrees", cols);
    files.push_back("analysis/" + name);
  }
};

// each layer's xy map and circular profile; returns the layers' record
nlohmann::json write_layer_tables(AnalysisTables& t, const AnalysisInput& in, const AnalysisResult& r, const AnalysisParams& p) {
  auto csv = [&](const std::string& name, const std::string& what, const std::vector<CsvColumn>& cols) { t.csv(name, what, cols); };
  nlohmann::json layers = nlohmann::json::array();
  for (const auto& l : r.layers) {
    csv("layer_" + l.name + "_map.csv", "xy map of sigma_zz at depth " + std::to_string(l.depth) + " d below/above c0 (" + p.halves + ")",
        {{"x", &l.map_x}, {"y", &l.map_y}, {"sigma_zz", &l.map}, {"sigma_zz_upper", &l.map_upper}, {"sigma_zz_lower", &l.map_lower}});
    std::vector<double> bous;
    for (double rho : l.profile.x) bous.push_back(boussinesq_zz(in.apparent_force, rho, l.depth));
    csv("layer_" + l.name + "_profile.csv", "circular average sigma(rho) at depth " + std::to_string(l.depth) + " d, Boussinesq with F = F_app",
        {{"rho", &l.profile.x}, {"sigma_zz", &l.profile.mean}, {"stderr", &l.profile.stderr_}, {"count", &l.profile.count},
         {"boussinesq", &bous}});
    layers.push_back({{"name", l.name}, {"depth", l.depth}, {"profile", l.twin_peak ? "twin-peak" : "single-peak"},
                      {"peak_rho", l.peak_rho}, {"peak_value", l.peak_value}, {"axis_value", l.axis_value},
                      {"fwhm", l.twin_peak ? nlohmann::json(nullptr) : nlohmann::json(l.fwhm)},
                      {"fwhm_ratio", l.twin_peak ? nlohmann::json(nullptr) : nlohmann::json(l.fwhm_ratio)},
                      {"asymmetry", l.asymmetry}});
  }
  return layers;
}

// The final contacts and the slid ones per bin of the (rho, z) map, in the halves it shows (NaN
// without the sliding record).
void contacts_per_map_bin(const AnalysisResult& r, const AnalysisParams& p, double box_length, const SlidingRecord* sliding,
                          std::vector<double>* contacts, std::vector<double>* slid) {
  if (!sliding) {
    contacts->assign(r.rz_rho.size(), NAN), slid->assign(r.rz_rho.size(), NAN);
    return;
  }
  const int half = p.halves == "fold" ? -1 : p.halves == "upper" ? 0 : 1;
  contacts_per_rho_z_bin(*sliding, {r.rz_bin, r.rz_nrho, r.rz_nz, half, box_length}, contacts, slid);
}

// the bottom layer against its references, and the (rho, z) map
void write_reference_tables(AnalysisTables& t, const AnalysisInput& in, const AnalysisResult& r, const AnalysisParams& p,
                            const DilatationResult& dref, const SlidingRecord* sliding) {
  auto csv = [&](const std::string& name, const std::string& what, const std::vector<CsvColumn>& cols) { t.csv(name, what, cols); };
  const LayerResult& bottom = r.bottom_layer();
  {
    std::vector<double> fit(bottom.profile.x.size());
    for (std::size_t i = 0; i < fit.size(); ++i) fit[i] = boussinesq_zz(r.boussinesq.fitted, bottom.profile.x[i], bottom.depth);
    std::vector<double> periodic = dref.bottom_profile;
    periodic.resize(bottom.profile.x.size(), NAN);  // NaN without the reference
    csv("bottom_references.csv", "bottom-layer profile against Boussinesq (F = F_app and fitted), the fitted centre of dilatation, "
                                 "and the parameter-free periodic dilatation reference (zero mean; NaN where it is not available)",
        {{"rho", &bottom.profile.x}, {"sigma_zz", &bottom.profile.mean}, {"boussinesq", &r.boussinesq.values},
         {"boussinesq_fit", &fit}, {"dilatation_fit", &r.dilatation.values}, {"dilatation_reference", &periodic}});
  }
  std::vector<double> rz_ref = dref.rho_z_map;
  rz_ref.resize(r.rz_rho.size(), NAN);  // NaN without the reference
  std::vector<double> contacts, slid;
  contacts_per_map_bin(r, p, in.grid.length, sliding, &contacts, &slid);
  csv("rho_z_map.csv", "azimuthal average sigma(rho, z) about the z axis through c0, and the parameter-free periodic dilatation "
                       "reference's on the same bins (dilatation_reference: zero mean, NaN where it is not available); "
                       "final_contacts and slid_contacts: the contacts of the final state, and the slid ones, whose branch midpoint "
                       "lies in the bin (NaN without the sliding record)",
      {{"rho", &r.rz_rho}, {"z", &r.rz_z}, {"sigma_zz", &r.rz_mean}, {"count", &r.rz_count}, {"dilatation_reference", &rz_ref},
       {"final_contacts", &contacts}, {"slid_contacts", &slid}});
}

// the angular scan, the per-layer table shells.csv and the mean angular profile
void write_scan_tables(AnalysisTables& t, const AnalysisResult& r, const AnalysisParams& p, const DilatationResult& dref,
                       const SlidingRecord* sliding) {
  auto csv = [&](const std::string& name, const std::string& what, const std::vector<CsvColumn>& cols) { t.csv(name, what, cols); };
  {
    std::vector<double> sr, st;
    for (double rr : r.shell_r)
      for (double t : r.angle_centres) sr.push_back(rr), st.push_back(t);
    csv("angular_scan.csv", "sigma(r, theta): radial layers x polar-angle bins, theta signed by x",
        {{"r", &sr}, {"theta", &st}, {"sigma_zz", &r.scan_mean}, {"stderr", &r.scan_stderr}, {"count", &r.scan_count}});
    // one column per field of the scanned layers, in this order
    const std::vector<std::pair<std::string, std::function<double(const ShellResult&)>>> shell_columns = {
        {"r", [](const ShellResult& s) { return s.r; }},
        {"theta_left", [](const ShellResult& s) { return s.theta_left; }},
        {"theta_right", [](const ShellResult& s) { return s.theta_right; }},
        {"theta_max", [](const ShellResult& s) { return s.theta_max; }},
        {"sigma_peak", [](const ShellResult& s) { return s.sigma_peak; }},
        {"sigma_axis", [](const ShellResult& s) { return s.sigma_axis; }},
        {"D", [](const ShellResult& s) { return s.difference; }},
        {"tolerance", [](const ShellResult& s) { return s.tolerance; }},
        {"anisotropic", [](const ShellResult& s) { return s.anisotropic ? 1.0 : 0.0; }},
        {"D_over_tolerance", [](const ShellResult& s) { return s.score; }},
        {"D_over_sigma", [](const ShellResult& s) { return s.d_over_sigma; }},
        {"in_zone", [](const ShellResult& s) { return s.in_zone ? 1.0 : 0.0; }},
        {"sigma_theta_mu", [](const ShellResult& s) { return s.sigma_theta_mu; }},
        {"D_theta_mu", [](const ShellResult& s) { return s.difference_theta_mu; }},
        {"tolerance_theta_mu", [](const ShellResult& s) { return s.tolerance_theta_mu; }},
        {"distinct_theta_mu", [](const ShellResult& s) { return s.distinct_theta_mu ? 1.0 : 0.0; }},
    };
    std::vector<std::vector<double>> c(shell_columns.size());
    for (const auto& s : r.shells)
      if (s.valid)
        for (std::size_t k = 0; k < shell_columns.size(); ++k) c[k].push_back(shell_columns[k].second(s));
    std::vector<CsvColumn> cols;
    for (std::size_t k = 0; k < shell_columns.size(); ++k) cols.push_back({shell_columns[k].first, &c[k]});
    const std::vector<double> slid = sliding ? slid_fraction(*sliding, c[0], p.shell_width) : std::vector<double>(c[0].size(), NAN);
    cols.push_back({"slid_fraction", &slid});
    std::vector<double> dft, dft_fn, dft_fn_max;
    if (sliding) tangential_change_per_shell(*sliding, c[0], p.shell_width, &dft, &dft_fn, &dft_fn_max);
    else dft.assign(c[0].size(), NAN), dft_fn.assign(c[0].size(), NAN), dft_fn_max.assign(c[0].size(), NAN);
    cols.push_back({"tangential_change", &dft});
    cols.push_back({"tangential_over_normal", &dft_fn});
    cols.push_back({"tangential_over_normal_max", &dft_fn_max});
    std::vector<double> dil(c[0].size(), NAN);
    if (dref.available)
      for (std::size_t k = 0; k < dil.size() && k < dref.shells.l2.size(); ++k) dil[k] = dref.shells.l2[k];
    cols.push_back({"dilatation_l2", &dil});
    csv("shells.csv", "per radial layer from r_min: peak angles, D(r) = sigma(r, theta_max) - sigma(r, 0), its tolerance, "
        "D/tolerance, D/sigma(r, theta_max), the anisotropic zone, and sigma(r, theta_mu) along the fixed direction theta_mu "
        "(0 if isotropic) with D_theta_mu = sigma(r, theta_mu) - sigma(r, 0) and its tolerance; "
        "slid_fraction: slid / all final contacts with their branch midpoint in the layer; "
        "tangential_change: the mean over the layer's contacts that existed before of |F_t,final - F_t,initial| (k d), and "
        "tangential_over_normal the mean of that over |F_n,initial| (a contact sliding from rest reaches mu) and "
        "tangential_over_normal_max its largest value in the layer, NaN without the contact forces; "
        "dilatation_l2: relative L2 error of sigma_zz - <sigma_zz> against the parameter-free dilatation reference "
        "over the layer's nodes (NaN without a reference)", cols);
    csv("angular_profile_mean.csv", "angular profile averaged over the anisotropic zone (zeros if isotropic)",
        {{"theta", &r.angle_centres}, {"sigma_zz", &r.mean_angular_profile}});
    std::vector<double> tf, ro, xm, xh, xc, tm;
    for (const auto& q : r.sensitivity)
      tf.push_back(q.tolerance_fraction), ro.push_back(q.r_min_offset), xm.push_back(q.xi_mu), xh.push_back(q.xi_half), xc.push_back(q.xi_cross),
          tm.push_back(q.theta_mu);
    csv("xi_sensitivity.csv", "xi_mu, xi_half, xi_cross and theta_mu read from the same angular scan with analysis.tolerance_fraction "
                              "(0.5 to 2 times its setting) or analysis.r_min_offset (1 d below to 3 d above it) changed, the other "
                              "settings as chosen (0: isotropic)",
        {{"tolerance_fraction", &tf}, {"r_min_offset", &ro}, {"xi_mu", &xm}, {"xi_half", &xh}, {"xi_cross", &xc}, {"theta_mu", &tm}});
  }
}

// the forces across spheres about c0 (the dilatation reference's input), when the run recorded them
void write_hemisphere_table(AnalysisTables& t, const DilatationResult& dref) {
  const auto& dir = t.dir;
  auto& files = t.files;
  if (!dref.radius.empty()) {
    std::vector<double> frad = dref.radial_force;
    if (frad.size() != dref.radius.size()) frad.assign(dref.radius.size(), NAN);
    std::vector<double> ratio(frad.size());
    for (std::size_t k = 0; k < ratio.size(); ++k) ratio[k] = frad[k] / dref.hemisphere_force[k];
    write_csv((dir / "hemisphere_force.csv").string(),
              "forces across the sphere of radius R about c0 over the F_app window, final minus initial state, force on the "
              "outer particle: F_hemi = sum f_z over crossing contacts with the outer particle in the lower half (z > z0); "
              "F_hemi_R = F_hemi * R (constant, 4 pi G A, for a centre of dilatation); F_rad = sum f . r_hat over all "
              "crossing contacts (whole sphere; 4 F_hemi for a centre of dilatation); forces in k d, lengths in d",
              {{"R", &dref.radius}, {"F_hemi", &dref.hemisphere_force}, {"F_hemi_R", &dref.force_times_radius},
               {"F_rad", &frad}, {"F_rad_over_F_hemi", &ratio}});
    files.push_back("analysis/hemisphere_force.csv");
  }
}

// F_rad(R), the radial load across every sphere about c0 from R_c to the scan limit, when the run
// has its sliding record (the states' contacts)
void write_radial_force_table(AnalysisTables& t, const AnalysisInput& in, const AnalysisResult& r, const SlidingRecord* sliding) {
  if (!sliding || sliding->radial_force.empty()) return;
  std::vector<double> R, F, FR, FRP;
  const double step = SlidingRecord::radial_force_step;
  for (std::size_t k = 0; k < sliding->radial_force.size(); ++k) {
    const double radius = double(k) * step;
    if (radius < in.source_radius || radius > r.scan_limit + 1e-9) continue;
    R.push_back(radius), F.push_back(sliding->radial_force[k]), FR.push_back(sliding->radial_force[k] * radius);
    FRP.push_back(FR.back() / hemisphere_periodic_factor(radius, in.grid.length));
  }
  t.csv("radial_force.csv", "F_rad(R) = sum f . r_hat over the contacts crossing the sphere of radius R about c0 (f the force on the "
                            "outer particle), final minus initial state, every " + std::to_string(step).substr(0, 3) + " d from R_c to the "
                            "scan limit; F_rad R, constant for a centre of dilatation in an infinite medium; and F_rad R over the periodic box's "
                            "factor 1 + 2 pi R^3 / (3 L^3), constant for one in this box (the zero-mean periodic field's uniform part "
                            "adds to F_rad as R^2); forces in k d",
        {{"R", &R}, {"F_rad", &F}, {"F_rad_R", &FR}, {"F_rad_R_over_periodic_factor", &FRP}});
}

// the dilatation reference's record (run.json analysis.dilatation_reference)
nlohmann::json dilatation_record(const DilatationResult& dref, const AnalysisResult& r, const AnalysisInput& in) {
  nlohmann::json dil = {
      {"available", dref.available},
      {"note", dref.note},
      {"shear_modulus", dref.shear_modulus > 0 ? number_or_null(dref.shear_modulus) : nlohmann::json(nullptr)},
      {"strength", dref.available ? number_or_null(dref.strength) : nlohmann::json(nullptr)},
      {"strength_from_swelling", number_or_null(dref.strength_from_swelling)},
      {"strength_over_swelling_strength", dref.available ? number_or_null(dref.strength / dref.strength_from_swelling)
                                                         : nlohmann::json(nullptr)},
      {"periodic_factor", dref.periodic_factor},
      {"hemisphere_force_times_radius", number_or_null(dref.mean_force_times_radius)},
      {"hemisphere_force_times_radius_spread", number_or_null(dref.force_times_radius_spread)},
      {"hemisphere_force_times_radius_rel_std", number_or_null(dref.force_times_radius_rel_std)},
      {"apparent_force", in.apparent_force},
      {"full_shell_radial_force", number_or_null(dref.mean_radial_force)},
      {"full_shell_over_apparent_force", number_or_null(dref.mean_radial_force / in.apparent_force)},
      {"r_min", r.r_min},
      {"scan_limit", r.scan_limit}};
  if (in.point_force > 0) dil["source"] = "point_force";  // the Kelvin reference (a swelling's record is what it was)
  if (dref.available) {
    std::vector<nlohmann::json> l2;
    for (double v : dref.shells.l2) l2.push_back(number_or_null(v));
    dil["shell_r"] = dref.shells.r;
    dil["shell_l2"] = l2;
    dil["l2_error"] = number_or_null(dref.shells.overall_l2);
    dil["mean_shell_l2"] = number_or_null(dref.shells.mean_l2);
    dil["max_shell_l2"] = number_or_null(dref.shells.max_l2);
    dil["diagnostic_fitted_scale"] = number_or_null(dref.shells.fitted_scale);
    dil["diagnostic_fitted_l2_error"] = number_or_null(dref.shells.fitted_l2);
  } else {
    dil["l2_error"] = nullptr;
  }
  return dil;
}

// Throws NoResponseError when the field holds no response: zero everywhere, so small that the
// analysis's squares (variances, L2 errors) underflow, or no larger than the round-off of the
// unperturbed stress that the response sigma_f - sigma_i is the difference of.
void check_response_present(const AnalysisInput& in) {
  const int n = in.grid.n;
  std::vector<double> buf(static_cast<std::size_t>(n));
  double mean = 0;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y) {
      const double* s = in.sigma_zz.row(y, z, buf.data());
      for (int x = 0; x < n; ++x) mean += s[x];
    }
  mean /= double(in.grid.points());
  double dev = 0, top = 0;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y) {
      const double* s = in.sigma_zz.row(y, z, buf.data());
      for (int x = 0; x < n; ++x) dev = std::max(dev, std::fabs(s[x] - mean)), top = std::max(top, std::fabs(s[x]));
    }
  char what[160];
  std::snprintf(what, sizeof what, "its largest deviation from its mean is %.3g k/d", dev);
  if (dev == 0)
    throw NoResponseError("no response: the response field sigma_zz is " + std::string(top == 0 ? "zero everywhere" : "uniform") +
                          " (nothing in the packing carried the perturbation: no contacts, or a perturbation too small to move "
                          "any contact); nothing to analyse");
  if (dev < 1e-150)
    throw NoResponseError(std::string("no response: the response field is below the range where its analysis holds (") + what +
                          ", under 1e-150, where its squares underflow): check contact.kn and the perturbation");
  if (in.unperturbed_stress != 0 && dev <= 1e-10 * std::fabs(in.unperturbed_stress)) {
    char bg[96];
    std::snprintf(bg, sizeof bg, "%.3g k/d", in.unperturbed_stress);
    throw NoResponseError(std::string("no response: the response field is at the round-off of the unperturbed stress (") + what +
                          ", against sigma_zz = " + bg + " before the perturbation): the perturbation moved nothing measurable");
  }
}

}  // namespace

AnalysisRecord analysis_step(const AnalysisInput& in, const AnalysisParams& p, const std::string& run_dir,
                             const SlidingRecord* sliding) {
  const double t0 = omp_get_wtime();
  check_response_present(in);
  const AnalysisResult r = analyze_response(in, p);
  const DilatationResult dref = analyze_dilatation(in, r, p);
  const double t1 = omp_get_wtime();
  AnalysisTables tables{std::filesystem::path(run_dir) / "analysis",
                        p.subtract_background ? " (background <sigma_zz> subtracted)" : " (background kept)"};
  // a fresh analysis/: tables of an earlier analysis (other layer names) and their metadata go
  std::filesystem::remove_all(tables.dir);
  std::filesystem::create_directories(tables.dir);
  const nlohmann::json layers = write_layer_tables(tables, in, r, p);
  write_reference_tables(tables, in, r, p, dref, sliding);
  write_scan_tables(tables, r, p, dref, sliding);
  write_hemisphere_table(tables, dref);
  write_radial_force_table(tables, in, r, sliding);
  const nlohmann::json dil = dilatation_record(dref, r, in);
  const nlohmann::json& files = tables.files;
  const LayerResult& bottom = r.bottom_layer();
  const double L = in.grid.length;
  const nlohmann::json record = {{"dilatation_reference", dil},
          {"background", r.background},
          {"asymmetry", r.asymmetry},
          {"response", r.response},
          {"xi_mu", r.xi_mu},
          {"xi_mu_over_L", r.xi_mu / L},
          {"isotropic", r.isotropic},
          {"spans_domain", r.spans_domain},
          {"box_limited", r.box_limited},
          {"zone_start", r.zone_start},
          {"zone_end", r.zone_end},
          {"peak_score", r.peak_score},
          {"peak_score_r", r.peak_score_r},
          {"xi_half", r.xi_half},
          {"xi_half_spans_domain", r.xi_half_spans},
          {"xi_half_box_limited", r.xi_half_box_limited},
          {"xi_half_disagrees", r.xi_half_disagrees},
          {"xi_cross", r.xi_cross},
          {"xi_cross_spans_domain", r.xi_cross_spans},
          {"xi_cross_box_limited", r.xi_cross_box_limited},
          {"theta_box_limited", r.theta_box_limited},
          {"R_s_box_limited", r.R_s_box_limited ? nlohmann::json(*r.R_s_box_limited) : nlohmann::json(nullptr)},
          {"xi_cross_disagrees", r.xi_cross_disagrees},
          {"xi_estimators_disagree", r.xi_half_disagrees || r.xi_cross_disagrees},
          {"theta_mu", r.theta_mu},
          {"theta_mu_left", r.theta_mu_left},
          {"theta_mu_right", r.theta_mu_right},
          {"theta_first", r.theta_first},
          {"theta_first_r", r.theta_first_r},
          {"ell_mu", r.xi_mu / L * std::sin(r.theta_mu * pi / 180)},
          {"r_min", r.r_min},
          {"scan_limit", r.scan_limit},
          {"scan_start", r.scan_start},
          {"layers_without_nodes", r.layers_without_nodes},
          {"settings", {{"angle_bin", p.angle_bin}, {"shell_width", p.shell_width}, {"r_min_offset", p.r_min_offset},
                        {"scan_limit", p.scan_limit}, {"tolerance_errors", p.tolerance_errors},
                        {"tolerance_fraction", p.tolerance_fraction}, {"box_limited_fraction", p.box_limited_fraction},
                        {"xi_half_box_limited_fraction", p.xi_half_box_limited_fraction},
                        {"xi_cross_box_limited_fraction", p.xi_cross_box_limited_fraction},
                        {"theta_box_limited_fraction", p.theta_box_limited_fraction},
                        {"R_s_box_limited_fraction", p.R_s_box_limited_fraction},
                        {"estimator_agreement", p.estimator_agreement}, {"halves", p.halves},
                        {"background", p.subtract_background ? "subtract" : "keep"}}},
          {"fwhm_ratio", bottom.twin_peak ? nlohmann::json(nullptr) : nlohmann::json(bottom.fwhm_ratio)},
          {"delta_b_over_z", r.delta_b_over_z},
          {"delta_b_note", "Delta_B = 2 z sqrt(2^(2/5) - 1) = 1.1305 z; the paper writes 1.113 z"},
          {"layers", layers},
          {"boussinesq", {{"force", in.apparent_force}, {"amplitude_ratio", number_or_null(r.boussinesq.amplitude_ratio)},
                          {"l2_error", r.boussinesq.l2_error}, {"force_fit", r.boussinesq.fitted},
                          {"fit_l2_error", r.boussinesq.fitted_l2_error}}},
          {"dilatation", {{"amplitude_fit", r.dilatation.fitted}, {"fit_l2_error", r.dilatation.fitted_l2_error},
                          {"fwhm_over_z", dilatation_fwhm_over_z()}}},
          {"better_reference", r.better_reference},
          {"source_radius", in.source_radius},
          {"origin", {in.origin.x, in.origin.y, in.origin.z}},
          {"files", files},
          {"timings", {{"analysis_s", t1 - t0}, {"write_s", omp_get_wtime() - t1}}}};
  return AnalysisRecord::from_json(record, "the analysis stage's record");  // checked as every reader checks it
}

void record_sliding(RunRecord& run, const SlidingRecord& r) {
  const bool recorded = r.slid_not_recorded.empty();
  run.slid_contacts = recorded ? std::optional<std::size_t>(r.slid) : std::nullopt;
  run.opened_contacts = r.opened;
  run.closed_contacts = r.closed;
  run.R_s = std::isfinite(r.R_s) ? std::optional<double>(r.R_s) : std::nullopt;
  run.R_s50 = std::isfinite(r.R_s50) ? std::optional<double>(r.R_s50) : std::nullopt;
  run.sliding = {{"contacts_initial", r.contacts_initial},
                 {"contacts_final", r.contacts_final},
                 {"slid_fraction", !recorded ? nlohmann::json(nullptr) : nlohmann::json(r.contacts_final ? double(r.slid) / double(r.contacts_final) : 0.0)},
                 {"slid_radius_max", r.slid_radius.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.slid_radius.back())},
                 {"position", "midpoint of the final-state branch, minimum-image distance from c0"}};
  if (!recorded) run.sliding["slid_note"] = r.slid_not_recorded;
}

}  // namespace greenpack
