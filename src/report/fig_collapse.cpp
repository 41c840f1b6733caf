// Fig. 17 (not in the paper): the collapse on x = mu / F_app. xi_mu, xi_half, xi_cross, theta_mu
// and R_s against x, one colour per F_app, with the fits of summary.json (fits.collapse) drawn over
// their windows, and the local exponents against x.
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "report/report_figures.hpp"

namespace greenpack::report_detail {

// Long because it is one figure: its data files, gnuplot script and caption together.
void Report::fig17_collapse() {
  Figure f{17, "fig17_collapse", "the collapse on x = mu / F_app, and the local exponents (not in the paper)", "", ""};
  if (single_run_) return missing(f, "needs a sweep: the collapse compares points of several frictions and forces (greenpack sweep)");
  const auto& c = summary_.collapse;
  struct Panel {
    std::string key, ylabel, greek, box;  // box: the row's box-limited flag
  };
  const std::vector<Panel> panels = {{"xi_mu", "ξ_μ (d)", "α", "box_limited"},
                                     {"xi_half", "ξ_{half} (d)", "α", "xi_half_box_limited"},
                                     {"xi_cross", "ξ_{cross} (d)", "α", "xi_cross_box_limited"},
                                     {"theta_mu", "θ_μ (degrees)", "β", "theta_box_limited"},
                                     {"R_s", "R_s (d)", "a_R", "R_s_box_limited"}};
  auto x_of = [](const Point& p) { return p.row.mu_over_force; };
  bool any = false;
  for (const auto& p : points_)
    for (const auto& pn : panels) any = any || (x_of(p) > 0 && row_num(p, pn.key) > 0);
  if (!any) return missing(f, "no point has mu > 0 with a value to draw");
  double xlo = 1e300, xhi = 0;  // over the points drawn (a single peak has no xi or theta to draw)
  for (const auto& p : points_) {
    bool drawn = false;
    for (const auto& pn : panels) drawn = drawn || row_num(p, pn.key) > 0;
    if (x_of(p) > 0 && drawn) xlo = std::min(xlo, x_of(p)), xhi = std::max(xhi, x_of(p));
  }
  std::vector<std::string> files;
  std::string caption;
  const int width = 1500, height = 1150;
  const std::string x_axis = "set xlabel 'x = μ / F_{app} (dimensionless)'\nset xtics (" + log_tics(xlo / 1.4, xhi * 1.4) + ")\n";
  std::string body = std::string(six_panels) + "set logscale xy\nset xrange [" + fmt(xlo / 1.4, 6) + ":" + fmt(xhi * 1.4, 6) + "]\n" + x_axis +
                     "set format y '%g'\nunset key\nset autoscale yfix\nset offsets 0, 0, graph 0.2, graph 0.06\n";
  // the legend of every series and symbol, drawn with the first panel
  {
    bool boxed = false, outside = false, fitted = false;
    for (const auto& p : points_) {
      outside = outside || !p.row.in_collapse_window.value_or(true);
      for (const auto& pn : panels) boxed = boxed || (!pn.box.empty() && x_of(p) > 0 && row_num(p, pn.key) > 0 && row_flag(p, pn.box));
    }
    for (const auto& pn : panels) fitted = fitted || (c.fits.count(pn.key) && c.fits.at(pn.key).valid);
    std::vector<LegendEntry> legend;
    for (std::size_t k = 0; k < forces_.size(); ++k) legend.push_back({"pt 7 ps 1.2" + series_colour(k), false, "F_{app} = " + fmt(forces_[k])});
    legend.push_back({"pt 6 ps 1.2 lc rgb 'black'", false, "open: not in the fit"});
    if (outside) legend.push_back({"pt 1 ps 1.2 lc rgb 'black'", false, "+: F_{app} outside the window"});
    if (boxed) legend.push_back({"pt 2 ps 1.6 lc rgb 'black'", false, "×: box-limited"});
    if (fitted) legend.push_back({"lw 2 lc rgb 'black'", true, "fit against x"});
    body += legend_across_top(legend, width, height, font_px(width, Print::double_column));
  }
  for (const auto& pn : panels) {
    // per F_app block: x value in_x_fit box_limited outside_window
    const std::string pname = dat(f.name + "_" + pn.key + ".dat", "per F_app block: x " + pn.key + " used_in_fit box_limited outside_window",
                                  [&](std::ostream& o) {
                                    for (double F2 : forces_) {
                                      o << "NaN NaN 0 0 0\n";
                                      for (const Point* p : at_force(F2)) {
                                        const double v = row_num(*p, pn.key);
                                        if (!(x_of(*p) > 0 && v > 0)) continue;
                                        const auto in = p->row.in_fit.find(pn.key + "_x");
                                        o << fmt(x_of(*p), 9) << " " << fmt(v, 9) << " " << (in != p->row.in_fit.end() && in->second ? 1 : 0)
                                          << " " << (!pn.box.empty() && row_flag(*p, pn.box) ? 1 : 0) << " "
                                          << (p->row.in_collapse_window.value_or(true) ? 0 : 1) << "\n";
                                      }
                                      o << "\n\n";
                                    }
                                  });
    files.push_back(pname);
    std::string items;
    for (std::size_t k = 0; k < forces_.size(); ++k) {
      const std::string lc = series_colour(k), idx = " index " + std::to_string(k);
      items += std::string(items.empty() ? "" : ", ") + gq(pname) + idx + " u 1:($3 > 0 ? $2 : 1/0) w p pt 7 ps 1.2" + lc + " notitle, " +
               gq(pname) + idx + " u 1:($3 > 0 || $5 > 0 ? 1/0 : $2) w p pt 6 ps 1.2" + lc +
               " notitle, " + gq(pname) + idx + " u 1:($5 > 0 ? $2 : 1/0) w p pt 1 ps 1.2" + lc + " notitle, " + gq(pname) + idx +
               " u 1:($4 > 0 ? $2 : 1/0) w p pt 2 ps 1.6" + lc + " notitle";
    }
    const auto it = c.fits.find(pn.key);
    std::string label;
    if (it != c.fits.end() && it->second.valid) {
      const FitRecord& j = it->second;
      items += ", (x >= " + fmt(j.mu_lo, 9) + " && x <= " + fmt(j.mu_hi, 9) + " ? " + fmt(j.prefactor, 9) + "*x**(-" + fmt(j.exponent, 9) +
               ") : 1/0) w l lw 2 lc rgb 'black' notitle";
      label = fit_labels({{pn.greek + " = " + fmt(j.exponent) + " ± " + fmt(j.exponent_error, 2), "black"}});
      caption += pn.key + " = C x^-a: a = " + fmt(j.exponent) + " +- " + fmt(j.exponent_error, 2) + " (bootstrap +- " +
                 fmt(j.bootstrap_error, 2) + "), " + std::to_string(j.points) + " points, x in [" + fmt(j.mu_lo) + ", " + fmt(j.mu_hi) +
                 "], scatter of ln " + pn.key + " " + fmt(c.scatter.count(pn.key) ? c.scatter.at(pn.key) : NAN, 2) + "; ";
    } else {
      caption += pn.key + ": no fit against x (" + (it == c.fits.end() ? std::string("no collapse record") : it->second.reason) + "); ";
    }
    double vlo = 1e300, vhi = 0;
    for (const auto& p : points_)
      if (const double v = row_num(p, pn.key); x_of(p) > 0 && v > 0) vlo = std::min(vlo, v), vhi = std::max(vhi, v);
    body += "set ylabel '" + pn.ylabel + "'\n";
    body += vhi > 0 ? "set ytics (" + log_tics(vlo / 1.15, vhi * 1.15) + ")\n" + label + "plot " + items + "\n"
                    : placeholder_panel(pn.ylabel.substr(0, pn.ylabel.find(" (")) + ": no points", x_axis);
    body += "unset label\nunset arrow\n";
  }
  // the local exponents: x_mid exponent error, one block per quantity
  const std::vector<std::pair<std::string, std::string>> local = {{"xi_mu", "ξ_μ"}, {"xi_half", "ξ_{half}"},
                                                                  {"theta_mu", "θ_μ"}, {"R_s", "R_s"}};
  const std::string lname = dat(f.name + "_local.dat", "per quantity block (xi_mu, xi_half, theta_mu, R_s): x_mid exponent error", [&](std::ostream& o) {
    for (const auto& [k, name] : local) {
      o << "NaN NaN NaN\n";
      if (const auto it = c.local.find(k); it != c.local.end())
        for (const auto& e : it->second) o << fmt(e.x_mid, 9) << " " << nan_or(e.exponent) << " " << nan_or(e.error) << "\n";
      o << "\n\n";
    }
  });
  files.push_back(lname);
  std::string items;
  std::size_t n_local = 0;
  for (const auto& [k, name] : local)
    if (const auto it = c.local.find(k); it != c.local.end()) n_local += it->second.size();
  for (std::size_t k = 0; k < local.size(); ++k)
    items += std::string(items.empty() ? "" : ", ") + gq(lname) + " index " + std::to_string(k) + " u 1:2:3 w yerrorlines pt 7 ps 1" +
             series_colour(k) + " t " + gq(local[k].second);
  body += "unset logscale y\nset ytics auto\nset ylabel 'local exponent (dimensionless)' offset 1.5,0\n"
          "set key top right horizontal maxcols 2 box opaque samplen 1\nset offsets 0, 0, graph 0.3, graph 0.1\n";
  body += n_local ? "plot " + items + ", 0 w l lc rgb '#999999' notitle\n"
                  : placeholder_panel("local exponents: no two x values to compare", x_axis);
  f.caption = "The estimators against x = mu / F_app (F_app measured), one colour per F_app. Filled: in the fit y = C x^-a over the "
              "points with F_app <= " + fmt(c.force_max) + " k d (summary.json fits.collapse; the same admission rules as the mu fits: "
              "calibrated, converged, not box-limited); open: left out; plus: F_app outside that window (flagged, not in these fits); "
              "crosses: box-limited. Each line spans the x window its fit used. Bottom right: the local exponents -d ln y / d ln x "
              "between neighbouring x values (local_exponents.csv), with errors from the scatter of ln y about the fit. " + caption;
  render(f, width, height, Print::double_column, body);
  use(f, files);
}

}  // namespace greenpack::report_detail
