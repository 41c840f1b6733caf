// Paper Fig. 12: the power laws of xi and theta against friction per estimator, and the collapse xi_mu / F_app^gamma.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "io/csv.hpp"
#include "report/report_figures.hpp"

namespace greenpack::report_detail {

// Long because it is one figure: its data files, gnuplot script and caption together (the parts share their locals).
void Report::fig12_power_laws() {
  const auto& fits = summary_.fits;
  Figure f{12, "fig12_power_laws", "xi and theta against friction: power-law fits per estimator", "", ""};
  struct Panel {
    std::string key, symbol, ylabel, exponent, greek, box;  // box: the row's box-limited flag of this estimator
  };
  const std::vector<Panel> panels = {{"xi_mu", "xi_mu", "ξ_μ (d)", "alpha", "α", "box_limited"},
                                     {"xi_half", "xi_half", "ξ_{half} (d)", "alpha", "α", "xi_half_box_limited"},
                                     {"xi_cross", "xi_cross", "ξ_{cross} (d)", "alpha", "α", "xi_cross_box_limited"},
                                     {"theta_mu", "theta_mu", "θ_μ (degrees)", "beta", "β", "theta_box_limited"},
                                     {"theta_first", "theta_first", "θ_{first} (degrees)", "beta", "β", "theta_box_limited"}};
  const auto& per = summary_.per_force;
  const auto& rules = summary_.rules;
  // the fit KEY of a set of fits (none: not valid)
  auto fit_of = [](const std::map<std::string, FitRecord>& m, const std::string& key) {
    const auto it = m.find(key);
    return it == m.end() ? FitRecord{} : it->second;
  };
  auto value_of = [](const SummaryPoint& row, const std::string& k) {  // a positive value of the row, or 0
    const double v = row.column(k);
    return v > 0 ? v : 0.0;
  };
  if (single_run_) return missing(f, "needs a sweep: the power laws are fitted over several frictions (greenpack sweep)");
  bool any = false;
  for (const auto& s : per)
    for (const auto& pn : panels) any = any || fit_of(s.fits, pn.key).valid;
  if (!any) {
    std::string why;
    for (const auto& s : per)
      if (s.fits.count("xi_mu") && !s.fits.at("xi_mu").valid)
        why += std::string(why.empty() ? "" : "; ") + "F_app = " + fmt(s.force) + ": " + s.fits.at("xi_mu").reason;
    return missing(f, "no power-law fit qualifies (a fit needs at least " + fmt(rules.min_points) +
                          " converged points with mu > 0, a finite value > 0 and not box-limited, over a friction ratio of at least " +
                          fmt(rules.min_mu_ratio) + ")" + (why.empty() ? "" : "; xi_mu: " + why));
  }
  auto fit_text = [](const FitRecord& j, const std::string& sym) {
    return sym + " = " + fmt(j.exponent) + " +- " + fmt(j.exponent_error, 2) + " (bootstrap +- " + fmt(j.bootstrap_error, 2) + "), " +
           std::to_string(j.points) + " points, mu in [" + fmt(j.mu_lo) + ", " + fmt(j.mu_hi) + "]";
  };
  // a fit's label in its panel: the exponent with its standard error (the window is the caption's)
  auto fit_key = [](const FitRecord& j, const std::string& greek) { return greek + " = " + fmt(j.exponent) + " ± " + fmt(j.exponent_error, 2); };
  // the frictions drawn (mu > 0 and some panel's value > 0), for an x range about the data
  double mlo = 1e300, mhi = 0;
  for (const auto& p : points_) {
    bool drawn = false;
    for (const auto& pn : panels) drawn = drawn || value_of(p.row, pn.key) > 0;
    if (p.mu > 0 && drawn) mlo = std::min(mlo, p.mu), mhi = std::max(mhi, p.mu);
  }
  const std::string xrange = mhi > 0 ? "set xrange [" + fmt(mlo / 1.4, 6) + ":" + fmt(mhi * 1.4, 6) + "]\n" : "";
  std::vector<std::string> files;
  // a fit's line C mu^-exponent over its window, as a data file (listed in files); returns its name
  auto fit_line = [&](const std::string& file, const std::string& comment, const FitRecord& j) {
    const double lo = j.mu_lo, hi = j.mu_hi, C = j.prefactor, e = j.exponent;
    const std::string lname = dat(file, comment, [&](std::ostream& o) {
      for (int q = 0; q <= 20; ++q) {
        const double m = lo * std::pow(hi / lo, q / 20.0);
        o << m << " " << C * std::pow(m, -e) << "\n";
      }
    });
    files.push_back(lname);
    return lname;
  };
  // log axes spanning less than a decade get tics at 1-2-5 steps, not just at the decades
  const int width = 1500, height = 1150;
  const std::string x_axis = "set xlabel 'μ (dimensionless)'\nset xtics (" + log_tics(mlo / 1.4, mhi * 1.4) + ")\n";
  std::string body = std::string(six_panels) + "set logscale xy\n" + xrange + x_axis + "set format y '%g'\nunset key\n" +
                     "set autoscale yfix\nset offsets 0, 0, graph 0.3, graph 0.06\n",  // room above the data, falling with mu, for the fits' labels
              ftext;
  bool first = true;
  for (const auto& pn : panels) {
    // points: mu value used-in-fit box-limited, one block per F_app; fit lines over their windows, one block per valid fit
    const std::string pname = dat(f.name + "_" + pn.key + ".dat", "per F_app block: mu " + pn.key + " used_in_fit box_limited (mu > 0, value > 0)",
                                  [&](std::ostream& o) {
                                    for (double F2 : forces_) {
                                      o << "NaN NaN 0 0\n";  // no block is empty: the index numbers stay those of forces_
                                      for (const Point* p : at_force(F2)) {
                                        const auto& r = p->row;
                                        if (p->mu <= 0 || value_of(r, pn.key) == 0) continue;
                                        // an angle's points count as used in its series' fit or in the fit over all F_app
                                        auto in = [&](const std::string& k) { return r.in_fit.count(k) && r.in_fit.at(k); };
                                        const bool used = in(pn.key) || (pn.exponent == "beta" && in(pn.key + "_all"));
                                        o << p->mu << " " << fmt(value_of(r, pn.key), 9) << " " << (used ? 1 : 0) << " "
                                          << (!pn.box.empty() && row_flag(*p, pn.box) ? 1 : 0) << "\n";
                                      }
                                      o << "\n\n";
                                    }
                                  });
    files.push_back(pname);
    std::string items;
    std::vector<std::pair<std::string, std::string>> labels;
    int drawn = 0;
    for (std::size_t k = 0; k < forces_.size() && k < per.size(); ++k) {
      const std::string lc = series_colour(k), idx = " index " + std::to_string(k);
      const FitRecord j = fit_of(per[k].fits, pn.key);
      if (!j.valid) ftext += pn.symbol + ", F_app = " + fmt(forces_[k]) + ": no fit (" + (j.reason.empty() ? std::string("?") : j.reason) + "); ";
      bool has_points = false;
      for (const Point* p : at_force(forces_[k])) has_points = has_points || (p->mu > 0 && value_of(p->row, pn.key) > 0);
      if (!has_points) continue;
      items += std::string(items.empty() ? "" : ", ") + gq(pname) + idx + " u 1:($3 > 0 ? $2 : 1/0) w p pt 7 ps 1.2" + lc + " notitle, " +
               gq(pname) + idx + " u 1:($3 > 0 ? 1/0 : $2) w p pt 6 ps 1.2" + lc + " notitle, " +
               gq(pname) + idx + " u 1:($4 > 0 ? $2 : 1/0) w p pt 2 ps 1.6" + lc + " notitle";
      ++drawn;
      if (!j.valid) continue;
      const std::string lname = fit_line(f.name + "_" + pn.key + "_fit_" + std::to_string(k) + ".dat",
                                         "mu C mu^-" + pn.exponent + " over the fitted window; F_app = " + fmt(forces_[k]), j);
      items += ", " + gq(lname) + " u 1:2 w l lw 2" + lc + " notitle";
      labels.push_back({fit_key(j, pn.greek), series_colours[k % n_series_colours]});
      ftext += pn.symbol + ", F_app = " + fmt(forces_[k]) + ": " + fit_text(j, pn.exponent) + "; ";
    }
    // an angle's fit over all F_app together (the caption's), drawn over its window
    if (const FitRecord j = fit_of(fits, pn.key + "_all"); pn.exponent == "beta" && drawn && j.valid) {
      const std::string lname = fit_line(f.name + "_" + pn.key + "_fit_all.dat", "mu C mu^-beta over the fitted window; every F_app together", j);
      items += ", " + gq(lname) + " u 1:2 w l lw 2 dt 2 lc rgb 'black' notitle";
      labels.push_back({"all F_{app}: " + fit_key(j, pn.greek), "black"});
    }
    double vlo = 1e300, vhi = 0;
    for (const auto& p : points_)
      if (const double v = p.mu > 0 ? value_of(p.row, pn.key) : 0.0; v > 0) vlo = std::min(vlo, v), vhi = std::max(vhi, v);
    body += "set ylabel '" + pn.ylabel + "'\n";
    if (vhi > 0) body += "set ytics (" + log_tics(vlo / 1.15, vhi * 1.15) + ")\n";
    if (first) {  // the legend of every series and symbol of the figure, drawn with the first panel
      bool boxed_anywhere = false, all_anywhere = false;
      for (const auto& p : points_)
        for (const auto& q : panels) boxed_anywhere = boxed_anywhere || (!q.box.empty() && p.mu > 0 && value_of(p.row, q.key) > 0 && row_flag(p, q.box));
      for (const auto& q : panels)
        all_anywhere = all_anywhere || (q.exponent == "beta" && fit_of(fits, q.key + "_all").valid);
      std::vector<LegendEntry> legend;
      for (std::size_t k = 0; k < forces_.size(); ++k) legend.push_back({"pt 7 ps 1.2" + series_colour(k), false, "F_{app} = " + fmt(forces_[k])});
      legend.push_back({"pt 6 ps 1.2 lc rgb 'black'", false, "open: not in the fit"});
      if (boxed_anywhere) legend.push_back({"pt 2 ps 1.6 lc rgb 'black'", false, "×: box-limited"});
      legend.push_back({"lw 2 lc rgb 'gray40'", true, "fit, one F_{app}"});
      if (all_anywhere) legend.push_back({"lw 2 dt 2 lc rgb 'black'", true, "fit, all F_{app}"});
      body += legend_across_top(legend, width, height, font_px(width, Print::double_column));
    }
    body += fit_labels(labels);
    body += drawn ? "plot " + items + "\n" : placeholder_panel(pn.symbol + ": no points", x_axis);
    body += "unset label\nunset arrow\n";
    first = false;
  }
  body += fig12_collapse(files, ftext, x_axis);
  for (const char* k : {"xi_half_joint", "xi_cross_joint"})
    if (fit_of(fits, k).valid) ftext += std::string("joint fit of ") + std::string(k).substr(0, std::string(k).size() - 6) + ": " + fit_text(fit_of(fits, k), "alpha") + "; ";
  for (const char* k : {"theta_mu_all", "theta_first_all"})
    if (fit_of(fits, k).valid) ftext += std::string(k).substr(0, std::string(k).size() - 4) + " over all F_app: " + fit_text(fit_of(fits, k), "beta") + "; ";
  f.caption = "Power laws xi ~ mu^-alpha and theta ~ mu^-beta for each estimator (least squares in log-log, standard errors from the fit "
              "and from " + std::to_string(rules.bootstrap_resamples) + " bootstrap resamples). Filled symbols: the points a fit "
              "used (converged, mu > 0, finite, not box-limited); open: left out; crosses: box-limited (xi at least " + box_limit_text(points_) +
              ", a lower bound). Each line spans only the friction window its fit used; the label of its colour in the panel gives its exponent "
              "with the standard error and window (black, dashed: the fit over every F_app together). A fit needs at least " + fmt(rules.min_points) + " points over a friction ratio of at least " +
              fmt(rules.min_mu_ratio) + ". " + collapse_caption_ + " " + ftext + "The paper: alpha = 0.5 +- 0.06, beta = 0.37 +- 0.07.";
  render(f, width, height, Print::double_column, body);
  use(f, files);
}

// The collapse panel of Fig. 12: xi_mu / F_app^gamma against mu, every F_app series on one curve.
// gamma from the joint fit xi_mu = C F^gamma mu^-alpha where it is valid; else from the per-F_app fits'
// prefactors (ln C_k against ln F_k, least squares) where two or more are valid; else no collapse.
std::string Report::fig12_collapse(std::vector<std::string>& files, std::string& ftext, const std::string& x_axis) {
  const auto found = summary_.fits.find("xi_mu_joint");
  const FitRecord j = found == summary_.fits.end() ? FitRecord{} : found->second;
  double g = std::nan(""), ge = std::nan("");
  std::string source;
  std::vector<std::pair<double, double>> lnfc;
  for (const auto& s : summary_.per_force)
    if (const auto it = s.fits.find("xi_mu"); it != s.fits.end() && it->second.valid && it->second.prefactor > 0)
      lnfc.push_back({std::log(s.force), std::log(it->second.prefactor)});
  if (j.valid) {
    g = j.force_exponent, ge = j.force_exponent_error;
    source = "the joint fit xi_mu = C F_app^gamma mu^-alpha (summary.json fits.xi_mu_joint)";
    ftext += "joint fit of xi_mu = C F^gamma mu^-alpha: alpha = " + fmt(j.exponent) + " +- " +
             fmt(j.exponent_error, 2) + ", gamma = " + fmt(g) + " +- " + fmt(ge, 2) + "; ";
  } else if (lnfc.size() >= 2) {
    double mx = 0, my = 0, sxx = 0, sxy = 0;
    for (const auto& [x, y] : lnfc) mx += x / double(lnfc.size()), my += y / double(lnfc.size());
    for (const auto& [x, y] : lnfc) sxx += (x - mx) * (x - mx), sxy += (x - mx) * (y - my);
    if (sxx > 0) g = sxy / sxx;
    source = "the prefactors of the " + std::to_string(lnfc.size()) + " per-F_app fits of xi_mu (ln C against ln F_app, least squares; "
             "no valid joint fit)";
  }
  if (!std::isfinite(g)) {
    collapse_caption_ = "Bottom right: no collapse (it needs a valid joint fit of xi_mu or valid xi_mu fits at two F_app or more).";
    return placeholder_panel("collapse ξ_μ / F_{app}^γ: no joint fit", x_axis);
  }
  const std::string cname = dat("fig12_power_laws_collapse.dat",
                                "per F_app block: mu xi_mu/F_app^gamma box_limited (gamma = " + fmt(g, 6) + " from " + source + ")",
                                [&](std::ostream& o) {
                                  for (double F2 : forces_) {
                                    o << "NaN NaN 0\n";
                                    for (const Point* p : at_force(F2))
                                      if (p->mu > 0 && row_num(*p, "xi_mu") > 0)
                                        o << p->mu << " " << fmt(row_num(*p, "xi_mu") / std::pow(p->force, g), 9) << " "
                                          << (row_flag(*p, "box_limited") ? 1 : 0) << "\n";
                                    o << "\n\n";
                                  }
                                });
  files.push_back(cname);
  std::string items;
  for (std::size_t k = 0; k < forces_.size(); ++k) {
    const std::string idx = " index " + std::to_string(k);
    items += std::string(items.empty() ? "" : ", ") + gq(cname) + idx + " u 1:($3 > 0 ? 1/0 : $2) w p pt 7 ps 1.2" + series_colour(k) +
             " notitle, " + gq(cname) + idx + " u 1:($3 > 0 ? $2 : 1/0) w p pt 2 ps 1.6" +
             series_colour(k) + " notitle";
  }
  std::string label;
  if (j.valid) {
    const double lo = j.mu_lo, hi = j.mu_hi;
    items += ", (x >= " + fmt(lo, 9) + " && x <= " + fmt(hi, 9) + " ? " + fmt(j.prefactor, 9) + "*x**(-" + fmt(j.exponent, 9) +
             ") : 1/0) w l lw 2 lc rgb 'black' notitle";
    label = fit_labels({{"joint fit: α = " + fmt(j.exponent) + " ± " + fmt(j.exponent_error, 2), "black"}});
  }
  const std::string gs = fmt(g, 3);
  collapse_caption_ = "Bottom right: the collapse xi_mu / F_app^gamma against mu of every F_app series, gamma = " + gs +
                      (std::isfinite(ge) ? " +- " + fmt(ge, 2) : std::string("")) + " from " + source + ".";
  double vlo = 1e300, vhi = 0;
  for (const auto& p : points_)
    if (p.mu > 0 && row_num(p, "xi_mu") > 0) {
      const double v = row_num(p, "xi_mu") / std::pow(p.force, g);
      vlo = std::min(vlo, v), vhi = std::max(vhi, v);
    }
  return "set ylabel " + gq("ξ_μ / F_{app}^{" + gs + "} (d (k d)^{-" + gs + "})") + "\n" +
         (vhi > 0 ? "set ytics (" + log_tics(vlo / 1.15, vhi * 1.15) + ")\n" : std::string("")) + label + "plot " + items + "\nunset label\n";
}

}  // namespace greenpack::report_detail
