#pragma once
// summary.json and summary.csv, the record of a sweep, as a type: written by the sweep's
// summary (sweep/summary.cpp), read by the report. One table of columns makes both files, so
// the CSV and the JSON cannot drift apart. Schema 1 is the first versioned summary; an older
// summary.json (no "schema") is refused with a message saying to run `greenpack sweep` again,
// which remakes it from the points.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace greenpack {

inline constexpr int sweep_summary_schema = 1;

// One power law y = C mu^-exponent (for a joint fit, C F^force_exponent mu^-exponent).
struct FitRecord {
  bool valid = false, joint = false;
  int points = 0, bootstrap_resamples = 0;
  double mu_lo = 0, mu_hi = 0;  // the window used (recorded when points > 0)
  std::string reason;           // why there is no fit (when !valid)
  double exponent = 0, exponent_error = 0, bootstrap_error = 0, prefactor = 0, r_squared = 0;
  double force_exponent = 0, force_exponent_error = 0, force_exponent_bootstrap_error = 0;  // joint fits

  static FitRecord from_json(const nlohmann::json& j, const std::string& where);
  nlohmann::json to_json() const;
};

// One finished point: NaN where the file has null (no value: no analysis, no sliding record).
struct SummaryPoint {
  std::string dir;  // its directory under points/
  double friction = 0, force_target = 0, apparent_force = 0, swelling = 0;
  double mu_over_force = 0;  // x = mu / F_app, the measured F_app (the collapse's variable)
  std::optional<bool> in_collapse_window;  // F_app within the collapse's window (its fits use only these)
  bool converged = false, calibrated = false;
  std::optional<std::string> response;  // "twin-peak" or "single-peak"; none without an analysis
  double xi_mu = 0, xi_mu_over_L = 0, xi_half = 0, xi_cross = 0, theta_mu = 0, theta_first = 0, ell_mu = 0, fwhm_ratio = 0;
  std::optional<bool> spans_domain, box_limited, xi_half_box_limited, xi_cross_box_limited, xi_estimators_disagree;
  std::optional<bool> theta_box_limited;  // the angles' flag (a point from before it: xi_mu's box_limited)
  std::optional<bool> R_s_box_limited;    // R_s's flag; none when nothing slid
  double slid_contacts = 0, opened_contacts = 0, closed_contacts = 0, R_s = 0, R_s50 = 0, dilatation_l2 = 0;
  double full_shell_radial_force = 0, particles = 0, relaxations = 0, wall_s = 0;
  double box_length = 0;  // L, d (the scan limit is L/2 unless analysis.scan_limit sets it)
  std::map<std::string, bool> in_fit;  // per fit key (xi_mu, xi_mu_joint, theta_mu_all, ...): the point is in that fit

  bool twin_peak() const { return response && *response == "twin-peak"; }
  // a value by its summary.csv column name (figures drawn from a table of columns); flags 1/0,
  // NaN for no value; Error for a name that is no column
  double column(const std::string& name) const;
};

// A headline exponent (docs/definitions.md, "Headline estimators"): the headline estimator's fit,
// quoted as exponent +- its statistical error +- the estimator spread, the largest difference
// from the other estimators' exponents refitted over the headline's window (the systematics).
struct HeadlineRecord {
  std::string estimator;                          // xi_cross (alpha) or theta_mu (beta)
  FitRecord fit;                                  // its fit (window, points, errors)
  std::map<std::string, FitRecord> systematics;   // the other estimators over the same window (the spread)
  std::map<std::string, FitRecord> beside;        // refitted over the same window, not in the spread
  double spread = 0;                              // max |a_other - a| over the systematics with a fit (NaN: none)
  double particles_lo = 0, particles_hi = 0;      // the box(es) of the points used (N)

  static HeadlineRecord from_json(const nlohmann::json& j, const std::string& where);
  nlohmann::json to_json() const;
};

struct SweepSummary {
  struct Series {
    double force = 0;
    std::map<std::string, FitRecord> fits;  // per estimator: xi_mu, xi_half, xi_cross, theta_mu, theta_first
    std::map<std::string, HeadlineRecord> headline;  // "alpha", "beta" (absent in older summaries)
  };
  struct Rules {
    int min_points = 0, bootstrap_resamples = 0;
    double min_mu_ratio = 0;
    unsigned long long bootstrap_seed = 0;
  };
  int schema = sweep_summary_schema;
  std::vector<SummaryPoint> points;  // by F_app, then friction
  std::vector<Series> per_force;
  std::map<std::string, FitRecord> fits;  // over all F_app: xi_*_joint, theta_*_all
  // The collapse on x = mu / F_app over the points with F_app <= collapse_force_max (sweep/collapse.hpp):
  struct LocalExponent {
    double x_lo = 0, x_hi = 0, x_mid = 0, exponent = 0, error = 0;
    int points_lo = 0, points_hi = 0;
  };
  struct Collapse {
    double force_max = 0, x_group = 0;
    std::map<std::string, FitRecord> fits;                          // per estimator: y = C x^-a
    std::map<std::string, FitRecord> windows;                       // per estimator and decade of x ("theta_mu x in [0.1, 1)")
    std::map<std::string, double> scatter;                          // ln y about each fit (NaN: no fit)
    std::map<std::string, std::vector<LocalExponent>> local;        // per estimator, by x
    std::map<std::string, HeadlineRecord> headline;                 // "alpha", "beta" over the whole window
  } collapse;
  Rules rules;
  std::string notes;

  static SweepSummary from_json(const nlohmann::json& j, const std::string& where);
  nlohmann::json to_json() const;
  // summary.csv's columns, in order, one value per point (flags 1/0, NaN for no value)
  static const std::vector<std::string>& csv_names();
  std::vector<std::vector<double>> csv_values() const;
};

// summary.json of a sweep directory, read and checked (Error naming the file when absent or invalid)
SweepSummary read_sweep_summary(const std::string& sweep_dir);

}  // namespace greenpack
