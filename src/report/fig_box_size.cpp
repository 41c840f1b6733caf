// Fig. 23 (not in the paper): the box size. Where the points the report sees hold the same
// (mu, F_app) at two or more N (greenpack combine's all_points.csv, which keeps the smaller boxes'
// points that summary.csv drops), xi_mu, xi_half, xi_cross, theta_mu and R_s against the box side L,
// one series per such (mu, F_app), box-limited values drawn open.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "report/report_figures.hpp"
#include "sweep/summary.hpp"

namespace greenpack::report_detail {

namespace {

// the columns the figure draws (summary.csv's names)
const std::vector<std::string> box_columns = {"xi_mu",    "box_limited",       "xi_half", "xi_half_box_limited", "xi_cross", "xi_cross_box_limited",
                                              "theta_mu", "theta_box_limited", "R_s",     "spans_domain",        "particles", "box_length"};

}  // namespace

std::vector<Report::BoxRow> Report::box_rows(std::string* source) const {
  std::vector<BoxRow> rows;
  const fs::path all = root_ / all_points_file;
  if (combined_ && fs::exists(all)) {
    const CsvTable t = read_csv(all.string());
    for (const auto& k : box_columns)
      if (std::find(t.names.begin(), t.names.end(), k) == t.names.end())
        throw Error(all.string() + ": no column " + k + " (remake it with greenpack combine)");
    const bool rs_flag = std::find(t.names.begin(), t.names.end(), "R_s_box_limited") != t.names.end();  // from 0.2.0
    for (std::size_t i = 0; i < t.rows(); ++i) {
      BoxRow r{t["friction"][i], t["force_target"][i], int(t["input"][i]), {}};
      for (const auto& k : box_columns) r.v[k] = t[k][i];
      r.v["R_s_box_limited"] = rs_flag ? t["R_s_box_limited"][i] : 0.0;
      rows.push_back(std::move(r));
    }
    *source = std::string(all_points_file) + " (every input's points, as greenpack combine kept them)";
  } else {
    for (const SummaryPoint& p : summary_.points) {
      BoxRow r{p.friction, p.force_target, 0, {}};
      for (const auto& k : box_columns) r.v[k] = p.column(k);
      r.v["R_s_box_limited"] = p.column("R_s_box_limited");
      rows.push_back(std::move(r));
    }
    *source = combined_ ? "summary.csv (this combine has no " + std::string(all_points_file) + ": run greenpack combine again to keep the smaller boxes' points)"
                        : std::string("summary.csv");
  }
  return rows;
}

void Report::fig23_box_size() {
  Figure f{23, "fig23_box_size", "xi_mu, xi_half, xi_cross, theta_mu and R_s against the box size (not in the paper)", "", ""};
  std::string source;
  const std::vector<BoxRow> rows = box_rows(&source);
  // per (mu, F_app): one value per N, the first input listed (greenpack combine's tie rule)
  std::map<std::pair<double, double>, std::map<double, const BoxRow*>> by_point;
  std::size_t no_length = 0;
  for (const BoxRow& r : rows) {
    if (!(r.v.at("box_length") > 0) || !(r.v.at("particles") > 0)) {
      ++no_length;
      continue;
    }
    auto& at = by_point[{r.mu, r.force}];
    if (!at.count(r.v.at("particles")) || r.input < at[r.v.at("particles")]->input) at[r.v.at("particles")] = &r;
  }
  std::vector<std::pair<std::pair<double, double>, std::vector<const BoxRow*>>> series;  // by F_app, then mu
  for (const auto& [key, at] : by_point) {
    if (at.size() < 2) continue;
    std::vector<const BoxRow*> v;
    for (const auto& [n, r] : at) v.push_back(r);
    series.push_back({key, v});
  }
  std::sort(series.begin(), series.end(), [](const auto& a, const auto& b) {
    return a.first.second != b.first.second ? a.first.second < b.first.second : a.first.first < b.first.first;
  });
  if (series.empty())
    return missing(f, std::string(single_run_ ? "needs several boxes: one run has one N"
                                              : combined_ ? "no (mu, F_app) of the inputs is at two or more N"
                                                          : "every point of a sweep has one N; greenpack combine of sweeps at several N (packing.cells) gives such points") +
                          " (read from " + source + ")");
  struct Panel {
    std::string key, box, ylabel, plain;
  };
  const std::vector<Panel> panels = {{"xi_mu", "box_limited", "ξ_μ (d)", "xi_mu"},
                                     {"xi_half", "xi_half_box_limited", "ξ_{half} (d)", "xi_half"},
                                     {"xi_cross", "xi_cross_box_limited", "ξ_{cross} (d)", "xi_cross"},
                                     {"theta_mu", "theta_box_limited", "θ_μ (degrees)", "theta_mu"},
                                     {"R_s", "R_s_box_limited", "R_s (d)", "R_s"}};
  std::vector<double> series_forces;  // the symbol of each series: its F_app
  for (const auto& s : series) series_forces.push_back(s.first.second);
  std::sort(series_forces.begin(), series_forces.end());
  series_forces.erase(std::unique(series_forces.begin(), series_forces.end()), series_forces.end());
  auto force_index = [&](double F) { return std::size_t(std::lower_bound(series_forces.begin(), series_forces.end(), F) - series_forces.begin()); };
  std::set<double> lengths;
  std::map<double, double> n_of_length;
  for (const auto& s : series)
    for (const BoxRow* r : s.second) lengths.insert(r->v.at("box_length")), n_of_length[r->v.at("box_length")] = r->v.at("particles");
  // one block per series: L N then value, flag per panel (flag 1: box-limited); xi = 0 (isotropic) as NaN
  const std::string name = dat(f.name + ".dat",
                               "per (mu, F_app) block: L N xi_mu box_limited xi_half xi_half_box_limited xi_cross xi_cross_box_limited "
                               "theta_mu theta_box_limited R_s 0 (lengths d, angles degrees; NaN: no value, or 0 for an isotropic point); from " +
                                   source,
                               [&](std::ostream& o) {
                                 for (const auto& s : series) {
                                   o << "# mu = " << fmt(s.first.first, 9) << ", F_app = " << fmt(s.first.second, 9) << "\n";
                                   for (const BoxRow* r : s.second) {
                                     o << fmt(r->v.at("box_length"), 9) << " " << fmt(r->v.at("particles"), 12);
                                     for (const auto& pn : panels) {
                                       const double v = r->v.at(pn.key);
                                       o << " " << (v > 0 ? nan_or(v) : std::string("NaN")) << " " << (!pn.box.empty() && r->v.at(pn.box) == 1 ? 1 : 0);
                                     }
                                     o << "\n";
                                   }
                                   o << "\n\n";
                                 }
                               });
  const int width = 1500;
  std::vector<LegendEntry> legend;
  for (std::size_t k = 0; k < series.size(); ++k)
    legend.push_back({"pt " + std::to_string(filled_pt[force_index(series[k].first.second) % 6]) + " ps 1.3" + series_colour(k), false,
                      "μ = " + fmt(series[k].first.first) + ", F_{app} = " + fmt(series[k].first.second)});
  legend.push_back({"pt 6 ps 1.3 lc rgb 'black'", false, "open: box-limited"});
  double legend_px = 0;
  legend_across_top(legend, width, 1000, font_px(width, Print::double_column), &legend_px);
  // the panels' height fixed, the canvas grown by the legend's rows
  const double panels_px = 960;
  const int height = int(std::ceil(panels_px + legend_px));
  const double top = 1 - (legend_px + 0.4 * font_px(width, Print::double_column)) / height;
  const double lo = *lengths.begin() / 1.2, hi = *lengths.rbegin() * 1.2;
  std::string tics;
  for (double L : lengths) tics += (tics.empty() ? "" : ", ") + std::string("'") + fmt(L, 3) + "' " + fmt(L, 12);
  const std::string x_axis = "set xlabel 'L (d)'\nset xtics (" + tics + ")\n";
  std::string body = "set multiplot layout 2,3 margins 0.075,0.985,0.085," + fmt(top, 6) + " spacing 0.085,0.12\nset logscale x\nset xrange [" +
                     fmt(lo, 6) + ":" + fmt(hi, 6) + "]\n" + x_axis + "unset key\nset autoscale yfix\nset offsets 0, 0, graph 0.12, graph 0.12\n";
  body += legend_across_top(legend, width, height, font_px(width, Print::double_column));
  std::string missing_text;
  for (std::size_t e = 0; e < panels.size(); ++e) {
    const Panel& pn = panels[e];
    const std::string c = std::to_string(3 + 2 * e), b = std::to_string(4 + 2 * e);
    std::string items;
    for (std::size_t k = 0; k < series.size(); ++k) {
      bool any = false;
      for (const BoxRow* r : series[k].second) any = any || r->v.at(pn.key) > 0;
      if (!any) continue;
      const std::string lc = series_colour(k), idx = " index " + std::to_string(k);
      const std::size_t fi = force_index(series[k].first.second) % 6;
      items += (items.empty() ? "" : ", ") + gq(name) + idx + " u 1:" + c + " w l lw 1.5" + lc + " notitle, " + gq(name) + idx + " u 1:($" + b +
               " > 0 ? 1/0 : $" + c + ") w p pt " + std::to_string(filled_pt[fi]) + " ps 1.3" + lc + " notitle, " + gq(name) + idx + " u 1:($" +
               b + " > 0 ? $" + c + " : 1/0) w p pt " + std::to_string(open_pt[fi]) + " ps 1.3" + lc + " notitle";
    }
    body += "set ylabel " + gq(pn.ylabel) + "\n";
    body += items.empty() ? placeholder_panel(pn.ylabel.substr(0, pn.ylabel.find(" (")) + ": no values", x_axis) : "plot " + items + "\n";
    if (e == 0) body += "unset label\nunset arrow\n";  // the legend drawn once
    if (items.empty()) missing_text += (missing_text.empty() ? "" : ", ") + pn.plain;
  }
  // the sixth cell: what the marks mean, and the boxes, one label a line
  std::vector<std::string> note = {"lines join one (μ, F_{app})", "across the boxes;", "open: box-limited", ""};
  for (const auto& [L, n] : n_of_length) note.push_back("L = " + fmt(L, 4) + " d: N = " + fmt(n, 12));
  body += "unset border\nunset xtics\nunset ytics\nunset xlabel\nunset ylabel\nunset logscale x\n";
  for (std::size_t i = 0; i < note.size(); ++i)
    body += "set label " + std::to_string(1 + i) + " " + gq(note[i]) + " at graph 0.02, graph " + fmt(0.92 - 0.1 * double(i), 4) + " left\n";
  body += "plot [0:1] [0:1] NaN notitle\nunset label\n";
  std::string list;
  for (const auto& s : series) {
    list += (list.empty() ? "" : "; ") + std::string("mu = ") + fmt(s.first.first) + ", F_app = " + fmt(s.first.second) + " at N =";
    for (std::size_t i = 0; i < s.second.size(); ++i) list += (i ? ", " : " ") + fmt(s.second[i]->v.at("particles"), 12);
  }
  // the change from the second largest box to the largest, per estimator, over the series (where both values exist)
  std::string change;
  for (const auto& pn : panels) {
    double worst = 0;
    int n = 0;
    for (const auto& s : series) {
      const double a = s.second[s.second.size() - 2]->v.at(pn.key), z = s.second.back()->v.at(pn.key);
      if (a > 0 && z > 0) worst = std::max(worst, std::fabs(z / a - 1)), ++n;
    }
    if (n) change += (change.empty() ? "" : ", ") + pn.plain + " " + fmt(100 * worst, 2) + " %";
  }
  f.caption = "Each (mu, F_app) the report's points hold at two or more box sizes N (read from " + source +
              "), its xi_mu, xi_half, xi_cross, theta_mu and R_s against the box side L (log axis), one colour per (mu, F_app), the symbol by F_app; "
              "open: box-limited by the value's own flag (theta_mu by theta_box_limited, R_s by R_s_box_limited), filled: not. Points: " + list +
              ". Where N repeats among the inputs, the first input listed is drawn. An isotropic point (xi = 0) and a point where nothing slid "
              "(R_s undefined) are not drawn." +
              (change.empty() ? std::string() : " The largest change from the second largest box to the largest, over the series: " + change + ".") +
              (missing_text.empty() ? std::string() : " No values to draw: " + missing_text + ".") +
              (no_length ? " " + std::to_string(no_length) + " point(s) without a recorded box size (N, L) left out." : std::string());
  render(f, width, height, Print::double_column, body);
  use(f, {name});
}

}  // namespace greenpack::report_detail
