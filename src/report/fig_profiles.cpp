// Paper Figs. 4, 5, 7 and 8: the bottom-layer profiles against friction and F_app, with the Boussinesq field, and their widths.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "io/csv.hpp"
#include "report/report_figures.hpp"

namespace greenpack::report_detail {

void Report::profiles(Figure f, const std::vector<const Point*>& pts, const std::string& key_of, bool with_boussinesq,
                      const std::string& caption, bool per_force) {
  if (pts.size() < 2) return missing(f, "needs at least two points (" + key_of + ")");
  std::vector<std::string> files;
  bool with_periodic = false;  // some point has the periodic dilatation reference
  std::vector<CsvTable> tables;
  std::vector<bool> periodic;  // the point has the parameter-free periodic dilatation reference (NaN otherwise)
  double top = 0;              // the largest |value| drawn, for the axis' power of ten
  double rho_max = 0;
  for (const Point* p : pts) {
    tables.push_back(read_csv((p->dir / "analysis" / "bottom_references.csv").string()));
    const CsvTable& t = tables.back();
    bool has = std::find(t.names.begin(), t.names.end(), "dilatation_reference") != t.names.end();
    if (has) {
      bool any = false;
      for (double v : t["dilatation_reference"]) any = any || std::isfinite(v);
      has = any;
    }
    periodic.push_back(has);
    with_periodic = with_periodic || (with_boussinesq && has);
    const double over = per_force ? p->force : 1.0;
    for (double r : t["rho"]) rho_max = std::max(rho_max, r);
    for (const char* c : {"sigma_zz", "boussinesq"})
      if (c == std::string("sigma_zz") || with_boussinesq)
        for (double v : t[c])
          if (std::isfinite(v)) top = std::max(top, std::fabs(v / over));
  }
  const DecadeScale ys = decade_scale(top);
  const int width = 760, height = 640;
  const double em = font_px(width, Print::single_column);
  // the line styles' legend across the top (the curves carry their own labels)
  double legend_px = 0;
  std::string legend;
  if (with_boussinesq) {
    std::vector<LegendEntry> styles = {{"lw 2 lc rgb 'gray40'", true, "simulation"}, {"lw 1.5 dt 2 lc rgb 'gray40'", true, "Boussinesq"}};
    if (with_periodic) styles.push_back({"lw 1.5 dt 4 lc rgb 'gray40'", true, "dilatation ref."});
    legend = legend_across_top(styles, width, height, em, &legend_px);
  }
  std::string body = "set xlabel 'ρ (d)'\nset ylabel '" +
                     (per_force ? "(" + zz_label_ + ") / F_{app} (" + ys.text + "1/d^2)" : zz_label_ + " (" + ys.text + "k/d)") +
                     "'\nunset key\nset xzeroaxis lt 0\nset autoscale xfix\n" + (rho_max > 12 ? "set xtics 5\n" : "") + legend;
  // a friction series in the sequential log-mu colours, an F_app series in the distinct ones
  std::vector<double> frictions;
  for (const Point* p : pts) frictions.push_back(p->mu);
  auto rgb = [&](std::size_t k) { return key_of == "mu" ? friction_rgb(pts[k]->mu, frictions) : std::string(series_colours[k % n_series_colours]); };
  std::string items, classes;
  std::vector<CurveLabel> labels;
  double lo = 0, hi = 0;  // the drawn values' range (the axis at zero inside it)
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const CsvTable& t = tables[k];
    const std::string name = f.name + "_" + std::to_string(k) + ".dat";
    dat(name, "rho sigma_zz boussinesq(F_app) dilatation_reference (periodic, parameter-free; NaN: none) at the bottom layer; " +
                  plain(*pts[k]), [&](std::ostream& o) {
      for (std::size_t i = 0; i < t.rows(); ++i)
        o << t["rho"][i] << " " << t["sigma_zz"][i] << " " << t["boussinesq"][i] << " "
          << (periodic[k] ? nan_or(t["dilatation_reference"][i]) : std::string("NaN")) << "\n";
    });
    files.push_back(name);
    const double by = (per_force ? pts[k]->force : 1.0) * ys.factor;
    const std::string over = fmt(by, 9), colour = " lc rgb '" + rgb(k) + "'";
    auto col = [&](int c) { return "($" + std::to_string(c) + " / " + over + ")"; };
    items += std::string(k ? ", \\\n     " : "") + gq(name) + " u 1:" + col(2) + " w l lw 2" + colour + " notitle";
    if (with_boussinesq) {
      items += ", " + gq(name) + " u 1:" + col(3) + " w l lw 1.5 dt 2" + colour + " notitle";
      if (periodic[k]) items += ", " + gq(name) + " u 1:" + col(4) + " w l lw 1.5 dt 4" + colour + " notitle";
    }
    // the label on the simulation's curve: the series' value (per F_app, the profile's class goes to the
    // caption: in the label it would take a third of the frame's width)
    CurveLabel c{key_of == "mu" ? "μ = " + fmt(pts[k]->mu) : "F_{app} = " + fmt(pts[k]->force), rgb(k), t["rho"], {}};
    classes += (classes.empty() ? "" : "; ") + std::string("F_app = ") + fmt(pts[k]->force) + ": " + (pts[k]->row.twin_peak() ? "twin" : "single") + " peak";
    for (double v : t["sigma_zz"]) c.y.push_back(v / by);
    labels.push_back(std::move(c));
    for (const char* column : {"sigma_zz", "boussinesq", "dilatation_reference"})
      if (column == std::string("sigma_zz") || (with_boussinesq && (column == std::string("boussinesq") || periodic[k])))
        for (double v : t[column])
          if (std::isfinite(v)) lo = std::min(lo, v / by), hi = std::max(hi, v / by);
  }
  const double pad = 0.05 * (hi > lo ? hi - lo : 1);
  body += curve_labels(labels, {width, height, em, lo - pad, hi + pad, legend_px}) + "plot " + items + "\n";
  f.caption = caption +
              (with_periodic ? " Dash-dotted: the parameter-free periodic dilatation reference (a centre of dilatation in the periodic "
                               "isotropic-elastic box, its strength from the measured F_hemi(R) R and G of the lattice, zero mean like "
                               "the data it is compared with; no fitted amplitude)."
                             : std::string("")) +
              (per_force ? " The profiles' classes: " + classes + "." : std::string("")) + profile_bin_text(*pts[0]);
  render(f, width, height, Print::single_column, body);
  use(f, files);
}

void Report::fig04_profiles_mu() {
  const double F = fmax();
  const auto series = at_force(F);
  profiles({4, "fig04_profiles_mu", "bottom-layer profiles against friction", "", ""}, series, "mu", false,
           "Circularly averaged " + zz_text_ + " at the bottom layer, F_app = " + fmt(F) + ", every friction of the sweep, each curve labelled with its friction "
           "at its right end.");
}

void Report::fig05_profiles_force() {
  // a friction at which the force changes the response (single peak at some F_app, twin at
  // others), the one nearest the paper's 0.01 among them; failing that, the friction nearest 0.01
  double m = -1;
  for (const auto& p : points_) {
    const auto series = at_friction(p.mu);
    const bool twin = std::any_of(series.begin(), series.end(), [](const Point* q) { return q->row.twin_peak(); });
    const bool single = std::any_of(series.begin(), series.end(), [](const Point* q) { return q->row.response && !q->row.twin_peak(); });
    auto dist = [](double mu) { return mu > 0 ? std::fabs(std::log(mu / 0.01)) : 1e100; };
    if (twin && single && (m < 0 || dist(p.mu) < dist(m))) m = p.mu;
  }
  const bool changes = m >= 0;
  if (!changes) m = nearest_mu(0.01);
  profiles({5, "fig05_profiles_force", "bottom-layer profiles against F_app", "", ""}, at_friction(m), "F", false,
           "Bottom-layer profiles at mu = " + fmt(m) + ", each over its F_app (sigma / F_app: a response linear in the force gives one "
           "curve), for every F_app, each curve labelled with its F_app. " +
               (changes ? "mu = " + fmt(m) + " is the friction of the sweep nearest the paper's 0.01 at which the force changes the "
                          "response between a single and a twin peak."
                        : "No friction of the sweep changes between a single and a twin peak with the force; mu = " + fmt(m) +
                              " is the friction nearest the paper's 0.01."),
           true);
}

void Report::fig07_boussinesq() {
  const double m = nearest_mu(10);
  const std::vector<const Point*> pts = at_friction(m);
  // how far the parameter-free curve lies from the data: the recorded axis ratio measured / Boussinesq
  std::string ratios;
  for (const Point* p : pts) {
    const json& b = p->analysis().detail.contains("boussinesq") ? p->analysis().detail["boussinesq"] : json();
    if (b.is_object() && b.contains("amplitude_ratio") && b["amplitude_ratio"].is_number())
      ratios += std::string(ratios.empty() ? "" : ", ") + fmt(b["amplitude_ratio"].get<double>(), 2) + " at F_app = " + fmt(p->force);
  }
  profiles({7, "fig07_boussinesq", "bottom-layer profiles and the Boussinesq field", "", ""}, pts, "F", true,
           "Bottom-layer profiles at mu = " + fmt(m) + " for every F_app (solid) and the Boussinesq field 3 F z^3/(2 pi r^5) "
           "with F = F_app, no free parameter (dashed), each labelled with its F_app at the right end of its solid curve." +
               (ratios.empty() ? std::string("")
                               : " On the axis the measured value is " + ratios +
                                     " times the Boussinesq value (run.json analysis.boussinesq.amplitude_ratio): where it is below 1 "
                                     "the dashed curve lies above the data by its inverse."));
}

// Delta over the width of the reference that fits the point's bottom profile better: Boussinesq's
// Delta_B = 1.1305 z, or the centre of dilatation's 1.00137 z (run.json analysis.better_reference)
struct WidthRatio {
  double ratio = std::nan("");
  bool dilatation = false;
};
static WidthRatio width_over_fitting_reference(const Point& p) {
  WidthRatio w;
  if (!std::isfinite(p.row.fwhm_ratio)) return w;
  const json& d = p.analysis().detail;
  w.dilatation = d.value("better_reference", std::string()) == "dilatation";
  const double db = d.value("delta_b_over_z", 1.1305);
  const double dd = d.contains("dilatation") && d["dilatation"].is_object() ? d["dilatation"].value("fwhm_over_z", 1.00137) : 1.00137;
  w.ratio = w.dilatation ? p.row.fwhm_ratio * db / dd : p.row.fwhm_ratio;
  return w;
}

void Report::fig08_fwhm() {
  Figure f{8, "fig08_fwhm", "full width at half height over the width of the fitting reference", "", ""};
  std::map<double, std::vector<const Point*>> by_force;  // single-peak points with friction, per F_app
  std::vector<const Point*> frictionless;
  for (const auto& p : points_)
    if (std::isfinite(p.row.fwhm_ratio)) (p.mu > 0 ? by_force[p.force] : frictionless).push_back(&p);
  for (auto& [F2, pts] : by_force)  // each line drawn from left to right, so that it ends, and is labelled, at its largest mu
    std::sort(pts.begin(), pts.end(), [](const Point* a, const Point* b) { return a->mu < b->mu; });
  if (by_force.empty()) {
    missing(f, frictionless.empty() ? "no single-peak point in the sweep" : "single-peak points at mu = 0 only (a log friction axis has no 0)");
  } else {
    const std::string name = dat(f.name + ".dat", "per F_app block: mu F_app Delta/Delta_ref fitting_reference (0 Boussinesq, 1 dilatation) Delta/Delta_B",
                                 [&](std::ostream& o) {
                                   for (const auto& [F2, pts] : by_force) {
                                     for (const Point* p : pts) {
                                       const WidthRatio w = width_over_fitting_reference(*p);
                                       o << p->mu << " " << F2 << " " << nan_or(w.ratio) << " " << (w.dilatation ? 1 : 0) << " "
                                         << p->row.fwhm_ratio << "\n";
                                     }
                                     o << "\n\n";
                                   }
                                 });
    // ranges with margins about the data, so that no point sits on the frame
    double mlo = 1e300, mhi = 0, ylo = 1.0, yhi = 1.0;
    int boussinesq = 0, dilatation = 0;
    for (const auto& [F2, pts] : by_force)
      for (const Point* p : pts) {
        const WidthRatio w = width_over_fitting_reference(*p);
        mlo = std::min(mlo, p->mu), mhi = std::max(mhi, p->mu);
        if (std::isfinite(w.ratio)) ylo = std::min(ylo, w.ratio), yhi = std::max(yhi, w.ratio);
        (w.dilatation ? dilatation : boussinesq)++;
      }
    const double mpad = mhi > mlo ? std::pow(mhi / mlo, 0.08) : 1.5, ypad = 0.08 * std::max(yhi - ylo, 0.2);
    const int width = 760, height = 640;
    const double em = font_px(width, Print::single_column);
    // the markers' legend across the top (each line carries its F_app as a label)
    double legend_px = 0;
    const std::string legend = legend_across_top({{"pt 7 ps 1.2 lc rgb 'gray30'", false, "filled: over Δ_B"},
                                                  {"pt 6 ps 1.4 lw 1.5 lc rgb 'gray30'", false, "open: over Δ_D"}},
                                                 width, height, em, &legend_px);
    std::string body = std::string("set logscale x\nset xlabel 'μ (dimensionless)'\n"
                       "set ylabel 'Δ / Δ_{ref} (dimensionless)'\nunset key\n") +
                       "set xrange [" + fmt(mlo / mpad, 6) + ":" + fmt(mhi * mpad, 6) + "]\nset xtics (" +
                       log_tics(mlo / mpad, mhi * mpad) + ")\n" + legend +
                       "set arrow from graph 0, first 1 to graph 1, first 1 nohead dt 3 lc rgb 'gray40'\n";
    std::string items;
    std::vector<CurveLabel> labels;
    int k = 0;
    for (const auto& [F2, pts] : by_force) {
      const std::string idx = " index " + std::to_string(k);
      // one line through the series, whichever reference each point is over; the markers say which
      items += std::string(k ? ", \\\n     " : "") + gq(name) + idx + " u 1:3 w l lw 1.5" + series_colour(k) + " notitle, " +
               gq(name) + idx + " u 1:($4 > 0 ? 1/0 : $3) w p pt 7 ps 1.2" + series_colour(k) + " notitle, " + gq(name) + idx +
               " u 1:($4 > 0 ? $3 : 1/0) w p pt 6 ps 1.4 lw 1.5" + series_colour(k) + " notitle";
      CurveLabel c{"F_{app} = " + fmt(F2), series_colours[k % n_series_colours], {}, {}};
      for (const Point* p : pts) c.x.push_back(p->mu), c.y.push_back(width_over_fitting_reference(*p).ratio);
      labels.push_back(std::move(c));
      ++k;
    }
    body += curve_labels(labels, {width, height, em, ylo - ypad, yhi + ypad, legend_px}) + "plot " + items + "\n";
    f.caption = "The full width at half height Delta of the single-peak bottom profiles over the width of the reference that fits the "
                "profile better (the smaller relative L2 error of a one-amplitude fit, run.json analysis.better_reference): filled, "
                "Boussinesq, Delta_B = 2z sqrt(2^{2/5} - 1) = 1.1305 z (the paper prints 1.113 z); open, the centre of dilatation, "
                "Delta_D = 1.00137 z. One series per F_app against friction, unshifted, each labelled with its F_app at its largest friction; dotted: ratio 1 (the width of the reference). " +
                std::to_string(boussinesq) + " point(s) over Delta_B, " + std::to_string(dilatation) + " over Delta_D. The .dat file "
                "keeps Delta/Delta_B beside each." +
                (frictionless.empty() ? std::string("") : " Not drawn, on no log axis: mu = 0, " + point_list(frictionless) + ".");
    render(f, width, height, Print::single_column, body);
    use(f, {name});
  }
}

}  // namespace greenpack::report_detail
