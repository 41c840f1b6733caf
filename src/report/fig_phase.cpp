// Paper Figs. 13 and 14: the phase diagrams of xi_mu / L, theta_mu and ell_mu over friction and F_app, with the anisotropic/isotropic boundary.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "io/csv.hpp"
#include "report/report_figures.hpp"

namespace greenpack::report_detail {

void Report::find_phase_boundary() {
  // The anisotropic/isotropic boundary, per F_app: it lies between the largest friction still
  // anisotropic (xi_mu > 0) and the next, isotropic one (xi_mu = 0). The figure draws that bracket,
  // not only a point inside it: a sweep's frictions can leave it decades wide.
  double mu_floor = 1e300;
  for (const auto& p : points_)
    if (p.mu > 0) mu_floor = std::min(mu_floor, p.mu);
  mu_floor_ = mu_floor < 1e300 ? mu_floor / 4 : 1e-3;  // where mu = 0 is drawn (its own column, Figs. 13-14)
  boundary_.clear();
  std::vector<std::string> texts;
  for (double F2 : forces_) {
    std::vector<const Point*> s2;  // the series' analysed points, by friction
    for (const Point* p : at_force(F2))
      if (std::isfinite(p->row.xi_mu)) s2.push_back(p);
    if (s2.empty()) continue;
    const std::string at = " at F_app = " + fmt(F2);
    auto aniso = [](const Point* p) { return p->row.xi_mu > 0; };
    // the first step from xi_mu > 0 to xi_mu = 0, in order of friction
    const auto step = std::adjacent_find(s2.begin(), s2.end(), [&](const Point* a, const Point* b) { return aniso(a) && !aniso(b); });
    const bool all_aniso = std::all_of(s2.begin(), s2.end(), aniso), all_iso = std::none_of(s2.begin(), s2.end(), aniso);
    if (all_aniso) {
      texts.push_back("above mu = " + fmt(s2.back()->mu) + at + " (every friction anisotropic)");
    } else if (all_iso) {
      texts.push_back(s2.front()->mu > 0 ? "below mu = " + fmt(s2.front()->mu) + at + " (every friction isotropic)"
                                         : "nowhere" + at + " (every friction isotropic, mu = 0 included)");
    } else if (step == s2.end()) {  // isotropic below, anisotropic above: no step from > 0 to 0
      texts.push_back("not bracketed" + at + " (xi_mu = 0 at low friction, > 0 above it)");
    } else {
      const PhaseBracket b{F2, (*step)->mu, (*std::next(step))->mu};
      boundary_.push_back(b);
      const bool wide = b.mu_aniso == 0 || b.mu_iso / b.mu_aniso > 10;
      texts.push_back("between mu = " + fmt(b.mu_aniso) + " and " + fmt(b.mu_iso) + at +
                      (wide ? " (more than a decade apart: add frictions between them to place it)" : ""));
    }
  }
  boundary_file_ = dat("phase_boundary.dat",
                       "mu_drawn F_app mu_aniso mu_iso: the anisotropic/isotropic boundary lies between mu_aniso (the last friction with xi_mu > 0; mu = 0 "
                       "written as " + fmt(mu_floor_, 6) + ") and mu_iso (the first with xi_mu = 0), drawn at their geometric mean",
                       [&](std::ostream& o) {
                         for (const auto& b : boundary_)
                           o << fmt(b.drawn_at(mu_floor_), 9) << " " << b.force << " " << fmt(b.mu_aniso > 0 ? b.mu_aniso : mu_floor_, 9) << " "
                             << b.mu_iso << "\n";
                       });
  boundary_text_.clear();
  for (const auto& t : texts) boundary_text_ += (boundary_text_.empty() ? "" : "; ") + t;
  // the boundary's line through the brackets' midpoints (those with a friction > 0 on both sides)
  std::vector<double> bf, bm;
  for (const auto& b : boundary_)
    if (b.mu_aniso > 0) bf.push_back(b.force), bm.push_back(b.drawn_at(mu_floor_));
  boundary_fit_ = fit_power_law(bf, bm);
  double lx = 0;
  for (std::size_t k = 0; k < bf.size(); ++k) lx += std::log(bm[k] / bf[k]);
  boundary_x_ = bf.empty() ? std::nan("") : std::exp(lx / double(bf.size()));
}

void Report::fig13_14_phase(Figure f, const std::string& column, const std::string& title_text, const std::string& plain_name, bool shows_xi) {
  if (points_.size() < 2) return missing(f, "needs at least two points");
  // mu = 0 is drawn as its own column left of an axis break, at mu_floor_ (a quarter of the smallest mu > 0), labelled 0
  double mlo = 1e300, mhi = 0;
  std::vector<double> xs, ys;
  for (const auto& p : points_) {
    if (p.mu > 0) mlo = std::min(mlo, p.mu), mhi = std::max(mhi, p.mu);
    xs.push_back(p.mu > 0 ? p.mu : mu_floor_);
    ys.push_back(p.force);
  }
  const bool has_zero = std::any_of(points_.begin(), points_.end(), [](const Point& p) { return p.mu == 0; });
  if (mhi == 0) mlo = mhi = mu_floor_;
  const double xlo = (has_zero ? mu_floor_ : mlo) / 1.35, xhi = mhi * 1.35;
  const double ylo0 = *std::min_element(ys.begin(), ys.end()), yhi0 = *std::max_element(ys.begin(), ys.end());
  const double ypad = yhi0 > ylo0 ? std::max(1.15, std::pow(yhi0 / ylo0, 0.15)) : 1.5;
  const double ylo = ylo0 / ypad, yhi = yhi0 * ypad;
  // markers as large as the closest neighbours allow (about 6 px per unit of point size before the
  // terminal's point scale, plot area about 480 x 330 px)
  const int width = 820, height = 700;
  const double unit_px = 6 * 0.6 * png_scale(width, Print::single_column);
  auto min_gap = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    double g = 1e300;
    for (std::size_t k = 1; k < v.size(); ++k) g = std::min(g, std::log(v[k] / v[k - 1]));
    return g;
  };
  const double px = std::min(480 * min_gap(xs) / std::log(xhi / xlo), 330 * min_gap(ys) / std::log(yhi / ylo));
  const double ps = std::clamp(0.8 * px / unit_px, 0.5, 3.0);
  const std::string name = dat(f.name + ".dat", "mu (mu = 0 drawn at " + fmt(mu_floor_, 6) + ", left of the axis break) F_app " + column +
                                                    " twin_peak box_limited",
                               [&](std::ostream& o) {
                                 for (const auto& p : points_) {
                                   const double v = row_num(p, column);
                                   o << (p.mu > 0 ? p.mu : mu_floor_) << " " << p.force << " " << (std::isfinite(v) ? fmt(v, 9) : "NaN")
                                     << " " << (p.row.twin_peak() ? 1 : 0) << " " << (row_flag(p, "box_limited") ? 1 : 0) << "\n";
                                 }
                               });
  // x tics: 0 at the mu = 0 column, the decades and their minor tics over mu > 0 only (nothing in the break)
  std::string tics = has_zero ? "'0' " + fmt(mu_floor_, 9) : "";
  for (int e = int(std::floor(std::log10(mlo))) - 1; e <= int(std::ceil(std::log10(mhi))); ++e)
    for (int m = 1; m <= 9; ++m) {
      const double v = m * std::pow(10.0, e);
      if (v < mlo / 1.3 || v > xhi) continue;
      if (!tics.empty()) tics += ", ";
      // a labelled decade, or a minor tic (append: gcc 12's -Wrestrict misfires on "..." + std::string&&); a decade
      // within a factor 8 of the mu = 0 column is left unlabelled, or its label would run into that column's "0"
      if (m == 1 && !(has_zero && v < 8 * mu_floor_)) tics.append("'").append(fmt(v)).append("' ").append(fmt(v, 9));
      else tics.append("'' ").append(fmt(v, 9)).append(" 1");
    }
  std::string ytics;  // F_app tics at the forces of the sweep
  for (double F2 : forces_) ytics += (ytics.empty() ? "'" : ", '") + fmt(F2) + "' " + fmt(F2, 9);
  std::string body = "set logscale xy\nset xlabel 'μ (dimensionless)'\nset ylabel 'F_{app} (k d)'\nset ytics (" + ytics + ")\n" +
                     std::string(viridis_palette) +
                     "set cbrange [0:*]\nset cblabel " + gq(title_text) + "\nset xrange [" + fmt(xlo, 9) + ":" + fmt(xhi, 9) + "]\nset yrange [" +
                     fmt(ylo, 9) + ":" + fmt(yhi, 9) + "]\nunset mxtics\nset xtics (" + tics + ")\n" +
                     key_above;
  if (has_zero) {  // the break: a dotted line between the mu = 0 column and the rest, and // on both axes
    const double b = std::sqrt(mu_floor_ * mlo);
    body += "set arrow from " + fmt(b, 9) + ", graph 0 to " + fmt(b, 9) + ", graph 1 nohead dt 3 lc rgb 'gray50'\n";
    for (const char* at : {"0", "1"})
      for (double s : {1 / 1.07, 1.07})
        body += "set arrow from " + fmt(b * s / 1.06, 9) + ", graph " + at + " - 0.02 to " + fmt(b * s * 1.06, 9) + ", graph " + at +
                " + 0.02 nohead lw 1.5 lc rgb 'black' front\n";
  }
  const std::string pss = fmt(ps, 3);
  // the boundary first, so that the points lie on top of its bars: the brackets, and a dashed line
  // through their midpoints where there are two or more
  std::string plot;
  if (!boundary_.empty()) {
    plot = gq(boundary_file_) + " u 1:2:3:4 w xerrorbars pt 7 ps 1 lw 2 lc rgb '#d55e00' t 'boundary', ";
    if (boundary_.size() > 1) plot += "'' u 1:2 w l lw 2 dt 2 lc rgb '#d55e00' notitle, ";
  }
  plot += gq(name) + " u 1:2:3 w p pt 5 ps " + pss + " lc palette notitle, '' u 1:($4 > 0 ? $2 : 1/0) w p pt 6 ps " + fmt(ps * 1.45, 3) +
          " lw 1.5 lc rgb 'black' t 'twin peak'";
  bool boxed = false;
  for (const auto& p : points_) boxed = boxed || row_flag(p, "box_limited");
  // a white cross outlined in black: visible on the darkest and the lightest fill
  if (shows_xi && boxed)
    plot += ", '' u 1:($5 > 0 ? $2 : 1/0) w p pt 2 ps " + fmt(ps * 0.8, 3) + " lw 4 lc rgb 'black' notitle, '' u 1:($5 > 0 ? $2 : 1/0) w p pt 2 ps " +
            fmt(ps * 0.8, 3) + " lw 1.5 lc rgb 'white' notitle, keyentry w p pt 2 ps " + fmt(ps * 0.8, 3) +
            " lw 1.5 lc rgb 'black' t 'box-limited ξ_μ'";
  // the boundary's fitted line mu_c = C F^s, drawn as F = (mu / C)^(1/s)
  const double slope = -boundary_fit_.exponent;
  const bool line = boundary_fit_.valid && std::fabs(slope) > 1e-3;
  if (line)
    plot += ", (x / " + fmt(boundary_fit_.prefactor, 9) + ")**(1.0 / " + fmt(slope, 9) + ") w l lw 1.5 dt 4 lc rgb 'gray20' t " +
            gq("μ_c ∝ F_{app}^{s}, s = " + fmt(slope) + " ± " + fmt(boundary_fit_.exponent_error, 2));
  body += "plot " + plot;
  f.caption = "Phase diagram of " + plain_name + " over friction and F_app" +
              (has_zero ? " (mu = 0 in its own column, left of the axis break)" : std::string("")) +
              "; open circles mark the twin-peak bottom profiles" +
              (shows_xi && boxed ? "; crosses the box-limited xi_mu (at least " + box_limit_text(points_) + ": a lower bound)" : "") +
              "; the anisotropic/isotropic boundary (xi_mu > 0 / xi_mu = 0) lies, per F_app, " +
              (boundary_text_.empty() ? std::string("nowhere: no point has a xi_mu") : boundary_text_) +
              (boundary_.empty() ? std::string(".")
                                 : std::string("; each bar spans that bracket, its marker at the geometric mean") +
                                       (boundary_.size() > 1 ? ", joined by the dashed line." : ".")) +
              (line ? " The midpoints follow mu_c = C F_app^s with s = " + fmt(slope) + " +- " + fmt(boundary_fit_.exponent_error, 2) +
                          " and C = " + fmt(boundary_fit_.prefactor) + " (dash-dotted grey line, least squares in log-log over " +
                          std::to_string(boundary_fit_.points) + " brackets); s = 1 is a boundary at fixed x = mu / F_app, here x_c = " +
                          fmt(boundary_x_) + " (the geometric mean of mu_c / F_app)."
                    : std::isfinite(boundary_x_) ? " Too few brackets with a friction > 0 on both sides for the boundary's line "
                                                   "(three are needed); their mu_c / F_app has the geometric mean x_c = " + fmt(boundary_x_) + "."
                                                 : std::string(""));
  render(f, width, height, Print::single_column, body);
  use(f, {name, boundary_file_});
}

}  // namespace greenpack::report_detail
