// Paper Figs. 2, 3 and 6: the displacement snapshots and the stress maps in planes normal (xy) and parallel (rho, z) to the force.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "core/constants.hpp"
#include "io/csv.hpp"
#include "report/report_figures.hpp"

namespace greenpack::report_detail {

void Report::fig02_snapshots() {
  const double F = fmax();
  const auto series = at_force(F);
  Figure f{2, "fig02_snapshots", "particles shaded by their displacement relative to the mean", "", ""};
  std::vector<const Point*> pick;
  if (!series.empty()) pick.push_back(series.front());
  if (series.size() > 1) pick.push_back(series.back());
  if (pick.empty()) {
    missing(f, "no point in the sweep");
  } else {
    std::vector<std::string> files;
    // coloured by r^2 |u| / <|u|>: constant for a centre of dilatation (u ~ 1/r^2), so what
    // departs from it is what friction does; r < r_min (the source, which would set the scale) grey
    std::string body = "set multiplot layout 1," + std::to_string(pick.size()) +
                       "\nset size ratio -1\nset xlabel 'x (d)'\nset ylabel 'z (d)'\nset cblabel 'r^2 |u| / <|u|> (d^2)'\n" +
                       viridis_palette + "set offsets 0.5, 0.5, 0.5, 0.5\nset autoscale fix\nset cbrange [0:*]\n";
    for (std::size_t k = 0; k < pick.size(); ++k) {
      // (offset from c0, |u| / <|u|>) of the particles within 0.5 d of the xz plane: from the run's
      // slab file, or, for runs made before it existed, from its contact lists
      std::vector<std::pair<Vec3, double>> slab;
      const fs::path slab_file = pick[k]->dir / "displacement_slab.csv";
      const fs::path ci = pick[k]->dir / "initial.contacts", cf = pick[k]->dir / "final.contacts";
      // half the side shown: out to the scan limit (12 d if the record has none)
      const double window = pick[k]->analysis().scan_limit > 0 ? pick[k]->analysis().scan_limit : 12.0;
      if (fs::exists(slab_file)) {
        const CsvTable t = read_csv(slab_file.string());
        for (std::size_t r = 0; r < t.rows(); ++r) {
          const Vec3 d{t["x"][r], 0.0, t["z"][r]};
          if (std::fabs(d.x) < window && std::fabs(d.z) < window) slab.push_back({d, t["u_rel"][r]});
        }
      } else if (fs::exists(ci) && fs::exists(cf)) {
        Box box;
        const auto a = positions(ci.string(), &box);
        const auto b = positions(cf.string(), nullptr);
        const Vec3 c0 = pick[k]->run.centre_position;
        double mean = 0;
        for (const auto& [id, x] : b) {
          const auto it = a.find(id);
          if (it == a.end()) continue;
          const double u = norm(box.min_image(x, it->second));
          mean += u / double(b.size());
          const Vec3 d = box.min_image(x, c0);
          if (std::fabs(d.y) < 0.5 && std::fabs(d.x) < window && std::fabs(d.z) < window) slab.push_back({d, u});
        }
        for (auto& e : slab) e.second /= mean;
      } else {
        missing(f, "point " + plain(*pick[k]) + " has neither displacement_slab.csv nor its contact lists "
                   "(run before greenpack 0.2.0 with output.contacts = false)");
        return;
      }
      const double r_min = pick[k]->analysis().r_min;
      const std::string name = f.name + "_" + std::to_string(k) + ".dat";
      dat(name, "x z |u|/<|u|> r r^2|u|/<|u|> (d^2) of the particles within 0.5 d of the xz plane through c0; " + plain(*pick[k]),
          [&](std::ostream& o) {
            for (const auto& [d, u] : slab) {
              const double r = std::hypot(d.x, d.z);
              o << d.x << " " << d.z << " " << u << " " << r << " " << r * r * u << "\n";
            }
          });
      files.push_back(name);
      const std::string rm = fmt(r_min, 6);
      body += "set title " + gq(label(*pick[k]) + " (" + gnuplot_plain_text(pick[k]->analysis().response) + ")") + "\nplot " + gq(name) +
              " u 1:($4 < " + rm + " ? $2 : 1/0) with points pt 7 ps 0.6 lc rgb 'gray75' notitle, '' u 1:($4 < " + rm +
              " ? 1/0 : $2):5 with points pt 7 ps 0.6 lc palette notitle\n";
    }
    f.caption = "Particles within 0.5 d of the xz plane through the source, out to the scan limit, shaded by r^2 |u| / <|u|> (the "
                "displacement from the unperturbed state over its mean, times the squared distance r from the source): a centre of "
                "dilatation, u ~ 1/r^2, is one colour, so the shading shows where and how the response departs from it. Grey: r < r_min = " +
                fmt(pick[0]->analysis().r_min) + " d, the source and its first layers, which would set the scale. F_app = " + fmt(F) +
                ", lowest and highest friction of the sweep.";
    render(f, 560 * int(pick.size()), 520, Print::double_column, body);
    use(f, files);
  }
}

void Report::fig03_xy_maps() {
  const double F = fmax();
  const auto series = at_force(F);
  Figure f{3, "fig03_xy_maps", "stress response in planes normal to the force", "", ""};
  // rows: the frictions nearest 0 and 10, and between them a point whose xi_mu lies between the
  // middle and the deepest layer's depth (the anisotropy ends between those panels), the one
  // nearest their geometric mean; failing that, the friction nearest 0.05
  const Point* middle = nullptr;
  double middle_lo = 0, middle_hi = 0;
  for (const Point* p : series) {
    const auto& ls = p->analysis().layers;
    if (ls.size() < 2) continue;
    std::vector<double> depths;
    for (const auto& l : ls) depths.push_back(l.depth);
    std::sort(depths.begin(), depths.end());
    const double lo = depths[depths.size() - 2], hi = depths.back(), xi = p->analysis().xi_mu;
    if (!(xi > lo && xi < hi) || p->analysis().spans_domain) continue;
    const double mid = std::sqrt(lo * hi);
    if (!middle || std::fabs(std::log(xi / mid)) < std::fabs(std::log(middle->analysis().xi_mu / mid))) middle = p, middle_lo = lo, middle_hi = hi;
  }
  std::vector<const Point*> rows;
  for (const Point* p : {find(nearest_mu(0.0), F), middle ? middle : find(nearest_mu(0.05), F), find(nearest_mu(10.0), F)})
    if (p && std::find(rows.begin(), rows.end(), p) == rows.end()) rows.push_back(p);
  if (rows.empty()) {
    missing(f, "no point at the largest F_app");
  } else {
    std::vector<std::string> files;
    // the layers at r_min or deeper: a plane inside r_min cuts through the source and its first
    // shells, which set the scale and hide the response (the "top layer at r_min or beyond")
    std::vector<AnalysisRecord::Layer> layers, inside;
    const double rmin = rows[0]->analysis().r_min;
    for (const auto& l : rows[0]->analysis().layers) (l.depth >= rmin ? layers : inside).push_back(l);
    if (layers.empty()) layers = rows[0]->analysis().layers, inside.clear();  // every plane inside: draw them, the caption says so
    // the panels with room on the right of each for its colour bar, whose values are in a power of
    // ten of k/d (short tic labels); x and y tics every 20 d in a box as large as the paper's
    const double half = rows[0]->run.box_length / 2;
    // margins in px of the 450 px a column gets: the y label's room on the left, each colour bar's
    // tics and label right of its panel
    const double W = 450.0 * double(layers.size());
    std::string body = "set multiplot layout " + std::to_string(rows.size()) + "," + std::to_string(layers.size()) + " margins " + fmt(80 / W, 4) +
                       "," + fmt(1 - 120 / W, 4) + ",0.05,0.94 spacing " + fmt(200 / W, 4) + ",0.13\nset size ratio -1\n" + diverging_palette +
                       "unset key\nset tics font ',8'\nset autoscale fix\nset xlabel 'x (d)' font ',8' offset 0,0.5\n"
                       "set ylabel 'y (d)' font ',8' offset 1,0\n" + (half > 25 ? "set xtics 20\nset ytics 20\n" : half > 12 ? "set xtics 10\nset ytics 10\n" : "");
    for (std::size_t r = 0; r < rows.size(); ++r)
      for (std::size_t li = 0; li < layers.size(); ++li) {
        const auto& l = layers[li];
        const std::string lname = l.name;
        const CsvTable t = read_csv((rows[r]->dir / "analysis" / ("layer_" + lname + "_map.csv")).string());
        // regular grid ordered y-major, x ascending, every other node at most 150 per side
        const auto& X = t["x"];
        const auto& Y = t["y"];
        const auto& S = t["sigma_zz"];
        const std::size_t n = std::size_t(std::llround(std::sqrt(double(t.rows()))));
        const std::size_t step = std::max<std::size_t>(1, n / 150);
        std::vector<std::size_t> order(n);
        for (std::size_t i = 0; i < n; ++i) order[i] = i;
        std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return X[a] < X[b]; });
        const std::string name = f.name + "_" + std::to_string(r) + "_" + std::to_string(li) + "_" + file_safe(lname) + ".dat";
        dat(name, "x y sigma_zz at the " + lname + " layer (depth " + fmt(l.depth) + " d); " + plain(*rows[r]),
            [&](std::ostream& o) {
              std::vector<std::size_t> yorder(n);
              for (std::size_t i = 0; i < n; ++i) yorder[i] = i * n;
              std::sort(yorder.begin(), yorder.end(), [&](std::size_t a, std::size_t b) { return Y[a] < Y[b]; });
              for (std::size_t yi = 0; yi < n; yi += step) {
                for (std::size_t xi = 0; xi < n; xi += step) {
                  const std::size_t k = yorder[yi] + order[xi];
                  o << X[k] << " " << Y[k] << " " << S[k] << "\n";
                }
                o << "\n";
              }
            });
        files.push_back(name);
        double amax = 0;  // the panel's own scale, symmetric about zero
        for (std::size_t i = 0; i < t.rows(); ++i)
          if (std::isfinite(S[i])) amax = std::max(amax, std::fabs(S[i]));
        const DecadeScale cs = decade_scale(amax);
        body += "set title " + gq(label(*rows[r]) + ", " + gnuplot_plain_text(lname)) + " font ',9'\nset cblabel " +
                gq(zz_label_ + " (" + cs.text + "k/d)") + " font ',8' offset 1.5,0\n" + symmetric_cbrange(amax / cs.factor) + "plot " +
                gq(name) + " u 1:2:($3 / " + fmt(cs.factor, 9) + ") with image\n";
      }
    std::string left_out;
    for (const auto& l : inside) left_out += (left_out.empty() ? "" : ", ") + l.name + " (" + fmt(l.depth) + " d)";
    if (!left_out.empty())
      left_out = " Left out, inside r_min = " + fmt(rmin) + " d (the source and its first shells): the layer(s) " + left_out +
                 "; analysis.layers sets the depths (fractions of L/2 = " + fmt(rows[0]->run.box_length / 2) + " d).";
    else if (!layers.empty() && layers.front().depth < rmin)
      left_out = " Every layer lies inside r_min = " + fmt(rmin) + " d: analysis.layers deeper would show the response beyond the source.";
    std::string planes;  // the layers' own names (analysis.layer_names) and depths, left to right
    for (std::size_t li = 0; li < layers.size(); ++li)
      planes += (li ? ", " : "") + layers[li].name + " (" + fmt(layers[li].depth) + " d)";
    const std::string fractions = config_text(*rows[0], "analysis", "layers");
    std::string frictions;  // the rows' own frictions (the sweep's nearest to 0, 0.05 and 10)
    for (std::size_t r = 0; r < rows.size(); ++r) frictions += (r ? ", " : "") + fmt(rows[r]->mu);
    f.caption = zz_text_ + " in the planes normal to the force at the depths from the source of the columns: " + planes +
                (fractions.empty() ? std::string("") : " (analysis.layers = " + fractions + " of L/2)") +
                " (the +z and -z halves folded); rows: mu = " + frictions + " at F_app = " + fmt(F) + " (the sweep's frictions nearest 0 and 10, and " +
                (middle ? "between them the point whose xi_mu = " + fmt(middle->analysis().xi_mu) + " d lies between the two deepest layers (" +
                              fmt(middle_lo) + " and " + fmt(middle_hi) + " d): the anisotropy ends between those panels)"
                        : "between them the friction nearest 0.05: no point's xi_mu lies between the two deepest layers)") +
                "; each panel has its own colour scale, symmetric about zero (white), in the power of ten of k/d its bar names: red above the box mean, blue below (stress positive in compression)." + left_out;
    render(f, 450 * int(layers.size()), 380 * int(rows.size()), Print::double_column, body);
    use(f, files);
  }
}

// (rho, z) maps, one panel per point of PICK, laid out for two columns (Figs. 6 and 20): VALUE
// the quantity a row of the point's rho_z_map.csv shows (NaN: not drawn), masked inside r_min;
// every panel on one scale symmetric about zero, the largest |value| of the panels, or with SCALE_BY
// the largest |SCALE_BY| of the same bins (another quantity's scale, to compare with its figure); dashed over each, the r_min circle and, with ARCS, the xi_mu arc and the
// +-theta_mu rays where the point has them; and OVERLAY's, where given. Its files are named NAME_K.dat and NAME_K_overlay.dat.
Report::RhoZMaps Report::rho_z_maps(const std::string& name, const std::vector<const Point*>& pick, const RhoZValue& value,
                                    const std::string& cblabel, const std::string& what, bool arcs, const RhoZValue* scale_by,
                                    const RhoZOverlay* overlay) {
  RhoZMaps out;
  const int most = overlay ? std::max(1, overlay->columns) : 3;
  const int cols = std::min(int(pick.size()), most), rows = int((int(pick.size()) + most - 1) / most);
  double aspect = 0.5;  // depth over mirrored width of the maps, for a canvas without blank bands
  double amax = 0;      // the largest |value| beyond r_min over all panels
  double bmax = 0;      // ... and of SCALE_BY
  double zreach = 0, rreach = 0;  // the maps' depth and largest rho, for the tic spacing
  std::vector<std::map<double, std::map<double, double>>> grids;
  for (std::size_t k = 0; k < pick.size(); ++k) {
    const CsvTable t = read_csv((pick[k]->dir / "analysis" / "rho_z_map.csv").string());
    const double rmin = pick[k]->analysis().r_min;
    std::map<double, std::map<double, double>> grid;  // z -> rho -> value (NaN inside r_min)
    for (std::size_t i = 0; i < t.rows(); ++i) {
      if (!(t["count"][i] > 0)) continue;
      const double rho = t["rho"][i], z = t["z"][i];
      const bool masked = std::hypot(rho, z) < rmin;
      const double v = masked ? std::nan("") : value(*pick[k], t, i);
      grid[z][rho] = v;
      if (std::isfinite(v)) amax = std::max(amax, std::fabs(v));
      if (const double b = scale_by && !masked ? (*scale_by)(*pick[k], t, i) : std::nan(""); std::isfinite(b)) bmax = std::max(bmax, std::fabs(b));
    }
    if (k == 0 && !grid.empty() && grid.begin()->second.size() > 1) {
      const double zspan = grid.rbegin()->first - grid.begin()->first, rspan = 2 * grid.begin()->second.rbegin()->first;
      if (zspan > 0 && rspan > 0) aspect = std::clamp(zspan / rspan, 0.2, 2.0);
      zreach = zspan, rreach = 0.5 * rspan;
    }
    grids.push_back(std::move(grid));
  }
  out.largest = amax;
  out.scale = scale_by ? bmax : amax;
  const double used = out.scale;
  // The panels placed by hand (px, then screen fractions): the y label and tics on the first
  // column only, the x label and tics on the last row only, one colour bar for all at the right.
  const int W = 1400;
  const double line = font_px(W, Print::double_column) * 1.2;  // a line of 9 pt text, px
  const double em = font_px(W, Print::double_column);
  double legend_px = 0;  // the overlay's legend above the panels (its rows do not depend on the height)
  if (overlay && !overlay->legend.empty()) legend_across_top(overlay->legend, W, 1000, em, &legend_px);
  const double left = 4.2 * line, right = 6.0 * line, gap = 0.8 * line, title_h = 1.5 * line;
  double top = 0.3 * line + legend_px, bottom = 2.8 * line;
  const double pw = (W - left - right - (cols - 1) * gap) / cols, ph = pw * aspect;
  {  // the colour bar's label, centred on the bar (the panels' height), may be longer: room for it above and below
    const double bar = rows * (title_h + ph) + (rows - 1) * 0.3 * line - title_h, text = 0.55 * em * visible_chars(cblabel);
    const double over = std::max(0.0, 0.5 * (text - bar)) + 0.3 * line;
    top += std::max(0.0, over - (top + title_h));
    bottom = std::max(bottom, over);
  }
  const int H = int(std::ceil(top + rows * (title_h + ph) + (rows - 1) * 0.3 * line + bottom));
  auto sx = [&](double px) { return fmt(px / W, 6); };
  auto sy = [&](double px) { return fmt(1 - px / H, 6); };  // px from the top
  out.body = "set multiplot\nset size ratio -1\n" + std::string(diverging_palette) + "unset key\nset autoscale fix\nset yrange [*:*] reverse\n" +
             // tics far enough apart to read at print size whatever the box: on z at least 1.8 lines
             // apart, on rho (labels of up to four characters) 3 ems apart
             "set xtics " + fmt(tic_step(2 * rreach, pw / (3.0 * em)), 6) + "\nset ytics " + fmt(tic_step(zreach, ph / (1.8 * line)), 6) +
             "\nset cbtics " + fmt(tic_step(2 * (used > 0 ? used : 1), (H - bottom - top - title_h) / (1.8 * line)), 6) +
             "\nset cblabel " + gq(cblabel) +
             "\n" + symmetric_cbrange(used > 0 ? used : 1) + "unset colorbox\n";
  const std::string colour_bar = "set colorbox user origin screen " + sx(W - right + 0.9 * line) + ", screen " + sy(H - bottom) + " size screen " +
                                 sx(0.9 * line) + ", screen " + fmt((H - bottom - top - title_h) / H, 6) + "\n";
  for (std::size_t k = 0; k < pick.size(); ++k) {
    const auto& grid = grids[k];
    const std::string map = name + "_" + std::to_string(k) + ".dat";
    dat(map, "rho (mirrored) z " + what + " (NaN inside r_min) azimuthal average; " + plain(*pick[k]), [&](std::ostream& o) {
      std::size_t width = 0;
      for (const auto& [z, row] : grid) width = std::max(width, row.size());
      for (const auto& [z, row] : grid) {
        if (row.size() != width) continue;  // keep a full rectangle
        for (auto it = row.rbegin(); it != row.rend(); ++it) o << -it->first << " " << z << " " << it->second << "\n";
        for (const auto& [rho, v] : row) o << rho << " " << z << " " << v << "\n";
        o << "\n";
      }
    });
    out.files.push_back(map);
    // the overlay: the r_min circle (the mask's edge), the xi_mu arc and the +-theta_mu rays
    const AnalysisRecord& a = pick[k]->analysis();
    const double extent = grid.empty() ? 0 : std::max(grid.rbegin()->first, grid.begin()->second.empty() ? 0.0 : grid.begin()->second.rbegin()->first);
    const std::string over = name + "_" + std::to_string(k) + "_overlay.dat";
    dat(over, std::string("x z: the r_min circle") + (arcs ? ", then (where the point has them) the xi_mu arc and the +-theta_mu rays" : "") +
                  ", blocks apart; " + plain(*pick[k]),
        [&](std::ostream& o) {
          auto arc = [&](double r) {
            for (int i = 0; i <= 90; ++i) {
              const double phi = -pi / 2 + pi * i / 90;
              o << r * std::sin(phi) << " " << r * std::cos(phi) << "\n";
            }
            o << "\n\n";
          };
          arc(a.r_min);
          if (arcs && a.xi_mu > 0) arc(a.xi_mu);
          if (arcs && a.theta_mu > 0)
            for (double sgn : {-1.0, 1.0}) {
              const double t = sgn * a.theta_mu * pi / 180;
              o << a.r_min * std::sin(t) << " " << a.r_min * std::cos(t) << "\n" << extent * std::sin(t) << " " << extent * std::cos(t) << "\n\n\n";
            }
        });
    out.files.push_back(over);
    std::string title = "μ = " + fmt(pick[k]->mu);  // F_app is the caption's
    if (arcs && a.xi_mu > 0) title += ", ξ_μ = " + fmt(a.xi_mu, 3) + " d";
    std::string ranges, more;  // the overlay's items, in the map's frame (fixed to the map's extent: they must not widen it)
    if (overlay) {
      if (overlay->title) title += overlay->title(k);
      if (overlay->items) more = overlay->items(k);
      if (!grid.empty() && !grid.begin()->second.empty()) {
        const auto& row = grid.begin()->second;
        const double w = 2 * row.begin()->first, x = row.rbegin()->first + 0.5 * w;  // rho bins centred on (i + 1/2) w
        ranges = "set xrange [" + fmt(-x, 9) + ":" + fmt(x, 9) + "]\nset yrange [" + fmt(grid.rbegin()->first + 0.5 * w, 9) + ":" +
                 fmt(grid.begin()->first - 0.5 * w, 9) + "]\n";  // (depth downward)
      }
    }
    const int r = int(k) / cols, c = int(k) % cols;
    const double x0 = left + c * (pw + gap), y0 = top + r * (title_h + ph + 0.3 * line) + title_h;
    const bool last_row = r == rows - 1 || int(k) + cols >= int(pick.size());
    out.body += "set lmargin at screen " + sx(x0) + "\nset rmargin at screen " + sx(x0 + pw) + "\nset tmargin at screen " + sy(y0) +
                "\nset bmargin at screen " + sy(y0 + ph) + "\n" +
                (c == 0 ? "set ylabel 'z (d)'\nset format y '%g'\n" : "unset ylabel\nset format y ''\n") +
                (last_row ? "set xlabel 'ρ (d)' offset 0,0.3\nset format x '%g'\n" : "unset xlabel\nset format x ''\n") +
                (k + 1 == pick.size() ? colour_bar : std::string()) + "set title " + gq(title) + " offset 0,-0.4\n";
    if (k == 0 && legend_px > 0) out.body += legend_across_top(overlay->legend, W, H, em);
    out.body += ranges + "plot " + gq(map) + " u 1:2:3 with image, " + gq(over) + " u 1:2 with lines lc rgb 'black' lw 1 dt 2" + more + "\n";
    if (k == 0 && legend_px > 0) out.body += "unset label\nunset arrow\n";  // the legend drawn once
  }
  out.width = W, out.height = H;
  return out;
}

// the points of Figs. 6 and 20: the series at the largest F_app, at most six spread over its frictions
std::vector<const Point*> Report::rho_z_pick() const {
  std::vector<const Point*> pick = at_force(fmax());
  if (pick.size() > 6) {
    std::vector<const Point*> p6;
    for (std::size_t k = 0; k < 6; ++k) p6.push_back(pick[k * (pick.size() - 1) / 5]);
    pick = p6;
  }
  return pick;
}

// r^2 sigma / F_app of a row of rho_z_map.csv (F_app measured, else the point's target)
static double r2_over_force(const Point& p, double sigma, double rho, double z) {
  const double F = p.row.apparent_force > 0 ? p.row.apparent_force : p.force;
  return (rho * rho + z * z) * sigma / F;
}
// Fig. 6's quantity, r^2 sigma / F_app, at row I of a point's rho_z_map.csv
static double measured_map(const Point& p, const CsvTable& t, std::size_t i) { return r2_over_force(p, t["sigma_zz"][i], t["rho"][i], t["z"][i]); }

// Fig. 6: r^2 sigma_zz / F_app, so that a point-force-like field (sigma ~ F/r^2) keeps one colour
// out to the box and the cone against the lobe is visible beyond the source; r < r_min (the source
// and its first layers, which would set the scale) masked; one symmetric scale for every panel, so
// that the panels compare; the xi_mu arc and the +-theta_mu rays drawn where the point has them.
void Report::fig06_rho_z_maps() {
  const double F = fmax();
  Figure f{6, "fig06_rho_z_maps", "stress response in planes parallel to the force, r^2 sigma_zz / F_app", "", ""};
  const std::vector<const Point*> pick = rho_z_pick();
  if (pick.empty()) return missing(f, "no point at the largest F_app");
  const RhoZMaps m = rho_z_maps(
      f.name, pick, measured_map, "r^2 (" + zz_label_ + ") / F_{app} (dimensionless)", "r^2 sigma_zz / F_app", true, nullptr);
  const Point& p0 = *pick[0];
  f.caption = "Azimuthal average of " + zz_text_ + " about the z axis through the source, times r^2 / F_app (rho mirrored, depth "
              "downward, +z and -z folded), F_app = " + fmt(F) + ". A point force's field falls as F/r^2, so this keeps one colour out "
              "to the box: the twin-peak cone and the single lobe show beyond the source. r < r_min = R_c + " + fmt(setting(p0, "r_min_offset")) +
              " d = " + fmt(p0.analysis().r_min) + " d (" + plain(p0) + ") is masked (white; its dashed circle), and every panel shares "
              "one colour scale, symmetric about zero (red above the box mean, blue below), the largest |value| beyond r_min over "
              "the panels. Dashed: the arc at xi_mu and the rays at +-theta_mu, where the point has them." + profile_bin_text(p0);
  render(f, m.width, m.height, Print::double_column, m.body);
  use(f, m.files);
}

// Fig. 20: what the centre of dilatation leaves: r^2 (sigma - sigma_ref) / F_app on Fig. 6's points
// and Fig. 6's colour scale, sigma_ref the parameter-free periodic dilatation reference.
void Report::fig20_dilatation_residual() {
  const double F = fmax();
  Figure f{20, "fig20_dilatation_residual", "the residual against the centre of dilatation, r^2 (sigma_zz - sigma_ref) / F_app (not in the paper)", "", ""};
  std::vector<const Point*> pick;
  for (const Point* p : rho_z_pick()) {
    const CsvTable t = read_csv((p->dir / "analysis" / "rho_z_map.csv").string());
    if (std::find(t.names.begin(), t.names.end(), "dilatation_reference") == t.names.end()) continue;
    if (std::any_of(t["dilatation_reference"].begin(), t["dilatation_reference"].end(), [](double v) { return std::isfinite(v); })) pick.push_back(p);
  }
  if (pick.empty())
    return missing(f, "no point at the largest F_app has the dilatation reference's (rho, z) map (rho_z_map.csv's dilatation_reference: "
                      "analysed by an older greenpack, or no reference for its packing; see run.json analysis.dilatation_reference.note)");
  // on Fig. 6's scale: the measured maps' largest |r^2 sigma / F_app| beyond r_min
  const RhoZValue measured = measured_map;
  const RhoZMaps m = rho_z_maps(
      f.name, pick,
      [](const Point& p, const CsvTable& t, std::size_t i) {
        return r2_over_force(p, t["sigma_zz"][i] - t["dilatation_reference"][i], t["rho"][i], t["z"][i]);
      },
      "r^2 Δσ / F_{app} (dimensionless)", "r^2 (sigma_zz - sigma_ref) / F_app", false, &measured);
  const double scale = m.scale;
  const Point& p0 = *pick[0];
  f.caption = "r^2 Delta sigma / F_app, Delta sigma = sigma - sigma_ref: the measured (rho, z) map of Fig. 6 less the parameter-free periodic dilatation reference's on the same bins (a centre "
              "of dilatation in the periodic isotropic-elastic box, its strength from the measured F_hemi(R) R and G of the lattice; "
              "rho_z_map.csv's dilatation_reference), times r^2 / F_app, F_app = " + fmt(F) + ", on Fig. 6's colour scale (the measured "
              "maps' largest |value| beyond r_min, " + fmt(scale) + "): where it is white the response is the dilatation's, what is "
              "coloured is not. The largest |residual| beyond r_min over the panels is " + fmt(m.largest) + ". r < r_min = " +
              fmt(p0.analysis().r_min) + " d is masked (dashed circle)." + profile_bin_text(p0);
  render(f, m.width, m.height, Print::double_column, m.body);
  use(f, m.files);
}

}  // namespace greenpack::report_detail

namespace greenpack::report_detail {

namespace {

// whether a point's rho_z_map.csv has the contacts per bin (analysed with its sliding record)
bool has_slid_contacts(const CsvTable& t) {
  if (std::find(t.names.begin(), t.names.end(), "slid_contacts") == t.names.end()) return false;
  const auto& c = t["final_contacts"];
  const auto& s = t["slid_contacts"];  // NaN: not recorded (engine.name = lammps)
  return std::any_of(c.begin(), c.end(), [](double v) { return v > 0; }) && std::all_of(s.begin(), s.end(), [](double v) { return std::isfinite(v); });
}

// The contacts of a (rho, z) map in blocks of K x K of its bins (width BIN): summed, since one bin
// of the field's grid holds too few contacts for a fraction to mean much. Per block with contacts:
// the contact-weighted mean of its bins' (rho, z), its final contacts and its slid ones.
struct SlidBlock {
  double rho = 0, z = 0, contacts = 0, slid = 0;
};
std::vector<SlidBlock> slid_blocks(const CsvTable& t, double bin, int k) {
  std::map<std::pair<int, int>, SlidBlock> acc;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const double c = t["final_contacts"][i], rho = t["rho"][i], z = t["z"][i];
    if (!(c > 0)) continue;
    SlidBlock& b = acc[{int(rho / bin) / k, int(std::lround(z / bin)) / k}];  // (rho centred on (i + 1/2) bin, z on j bin)
    b.rho += c * rho, b.z += c * z, b.contacts += c, b.slid += t["slid_contacts"][i];
  }
  std::vector<SlidBlock> out;
  for (auto& [key, b] : acc) out.push_back({b.rho / b.contacts, b.z / b.contacts, b.contacts, b.slid});
  return out;
}

}  // namespace

// Fig. 22: where the contacts slid, over Fig. 6's maps: each panel's right half carries the slid
// fraction in blocks of the map's bins as circles (area the fraction) and R_s as an arc; its left
// half is Fig. 6's map alone, to compare with. A figure of its own, so that Fig. 6 stays clear.
void Report::fig22_slid_map() {
  const double F = fmax();
  Figure f{22, "fig22_slid_map", "where the contacts slid, over the (rho, z) map of r^2 sigma_zz / F_app (not in the paper)", "", ""};
  // Fig. 6's points with friction that have their contacts per bin; mu = 0 apart (every contact slides there)
  std::vector<const Point*> pick, frictionless, unrecorded;
  std::map<const Point*, CsvTable> table;
  for (const Point* p : rho_z_pick()) {
    if (p->slid_not_recorded()) {
      unrecorded.push_back(p);
      continue;
    }
    CsvTable t = read_csv((p->dir / "analysis" / "rho_z_map.csv").string());
    if (!has_slid_contacts(t)) continue;
    (p->mu > 0 ? pick : frictionless).push_back(p);
    table[p] = std::move(t);
  }
  const std::string unrecorded_note =
      unrecorded.empty() ? std::string() : std::string(" Not drawn, ") + slid_not_recorded_text + ": " + point_list(unrecorded) + ".";
  if (pick.empty() && frictionless.empty() && !unrecorded.empty())
    return missing(f, std::string(slid_not_recorded_text) + " (" + point_list(unrecorded) + ")");
  if (pick.empty())
    return missing(f, (frictionless.empty() ? "no point at the largest F_app has its contacts per (rho, z) bin (rho_z_map.csv's slid_contacts: "
                                              "analysed by an older greenpack, or without the run's contact lists)"
                                            : "only mu = 0 has its contacts per (rho, z) bin, and there every contact is free to slide") +
                          (unrecorded.empty() ? std::string() : ";" + unrecorded_note.substr(0, unrecorded_note.size() - 1)));
  // blocks of k x k bins, about 12 across the map's half-width
  const CsvTable& t0 = table[pick[0]];
  const double bin = 2 * t0["rho"][0], reach = *std::max_element(t0["rho"].begin(), t0["rho"].end()) + 0.5 * bin;
  const int k = std::max(1, int(std::lround(reach / (12 * bin))));
  const double block = k * bin;
  const std::string rs_rgb = "#009e73";  // R_s: a colour the diverging map does not have
  std::vector<std::string> files;
  std::string per;
  for (std::size_t i = 0; i < pick.size(); ++i) {
    const Point& p = *pick[i];
    const std::vector<SlidBlock> blocks = slid_blocks(table[&p], bin, k);
    double slid = 0, all = 0;
    files.push_back(dat(f.name + "_" + std::to_string(i) + "_slid.dat",
                        "rho z (the block's contact-weighted mean) circle_radius slid_fraction final_contacts slid_contacts per block of " +
                            std::to_string(k) + " x " + std::to_string(k) + " (rho, z) bins (" + fmt(block, 9) +
                            " d); circle_radius = block/2 sqrt(slid_fraction); " + plain(p),
                        [&](std::ostream& o) {
                          for (const SlidBlock& b : blocks) {
                            const double q = b.slid / b.contacts;
                            o << b.rho << " " << b.z << " " << 0.5 * block * std::sqrt(q) << " " << q << " " << b.contacts << " " << b.slid << "\n";
                            slid += b.slid, all += b.contacts;
                          }
                        }));
    // R_s on the right half, inside the map (an arc beyond it would widen the frame)
    const double rs = p.run.R_s.value_or(std::nan("")), zmax = table[&p]["z"].empty() ? 0 : *std::max_element(table[&p]["z"].begin(), table[&p]["z"].end());
    if (std::isfinite(rs))
      files.push_back(dat(f.name + "_" + std::to_string(i) + "_R_s.dat", "x z: the arc at R_s = " + fmt(rs) + " d inside the map; " + plain(p),
                          [&](std::ostream& o) {
                            for (int j = 0; j <= 90; ++j) {
                              const double phi = pi / 2 * j / 90, x = rs * std::sin(phi), z = rs * std::cos(phi);
                              if (x <= reach && z <= zmax) o << x << " " << z << "\n";
                              else o << "\n";
                            }
                          }));
    per += std::string(per.empty() ? "" : "; ") + "mu = " + fmt(p.mu) + ": " + fmt(slid, 9) + " of the " + fmt(all, 9) + " contacts in the map's bins (rho < L/2) slid (" +
           fmt(double(p.run.slid_contacts.value_or(0)), 9) + " in the box), R_s " + (std::isfinite(rs) ? "= " + fmt(rs) + " d" : std::string("undefined"));
  }
  RhoZOverlay overlay;
  overlay.columns = 2;  // titles with R_s too
  overlay.legend = {{"pt 6 ps 1.6 lw 1.5 lc rgb 'black'", false, "slid fraction (circle area; fills its block at 1)"},
                    {"lw 2 lc rgb '" + rs_rgb + "'", true, "R_s"},
                    {"dt 2 lc rgb 'black'", true, "r_{min}, ξ_μ, ±θ_μ"}};
  overlay.items = [&](std::size_t i) {
    const std::string name = f.name + "_" + std::to_string(i);
    std::string s = ", " + gq(name + "_slid.dat") + " u 1:($6 > 0 ? $2 : 1/0):3 with circles lc rgb 'black' lw 1.5 fs empty notitle";
    if (pick[i]->run.R_s) s += ", " + gq(name + "_R_s.dat") + " u 1:2 with lines lw 2 lc rgb '" + rs_rgb + "' notitle";
    return s;
  };
  overlay.title = [&](std::size_t i) { return pick[i]->run.R_s ? ", R_s = " + fmt(*pick[i]->run.R_s) + " d" : std::string(", nothing slid"); };
  const RhoZMaps m = rho_z_maps(f.name, pick, measured_map, "r^2 (" + zz_label_ + ") / F_{app} (dimensionless)", "r^2 sigma_zz / F_app", true, nullptr, &overlay);
  std::string zero;
  for (const Point* p : frictionless)
    zero += std::string(zero.empty() ? "" : "; ") + plain(*p) + ": " + fmt(double(p->run.slid_contacts.value_or(0)), 9) + " slid contacts" +
            (is_number(p->run.sliding, "slid_fraction") ? ", a fraction " + fmt(p->run.sliding["slid_fraction"].get<double>()) + " of the final contacts"
                                                          : std::string());
  f.caption = "Where the contacts slid, against the stress response: Fig. 6's panels with friction (F_app = " + fmt(F) +
              "), the map r^2 (" + zz_text_ + ") / F_app on one colour scale symmetric about zero (the largest |value| beyond r_min over these panels, " +
              fmt(m.scale) + "). The left half of each panel (rho mirrored) is the map alone, as in Fig. 6; over the right half, a black circle per "
              "block of " + std::to_string(k) + " x " + std::to_string(k) + " bins of rho_z_map.csv (" + fmt(block) + " d square, at the block's "
              "contacts' mean (rho, z)) whose area is the slid fraction there: the slid contacts of the final state over all of them, each placed by its "
              "branch midpoint (slid_contacts / final_contacts); a circle fills its block where every contact slid, and there is none where none did. "
              "Green: R_s, the radius about the source holding 90 % of the slid contacts; dashed: the r_min circle (r < r_min masked), the xi_mu arc "
              "and the +-theta_mu rays where the point has them. A figure of its own rather than panels beside Fig. 6, so that Fig. 6 stays "
              "unobstructed. " + per + "." +
              (zero.empty() ? std::string("") : " mu = 0 is not drawn: without friction every contact is free to slide, so the circles would fill the map (" + zero + ").") +
              unrecorded_note;
  render(f, m.width, m.height, Print::double_column, m.body);
  files.insert(files.begin(), m.files.begin(), m.files.end());
  use(f, files);
}

}  // namespace greenpack::report_detail
