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
  // the key outside the frame, on the right, so that no curve is hidden
  std::string body = "set xlabel '{/Symbol r} (d)'\nset ylabel '" + (per_force ? "(" + zz_label_ + ") / F_{app} (1/d^2)" : zz_label_ + " (k/d)") +
                     "'\nset key outside right top box opaque spacing 1.2\nset xzeroaxis lt 0\nset autoscale xfix\nplot ";
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const CsvTable t = read_csv((pts[k]->dir / "analysis" / "bottom_references.csv").string());
    const std::string name = f.name + "_" + std::to_string(k) + ".dat";
    dat(name, "rho sigma_zz boussinesq(F_app) at the bottom layer; " + plain(*pts[k]), [&](std::ostream& o) {
      for (std::size_t i = 0; i < t.rows(); ++i) o << t["rho"][i] << " " << t["sigma_zz"][i] << " " << t["boussinesq"][i] << "\n";
    });
    files.push_back(name);
    const std::string title = key_of == "mu" ? "{/Symbol m} = " + fmt(pts[k]->mu) : "F_{app} = " + fmt(pts[k]->force);
    const std::string y = per_force ? "($2 / " + fmt(pts[k]->force, 9) + ")" : "2", yb = per_force ? "($3 / " + fmt(pts[k]->force, 9) + ")" : "3";
    const bool twin = pts[k]->row.twin_peak();
    body += std::string(k ? ", \\\n     " : "") + gq(name) + " u 1:" + y + " w l lw 2" + series_colour(k) + " t " +
            gq(title + (per_force ? (twin ? ", twin peak" : ", single peak") : ""));
    if (with_boussinesq) body += ", " + gq(name) + " u 1:" + yb + " w l lw 1.5 dt 2" + series_colour(k) + " notitle";
  }
  if (with_boussinesq)
    body += ", \\\n     keyentry w l lw 2 lc rgb 'gray40' t 'solid: simulation', keyentry w l lw 1.5 dt 2 lc rgb 'gray40' t 'dashed: Boussinesq'";
  f.caption = caption + profile_bin_text(*pts[0]);
  render(f, 760, 520, body);
  use(f, files);
}

void Report::fig04_profiles_mu() {
  const double F = fmax();
  const auto series = at_force(F);
  profiles({4, "fig04_profiles_mu", "bottom-layer profiles against friction", "", ""}, series, "mu", false,
           "Circularly averaged " + zz_text_ + " at the bottom layer, F_app = " + fmt(F) + ", every friction of the sweep.");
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
           "curve), for every F_app; each key names the profile's class. " +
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
           "with F = F_app, no free parameter (dashed)." +
               (ratios.empty() ? std::string("")
                               : " On the axis the measured value is " + ratios +
                                     " times the Boussinesq value (run.json analysis.boussinesq.amplitude_ratio): where it is below 1 "
                                     "the dashed curve lies above the data by its inverse."));
}

void Report::fig08_fwhm() {
  Figure f{8, "fig08_fwhm", "full width at half height over the Boussinesq width", "", ""};
  std::map<double, std::vector<const Point*>> by_mu;
  for (const auto& p : points_)
    if (std::isfinite(p.row.fwhm_ratio)) by_mu[p.mu].push_back(&p);
  if (by_mu.empty()) {
    missing(f, "no single-peak point in the sweep");
  } else {
    const std::string name = dat(f.name + ".dat", "mu F_app Delta/Delta_B shifted (index of mu) Delta/Delta_B", [&](std::ostream& o) {
      int shift = 0;
      for (const auto& [mu, pts] : by_mu) {
        for (const Point* p : pts) o << mu << " " << p->force << " " << p->row.fwhm_ratio + shift << " "
                                     << p->row.fwhm_ratio << "\n";
        o << "\n\n";
        ++shift;
      }
    });
    // ranges with margins about the data, so that no point sits on the frame
    double flo = 1e300, fhi = 0, ylo = 1e300, yhi = -1e300;
    int shift = 0;
    for (const auto& [mu, pts] : by_mu) {
      for (const Point* p : pts) {
        flo = std::min(flo, p->force), fhi = std::max(fhi, p->force);
        const double y = p->row.fwhm_ratio + shift;
        ylo = std::min({ylo, y, 1.0 + shift}), yhi = std::max({yhi, y, 1.0 + shift});
      }
      ++shift;
    }
    const double fpad = fhi > flo ? std::pow(fhi / flo, 0.08) : 1.5;
    std::string body = "set logscale x\nset xlabel 'F_{app} (k d)'\n"
                       "set ylabel '{/Symbol D}/{/Symbol D}_B + shift (dimensionless; shifted by one per {/Symbol m})'\n"
                       "set key outside right top box\nset xrange [" + fmt(flo / fpad, 6) + ":" + fmt(fhi * fpad, 6) + "]\nset xtics (" +
                       log_tics(flo / fpad, fhi * fpad) + ")\nset yrange [" +
                       fmt(ylo - 0.4, 6) + ":" + fmt(yhi + 0.4, 6) + "]\nplot ";
    int k = 0;
    for (const auto& [mu, pts] : by_mu) {
      body += std::string(k ? ", \\\n     " : "") + gq(name) + " index " + std::to_string(k) + " u 2:3 w lp pt 7 ps 1.2" + series_colour(k) +
              " t " + gq("{/Symbol m} = " + fmt(mu)) + ", " + std::to_string(k + 1) + " w l dt 3" + series_colour(k) + " notitle";
      ++k;
    }
    f.caption = "Delta/Delta_B of the single-peak bottom profiles, Delta_B = 2z sqrt(2^{2/5} - 1) = 1.1305 z (the paper prints "
                "1.113 z); each friction shifted by one unit, dotted lines at ratio 1.";
    render(f, 760, 520, body);
    use(f, {name});
  }
}

}  // namespace greenpack::report_detail
