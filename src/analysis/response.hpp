#pragma once
// Analysis of one response field (docs/definitions.md, "Analysis origin and axes" onward): pure functions from
// the sigma_zz field on the periodic grid, the source centre c0, the source
// radius R_c and F_app to profiles, maps, the angular scan and the scalars
// theta_mu, xi_mu, Delta / Delta_B and the Boussinesq and
// centre-of-dilatation comparisons.
//
// Geometry: d = minimum image of (node - c0); the depth is |d_z| when the
// +z and -z halves are folded (the default; "upper" / "lower" use one half);
// rho = |(d_x, d_y)|, r = |d|, theta = the polar angle from the z axis,
// signed by d_x (the 2D projection with a left and a right peak).
// Units: lengths in d, stresses in k/d, forces in k d, angles in degrees.
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "cg/field_view.hpp"
#include "cg/grid.hpp"
#include "core/vec3.hpp"

namespace greenpack {

struct AnalysisParams {
  std::vector<double> layer_depths{0.2, 0.5, 0.85};  // fractions of L/2: top, middle, bottom
  std::vector<std::string> layer_names{"top", "middle", "bottom"};
  std::string halves = "fold";        // fold, upper (+z), lower (-z)
  bool subtract_background = true;    // profiles, fits and classification use sigma - <sigma>
  double profile_bin = 0;             // circular-profile and (rho, z) bin width, d (0: grid spacing)
  double angle_bin = 4;               // degrees
  double shell_width = 0.5;           // radial layers of the angular scan, d
  double r_min_offset = 2;            // the scan starts at R_c + this, d
  double scan_limit = 0;              // the scan ends here, d (0: L/2)
  double tolerance_errors = 2;        // indistinguishable within this many combined standard errors
  double tolerance_fraction = 0.05;   // ... or this fraction of sigma(r, theta_max)
  // Each estimator is box_limited from this fraction of the scan limit on: below it, a box 8x
  // larger moved the estimator by at most 1 % (measured: docs/results.md, "Finite size").
  double box_limited_fraction = 0.50;          // xi_mu
  double xi_half_box_limited_fraction = 0.74;  // xi_half
  double xi_cross_box_limited_fraction = 0.49; // xi_cross
  double theta_box_limited_fraction = 0.95;    // the angles: xi_mu (their zone's end) at this fraction
  double R_s_box_limited_fraction = 0.86;      // the sliding radius R_s (compared at equal mu / F_app)
  double estimator_agreement = 1;     // xi_half, xi_cross disagree with xi_mu beyond this, d
  int threads = 0;
};

// R_s is box-limited from this fraction of the scan limit on (AnalysisParams::R_s_box_limited_fraction)
inline bool sliding_radius_box_limited(double R_s, double scan_limit, const AnalysisParams& p) {
  return R_s >= p.R_s_box_limited_fraction * scan_limit;
}

struct AnalysisInput {
  CgGrid grid;
  FieldView sigma_zz;                 // on grid (whole, or an octant: cg/field_view.hpp)
  Vec3 origin;                        // c0
  double source_radius = 0;           // R_c
  double apparent_force = 0;          // F_app
  // the dilatation reference (analysis/dilatation_reference.hpp); not computed while shear_modulus = 0
  double width = 0;                   // w of the coarse-graining Gaussian
  double shear_modulus = 0;           // G of the lattice
  double point_force = 0;             // > 0: the source is this point force, the reference Kelvin's (no G needed)
  double strength_from_swelling = std::numeric_limits<double>::quiet_NaN();  // A from s alone
  std::string reference_note{};       // why there is no reference (shear_modulus = 0), or a caveat
  std::vector<double> hemisphere_radius{}, hemisphere_force{};  // F_hemi(R) over the F_app window
  std::vector<double> radial_force{}; // F_rad(R) at the same R (empty: not recorded)
  double unperturbed_stress = 0;      // sigma_zz of the unperturbed packing: the response's round-off scale (0: unknown)
  double sliding_radius = std::numeric_limits<double>::quiet_NaN();  // R_s of the run's sliding record (NaN: none)
};

struct Profile {                      // a binned 1D profile
  std::vector<double> x, mean, stderr_, count;
};

struct LayerResult {
  std::string name;
  double depth = 0;                   // z of the plane below (and above) c0
  std::vector<double> map_x, map_y, map, map_upper, map_lower;  // the xy map, one value per grid column
  Profile profile;                    // circular average sigma(rho)
  bool twin_peak = false;
  double peak_rho = 0, peak_value = 0, axis_value = 0;
  double fwhm = 0;                    // Delta (single-peak profiles; 0 otherwise)
  double fwhm_ratio = 0;              // Delta / Delta_B
  double asymmetry = 0;               // rms(upper - lower) / rms of the folded map
};

struct ReferenceFit {                 // a reference profile against the measured one
  double amplitude_ratio = 0;         // measured / reference at the axis (reference with F = F_app)
  double l2_error = 0;                // relative L2 error with F = F_app (Boussinesq only)
  double fitted = 0;                  // least-squares amplitude (F_fit for Boussinesq)
  double fitted_l2_error = 0;         // relative L2 error of the fitted reference
  std::vector<double> values;         // the reference on the profile's bins (F = F_app, or fitted amplitude)
};

struct ShellResult {                  // one radial layer of the angular scan
  double r = 0;
  double theta_left = 0, theta_right = 0, theta_max = 0;
  double sigma_peak = 0, sigma_axis = 0, difference = 0, tolerance = 0;
  double score = 0;                   // D / tolerance (0 where the tolerance is 0)
  double d_over_sigma = 0;            // D / sigma(r, theta_max) (0 where sigma(r, theta_max) <= 0)
  // along the fixed direction theta_mu (the mean angular profile's peaks, left and right):
  double sigma_theta_mu = 0, difference_theta_mu = 0, tolerance_theta_mu = 0;
  bool anisotropic = false, valid = false;
  bool in_zone = false;               // part of the anisotropic zone [zone_start, zone_end]
  bool distinct_theta_mu = false;     // sigma(r, theta_mu) - sigma(r, 0) > tolerance_theta_mu
};

// The detector's systematics: xi and theta_mu read again from the same angular scan with the
// tolerance fraction or r_min_offset changed (each row holds both settings it was read with).
struct SensitivityRow {
  double tolerance_fraction = 0, r_min_offset = 0;
  double xi_mu = 0, xi_half = 0, xi_cross = 0, theta_mu = 0;
};

struct AnalysisResult {
  double background = 0;              // <sigma_zz> over the box
  double asymmetry = 0;               // rms(upper - lower) / rms(folded) over the (rho, z) map within the scan limit
  std::vector<LayerResult> layers;
  // the deepest layer ("bottom"): the references and the response class are taken there
  const LayerResult& bottom_layer() const;
  // (rho, z) map (folded or the chosen half), bins of profile_bin
  std::vector<double> rz_rho, rz_z, rz_mean, rz_count;
  int rz_nrho = 0, rz_nz = 0;
  double rz_bin = 0;  // its bin width (d)
  // angular scan: shells x angle bins
  std::vector<double> shell_r, angle_centres;
  std::vector<double> scan_mean, scan_stderr, scan_count;  // [shell * angles + bin]
  std::vector<ShellResult> shells;
  double r_min = 0, scan_limit = 0;
  double scan_start = 0;              // the first layer read (> r_min when layers had an angle bin without nodes)
  int layers_without_nodes = 0;       // layers from r_min to scan_start left out for that
  // xi_mu: the outer end of the anisotropic zone, the run of consecutive anisotropic
  // layers that holds the most anisotropic one (largest D / tolerance)
  double xi_mu = 0;
  bool isotropic = false, spans_domain = false;
  bool box_limited = false;           // xi_mu >= box_limited_fraction * scan_limit
  double zone_start = 0, zone_end = 0;  // centres of the zone's first and last layers (0: no zone)
  double peak_score = 0, peak_score_r = 0;  // the most anisotropic layer: D / tolerance and its r
  // the two other estimators (0 for an isotropic response)
  double xi_half = 0;                 // outer radius where D / sigma(r, theta_max) falls to half its maximum
  double xi_cross = 0;                // where sigma(r, theta_mu) becomes indistinguishable from sigma(r, 0)
  bool xi_half_spans = false, xi_cross_spans = false;  // the estimator reached the scan limit
  bool xi_half_box_limited = false, xi_cross_box_limited = false;
  bool theta_box_limited = false;     // xi_mu >= theta_box_limited_fraction * scan_limit: theta_mu, theta_first
  std::optional<bool> R_s_box_limited;  // R_s >= R_s_box_limited_fraction * scan_limit; none without an R_s
  bool xi_half_disagrees = false, xi_cross_disagrees = false;  // by more than estimator_agreement
  double theta_mu = 0, theta_mu_left = 0, theta_mu_right = 0;
  double theta_first = 0, theta_first_r = 0;  // theta_max at the first anisotropic layer, and its r
  std::vector<double> mean_angular_profile;  // averaged over the anisotropic zone
  std::string response;               // "twin-peak" or "single-peak" (bottom layer)
  ReferenceFit boussinesq, dilatation;
  std::string better_reference;       // "boussinesq" or "dilatation"
  double delta_b_over_z = 0;          // 2 sqrt(2^{2/5} - 1) = 1.1305
  // the tolerance fraction at 0.5 to 2 times its setting, r_min_offset from 1 d below it to 3 d
  // above (each row with the other settings as chosen; the rows at the chosen value equal the result's)
  std::vector<SensitivityRow> sensitivity;
};

AnalysisResult analyze_response(const AnalysisInput& in, const AnalysisParams& params);

// The checks analyze_response makes first; errors name the analysis.* key.
void validate(const AnalysisParams& params);

// The reference fields: Boussinesq sigma_zz = 3 F z^3 / (2 pi r^5), and the
// centre of dilatation sigma_zz = A (3 cos^2 theta - 1) / r^3 = A (2 z^2 - rho^2) / r^5.
double boussinesq_zz(double force, double rho, double z);
double dilatation_zz(double amplitude, double rho, double z);
// Their full widths at half height in units of the depth z.
double boussinesq_fwhm_over_z();
double dilatation_fwhm_over_z();

}  // namespace greenpack
