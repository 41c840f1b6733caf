#include "sweep/summary.hpp"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "analysis/response.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/json_file.hpp"
#include "records/run_record.hpp"
#include "records/summary_record.hpp"
#include "sweep/grid.hpp"
#include "sweep/collapse.hpp"
#include "sweep/power_law.hpp"

namespace greenpack {

namespace {

namespace fs = std::filesystem;

std::string fmt_number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

FitRecord fit_record(const PowerLaw& f, bool joint = false) {
  FitRecord r;
  r.valid = f.valid;
  r.joint = joint;
  r.points = f.points;
  r.mu_lo = f.mu_lo;
  r.mu_hi = f.mu_hi;
  r.reason = f.reason;
  r.exponent = f.exponent;
  r.exponent_error = f.exponent_error;
  r.bootstrap_error = f.bootstrap_error;
  r.bootstrap_resamples = f.bootstrap_resamples;
  r.prefactor = f.prefactor;
  r.r_squared = f.r_squared;
  r.force_exponent = f.force_exponent;
  r.force_exponent_error = f.force_exponent_error;
  r.force_exponent_bootstrap_error = f.bootstrap_force_error;
  return r;
}

}  // namespace

// a point's row: its record's values (NaN where it has none)
SummaryPoint summary_point(const RunRecord& j, const std::string& dir) {
  SummaryPoint v;
  v.dir = dir;
  v.friction = j.friction;
  v.force_target = j.force_setting();
  v.apparent_force = j.apparent_force;
  v.mu_over_force = j.apparent_force > 0 ? j.friction / j.apparent_force : std::nan("");
  v.swelling = j.swelling;
  v.converged = j.converged;
  v.calibrated = j.calibrated;
  const double nan = std::nan("");
  const AnalysisRecord* a = j.analysis ? &*j.analysis : nullptr;
  if (a) {
    v.response = a->response;
    v.xi_mu = a->xi_mu, v.xi_mu_over_L = a->xi_mu / j.box_length, v.xi_half = a->xi_half, v.xi_cross = a->xi_cross;
    v.theta_mu = a->theta_mu, v.theta_first = a->theta_first, v.ell_mu = a->ell_mu, v.fwhm_ratio = a->fwhm_ratio.value_or(nan);
    v.spans_domain = a->spans_domain, v.box_limited = a->box_limited, v.xi_half_box_limited = a->xi_half_box_limited;
    v.xi_cross_box_limited = a->xi_cross_box_limited, v.xi_estimators_disagree = a->xi_estimators_disagree;
    v.theta_box_limited = a->theta_box_limited.value_or(a->box_limited);
    // the parameter-free reference: relative L2 of the measured field beyond R_c + 2 d
    v.dilatation_l2 = a->dilatation_l2.value_or(nan);
  } else {
    v.xi_mu = v.xi_mu_over_L = v.xi_half = v.xi_cross = v.theta_mu = v.theta_first = v.ell_mu = v.fwhm_ratio = v.dilatation_l2 = nan;
  }
  // the sliding record (R_s NaN when nothing slid)
  v.slid_contacts = j.slid_contacts ? double(*j.slid_contacts) : nan;  // NaN: not recorded (engine.name = lammps)
  v.opened_contacts = double(j.opened_contacts);
  v.closed_contacts = double(j.closed_contacts);
  v.R_s = j.R_s.value_or(nan);
  v.R_s50 = j.R_s50.value_or(nan);
  if (a) v.R_s_box_limited = a->R_s_box_limited;
  if (a && !a->detail.contains("R_s_box_limited")) set_R_s_box_limited(v, a->scan_limit);  // a run.json from before the flag
  if (!a) set_R_s_box_limited(v, 0.5 * j.box_length);  // no analysis: the default scan limit
  v.full_shell_radial_force = j.full_shell_radial_force;
  v.particles = double(j.particles);
  v.box_length = j.box_length;
  v.relaxations = j.relaxations;  // full relaxations the calibration used
  v.wall_s = j.timings.at("total_s");
  return v;
}

namespace {

// one line of fits.txt
// VAR names the fitted variable's window (mu, or x for the collapse)
std::string fit_line(const std::string& what, const std::string& symbol, const PowerLaw& f, bool joint = false,
                     const char* var = "mu") {
  char b[512];
  if (!f.valid) {
    std::snprintf(b, sizeof b, "%-36s %s: no fit (%s)\n", what.c_str(), symbol.c_str(), f.reason.c_str());
    return b;
  }
  std::snprintf(b, sizeof b, "%-36s %s = %.3f +- %.3f (bootstrap +- %.3f), %d points, %s in [%g, %g]", what.c_str(), symbol.c_str(),
                f.exponent, f.exponent_error, f.bootstrap_error, f.points, var, f.mu_lo, f.mu_hi);
  std::string line = b;
  if (joint) {
    std::snprintf(b, sizeof b, ", gamma = %.3f +- %.3f (bootstrap +- %.3f)", f.force_exponent, f.force_exponent_error,
                  f.bootstrap_force_error);
    line += b;
  }
  return line + "\n";
}

// Every finished point of the current grid, each made with the grid's configuration; a point
// whose run.json cannot be read as a row is left out, with a warning naming the file.
std::vector<SummaryPoint> collect_points(const std::string& sweep_dir) {
  const fs::path root(sweep_dir);
  std::vector<SummaryPoint> rows;
  for (const SweepPoint& p : recorded_grid(sweep_dir)) {
    const fs::path file = root / "points" / p.name / "run.json";
    RunRecord j;
    std::string why;
    const PointState state = point_state((root / "points" / p.name).string(), p.hash, &j, &why);
    if (state == PointState::missing) continue;
    if (state == PointState::failed || state == PointState::unreadable) {
      // the reader's messages name the file already
      const bool named = why.rfind(file.string(), 0) == 0;
      std::fprintf(stderr, "greenpack: warning: %s%s%s; the point is left out of the summary\n", named ? "" : file.string().c_str(),
                   named ? "" : ": ", why.c_str());
      continue;
    }
    if (state == PointState::stale) {
      if (j.point_hash.empty())  // an older schema: the message names the file
        std::fprintf(stderr, "greenpack: warning: %s; the point is left out of the summary\n", why.c_str());
      else
        std::fprintf(stderr, "greenpack: warning: %s: made with another configuration than the sweep's (point_hash); the point is left out of the summary\n",
                     file.string().c_str());
      continue;
    }
    try {
      rows.push_back(summary_point(j, p.name));
    } catch (const std::exception& x) {
      std::fprintf(stderr, "greenpack: warning: %s: %s; the point is left out of the summary\n", file.string().c_str(), x.what());
    }
  }
  return rows;
}

// An estimator a power law is fitted to: its summary value and the box-limited flag that admits
// it (each xi estimator by its own, the angles by theta_box_limited: their zone ends at the box;
// R_s by its own).
struct Estimator {
  std::string name, symbol;
  double SummaryPoint::*value;
  std::optional<bool> SummaryPoint::*box;  // nullptr: no box flag
  bool length;                             // a xi (joint fit over F_app) or not (one fit over all points)
};

// the estimators fitted against mu
const std::vector<Estimator>& mu_estimators() {
  using P = SummaryPoint;
  static const std::vector<Estimator> e = {{"xi_mu", "alpha", &P::xi_mu, &P::box_limited, true},
                                           {"xi_half", "alpha", &P::xi_half, &P::xi_half_box_limited, true},
                                           {"xi_cross", "alpha", &P::xi_cross, &P::xi_cross_box_limited, true},
                                           {"theta_mu", "beta", &P::theta_mu, &P::theta_box_limited, false},
                                           {"theta_first", "beta", &P::theta_first, &P::theta_box_limited, false}};
  return e;
}

// What admits a point to a fit of E: mu > 0, converged, the value finite and > 0, not box-limited
// (a point without the flag, an old run.json, is left out).
bool admitted(const SummaryPoint& p, const Estimator& e) {
  const double y = p.*e.value;
  const bool box_ok = !e.box || ((p.*e.box).has_value() && !*(p.*e.box));
  return p.friction > 0 && p.converged && std::isfinite(y) && y > 0 && box_ok;
}

// The headline estimators (docs/definitions.md, "Headline estimators"): xi_cross is the paper's
// own construction (the stress along theta_mu against theta = 0 in the same layer), theta_mu the
// mean of the two peak directions; the others are its systematics.
// theta_first is refitted beside beta but kept out of its spread: it is the angle of the layer
// nearest the source, not another reading of theta_mu, and trends the other way.
struct HeadlineChoice {
  const char* symbol;
  const char* estimator;
  std::vector<const char*> systematics, beside;
};
const std::vector<HeadlineChoice>& headline_choices() {
  static const std::vector<HeadlineChoice> c = {{"alpha", "xi_cross", {"xi_mu", "xi_half"}, {}}, {"beta", "theta_mu", {}, {"theta_first"}}};
  return c;
}

const Estimator& estimator_named(const std::string& name) {
  for (const auto& e : mu_estimators())
    if (e.name == name) return e;
  throw Error("no estimator " + name);
}

// One headline over the points ROWS whose variable VAR (friction, or x) a fit uses: the
// headline estimator's fit HEAD as made, each systematic refitted with the same admission
// USABLE over HEAD's window, and the spread between them.
template <class Usable>
HeadlineRecord headline_of(const HeadlineChoice& choice, const PowerLaw& head, const std::vector<const SummaryPoint*>& rows,
                           double SummaryPoint::*var, Usable usable, const FitRules& rules) {
  HeadlineRecord h;
  h.estimator = choice.estimator;
  h.fit = fit_record(head);
  h.spread = std::nan("");
  if (!head.valid) return h;
  auto inside = [&](const SummaryPoint& p) { return p.*var >= head.mu_lo * (1 - 1e-12) && p.*var <= head.mu_hi * (1 + 1e-12); };
  h.particles_lo = HUGE_VAL, h.particles_hi = 0;
  const Estimator& headline = estimator_named(choice.estimator);
  for (const SummaryPoint* p : rows)
    if (usable(*p, headline) && inside(*p))
      h.particles_lo = std::min(h.particles_lo, p->particles), h.particles_hi = std::max(h.particles_hi, p->particles);
  auto refit = [&](const char* name) {
    const Estimator& e = estimator_named(name);
    std::vector<double> v, y;
    for (const SummaryPoint* p : rows)
      if (usable(*p, e) && inside(*p)) v.push_back(p->*var), y.push_back(p->*e.value);
    return var == &SummaryPoint::mu_over_force ? fit_collapse(v, y, rules) : fit_mu_series(v, y, rules);
  };
  for (const char* name : choice.systematics) {
    const PowerLaw f = refit(name);
    h.systematics[name] = fit_record(f);
    if (f.valid) h.spread = std::isfinite(h.spread) ? std::max(h.spread, std::abs(f.exponent - head.exponent)) : std::abs(f.exponent - head.exponent);
  }
  for (const char* name : choice.beside) h.beside[name] = fit_record(refit(name));
  return h;
}

// one line of fits.txt for a headline
std::string headline_line(const std::string& what, const std::string& symbol, const HeadlineRecord& h, const char* var) {
  if (!h.fit.valid) return "  headline " + symbol + " " + what + " (" + h.estimator + "): no fit (" + h.fit.reason + ")\n";
  char b[512];
  std::snprintf(b, sizeof b, "  headline %s %s (%s) = %.3f +- %.3f (stat)", symbol.c_str(), what.c_str(), h.estimator.c_str(),
                h.fit.exponent, h.fit.exponent_error);
  std::string line = b;
  auto list = [&](const std::map<std::string, FitRecord>& m) {
    for (const auto& [k, f] : m) {
      if (f.valid) std::snprintf(b, sizeof b, " %s %.3f", k.c_str(), f.exponent);
      else std::snprintf(b, sizeof b, " %s no fit", k.c_str());
      line += b;
    }
  };
  if (!h.systematics.empty()) {
    // no other estimator refitted: the spread is unmeasured, not zero
    if (std::isfinite(h.spread)) std::snprintf(b, sizeof b, " +- %.3f (estimators:", h.spread);
    else std::snprintf(b, sizeof b, " +- ? (spread not measured: no other estimator fits the window; estimators:");
    line += b;
    list(h.systematics);
    line += ")";
  }
  if (!h.beside.empty()) {
    line += " (beside, not in the spread:";
    list(h.beside);
    line += ")";
  }
  std::snprintf(b, sizeof b, ", %d points, %s in [%g, %g], N = %g", h.fit.points, var, h.fit.mu_lo, h.fit.mu_hi, h.particles_lo);
  line += b;
  if (h.particles_hi != h.particles_lo) line += " to " + fmt_number(h.particles_hi);
  return line + "\n";
}

// The power laws of every estimator, per F_app series and over all of them, into SUM; each
// point's in_fit flags set; returns the lines of fits.txt.
std::string fit_estimators(SweepSummary& sum, const FitRules& rules) {
  auto& rows = sum.points;
  std::map<double, std::vector<std::size_t>> series;
  for (std::size_t i = 0; i < rows.size(); ++i) series[rows[i].force_target].push_back(i);
  const std::vector<Estimator>& estimators = mu_estimators();
  auto usable = [&](std::size_t i, const Estimator& e) { return admitted(rows[i], e); };
  std::string lines;
  for (const auto& [force, idx] : series) {
    SweepSummary::Series s{force, {}, {}};
    std::map<std::string, PowerLaw> fitted;
    for (const auto& e : estimators) {
      std::vector<double> m, y;
      for (std::size_t i : idx)
        if (usable(i, e)) m.push_back(rows[i].friction), y.push_back(rows[i].*e.value);
      const PowerLaw f = fit_mu_series(m, y, rules);
      s.fits[e.name] = fit_record(f);
      for (std::size_t i : idx) rows[i].in_fit[e.name] = f.valid && usable(i, e);
      char what[96];
      std::snprintf(what, sizeof what, "%s, F_app = %g:", e.name.c_str(), force);
      lines += fit_line(what, e.symbol, f);
      fitted[e.name] = f;
    }
    std::vector<const SummaryPoint*> in_series;
    for (std::size_t i : idx) in_series.push_back(&rows[i]);
    for (const auto& c : headline_choices()) {
      s.headline[c.symbol] = headline_of(c, fitted.at(c.estimator), in_series, &SummaryPoint::friction, admitted, rules);
      lines += headline_line("at F_app = " + fmt_number(force), c.symbol, s.headline[c.symbol], "mu");
    }
    sum.per_force.push_back(std::move(s));
  }
  for (const auto& e : estimators) {
    std::vector<double> m, F, y;
    for (std::size_t i = 0; i < rows.size(); ++i)
      if (usable(i, e)) m.push_back(rows[i].friction), F.push_back(rows[i].force_target), y.push_back(rows[i].*e.value);
    const std::string key = e.name + (e.length ? "_joint" : "_all");
    const PowerLaw f = e.length ? fit_mu_joint(m, F, y, rules) : fit_mu_series(m, y, rules);
    sum.fits[key] = fit_record(f, e.length);
    lines += fit_line(e.name + (e.length ? ", joint C F^gamma mu^-alpha:" : ", all F_app together:"), e.symbol, f, e.length);
    for (std::size_t i = 0; i < rows.size(); ++i) rows[i].in_fit[key] = f.valid && usable(i, e);
  }
  sum.rules = {rules.min_points, rules.resamples, rules.min_mu_ratio, (unsigned long long)rules.seed};
  return lines;
}

// The collapse on x = mu / F_app (sweep/collapse.hpp) into SUM: every estimator, and R_s, fitted
// against x over the points with F_app <= the window's edge (the others flagged
// in_collapse_window = false, and left out of these fits only), in decades of x, and the local
// exponents between neighbouring x values; returns the lines of fits.txt.
std::string fit_collapse_estimators(SweepSummary& sum, const FitRules& rules, const CollapseRules& crules) {
  auto& rows = sum.points;
  std::vector<Estimator> estimators = mu_estimators();
  estimators.push_back({"R_s", "a_R", &SummaryPoint::R_s, &SummaryPoint::R_s_box_limited, false});
  // by the F_app a point was calibrated to (a point of target 0.05 that landed on 0.0504, within the
  // calibration's tolerance, is in); by the measured one for a point at a fixed swelling
  for (auto& p : rows) {
    const double F = p.force_target > 0 ? p.force_target : p.apparent_force;
    p.in_collapse_window = std::isfinite(F) && F <= crules.force_max * (1 + 1e-9);
  }
  // the mu fits' admission, inside the F_app window, calibrated, with a finite x
  auto usable = [&](const SummaryPoint& p, const Estimator& e) {
    return admitted(p, e) && *p.in_collapse_window && p.calibrated && std::isfinite(p.mu_over_force);
  };
  SweepSummary::Collapse& c = sum.collapse;
  c = {};
  c.force_max = crules.force_max;
  c.x_group = crules.x_group;
  std::string lines;
  std::map<std::string, PowerLaw> fitted;
  for (const auto& e : estimators) {
    std::vector<double> x, y;
    for (const auto& p : rows)
      if (usable(p, e)) x.push_back(p.mu_over_force), y.push_back(p.*e.value);
    const PowerLaw f = fit_collapse(x, y, rules);
    c.fits[e.name] = fit_record(f);
    fitted[e.name] = f;
    for (auto& p : rows) p.in_fit[e.name + "_x"] = f.valid && usable(p, e);
    const double s = collapse_scatter(x, y, f);
    c.scatter[e.name] = s;
    char what[128];
    std::snprintf(what, sizeof what, "%s against x = mu/F_app (F_app <= %g):", e.name.c_str(), crules.force_max);
    std::string line = fit_line(what, e.symbol, f, false, "x");
    if (f.valid) {
      char b[96];
      std::snprintf(b, sizeof b, ", scatter of ln %s about it %.3f", e.name.c_str(), s);
      line.insert(line.size() - 1, b);
    }
    lines += line;
    // the decades of x, each fitted alone where it has the points (theta levels off at small x)
    if (!x.empty()) {
      const double lo = std::floor(std::log10(*std::min_element(x.begin(), x.end())));
      const double hi = std::floor(std::log10(*std::max_element(x.begin(), x.end())));
      for (double k = lo; k <= hi; ++k) {
        const double a = std::pow(10.0, k), b = std::pow(10.0, k + 1);
        std::vector<double> xw, yw;
        for (std::size_t i = 0; i < x.size(); ++i)
          if (x[i] >= a && x[i] < b) xw.push_back(x[i]), yw.push_back(y[i]);
        const PowerLaw fw = fit_collapse(xw, yw, rules);
        char key[96];
        std::snprintf(key, sizeof key, "%s x in [%g, %g)", e.name.c_str(), a, b);
        if (fw.valid || xw.size() >= 2) {
          c.windows[key] = fit_record(fw);
          lines += "  " + fit_line(std::string(key) + ":", e.symbol, fw, false, "x");
        }
      }
    }
    const auto local = local_exponents(x, y, s, crules);
    auto& out = c.local[e.name];
    for (const auto& l : local) out.push_back({l.x_lo, l.x_hi, l.x_mid, l.exponent, l.error, l.points_lo, l.points_hi});
  }
  std::vector<const SummaryPoint*> all;
  for (const auto& p : rows) all.push_back(&p);
  for (const auto& hc : headline_choices()) {
    c.headline[hc.symbol] = headline_of(hc, fitted.at(hc.estimator), all, &SummaryPoint::mu_over_force, usable, rules);
    lines += headline_line("against x", hc.symbol, c.headline[hc.symbol], "x");
  }
  return lines;
}

// local_exponents.csv: every estimator's local exponents, one row per pair of neighbouring x values
void write_local_exponents(const fs::path& root, const SweepSummary& sum) {
  std::vector<double> est, xlo, xhi, xmid, a, err, nlo, nhi;
  const std::vector<std::string> order = {"xi_mu", "xi_half", "xi_cross", "theta_mu", "theta_first", "R_s"};
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto it = sum.collapse.local.find(order[k]);
    if (it == sum.collapse.local.end()) continue;
    for (const auto& l : it->second) {
      est.push_back(double(k)), xlo.push_back(l.x_lo), xhi.push_back(l.x_hi), xmid.push_back(l.x_mid);
      a.push_back(l.exponent), err.push_back(l.error), nlo.push_back(l.points_lo), nhi.push_back(l.points_hi);
    }
  }
  write_csv((root / "local_exponents.csv").string(),
            "local exponents -d ln y / d ln x between neighbouring values of x = mu / F_app (F_app measured, F_app <= " +
                fmt_number(sum.collapse.force_max) + " k d; points within a factor " + fmt_number(sum.collapse.x_group) +
                " of each other are one x value); estimator: 0 xi_mu, 1 xi_half, 2 xi_cross, 3 theta_mu, 4 theta_first, 5 R_s; "
                "error: the scatter of ln y about the collapse's fit times sqrt(1/n_lo + 1/n_hi), over the log-distance",
            {{"estimator", &est}, {"x_lo", &xlo}, {"x_hi", &xhi}, {"x_mid", &xmid}, {"exponent", &a}, {"error", &err},
             {"points_lo", &nlo}, {"points_hi", &nhi}});
}

}  // namespace

SweepSummary summarize_sweep(const std::string& sweep_dir) { return summarize_points(collect_points(sweep_dir), sweep_dir); }

std::string summary_input_name(const std::string& dir) {
  const fs::path p = fs::absolute(dir).lexically_normal();
  return p.filename().empty() ? p.parent_path().filename().string() : p.filename().string();
}

void set_R_s_box_limited(SummaryPoint& p, double scan_limit) {
  if (std::isfinite(p.R_s) && scan_limit > 0) p.R_s_box_limited = sliding_radius_box_limited(p.R_s, scan_limit, AnalysisParams{});
}

SweepSummary combine_summaries(const std::vector<NamedSummary>& inputs, const std::string& out_dir) {
  // per (mu, F_app target): the point of the largest box; the first input listed wins a tie
  std::map<std::pair<double, double>, SummaryPoint> best;
  for (const NamedSummary& in : inputs) {
    for (SummaryPoint p : in.summary.points) {
      p.dir = in.name + "/" + p.dir;
      p.in_fit.clear();  // the combined fits set their own
      const auto key = std::make_pair(p.friction, p.force_target);
      const auto it = best.find(key);
      if (it == best.end() || p.particles > it->second.particles) best[key] = std::move(p);
      else if (p.particles == it->second.particles)
        std::fprintf(stderr, "greenpack: warning: mu = %g, F_app = %g at N = %g is in %s and in an earlier input; the earlier one (%s) is kept\n",
                     p.friction, p.force_target, p.particles, in.dir.c_str(), it->second.dir.c_str());
    }
  }
  std::vector<SummaryPoint> points;
  for (auto& [k, p] : best) points.push_back(std::move(p));
  return summarize_points(std::move(points), out_dir);
}

void write_all_points(const std::vector<NamedSummary>& inputs, const SweepSummary& combined, const std::string& out_dir) {
  std::set<std::string> kept;
  for (const auto& p : combined.points) kept.insert(p.dir);
  const std::vector<std::string>& names = SweepSummary::csv_names();
  std::vector<std::vector<double>> values(names.size() + 2);
  for (std::size_t k = 0; k < inputs.size(); ++k)
    for (const SummaryPoint& p : inputs[k].summary.points) {  // (each input's points by F_app, then friction)
      for (std::size_t c = 0; c < names.size(); ++c) values[c].push_back(p.column(names[c]));
      values[names.size()].push_back(double(k));
      values[names.size() + 1].push_back(kept.count(inputs[k].name + "/" + p.dir) ? 1 : 0);
    }
  std::vector<CsvColumn> columns;
  for (std::size_t c = 0; c < names.size(); ++c) columns.push_back({names[c], &values[c]});
  columns.push_back({"input", &values[names.size()]});
  columns.push_back({"kept", &values[names.size() + 1]});
  write_csv((fs::path(out_dir) / all_points_file).string(),
            "greenpack combine: every point of every input, the smaller boxes' included (summary.csv keeps, per (friction, force_target), "
            "the point of the largest N); summary.csv's columns, then input: the input's index in combined.json's inputs (0 first), "
            "kept: 1 for the point summary.csv holds",
            columns);
}

SweepSummary summarize_points(std::vector<SummaryPoint> points, const std::string& out_dir) {
  const fs::path root(out_dir);
  SweepSummary sum;
  sum.points = std::move(points);
  std::sort(sum.points.begin(), sum.points.end(), [](const SummaryPoint& a, const SummaryPoint& b) {
    return a.force_target != b.force_target ? a.force_target < b.force_target : a.friction < b.friction;
  });
  const FitRules rules;
  const std::string lines = fit_estimators(sum, rules) + fit_collapse_estimators(sum, rules, CollapseRules{});
  sum.notes = "power laws by least squares in log-log, one per estimator, with bootstrap standard errors "
              "beside the least-squares ones; a fit uses the points with mu > 0 that converged, whose value "
              "is finite and > 0 and that are not box_limited (xi_half and xi_cross by their own flags, "
              "the angles by theta_box_limited, R_s by R_s_box_limited), and is valid only with at least " +
              std::to_string(rules.min_points) + " such points spanning a friction ratio of at least " +
              fmt_number(rules.min_mu_ratio) + "; mu_lo, mu_hi give the window each fit used";
  const std::vector<std::vector<double>> values = sum.csv_values();
  std::vector<CsvColumn> csv_columns;
  for (std::size_t k = 0; k < values.size(); ++k) csv_columns.push_back({SweepSummary::csv_names()[k], &values[k]});
  write_csv((root / "summary.csv").string(),
            "greenpack sweep summary: one row per finished point; lengths in d, forces in k d, angles in degrees; response 1 = twin-peak; "
            "flags 1/0; slid/opened/closed_contacts, R_s, R_s50: the sliding record (R_s NaN when nothing slid, all NaN for a point "
            "from before the record); dilatation_l2: relative L2 error against the parameter-free dilatation reference beyond "
            "R_c + 2 d; full_shell_radial_force: F_rad over the F_app window",
            csv_columns);
  write_file_atomically((root / "fits.txt").string(), [&](std::ostream& o) {
    o << "# greenpack sweep fits: xi ~ mu^-alpha, theta ~ mu^-beta (least-squares error, bootstrap error, window of mu used); "
         "then the collapse, y ~ x^-a with x = mu / F_app, over the F_app window, whole and by decades of x\n"
      << lines;
  });
  write_local_exponents(root, sum);
  write_json_file((root / "summary.json").string(), sum.to_json());
  return sum;
}

}  // namespace greenpack
