// Paper Figs. 9, 10 and 11: the angular scan of the response, its mean angular profile (theta_mu) and the lengths xi_mu, xi_half, xi_cross.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>
#include <tuple>

#include "io/csv.hpp"
#include "report/report_figures.hpp"

namespace greenpack::report_detail {

// Fig. 9: each radial layer normalised by its own largest |sigma| over theta, so the direction of
// the largest stress shows at every distance whatever the 1/r^2 fall-off; r < r_min masked;
// theta_max(r) of the layers, the anisotropic zone and xi_mu drawn over it.
void Report::fig09_angular_scan() {
  const Point* scan = scan_point();
  Figure f{9, "fig09_angular_scan", "scanning the response over angle and radius", "", ""};
  if (!scan) return missing(f, "no point at the largest F_app");
  const CsvTable t = read_csv((scan->dir / "analysis" / "angular_scan.csv").string());
  const AnalysisRecord& a = scan->analysis();
  const double limit = a.scan_limit, rmin = a.r_min;
  // the layers' largest |sigma| over theta, by r
  std::map<double, double> peak;
  for (std::size_t i = 0; i < t.rows(); ++i)
    if (std::isfinite(t["sigma_zz"][i])) peak[t["r"][i]] = std::max(peak[t["r"][i]], std::fabs(t["sigma_zz"][i]));
  const std::string name = dat(f.name + ".dat", "theta r sigma_zz / (its layer's largest |sigma_zz| over theta), NaN below r_min; " + plain(*scan),
                               [&](std::ostream& o) {
                                 double last = -1;
                                 for (std::size_t i = 0; i < t.rows(); ++i) {
                                   const double r = t["r"][i];
                                   if (r > limit) break;
                                   if (r != last && last >= 0) o << "\n";
                                   last = r;
                                   const double v = t["sigma_zz"][i], m = peak[r];
                                   const double w = r < rmin || !std::isfinite(v) || !(m > 0) ? std::nan("") : v / m;
                                   o << t["theta"][i] << " " << r << " " << w << "\n";
                                 }
                               });
  // theta_max(r) on both sides, for the layers of the anisotropic zone (in_zone) and the others
  const CsvTable sh = read_csv((scan->dir / "analysis" / "shells.csv").string());
  const std::string peaks = dat(f.name + "_peaks.dat", "r theta_left theta_right in_zone anisotropic (the scanned layers of shells.csv); " + plain(*scan),
                                [&](std::ostream& o) {
                                  for (std::size_t i = 0; i < sh.rows(); ++i)
                                    if (std::isfinite(sh["theta_left"][i]))
                                      o << sh["r"][i] << " " << sh["theta_left"][i] << " " << sh["theta_right"][i] << " " << sh["in_zone"][i] << " "
                                        << sh["anisotropic"][i] << "\n";
                                });
  std::string marks = "set arrow from 0,graph 0 to 0,graph 1 nohead dt 2 lc rgb 'black' front\n";
  if (a.xi_mu > 0)
    marks += "set arrow from graph 0, first " + fmt(a.xi_mu, 6) + " to graph 1, first " + fmt(a.xi_mu, 6) + " nohead lw 2 lc rgb '#009e73' front\n"
             "set label " + gq("ξ_μ = " + fmt(a.xi_mu, 3) + " d") + " at graph 0.02, first " + fmt(a.xi_mu, 6) +
             " offset 0,0.6 front tc rgb '#009e73'\n";
  const std::string body = std::string(diverging_palette) + symmetric_cbrange(1) + "set autoscale fix\n"
                           "set xlabel 'θ (degrees, signed by x)'\nset ylabel 'r (d)'\n"
                           "set xtics 30\nset cblabel 'σ / max_θ |σ| (dimensionless)'\n"
                           "set title " + gq(label(*scan)) + "\n" + key_above + marks +
                           "plot " + gq(name) + " u 1:2:3 with image notitle, " +
                           gq(peaks) + " u ($4 > 0 ? $2 : 1/0):1 w p pt 7 ps 0.6 lc rgb 'black' t 'θ_{max}, zone', " +
                           gq(peaks) + " u ($4 > 0 ? $3 : 1/0):1 w p pt 7 ps 0.6 lc rgb 'black' notitle, " +
                           gq(peaks) + " u ($4 > 0 ? 1/0 : $2):1 w p pt 6 ps 0.6 lc rgb '#555555' t 'θ_{max}, other', " +
                           gq(peaks) + " u ($4 > 0 ? 1/0 : $3):1 w p pt 6 ps 0.6 lc rgb '#555555' notitle";
  f.caption = zz_text_ + " at (r, theta) in " + fmt(setting(*scan, "shell_width")) + " d radial layers and " + fmt(setting(*scan, "angle_bin")) +
              " degree bins, each layer divided by its own largest |value| over theta, so that the direction of the largest stress shows at "
              "every distance (colour scale symmetric about zero: red above the box mean, blue below). Below r_min = " + fmt(rmin) +
              " d (the source) nothing is drawn. Dots: the peak directions theta_max(r) on both sides, filled for the layers of the anisotropic "
              "zone, open for the others; dashed: the isotropic direction theta = 0" +
              (a.xi_mu > 0 ? "; green: xi_mu = " + fmt(a.xi_mu) + " d, where the zone ends" : std::string("; the response is isotropic: no zone")) +
              ". " + plain(*scan) + ".";
  render(f, 760, 560, Print::single_column, body);
  use(f, {name, peaks});
}

void Report::fig10_theta_profile() {
  const Point* scan = scan_point();
  Figure f{10, "fig10_theta_profile", "angular profile and the two peaks", "", ""};
  if (!scan) {
    missing(f, "no point at the largest F_app");
  } else if (scan->analysis().isotropic) {
    missing(f, "the point " + plain(*scan) + " is isotropic (no anisotropic layers to average)");
  } else {
    const CsvTable t = read_csv((scan->dir / "analysis" / "angular_profile_mean.csv").string());
    const std::string name = dat(f.name + ".dat", "theta sigma_zz averaged over the anisotropic layers; " + plain(*scan), [&](std::ostream& o) {
      for (std::size_t i = 0; i < t.rows(); ++i) o << t["theta"][i] << " " << t["sigma_zz"][i] << "\n";
    });
    const double tl = scan->analysis().theta_mu_left, tr = scan->analysis().theta_mu_right;
    double top = 0;
    for (double v : t["sigma_zz"])
      if (std::isfinite(v)) top = std::max(top, std::fabs(v));
    const DecadeScale ys = decade_scale(top);
    const std::string body = "set xlabel 'θ (degrees)'\nset xtics 30\nset ylabel '" + zz_label_ + " (" + ys.text + "k/d)'\nset title " + gq(label(*scan)) + "\n"
                             "set arrow from " + fmt(tl, 6) + ",graph 0 to " + fmt(tl, 6) + ",graph 1 nohead lc rgb 'red'\n"
                             "set arrow from " + fmt(tr, 6) + ",graph 0 to " + fmt(tr, 6) + ",graph 1 nohead lc rgb 'red'\n"
                             "set autoscale xfix\nset offsets 2, 2, graph 0.05, graph 0.05\n"
                             "plot " + gq(name) + " u 1:($2 / " + fmt(ys.factor, 9) + ") w lp pt 7 ps 0.8" + series_colour(0) + " notitle";
    const auto& an = scan->analysis().detail;
    f.caption = "The angular profile averaged over the anisotropic zone (the layers " + fmt(an.value("zone_start", 0.0)) + " to " +
                fmt(an.value("zone_end", 0.0)) + " d, in bins of " + fmt(setting(*scan, "angle_bin")) + " degrees); the peaks (red) at " + fmt(tl) + " and " +
                fmt(tr) + " degrees give theta_mu = " + fmt(scan->analysis().theta_mu) + " degrees. " + plain(*scan) + ".";
    render(f, 760, 520, Print::single_column, body);
    use(f, {name});
  }
}

namespace {
int xi_kind(const Point& p) {  // 0 finite xi_mu, 1 spans the domain, 2 isotropic
  const AnalysisRecord& a = p.analysis();
  return !(a.xi_mu > 0) ? 2 : a.spans_domain ? 1 : 0;
}
}  // namespace

// The point Figs. 11 and 19 read xi off: one with a finite xi_mu (anisotropic, not spanning the
// domain), preferably not box-limited, then the friction nearest 0.05, then the largest F_app;
// failing that, one that spans the domain, failing that an isotropic one.
const Point* Report::xi_point() const {
  const double F = fmax();
  auto rank = [&](const Point& p) {
    const double dmu = p.mu > 0 ? std::fabs(std::log(p.mu / 0.05)) : 1e100;
    return std::make_tuple(xi_kind(p), p.analysis().box_limited ? 1 : 0, dmu, F > 0 ? std::fabs(std::log(p.force / F)) : 0.0);
  };
  const Point* xp = nullptr;
  for (const auto& p : points_)
    if (!xp || rank(p) < rank(*xp)) xp = &p;
  return xp;
}

std::string Report::xi_point_text(const Point& p) const {
  return xi_kind(p) == 0   ? " (the point with a finite xi_mu, not box-limited where the sweep has one, then friction nearest 0.05, then the largest F_app)"
         : xi_kind(p) == 1 ? " (no point of the sweep has a finite xi_mu: this one spans the domain)"
                           : " (no point of the sweep is anisotropic: this one is isotropic)";
}

// Long because it is one figure: its data files, gnuplot script and caption together (the parts share their locals).
void Report::fig11_xi() {
  Figure f{11, "fig11_xi", "stress along the direction theta_mu against the axis; xi_mu, xi_half, xi_cross", "", ""};
  const Point* xp = xi_point();
  const CsvTable t = xp ? read_csv((xp->dir / "analysis" / "shells.csv").string()) : CsvTable{};
  const bool has_mu_column = std::find(t.names.begin(), t.names.end(), "sigma_theta_mu") != t.names.end();
  if (!xp) {
    missing(f, "no point in the sweep");
  } else if (!has_mu_column) {
    missing(f, "the point " + plain(*xp) + " was analysed by an older greenpack (no sigma_theta_mu in shells.csv): rerun greenpack analyze on it");
  } else {
    // D and the tolerances as fractions of the stress they are read against: where the upper
    // panel's curves merge, the lower panel's points enter their band (1/0 where that stress is not positive)
    auto ratio = [&](const char* num, const char* den, std::size_t i) {
      const double d = t[den][i];
      return d > 0 ? t[num][i] / d : std::nan("");
    };
    const std::string name = dat(f.name + ".dat", "r sigma(r, theta_mu) sigma(r, 0) sigma(r, theta_max(r)) anisotropic in_zone "
                                 "D/sigma(r, theta_max) tolerance/sigma(r, theta_max) D_theta_mu/sigma(r, theta_mu) "
                                 "tolerance_theta_mu/sigma(r, theta_mu); " + plain(*xp),
                                 [&](std::ostream& o) {
                                   auto num = [&](double v) { return std::isfinite(v) ? fmt(v, 10) : std::string("nan"); };
                                   for (std::size_t i = 0; i < t.rows(); ++i)
                                     o << t["r"][i] << " " << t["sigma_theta_mu"][i] << " " << t["sigma_axis"][i] << " "
                                       << t["sigma_peak"][i] << " " << t["anisotropic"][i] << " " << t["in_zone"][i] << " "
                                       << num(ratio("D", "sigma_peak", i)) << " " << num(ratio("tolerance", "sigma_peak", i)) << " "
                                       << num(ratio("D_theta_mu", "sigma_theta_mu", i)) << " "
                                       << num(ratio("tolerance_theta_mu", "sigma_theta_mu", i)) << "\n";
                                 });
    const AnalysisRecord& a = xp->analysis();
    const double xi = a.xi_mu, th = a.theta_mu, xh = a.xi_half, xc = a.xi_cross;
    // the largest D/sigma(r, theta_max) in the anisotropic zone: xi_half is read at half of it
    double zone_max = 0;
    for (std::size_t i = 0; i < t.rows(); ++i)
      if (t["in_zone"][i] > 0 && std::isfinite(ratio("D", "sigma_peak", i))) zone_max = std::max(zone_max, ratio("D", "sigma_peak", i));
    // a log scale when both curves are positive throughout, else r^2 sigma on a linear scale
    bool logy = true;
    for (std::size_t i = 0; i < t.rows(); ++i) logy = logy && t["sigma_theta_mu"][i] > 0 && t["sigma_axis"][i] > 0;
    const std::string yv = logy ? "" : "$1*$1*";
    // two panels on one r axis: the stresses (top), and D over the stress it is read against with
    // the tolerance band (bottom), so the reader sees where each xi is read off
    std::string body = "set multiplot\nset style textbox opaque noborder\nset lmargin at screen 0.09\nset rmargin at screen 0.62\n"
                       "set key at screen 0.64, screen 0.93 left top box reverse Left\nset title " + gq(label(*xp)) + "\nset xrange [" +
                       fmt(a.r_min, 6) + ":" + fmt(a.scan_limit, 6) + "]\nset tmargin at screen 0.93\nset bmargin at screen 0.50\n"
                       "set format x ''\n" +
                       (logy ? "set logscale y\nset format y '10^{%T}'\nset ylabel '" + zz_label_ + " (k/d)'\n"
                             : "set ylabel 'r^2 (" + zz_label_ + ") (k d)'\nset xzeroaxis\n");
    auto vline = [&](double x, const std::string& style, const std::string& text, double at) {
      if (!(x > 0)) return;
      body += "set arrow from " + fmt(x, 6) + ",graph 0 to " + fmt(x, 6) + ",graph 1 nohead " + style + "\n"
              "set label " + gq(text) + " at " + fmt(x, 6) + ",graph " + fmt(at) + " right offset -0.5,0 font ',9' boxed front\n";
    };
    // a box-limited estimator is marked in its label (its value is a lower bound)
    auto boxed = [&](bool limited) { return limited ? std::string(" (box-limited)") : std::string(""); };
    vline(xi, "lw 2 lc rgb 'black'", "ξ_μ" + boxed(a.box_limited), 0.95);
    vline(xh, "dt 2 lc rgb 'blue'", "ξ_{half}" + boxed(a.xi_half_box_limited), 0.88);
    vline(xc, "dt 4 lc rgb '#009e73'", "ξ_{cross}" + boxed(a.xi_cross_box_limited), 0.81);
    auto col = [&](int c, const std::string& cond) {
      return "1:(" + cond + (logy ? "$" + std::to_string(c) + " > 0" : "1") + " ? " + yv + "$" + std::to_string(c) + " : 1/0)";
    };
    body += "plot " + gq(name) + " u " + col(2, "") + " w lp pt 7 lc rgb 'red' t 'σ(r, θ_μ = " + fmt(th) + "°)', "
            "'' u " + col(3, "") + " w lp pt 6 lc rgb 'black' t 'σ(r, 0)', "
            "'' u " + col(4, "") + " w l dt 3 lc rgb 'gray40' t 'σ(r, θ_{max}(r))', "
            "'' u " + col(4, "$6 > 0 && ") + " w p pt 5 ps 0.7 lc rgb '#e69f00' t 'anisotropic zone'\n";
    body += "unset title\nunset logscale y\nunset label\nunset xzeroaxis\nset format x '%g'\nset format y '%g'\nset xlabel 'r (d)'\n"
            "set ylabel 'D / σ (dimensionless)'\nset tmargin at screen 0.48\nset bmargin at screen 0.1\n"
            "set key at screen 0.64, screen 0.48 left top box reverse Left\nset yrange [0:*]\n";
    if (zone_max > 0)
      body += "set arrow from graph 0, first " + fmt(0.5 * zone_max, 6) + " to graph 1, first " + fmt(0.5 * zone_max, 6) +
              " nohead dt 2 lc rgb 'blue'\nset label 'half the zone maximum' at graph 0.98, first " + fmt(0.5 * zone_max, 6) +
              " right offset 0,0.6 font ',9' tc rgb 'blue'\n";
    body += "plot " + gq(name) + " u 1:(0):8 w filledcurves fs transparent solid 0.25 noborder lc rgb '#e69f00' t 'tolerance / σ_{max}', "
            "'' u 1:7 w lp pt 7 ps 0.8 lc rgb '#d55e00' t 'D / σ_{max}: ξ_μ, ξ_{half}', "
            "'' u 1:10 w l dt 4 lw 1.5 lc rgb 'gray30' t 'tolerance_μ / σ_μ', "
            "'' u 1:9 w lp pt 6 ps 0.8 dt 4 lc rgb '#009e73' t 'D_μ / σ_μ: ξ_{cross}'\n";
    const std::string te = fmt(setting(*xp, "tolerance_errors")), tf = fmt(setting(*xp, "tolerance_fraction"));
    std::string notes;
    if (a.box_limited)
      notes += " xi_mu is box-limited (at least " + fmt(setting(*xp, "box_limited_fraction")) + " of the scan limit): fits leave it out.";
    if (a.xi_estimators_disagree)
      notes += " The estimators disagree by more than " + fmt(setting(*xp, "estimator_agreement")) + " d.";
    f.caption = zz_text_ + " along the fixed direction theta_mu = " + fmt(th) + " degrees (red; the mean of the left and "
                "right peaks of the angular profile averaged over the anisotropic zone), along the axis theta = 0 (black) and along "
                "the peak direction theta_max(r) of each layer (dotted; squares: the anisotropic zone), in radial layers of " +
                fmt(setting(*xp, "shell_width")) + " d and angle bins of " + fmt(setting(*xp, "angle_bin")) + " degrees from r_min = R_c + " +
                fmt(setting(*xp, "r_min_offset")) + " d = " + fmt(a.r_min) + " d to the scan limit " +
                fmt(a.scan_limit) + " d. A layer is anisotropic when theta_max exceeds one bin and D = sigma(r, theta_max) - "
                "sigma(r, 0) exceeds the tolerance max(" + te + " combined standard errors, " + tf + " sigma(r, theta_max)); the zone is the run "
                "of anisotropic layers around the one with the largest D/tolerance. xi_mu = " + fmt(xi) + " d (solid), where D falls within "
                "the tolerance at the zone's outer end; xi_half = " + fmt(xh) + " d (dashed), where D/sigma(r, theta_max) falls to half its "
                "largest value in the zone; xi_cross = " + fmt(xc) + " d (dash-dotted), where sigma(r, theta_mu) falls within the same "
                "tolerance of sigma(r, 0)." + notes +
                (logy ? " Top: log scale." : " Top: shown as r^2 sigma on a linear scale (sigma changes sign within the scan).") +
                " Bottom, on a linear scale: D / sigma_max, sigma_max = sigma(r, theta_max) (vermilion), with the tolerance as the same "
                "fraction (shaded) -- xi_mu is where the points enter the band at the zone's outer end, xi_half where they cross half "
                "their zone maximum (dashed) -- and D_mu / sigma_mu, D_mu = sigma(r, theta_mu) - sigma(r, 0), sigma_mu = sigma(r, theta_mu) "
                "(green), with its own tolerance over sigma_mu (grey dash-dotted line), which it meets at xi_cross; layers where the stress divided "
                "by is not positive are left out. " + plain(*xp) + xi_point_text(*xp) + ".";
    render(f, 1100, 720, Print::double_column, body);
    use(f, {name});
  }
}

}  // namespace greenpack::report_detail

namespace greenpack::report_detail {

// Fig. 19: the detector's systematics at Fig. 11's point: xi_mu, xi_half and xi_cross read from
// the same angular scan with the tolerance fraction, or r_min, changed (analysis/xi_sensitivity.csv).
void Report::fig19_sensitivity() {
  Figure f{19, "fig19_sensitivity", "xi's sensitivity to the tolerance and to r_min (not in the paper)", "", ""};
  const Point* xp = xi_point();
  if (!xp) return missing(f, "no point in the sweep");
  const fs::path file = xp->dir / "analysis" / "xi_sensitivity.csv";
  if (!fs::exists(file)) return missing(f, "the point " + plain(*xp) + " was analysed by an older greenpack (no analysis/xi_sensitivity.csv): rerun greenpack analyze on it");
  const CsvTable t = read_csv(file.string());
  const AnalysisRecord& a = xp->analysis();
  const double tol = setting(*xp, "tolerance_fraction"), off = setting(*xp, "r_min_offset"), rc = a.r_min - off;
  struct Row {
    double x, xi_mu, xi_half, xi_cross, theta_mu;
  };
  // each series in order of its setting; the row at both chosen settings is in the file once per series
  std::map<double, Row> tol_rows, rmin_rows;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    Row r{0, t["xi_mu"][i], t["xi_half"][i], t["xi_cross"][i], t["theta_mu"][i]};
    if (t["r_min_offset"][i] == off) r.x = t["tolerance_fraction"][i], tol_rows[r.x] = r;
    if (t["tolerance_fraction"][i] == tol) r.x = rc + t["r_min_offset"][i], rmin_rows[r.x] = r;
  }
  std::vector<Row> by_tol, by_rmin;
  for (const auto& [x, r] : tol_rows) by_tol.push_back(r);
  for (const auto& [x, r] : rmin_rows) by_rmin.push_back(r);
  if (by_tol.size() < 2 || by_rmin.size() < 2) return missing(f, "xi_sensitivity.csv of " + plain(*xp) + " holds too few rows");
  auto write = [&](const std::string& name, const std::string& what, const std::vector<Row>& rows) {
    return dat(name, what + " xi_mu xi_half xi_cross theta_mu; " + plain(*xp), [&](std::ostream& o) {
      for (const Row& r : rows) o << r.x << " " << r.xi_mu << " " << r.xi_half << " " << r.xi_cross << " " << r.theta_mu << "\n";
    });
  };
  const std::string ltol = write(f.name + "_tolerance.dat", "tolerance_fraction (r_min as chosen)", by_tol);
  const std::string lrmin = write(f.name + "_r_min.dat", "r_min = R_c + r_min_offset (tolerance as chosen)", by_rmin);
  const int width = 1100, height = 520;
  double below = 0;
  const std::vector<LegendEntry> legend = {{"lw 2" + series_colour(0), true, "ξ_μ"},
                                           {"lw 2" + series_colour(1), true, "ξ_{half}"},
                                           {"lw 2" + series_colour(2), true, "ξ_{cross}"},
                                           {"dt 3 lc rgb 'gray40'", true, "the setting analysed"}};
  const std::string key = legend_across_top(legend, width, height, font_px(width, Print::double_column), &below);
  auto panel = [&](const std::string& name, double chosen) {
    std::string s = "set arrow from " + fmt(chosen, 9) + ", graph 0 to " + fmt(chosen, 9) + ", graph 1 nohead dt 3 lc rgb 'gray40'\nplot ";
    for (int c = 0; c < 3; ++c)
      s += std::string(c ? ", " : "") + gq(name) + " u 1:" + std::to_string(2 + c) + " w lp pt 7 ps 1 lw 2" + series_colour(std::size_t(c)) + " notitle";
    return s + "\nunset label\nunset arrow\n";
  };
  const std::string body = "set multiplot layout 1,2 margins 0.08,0.98,0.15," + fmt(1 - below / height, 4) + " spacing 0.1\nunset key\n" + key +
                           "set yrange [0:*]\nset ylabel 'ξ (d)'\nset xlabel 'tolerance fraction (dimensionless)'\n" +
                           panel(ltol, tol) + "set xlabel 'r_{min} (d)'\n" + panel(lrmin, a.r_min) + "unset multiplot\n";
  // the spread over each panel, for the caption
  auto range = [](const std::vector<Row>& rows, double Row::*m) {
    double lo = 1e300, hi = -1e300;
    for (const Row& r : rows) lo = std::min(lo, r.*m), hi = std::max(hi, r.*m);
    return fmt(lo) + (hi > lo ? "-" + fmt(hi) : "");
  };
  auto ranges = [&](const std::vector<Row>& rows) {
    return "xi_mu " + range(rows, &Row::xi_mu) + " d, xi_half " + range(rows, &Row::xi_half) + " d, xi_cross " + range(rows, &Row::xi_cross) +
           " d, theta_mu " + range(rows, &Row::theta_mu) + " degrees";
  };
  f.caption = "The three crossover lengths read from the same angular scan of " + plain(*xp) + xi_point_text(*xp) +
              " with one setting of the detector changed (analysis/xi_sensitivity.csv; 0: isotropic). Left: the relative tolerance "
              "analysis.tolerance_fraction from " + fmt(by_tol.front().x) + " to " + fmt(by_tol.back().x) + " (analysed with " + fmt(tol) +
              "): " + ranges(by_tol) + ". Right: r_min = R_c + analysis.r_min_offset, R_c = " + fmt(rc) + " d, from " + fmt(by_rmin.front().x) +
              " to " + fmt(by_rmin.back().x) + " d (analysed with " + fmt(a.r_min) + " d): " + ranges(by_rmin) +
              ". A length that moves little across a panel is set by the field, not by the detector's setting.";
  render(f, width, height, Print::double_column, body);
  use(f, {ltol, lrmin});
}

}  // namespace greenpack::report_detail
