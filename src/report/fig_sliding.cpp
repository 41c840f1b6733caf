// Report Figs. 15 and 16 (not in the paper): xi against the sliding radius R_s, and the slid fraction of the contacts against r.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "io/csv.hpp"
#include "report/report_figures.hpp"

namespace greenpack::report_detail {

// Long because it is one figure: its data files, gnuplot script and caption together (the parts share their locals).
void Report::fig15_xi_vs_sliding_radius() {
  Figure f{15, "fig15_xi_vs_sliding_radius", "xi_mu, xi_half and xi_cross against the sliding radius R_s (not in the paper)", "", ""};
  // mu = 0 is drawn apart: every contact is free to slide there, so its R_s measures the
  // extent of the response, not a friction's reach (its xi are lines across the panels)
  std::vector<const Point*> drawn, none_slid, frictionless, unrecorded;
  for (const auto& p : points_) (p.slid_not_recorded() ? unrecorded : p.mu == 0 ? frictionless : p.run.R_s ? drawn : none_slid).push_back(&p);
  std::string left_out;
  if (!none_slid.empty()) left_out += " Not drawn, nothing slid (R_s undefined): " + point_list(none_slid) + ".";
  if (!unrecorded.empty()) left_out += std::string(" Not drawn, ") + slid_not_recorded_text + ", so R_s is unknown: " + point_list(unrecorded) + ".";
  if (points_.empty()) {
    missing(f, "no point in the sweep");
  } else if (drawn.empty()) {
    missing(f, !unrecorded.empty() && none_slid.empty() && frictionless.empty()
                   ? std::string(slid_not_recorded_text) + " at every point, so R_s is unknown (" + point_list(unrecorded) + ")"
               : (none_slid.empty() ? std::string("only mu = 0 points, where every contact is free to slide and R_s is not a friction's reach")
                                    : "no point with friction has slid contacts, so R_s is undefined throughout (" + point_list(none_slid) + ")") +
                     (unrecorded.empty() ? std::string() : std::string("; ") + slid_not_recorded_text + ": " + point_list(unrecorded)));
  } else {
    struct Est {
      std::string key, box, ylabel;
    };
    const std::vector<Est> ests = {{"xi_mu", "box_limited", "ξ_μ (d)"},
                                   {"xi_half", "xi_half_box_limited", "ξ_{half} (d)"},
                                   {"xi_cross", "xi_cross_box_limited", "ξ_{cross} (d)"}};
    // a common scale for both axes; the scan limit drawn when every point shares one
    double top = 0, limit = std::nan("");
    bool one_limit = true;
    for (const Point* p : drawn) {
      top = std::max(top, p->run.R_s.value_or(std::nan("")));
      for (const auto& e : ests)
        if (std::isfinite(row_num(*p, e.key))) top = std::max(top, row_num(*p, e.key));
      const double s = p->analysis().scan_limit;
      if (std::isnan(limit)) limit = s;
      one_limit = one_limit && s == limit;
    }
    for (const Point* p : frictionless)
      for (const auto& e : ests)
        if (std::isfinite(row_num(*p, e.key)) && !(one_limit && row_num(*p, e.key) > limit)) top = std::max(top, row_num(*p, e.key));
    if (one_limit) top = std::max(top, limit);
    top = top > 0 ? 1.08 * top : 1;
    // each point's friction as a label in each panel, but points that fall on an earlier one
    // (within 4 % of the axis in x and 2 % in y) add their friction to its label instead, and
    // points at the scan limit (they pile up there) get none: "-" in the label columns
    std::map<const Point*, std::array<std::string, 3>> label;
    for (std::size_t e = 0; e < ests.size(); ++e) {
      std::vector<std::pair<const Point*, std::pair<double, double>>> placed;
      for (double F2 : forces_)
        for (const Point* p : drawn) {
          if (p->force != F2) continue;
          const double x = p->run.R_s.value_or(std::nan("")), y = row_num(*p, ests[e].key);
          label[p][e] = "-";
          if (!std::isfinite(x) || !std::isfinite(y) || (one_limit && y >= 0.999 * limit)) continue;
          bool merged = false;
          for (auto& [q, xy] : placed)
            if (std::fabs(xy.first - x) < 0.04 * top && std::fabs(xy.second - y) < 0.02 * top) {
              label[q][e] += "/" + fmt(p->mu);
              merged = true;
              break;
            }
          if (!merged) {
            label[p][e] = fmt(p->mu);
            placed.push_back({p, {x, y}});
          }
        }
    }
    const std::string name = dat(f.name + ".dat",
                                 "per F_app block: R_s R_s50 xi_mu box_limited xi_half xi_half_box_limited xi_cross "
                                 "xi_cross_box_limited mu, then the label of the point in each panel (-: none) "
                                 "(points where something slid)",
                                 [&](std::ostream& o) {
                                   for (double F2 : forces_) {
                                     o << "NaN NaN NaN 0 NaN 0 NaN 0 NaN - - -\n";  // no block is empty: index k is forces_[k]
                                     for (const Point* p : drawn) {
                                       if (p->force != F2) continue;
                                       o << nan_or(p->run.R_s.value_or(std::nan(""))) << " " << nan_or(p->run.R_s50.value_or(std::nan("")));
                                       for (const auto& e : ests) o << " " << nan_or(row_num(*p, e.key)) << " " << (row_flag(*p, e.box) ? 1 : 0);
                                       o << " " << p->mu;
                                       for (const std::string& t : label[p]) o << " " << t;
                                       o << "\n";
                                     }
                                     o << "\n\n";
                                   }
                                 });
    const int width = 1500, height = 620;
    std::string body = "set multiplot layout 1,3 margins 0.07,0.99,0.16,0.87 spacing 0.09\nset size square\nset xlabel 'R_s (d)'\nunset key\nset xrange [0:" +
                       fmt(top, 6) + "]\nset yrange [" + fmt(-0.025 * top, 6) + ":" + fmt(top, 6) + "]\n";  // xi = 0 whole above the axis
    const std::string limit_marks = one_limit ? "set arrow 1 from graph 0, first " + fmt(limit, 6) + " to graph 1, first " + fmt(limit, 6) +
                                                    " nohead dt 3 lc rgb 'gray50'\nset label 1 'scan limit' at graph 0.02, first " + fmt(limit, 6) +
                                                    " left offset 0,0.6 font ',8' tc rgb 'gray40'\n"
                                              : std::string();
    body += limit_marks;
    std::string symbols;
    for (std::size_t k = 0; k < forces_.size(); ++k) {
      bool any = false;
      for (const Point* p : drawn) any = any || p->force == forces_[k];
      if (any) symbols += (symbols.empty() ? "" : ", ") + std::string(pt_name[k % 6]) + " F_app = " + fmt(forces_[k]);
    }
    {  // the legend, drawn with the first panel
      std::vector<LegendEntry> legend;
      for (std::size_t k = 0; k < forces_.size(); ++k)
        if (std::any_of(drawn.begin(), drawn.end(), [&](const Point* p) { return p->force == forces_[k]; }))
          legend.push_back({"pt " + std::to_string(filled_pt[k % 6]) + " ps 1.4" + series_colour(k), false, "F_{app} = " + fmt(forces_[k])});
      legend.push_back({"pt 6 ps 1.4 lc rgb 'black'", false, "open: box-limited"});
      legend.push_back({"dt 2 lc rgb 'black'", true, "ξ = R_s"});
      if (!frictionless.empty()) legend.push_back({"dt 4 lw 1.5 lc rgb 'gray35'", true, "μ = 0 (drawn apart)"});
      body += legend_across_top(legend, width, height, font_px(width, Print::double_column));
    }
    for (std::size_t e = 0; e < ests.size(); ++e) {
      const std::string c = std::to_string(3 + 2 * e), b = std::to_string(4 + 2 * e);
      std::string items;
      for (std::size_t k = 0; k < forces_.size(); ++k) {
        bool any = false;
        for (const Point* p : drawn) any = any || (p->force == forces_[k] && std::isfinite(row_num(*p, ests[e].key)));
        if (!any) continue;
        const std::string lc = series_colour(k), idx = " index " + std::to_string(k);
        items += (items.empty() ? "" : ", ") + gq(name) + idx + " u 1:($" + b + " > 0 ? 1/0 : $" + c + ") w p pt " +
                 std::to_string(filled_pt[k % 6]) + " ps 1.4" + lc + " notitle, " + gq(name) +
                 idx + " u 1:($" + b + " > 0 ? $" + c + " : 1/0) w p pt " + std::to_string(open_pt[k % 6]) + " ps 1.4" + lc + " notitle";
        const std::string lcol = std::to_string(10 + e);
        items += ", " + gq(name) + idx + " u 1:(strcol(" + lcol + ") eq '-' ? 1/0 : $" + c + "):(strcol(" + lcol +
                 ")) w labels left offset char 0.9,0.35 font ',7' tc rgb '" + series_colours[k % n_series_colours] + "' notitle";
      }
      // the mu = 0 points' xi across the panel, labelled by their F_app at the right end; lines
      // closer than 3 % of the axis share one label
      std::string zero;
      std::vector<std::pair<double, std::string>> groups;  // xi, F_app list
      for (const Point* p : frictionless) {
        const double y = row_num(*p, ests[e].key);
        if (!std::isfinite(y)) continue;
        zero += ", " + fmt(y, 6) + " w l dt 4 lw 1.5 lc rgb 'gray35' notitle";
        if (!groups.empty() && std::fabs(groups.back().first - y) < 0.03 * top) groups.back().second += ", " + fmt(p->force);
        else groups.push_back({y, fmt(p->force)});
      }
      const int zk = int(groups.size());
      for (int k = 0; k < zk; ++k)
        body += "set label " + std::to_string(21 + k) + " " + gq("F_{app} = " + groups[k].second) + " at graph 0.98, first " + fmt(groups[k].first, 6) +
                " right offset 0,-0.6 font ',7' tc rgb 'gray35'\n";
      body += "set ylabel '" + ests[e].ylabel + "'\nplot " + (items.empty() ? "" : items + ", ") +
              "x w l dt 2 lc rgb 'black' notitle" + zero + "\n";
      for (int k = 1; k <= zk; ++k) body += "unset label " + std::to_string(20 + k) + "\n";
      if (e == 0) body += "unset label\nunset arrow\n" + limit_marks;  // the legend drawn once
    }
    // what the numbers say: xi_mu / R_s over the points with a finite xi_mu > 0, not box-limited
    double rlo = 1e300, rhi = -1e300;
    int n = 0, isotropic = 0, boxed = 0;
    for (const Point* p : drawn) {
      const double xi = row_num(*p, "xi_mu");
      if (!(xi > 0)) {
        isotropic += std::isfinite(xi) && xi == 0;
        continue;
      }
      if (row_flag(*p, "box_limited")) {
        ++boxed;
        continue;
      }
      const double q = xi / p->run.R_s.value_or(std::nan(""));
      rlo = std::min(rlo, q), rhi = std::max(rhi, q), ++n;
    }
    const std::string ratio = n ? "Over the " + std::to_string(n) + " point(s) with xi_mu > 0 not box-limited, xi_mu / R_s = " +
                                      fmt(rlo) + (n > 1 ? " to " + fmt(rhi) : "")
                                : boxed ? "No point with xi_mu > 0 is free of the box, so xi_mu / R_s is not given"
                                        : "No point drawn has xi_mu > 0, so xi_mu / R_s is not given";
    f.caption = "xi_mu (left), xi_half (middle) and xi_cross (right) against the sliding radius R_s (the radius about the source "
                "holding 90 % of the slid contacts) at the " + std::to_string(drawn.size()) + " point(s) of the sweep where something "
                "slid, each labelled with its friction (but those at the scan limit; points that fall on one another share one label, "
                "their frictions in the order of F_app, coloured as the first); symbols by F_app (" + symbols + "); filled: not box-limited, open: box-limited (each estimator by its own flag); "
                "xi = 0: isotropic. Dashed: xi = R_s" + (one_limit ? "; dotted: the scan limit " + fmt(limit) + " d" : "") + ". " + ratio +
                "; of the points drawn, " + std::to_string(boxed) + " have xi_mu box-limited and " + std::to_string(isotropic) +
                " are isotropic (xi_mu = 0)." + left_out;
    if (!frictionless.empty()) {
      f.caption += " mu = 0 is drawn apart, each point's xi as a grey dash-dotted line across the panel, labelled with its F_app: without friction every "
                   "contact is free to slide, so its R_s measures the extent of the response, not how far friction lets contacts slide (";
      for (std::size_t k = 0; k < frictionless.size(); ++k) {
        const Point& p = *frictionless[k];
        f.caption += (k ? "; " : "") + plain(p) + ": xi_mu = " + fmt(row_num(p, "xi_mu")) + " d, R_s = " +
                     (p.run.R_s ? fmt(*p.run.R_s) + " d" : std::string("undefined"));
      }
      f.caption += ").";
    }
    render(f, width, height, Print::double_column, body);
    use(f, {name});
  }
}

// Long because it is one figure: its data files, gnuplot script and caption together (the parts share their locals).
void Report::fig16_slid_fraction() {
  Figure f{16, "fig16_slid_fraction", "slid fraction of the contacts against the distance from the source (not in the paper)", "", ""};
  // a point's slid fraction per layer (r, fraction), empty without one (shells.csv from before the sliding record)
  auto fraction = [](const Point& p) {
    std::vector<std::pair<double, double>> v;
    const fs::path file = p.dir / "analysis" / "shells.csv";
    if (!fs::exists(file)) return v;
    const CsvTable t = read_csv(file.string());
    if (std::find(t.names.begin(), t.names.end(), "slid_fraction") == t.names.end()) return v;
    bool any = false;
    for (std::size_t i = 0; i < t.rows(); ++i) {
      v.push_back({t["r"][i], t["slid_fraction"][i]});
      any = any || std::isfinite(t["slid_fraction"][i]);
    }
    if (!any) v.clear();
    return v;
  };
  std::map<const Point*, std::vector<std::pair<double, double>>> frac;
  std::map<double, int> count, finite;  // F_app -> points with a slid fraction, and of them with a finite xi_mu (> 0, not spanning)
  std::vector<const Point*> without;
  for (const auto& p : points_) {
    auto v = fraction(p);
    if (v.empty()) {
      without.push_back(&p);
      continue;
    }
    ++count[p.force];
    finite[p.force] += row_num(p, "xi_mu") > 0 && !row_flag(p, "spans_domain");
    frac[&p] = std::move(v);
  }
  double Fs = 0;
  int most = 0, most_finite = 0;
  for (const auto& [F2, c] : count)  // ties: more finite xi_mu, then the larger F_app
    if (c > most || (c == most && finite[F2] >= most_finite)) most = c, most_finite = finite[F2], Fs = F2;
  bool tie = false;
  for (const auto& [F2, c] : count) tie = tie || (F2 != Fs && c == most);
  if (points_.empty()) {
    missing(f, "no point in the sweep");
  } else if (!most) {
    std::vector<const Point*> unrecorded;
    for (const Point* p : without)
      if (p->slid_not_recorded()) unrecorded.push_back(p);
    if (unrecorded.size() == without.size())
      missing(f, std::string("no point of the sweep has a slid fraction: ") + slid_not_recorded_text + " (" + point_list(unrecorded) + ")");
    else
      missing(f, "no point of the sweep has a slid fraction (no slid_fraction column in analysis/shells.csv, or only NaN: analysed before "
                 "greenpack recorded sliding, or from contact files without the slid flag; rerun the points)" +
                     (unrecorded.empty() ? std::string() : std::string("; ") + slid_not_recorded_text + ": " + point_list(unrecorded)));
  } else {
    // mu = 0 apart (every contact is free to slide: a grey line, not one of the friction series)
    std::vector<const Point*> pts, frictionless;
    for (const Point* p : at_force(Fs))
      if (frac.count(p)) (p->mu == 0 ? frictionless : pts).push_back(p);
    if (pts.empty()) std::swap(pts, frictionless);  // (a series of mu = 0 only: drawn as the series)
    std::vector<std::string> files;
    // the source and its first layers, r < r_min, which the analysis leaves out: shaded
    const double r_min = (pts.empty() ? frictionless[0] : pts[0])->analysis().r_min;
    std::string body = "set xlabel 'r (d)'\nset ylabel 'slid fraction of the contacts (dimensionless)'\nunset key\n"
                       "set ytics 0, 0.2, 1\nset xrange [0:*]\n";
    if (r_min > 0)
      body += "set object 1 rect from graph 0, graph 0 to first " + fmt(r_min, 6) + ", graph 1 fc rgb '#e8e8e8' fs solid noborder behind\n"
              "set label 1 'r < r_{min}' at first " + fmt(0.5 * r_min, 6) + ", graph 0.5 center rotate by 90 font ',9' tc rgb 'gray30'\n";
    std::string items;
    std::vector<CurveLabel> labels;
    auto curve = [&](const std::string& text, const std::string& rgb, const Point& p) {
      CurveLabel c{text, rgb, {}, {}};
      for (const auto& [r, q] : frac[&p]) c.x.push_back(r), c.y.push_back(q);
      labels.push_back(std::move(c));
    };
    for (std::size_t k = 0; k < frictionless.size(); ++k) {
      const Point& p = *frictionless[k];
      const std::string name = dat(f.name + "_mu0_" + std::to_string(k) + ".dat", "r slid_fraction per radial layer; " + plain(p),
                                   [&](std::ostream& o) {
                                     for (const auto& [r, q] : frac[&p]) o << r << " " << nan_or(q) << "\n";
                                   });
      files.push_back(name);
      // black, as friction_rgb draws mu = 0 elsewhere (a grey is too light on white at print size)
      const std::string rgb = friction_rgb(0, {});
      items += gq(name) + " u 1:2 w l dt 4 lw 2 lc rgb '" + rgb + "' notitle, \\\n     ";
      curve("μ = 0", rgb, p);
    }
    std::vector<double> frictions;  // the friction colours' series
    for (const Point* p : pts) frictions.push_back(p->mu);
    std::string per, marks, rs_marks;
    const std::string mname = f.name + "_xi.dat";
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const Point& p = *pts[k];
      const auto& v = frac[&p];
      const std::string rgb = friction_rgb(p.mu, frictions);
      const std::string name = dat(f.name + "_" + std::to_string(k) + ".dat", "r slid_fraction per radial layer; " + plain(p),
                                   [&](std::ostream& o) {
                                     for (const auto& [r, q] : v) o << r << " " << nan_or(q) << "\n";
                                   });
      files.push_back(name);
      items += std::string(k ? ", \\\n     " : "") + gq(name) + " u 1:2 w lp pt 7 ps 0.5 lw 2 lc rgb '" + rgb + "' notitle";
      curve("μ = " + fmt(p.mu), rgb, p);
      // xi_mu on the curve: the fraction interpolated between the layers about it
      const double xi = row_num(p, "xi_mu");
      std::string xtext;
      if (xi > 0 && !row_flag(p, "spans_domain")) {
        double q = std::nan("");
        for (std::size_t i = 0; i + 1 < v.size() && std::isnan(q); ++i)
          if (v[i].first <= xi && xi <= v[i + 1].first && std::isfinite(v[i].second) && std::isfinite(v[i + 1].second))
            q = v[i].second + (v[i + 1].second - v[i].second) * (xi - v[i].first) / (v[i + 1].first - v[i].first);
        if (std::isnan(q)) {  // beyond the layers' centres, or next to a NaN layer: the nearest finite layer
          double best = 1e300;
          for (const auto& [r, s] : v)
            if (std::isfinite(s) && std::fabs(r - xi) < best) best = std::fabs(r - xi), q = s;
        }
        marks += nan_or(xi) + " " + nan_or(q) + " " + (row_flag(p, "box_limited") ? "1" : "0") + " " + rgb_number(rgb) + "\n";
        xtext = "xi_mu = " + fmt(xi) + " d" + (row_flag(p, "box_limited") ? " (box-limited)" : "");
      } else {
        xtext = !std::isfinite(xi) ? "no xi_mu" : xi > 0 ? "spans the domain (xi_mu >= the scan limit " + fmt(xi) + " d)" : "isotropic (xi_mu = 0)";
      }
      const double rs = p.run.R_s.value_or(std::nan(""));
      if (std::isfinite(rs)) rs_marks += nan_or(rs) + " " + rgb_number(rgb) + "\n";
      per += std::string(per.empty() ? "" : "; ") + "mu = " + fmt(p.mu) + ": " + xtext + ", R_s " +
             (std::isfinite(rs) ? "= " + fmt(rs) + " d" : std::string("undefined (nothing slid)")) +
             ", " + fmt(double(p.run.slid_contacts.value_or(0)), 9) + " slid contacts";
    }
    // the marks' legend across the top (the curves carry their frictions as labels)
    std::vector<LegendEntry> legend;
    if (!marks.empty()) {
      dat(mname, "xi_mu, slid fraction there, box_limited, curve colour 0xRRGGBB (points with xi_mu > 0)", [&](std::ostream& o) { o << marks; });
      files.push_back(mname);
      items += ", \\\n     " + gq(mname) + " u 1:($3 > 0 ? 1/0 : $2):4 w p pt 7 ps 2.2 lc rgb variable notitle, " + gq(mname) +
               " u 1:($3 > 0 ? $2 : 1/0):4 w p pt 6 ps 2.2 lw 2 lc rgb variable notitle";
      legend.push_back({"pt 7 ps 2.2 lc rgb 'black'", false, "ξ_μ"});
      legend.push_back({"pt 6 ps 2.2 lw 2 lc rgb 'black'", false, "ξ_μ box-lim."});
    }
    if (!rs_marks.empty()) {  // R_s of each curve along the top (it may lie beyond the scanned layers)
      const std::string rname = dat(f.name + "_R_s.dat", "R_s, curve colour 0xRRGGBB (points where something slid)", [&](std::ostream& o) { o << rs_marks; });
      files.push_back(rname);
      items += ", \\\n     " + gq(rname) + " u 1:(1.05):2 w p pt 11 ps 1.6 lc rgb variable notitle";
      legend.push_back({"pt 11 ps 1.6 lc rgb 'black'", false, "R_s"});
    }
    const int width = 760, height = 760;
    const double em = font_px(width, Print::single_column);
    double legend_px = 0;
    if (!legend.empty()) body += legend_across_top(legend, width, height, em, &legend_px);
    body += curve_labels(labels, {width, height, em, -0.04, 1.1, legend_px}) + "plot " + items + "\n";
    const double w = setting(*pts[0], "shell_width");
    std::string others, unrecorded;
    for (const Point* p : without)
      if (p->force == Fs) (p->slid_not_recorded() ? unrecorded : others) += std::string((p->slid_not_recorded() ? unrecorded : others).empty() ? "" : "; ") + plain(*p);
    f.caption = "The slid fraction (slid contacts over all contacts of the final state whose branch midpoint lies in the layer) in "
                "radial layers of " + fmt(w) + " d about the source, against their distance r, at F_app = " + fmt(Fs) +
                " (the F_app with the most points that have a slid fraction: " + std::to_string(pts.size()) +
                (tie ? ", a tie broken by the most points with a finite xi_mu, " + std::to_string(most_finite) + ", then the larger F_app" : "") +
                "), one curve per friction, labelled with it at its right end; large circles mark xi_mu on each curve where it is finite (> 0 and not spanning the domain; "
                "open: box-limited); triangles along the top: each curve's R_s. " + per + "." +
                (frictionless.empty() ? std::string("")
                                      : " mu = 0 is drawn apart (black dash-dotted): without friction every contact is free to slide, so its "
                                        "fraction is not a friction's reach and it has no R_s to compare.") +
                (r_min > 0 ? " Shaded: r < r_min = " + fmt(r_min) + " d, the source and the layers next to it, which the analysis leaves out." : "") +
                (others.empty() ? "" : " Not drawn at this F_app, no slid fraction in shells.csv (analysed before the sliding record): " +
                                           others + ".") +
                (unrecorded.empty() ? "" : std::string(" Not drawn at this F_app, ") + slid_not_recorded_text + ": " + unrecorded + ".");
    render(f, width, height, Print::single_column, body);
    use(f, files);
  }
}

// Fig. 18 (not in the paper): the mechanism. Per layer, the contacts' tangential-force change
// times r^3 / F_app (flat where it falls as a dilatation's r^-3), and the largest change over the
// background normal force in units of mu (sliding where it nears 1), with R_s marked: from the
// shells.csv columns that runs with their contact lists have.
void Report::fig18_mechanism() {
  Figure f{18, "fig18_mechanism", "the mechanism: the contacts' tangential-force change against the distance (not in the paper)", "", ""};
  struct Series {
    const Point* p;
    std::vector<double> r, scaled, ratio;
  };
  std::vector<Series> all;
  for (const auto& p : points_) {
    const fs::path file = p.dir / "analysis" / "shells.csv";
    if (!fs::exists(file) || !(p.mu > 0)) continue;
    const CsvTable t = read_csv(file.string());
    if (std::find(t.names.begin(), t.names.end(), "tangential_over_normal_max") == t.names.end()) continue;
    Series s{&p, {}, {}, {}};
    const double F = p.row.apparent_force;
    for (std::size_t i = 0; i < t.rows(); ++i)
      if (std::isfinite(t["tangential_change"][i]) && F > 0) {
        const double r = t["r"][i];
        s.r.push_back(r), s.scaled.push_back(t["tangential_change"][i] * r * r * r / F), s.ratio.push_back(t["tangential_over_normal_max"][i] / p.mu);
      }
    if (!s.r.empty()) all.push_back(std::move(s));
  }
  if (all.empty())
    return missing(f, "no point with mu > 0 has the contacts' force changes (shells.csv's tangential_change: a run keeps them with "
                      "output.contacts = true, or greenpack analyze finds its contact lists)");
  if (all.size() > 6) {  // six spread over the list, as Fig. 6 picks
    std::vector<Series> six;
    for (std::size_t k = 0; k < 6; ++k) six.push_back(all[k * (all.size() - 1) / 5]);
    all = std::move(six);
  }
  std::vector<std::string> files;
  std::string left = "set xlabel 'r (d)'\nset ylabel '|ΔF_t| r^3 / F_{app} (d^3)'\nset logscale y\nunset key\nplot ";
  std::string right = "unset logscale y\nunset key\nset xlabel 'r (d)'\nset ylabel 'max |ΔF_t| / (|F_n| μ) (dimensionless)'\n"
                      "set arrow from graph 0, first 1 to graph 1, first 1 nohead dt 2 lc rgb 'black'\nplot ";
  std::string marks;
  std::vector<LegendEntry> legend;
  for (std::size_t k = 0; k < all.size(); ++k) {
    const Series& s = all[k];
    const std::string name = dat(f.name + "_" + std::to_string(k) + ".dat", "r |dF_t| r^3/F_app max(|dF_t|/|F_n,initial|)/mu per layer; " + plain(*s.p),
                                 [&](std::ostream& o) {
                                   for (std::size_t i = 0; i < s.r.size(); ++i) o << s.r[i] << " " << nan_or(s.scaled[i]) << " " << nan_or(s.ratio[i]) << "\n";
                                 });
    files.push_back(name);
    left += std::string(k ? ", " : "") + gq(name) + " u 1:2 w lp pt 7 ps 0.4" + series_colour(k) + " notitle";
    legend.push_back({"lw 2" + series_colour(k), true, label(*s.p) + (std::isfinite(s.p->row.R_s) ? ", R_s = " + fmt(s.p->row.R_s) + " d" : "")});
    right += std::string(k ? ", " : "") + gq(name) + " u 1:3 w lp pt 7 ps 0.4" + series_colour(k) + " notitle";
    if (std::isfinite(s.p->row.R_s))
      marks += "set arrow from " + fmt(s.p->row.R_s, 6) + ", graph 0 to " + fmt(s.p->row.R_s, 6) + ", graph 1 nohead dt 3 lw 1.5" + series_colour(k) + "\n";
  }
  // one r axis for both panels, over the layers and every R_s, so that each R_s line lies inside
  // both frames (an arrow beyond the axis is drawn outside the frame, between the panels)
  double lo = 1e300, hi = -1e300;
  for (const Series& s : all) {
    for (double r : s.r) lo = std::min(lo, r), hi = std::max(hi, r);
    if (std::isfinite(s.p->row.R_s)) lo = std::min(lo, s.p->row.R_s), hi = std::max(hi, s.p->row.R_s);
  }
  const double pad = 0.04 * (hi > lo ? hi - lo : 1);
  const std::string xrange = "set xrange [" + fmt(lo - pad, 6) + ":" + fmt(hi + pad, 6) + "]\n";
  const int width = 1100, height = 600;
  const double em = font_px(width, Print::double_column);
  double below = 0;
  const std::string key = legend_across_top(legend, width, height, em, &below);
  // the left margin and the gap hold each panel's tic labels and y label (6 em; less cut the label off)
  const std::string body = "set multiplot layout 1,2 margins " + fmt(6 * em / width, 4) + ",0.98,0.14," + fmt(1 - below / height, 4) +
                           " spacing " + fmt(6 * em / width, 4) + "\n" + key + xrange + marks + left + "\nunset label\n" + right +
                           "\nunset multiplot\n";
  f.caption = "Per radial layer (binned by the contacts' branch midpoints, as the slid fraction), over the contacts that existed before "
              "the perturbation. Left: their mean tangential-force change |dF_t| times r^3 / F_app, flat where the change falls as r^-3 "
              "(a centre of dilatation; a point force's would fall as r^-2). Right: the largest |dF_t| / |F_n,initial| of the layer in "
              "units of mu; a contact sliding from rest reaches 1 (dashed). Dotted: each point's R_s, the radius holding 90 % of the "
              "slid contacts (the r axis reaches every R_s, in both panels). " + std::to_string(all.size()) + " point(s) with the contacts' force changes.";
  render(f, width, height, Print::double_column, body);
  use(f, files);
}

}  // namespace greenpack::report_detail

namespace greenpack::report_detail {

// Fig. 21: how the perturbation's load falls with the distance: F_rad(R) R / (4 F_app) over the
// periodic box's factor, against R (analysis/radial_force.csv): flat where the packing carries it
// as a centre of dilatation in this box, rising as R where it carries it undiminished; R_s marked.
void Report::fig21_radial_load() {
  Figure f{21, "fig21_radial_load", "the load across spheres about the source, F_rad(R) R / 4 F_app (not in the paper)", "", ""};
  std::vector<const Point*> pick;
  for (const Point* p : rho_z_pick())
    if (fs::exists(p->dir / "analysis" / "radial_force.csv") && p->row.apparent_force > 0) pick.push_back(p);
  if (pick.empty())
    return missing(f, "no point at the largest F_app has analysis/radial_force.csv (analysed by an older greenpack, or by greenpack "
                      "analyze without the run's contact lists)");
  std::vector<std::string> files;
  std::string body = "set xlabel 'R (d)'\nset ylabel 'F_{rad} R / (4 F_{app} P(R)) (d)'\nunset key\nset xzeroaxis lt 0\nset autoscale xfix\n";
  std::string items, marks, per;
  std::vector<CurveLabel> labels;
  double lo = 0, hi = 0;  // the drawn values' range (the axis at zero inside it)
  std::vector<double> frictions;  // the friction colours' series (mu = 0 is black)
  for (const Point* p : pick) frictions.push_back(p->mu);
  for (std::size_t k = 0; k < pick.size(); ++k) {
    const Point& p = *pick[k];
    const std::string rgb = friction_rgb(p.mu, frictions), colour = " lc rgb '" + rgb + "'";
    const CsvTable t = read_csv((p.dir / "analysis" / "radial_force.csv").string());
    const double F = p.row.apparent_force;
    const bool corrected = std::find(t.names.begin(), t.names.end(), "F_rad_R_over_periodic_factor") != t.names.end();
    const std::vector<double>& y = t[corrected ? "F_rad_R_over_periodic_factor" : "F_rad_R"];
    const std::string name = dat(f.name + "_" + std::to_string(k) + ".dat", "R F_rad F_rad*R/(4 F_app P(R)), P the periodic factor (1 where not recorded); " + plain(p),
                                 [&](std::ostream& o) {
                                   for (std::size_t i = 0; i < t.rows(); ++i) o << t["R"][i] << " " << nan_or(t["F_rad"][i]) << " " << nan_or(y[i] / (4 * F)) << "\n";
                                 });
    files.push_back(name);
    items += std::string(k ? ", \\\n     " : "") + gq(name) + " u 1:3 w l lw 2" + colour + " notitle";
    CurveLabel c{"μ = " + fmt(p.mu), rgb, t["R"], {}};
    for (double v : y) c.y.push_back(v / (4 * F));
    for (double v : c.y)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    labels.push_back(std::move(c));
    // R_s as a tick, where it lies on the axis (the axis ends at the scan limit: arrows are not clipped)
    const double r_end = t["R"].empty() ? std::nan("") : *std::max_element(t["R"].begin(), t["R"].end());
    if (std::isfinite(p.row.R_s) && p.mu > 0 && p.row.R_s <= r_end)
      marks += "set arrow from " + fmt(p.row.R_s, 6) + ", graph 0 to " + fmt(p.row.R_s, 6) + ", graph 0.12 nohead lw 2" + colour + "\n";
    // the far value: F_rad R / 4 F_app at the largest and the smallest R past R_s (or r_min)
    double near = std::nan(""), far = std::nan("");
    const double from = std::isfinite(p.row.R_s) && p.mu > 0 ? p.row.R_s : p.analysis().r_min;
    for (std::size_t i = 0; i < t.rows(); ++i)
      if (t["R"][i] >= from && std::isfinite(y[i])) {
        if (std::isnan(near)) near = y[i] / (4 * F);
        far = y[i] / (4 * F);
      }
    per += std::string(per.empty() ? "" : "; ") + "mu = " + fmt(p.mu) + ": " + fmt(near) + " d at R = " + fmt(from) + " d, " + fmt(far) +
           " d at the scan limit";
  }
  const int width = 760, height = 640;
  const double pad = 0.05 * (hi > lo ? hi - lo : 1);
  body += marks + curve_labels(labels, {width, height, font_px(width, Print::single_column), lo - pad, hi + pad, 0}) + "plot " + items + "\n";
  f.caption = "F_rad(R), the radial force the contacts crossing the sphere of radius R about the source carry (f . r_hat on the outer "
              "particle, final minus initial state; analysis/radial_force.csv), times R over 4 F_app and over the periodic box's factor "
              "P(R) = 1 + 2 pi R^3 / (3 L^3), F_app = " + fmt(fmax()) + ", from R_c to the scan limit, each curve labelled with its friction at its right end. A centre of dilatation in this "
              "box carries F_rad = 4 F_hemi ~ P(R)/R: a flat line, at about R_c + 2 d (where F_rad = 4 F_app). A load carried undiminished (F_rad constant, as through a point force's hemisphere) rises as R. "
              "Ticks at the bottom: each point's R_s (none where it lies beyond the scan limit). " + per + ".";
  render(f, width, height, Print::single_column, body);
  use(f, files);
}

}  // namespace greenpack::report_detail
