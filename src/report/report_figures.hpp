#pragma once
// Internal to the report (src/report/ only; the public interface is report.hpp): the Report class, whose
// methods are defined in report.cpp (reading the sweep, writing .dat and .gp files, index.html) and in the
// fig_*.cpp files (the figures, grouped by subject), and the helpers they share (defined in report_helpers.cpp).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iterator>
#include <map>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/box.hpp"
#include "io/csv.hpp"
#include "records/run_record.hpp"
#include "records/summary_record.hpp"
#include "report/escape.hpp"
#include "report/report.hpp"
#include "sweep/power_law.hpp"

namespace greenpack::report_detail {

namespace fs = std::filesystem;
using nlohmann::json;

struct Point {
  double mu = 0, force = 0;
  fs::path dir;
  SummaryPoint row;  // the summary row
  RunRecord run;     // run.json (the report keeps only analysed points; a combined summary's Figs. 12-14, 17 and 23 draw rows alone)
  const AnalysisRecord& analysis() const { return *run.analysis; }
  // the engine kept no slid record (engine.name = lammps): slid counts, R_s and slid fractions unknown
  bool slid_not_recorded() const { return !run.slid_contacts; }
};

// what the report says of points whose sliding was not recorded
inline const char* slid_not_recorded_text = "sliding not recorded (engine.name = lammps: LAMMPS keeps no record of which contacts slid)";

struct Figure {
  int number;
  std::string name, title, caption, missing;
};

inline std::string fmt(double v, int digits = 3) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

// gnuplot string literals and HTML text: every interpolated string goes through these
inline std::string gq(const std::string& s) { return gnuplot_quote(s); }

// a file name made of a user's text (a layer name): letters, digits, - and _ only
std::string file_safe(const std::string& s);

// Colour maps: magnitudes on viridis (perceptually uniform), signed quantities on a blue-white-red
// diverging map whose white is zero (with a symmetric cbrange, symmetric_cbrange).
inline constexpr unsigned viridis_stops[] = {0x440154, 0x482878, 0x3e4989, 0x31688e, 0x26828e,
                                             0x1f9e89, 0x35b779, 0x6ece58, 0xb5de2b, 0xfde725};
inline const std::string viridis_palette = [] {
  std::string s = "set palette defined (";
  char b[24];
  for (std::size_t k = 0; k < std::size(viridis_stops); ++k) {
    std::snprintf(b, sizeof b, "%s%zu '#%06x'", k ? ", " : "", k, viridis_stops[k]);
    s += b;
  }
  s += ")\n";  // (append: gcc 12's -Wrestrict misfires on s + "...")
  return s;
}();
inline constexpr const char* diverging_palette =
    "set palette defined (0 '#053061', 1 '#2166ac', 2 '#4393c3', 3 '#92c5de', 4 '#d1e5f0', 5 '#f7f7f7', 6 '#fddbc7', "
    "7 '#f4a582', 8 '#d6604d', 9 '#b2182b', 10 '#67001f')\n";
// a colour range [-a, a] about zero (a > 0), for the diverging map
std::string symmetric_cbrange(double a);
// The colours of the series of one plot: fourteen that stay apart on white (Okabe-Ito, then Tol's
// muted set; no black, which marks reference lines and key entries), cycled beyond; every series is drawn with
// `series_colour(k)`, never a gnuplot line type.
inline constexpr const char* series_colours[] = {"#0072b2", "#d55e00", "#009e73", "#cc79a7", "#e69f00", "#56b4e9", "#8c564b",
                                                 "#000000", "#44aa99", "#332288", "#999933", "#aa4499", "#117733", "#999999"};
inline constexpr std::size_t n_series_colours = sizeof series_colours / sizeof series_colours[0];
inline std::string series_colour(std::size_t k) { return std::string(" lc rgb '") + series_colours[k % n_series_colours] + "'"; }

// A friction series' colour: sequential in log mu and in rank among FRICTIONS (viridis, its light yellow
// end left out so every curve stays visible on white), mu = 0 black; distinct frictions get
// distinct colours, and the order of the colours is the order of the frictions. friction_rgb is the
// colour itself ("#rrggbb"), for labels (`tc rgb`) and `lc rgb variable` columns.
std::string friction_rgb(double mu, const std::vector<double>& frictions);
inline std::string friction_colour(double mu, const std::vector<double>& frictions) { return " lc rgb '" + friction_rgb(mu, frictions) + "'"; }
// "#rrggbb" as the integer 0xRRGGBB of an `lc rgb variable` column
inline std::string rgb_number(const std::string& rgb) { return std::to_string(std::stol(rgb.substr(1), nullptr, 16)); }

inline bool is_number(const json& o, const char* k) { return o.is_object() && o.contains(k) && o[k].is_number(); }

// particle positions by id from a contact list (every particle of a dense packing has contacts)
std::map<std::int64_t, Vec3> positions(const std::string& path, Box* box);
// an analysis setting a point was analysed with, as recorded in its run.json (NaN if not recorded)
double setting(const Point& p, const char* k);
// "the fraction F of the scan limit" with analysis.settings.box_limited_fraction as the points recorded it (one value), else in words
std::string box_limit_text(const std::vector<Point>& points);
// a configuration value as recorded in a point's run.json (config.SECT.K, as text; "" if not recorded)
std::string config_text(const Point& p, const char* sect, const char* k);
// the radial bin of the circular profiles and (rho, z) maps, for a caption (analysis.profile_bin; 0: the grid spacing)
std::string profile_bin_text(const Point& p);

inline double row_num(const Point& p, const std::string& k) { return p.row.column(k); }
inline bool row_flag(const Point& p, const std::string& k) { return p.row.column(k) == 1; }
// Tics for a log axis over [lo, hi]: the decades, 2 and 5 times them when the axis spans less
// than two decades, finer steps below a factor of 4 (a log axis inside one decade would
// otherwise carry no number at all).
std::string log_tics(double lo, double hi);

// The key of a figure laid out for one column: above the frame, across it, so that it hides no
// data and leaves the frame the column's width (gnuplot's key below the frame collides with the
// x label at these font sizes).
inline constexpr const char* key_above = "set key outside top center horizontal box opaque samplen 2\n";

// A figure of 2 x 3 panels laid out for two columns: the panels below a key that they share
// (legend_across_top) and no key of their own.
inline constexpr const char* six_panels = "set multiplot layout 2,3 margins 0.085,0.985,0.085,0.9 spacing 0.095,0.11\n";
// A panel of a multi-panel figure with nothing to draw: TEXT in its middle, no frame, tics or
// labels (an empty frame would read as broken axes); RESTORE is what the next panels need set
// again (the x label and tics the figure set once).
inline std::string placeholder_panel(const std::string& text, const std::string& restore) {
  return "unset border\nunset xtics\nunset ytics\nset xlabel ' '\nunset ylabel\nset label 1 " + gnuplot_quote(text) +
         " at graph 0.5, graph 0.5 center\nplot [1:2] [1:2] NaN notitle\nunset label 1\nset border\nset ytics\n" + restore;
}

// The legend of a multi-panel figure, across its top, laid out by hand (gnuplot's key cannot be
// wider than one panel): each entry a sample, a point ("pt 7 ps 1.2 lc rgb '#...'") or a line
// ("lw 2 dt 2 lc rgb '...'"), and its text. Returns the labels (tags 100 on) and arrows that draw
// it; they are drawn with the next plot and should be unset after it (`unset label`, `unset arrow`).
struct LegendEntry {
  std::string sample;
  bool line = false;
  std::string text;  // gnuplot enhanced text
};
// BELOW, when given, receives the px from the figure's top to below the legend's last row.
std::string legend_across_top(const std::vector<LegendEntry>& entries, int width_px, int height_px, double font_px, double* below = nullptr);
// The characters a gnuplot enhanced text shows (markup left out, a UTF-8 character counted once),
// for the width it takes: about half a font size each.
double visible_chars(const std::string& text);

// Labels on the curves of one plot, in place of a key, so that a reader finds each curve's friction
// (or F_app) on the curve and need not match colours against a key: each curve's text in its own
// colour just right of the frame, level with the curve's last finite point and joined to it by a
// dotted leader in the same colour (dotted: where a curve ends short of the frame's edge, the leader
// must not read as more of the curve). The labels keep the order of the curves' ends (a crowd of
// converging ends: the order where its curves come apart) and, where two would come closer than a
// line of their text, are moved apart by as little as they can (spread_apart). The commands fix the
// frame (its top, bottom and right margins, the room for the labels, and the y range), since the
// labels' spacing is measured in it.
struct CurveLabel {
  std::string text;          // gnuplot enhanced text, e.g. "μ = 0.002"
  std::string rgb;           // its curve's colour, "#rrggbb" or a gnuplot colour name
  std::vector<double> x, y;  // the curve as drawn, in the plot's units (NaN: not drawn there); no finite point: no label
};
struct LabelFrame {
  int width = 0, height = 0;  // the figure (px)
  double font_px = 0;         // the terminal's 9 pt font (Report::font_px)
  double ylo = 0, yhi = 1;    // the linear y range, which the commands set
  double top_px = 0;          // px above the frame kept free (a legend across the top, legend_across_top's BELOW)
};
inline constexpr double curve_label_pt = 8;  // the labels' font (pt at print size; the key's is 9)
inline constexpr int curve_label_tag = 200;  // the labels' and leaders' tags (legend_across_top uses 100 on)
std::string curve_labels(const std::vector<CurveLabel>& curves, const LabelFrame& frame);
// Positions for label centres wanted at Y (ascending), at least GAP apart in that order and within
// [LO, HI] where they fit (centred on the middle where they do not), the sum of the squared moves
// the least: the order-keeping (isotonic) fit of y_i - i GAP, clamped, plus i GAP.
std::vector<double> spread_apart(const std::vector<double>& y, double gap, double lo, double hi);

// The fits of one panel (text, colour) as labels in its top right corner, where the falling data
// leave room; a panel's plot is followed by `unset label`.
std::string fit_labels(const std::vector<std::pair<std::string, std::string>>& fits);

// A tic step for an axis spanning SPAN that leaves at most MAX_INTERVALS steps across it (at least
// one): the smallest of 1, 2, 2.5, 5 times a power of ten that does
double tic_step(double span, double max_intervals);

// A power of ten to divide a quantity by, so that its tick labels stay short at print size: 10^k,
// k the decade of MAX_ABS, where that is outside 0.1 .. 999 (else 1); TEXT goes before the unit in
// the axis label ("10^{-7} k/d").
struct DecadeScale {
  double factor = 1;
  std::string text;
};
DecadeScale decade_scale(double max_abs);

inline std::string nan_or(double v) { return std::isfinite(v) ? fmt(v, 9) : std::string("NaN"); }
// one symbol per F_app (filled, open, its name), cycling beyond six forces
inline constexpr int filled_pt[] = {7, 5, 9, 11, 13, 15}, open_pt[] = {6, 4, 8, 10, 12, 14};
inline constexpr const char* pt_name[] = {"circles", "squares", "triangles", "inverted triangles", "diamonds", "pentagons"};

class Report {
 public:
  explicit Report(const fs::path& root);  // reads summary.json and every analysed point's run.json (report.cpp)
  // a single run's report: ROOT is the run directory itself, SUMMARY its one row
  Report(const fs::path& root, SweepSummary summary, bool single_run);

  ReportResult build();

 private:
  // one function per figure of the report (each adds its Figure to figures_)
  void fig02_snapshots();
  void fig03_xy_maps();
  void fig04_profiles_mu();
  void fig05_profiles_force();
  void fig06_rho_z_maps();
  void fig07_boussinesq();
  void fig08_fwhm();
  void fig09_angular_scan();
  void fig10_theta_profile();
  void fig11_xi();
  void fig12_power_laws();
  std::string fig12_collapse(std::vector<std::string>& files, std::string& ftext, const std::string& x_axis);  // the collapse panel's gnuplot commands
  void find_phase_boundary();
  void fig13_14_phase(Figure f, const std::string& column, const std::string& title_text, const std::string& plain_name, bool shows_xi);
  void fig15_xi_vs_sliding_radius();
  void fig16_slid_fraction();
  void fig17_collapse();
  void fig18_mechanism();
  void fig19_sensitivity();
  void fig20_dilatation_residual();
  void fig21_radial_load();
  void fig22_slid_map();
  void fig23_box_size();
  // The rows Fig. 23 compares across boxes (fig_box_size.cpp): a combined directory's
  // all_points.csv (every input's points), else the summary's points; SOURCE says which
  struct BoxRow {
    double mu = 0, force = 0;
    int input = 0;                    // the input's index in combined.json (0 outside a combine)
    std::map<std::string, double> v;  // summary.csv's columns by name
  };
  std::vector<BoxRow> box_rows(std::string* source) const;
  // the (rho, z) maps of Figs. 6 and 20 (fig_maps.cpp)
  struct RhoZMaps {
    int width = 0, height = 0;
    std::string body;
    std::vector<std::string> files;
    double largest = 0;  // the largest |value| beyond r_min over the panels
    double scale = 0;    // the colour scale's end: LARGEST, or SCALE_BY's largest
  };
  using RhoZValue = std::function<double(const Point&, const CsvTable&, std::size_t)>;
  // What a figure draws over the maps (Fig. 22): a legend across the top, and per panel K more
  // plot items (", ...", clipped to the map's frame) and text after its title; COLUMNS at most
  // (fewer than three: room for a longer title)
  struct RhoZOverlay {
    int columns = 3;
    std::vector<LegendEntry> legend;
    std::function<std::string(std::size_t k)> items, title;
  };
  RhoZMaps rho_z_maps(const std::string& name, const std::vector<const Point*>& pick, const RhoZValue& value, const std::string& cblabel,
                      const std::string& what, bool arcs, const RhoZValue* scale_by, const RhoZOverlay* overlay = nullptr);
  std::vector<const Point*> rho_z_pick() const;
  // the point Figs. 11 and 19 read xi off (fig_scan.cpp), and the caption's words on why it
  const Point* xi_point() const;
  std::string xi_point_text(const Point& p) const;
  ReportResult write_index();
  void write_header(std::ostream& h) const;  // N, versions, date, the configuration, the sweep's name
  void write_headline(std::ostream& h) const;  // the headline exponents of a sweep (none for one run)
  std::string sweep_name() const;            // the sweep directory as a relative path (its name)

  // the bottom-layer profiles of a list of points (Figs. 4, 5, 7)
  // PER_FORCE: each profile over its F_app (sigma / F_app), so profiles of different forces compare in shape
  void profiles(Figure f, const std::vector<const Point*>& pts, const std::string& key_of, bool with_boussinesq, const std::string& caption,
                bool per_force = false);
  // the point that shows the angular construction (Figs. 9, 10): mu nearest 0.05 at the largest F_app
  // the point of Figs. 9-10: at the largest F_app, the friction nearest the paper's mu = 0.05 among
  // the anisotropic points (xi_mu > 0: Fig. 10 averages their anisotropic layers), else among all
  const Point* scan_point() const {
    const Point* best = nullptr;
    double dist = 1e300;
    for (bool aniso : {true, false}) {
      for (const auto& p : points_) {
        if (p.force != fmax() || (aniso && !(p.row.xi_mu > 0))) continue;
        const double d = p.mu == 0 ? 1e200 : std::fabs(std::log(p.mu / 0.05));
        if (!best || d < dist) dist = d, best = &p;
      }
      if (best) return best;
    }
    return nullptr;
  }
  void missing(Figure f, const std::string& why) {
    f.missing = why;
    figures_.push_back(f);
  }
  void use(Figure f, const std::vector<std::string>& files) {
    data_[f.name] = files;
    figures_.push_back(f);
  }
  std::string point_list(const std::vector<const Point*>& v) const {
    std::string s;
    for (const Point* p : v) s += (s.empty() ? "" : "; ") + plain(*p);
    return s;
  }

  // the points for which keep(p) holds, ordered by `by`
  template <class Keep, class By>
  std::vector<const Point*> points_where(Keep keep, By by) const {
    std::vector<const Point*> v;
    for (const auto& p : points_)
      if (keep(p)) v.push_back(&p);
    std::sort(v.begin(), v.end(), [&](auto a, auto b) { return by(*a) < by(*b); });
    return v;
  }
  // points at force f, by friction; at friction mu, by force
  std::vector<const Point*> at_force(double f) const {
    return points_where([f](const Point& p) { return p.force == f; }, [](const Point& p) { return p.mu; });
  }
  std::vector<const Point*> at_friction(double mu) const {
    return points_where([mu](const Point& p) { return p.mu == mu; }, [](const Point& p) { return p.force; });
  }
  // the friction of the sweep nearest `mu` (log distance; 0 only matches 0)
  double nearest_mu(double mu) const {
    double best = -1, dist = 1e300;
    for (const auto& p : points_) {
      const double d = (mu == 0 || p.mu == 0) ? (mu == p.mu ? 0 : 1e200) : std::fabs(std::log(p.mu / mu));
      if (d < dist) dist = d, best = p.mu;
    }
    return best;
  }
  const Point* find(double mu, double f) const {
    for (const auto& p : points_)
      if (p.mu == mu && p.force == f) return &p;
    return nullptr;
  }
  double fmax() const { return forces_.empty() ? 0 : forces_.back(); }
  // for gnuplot titles (enhanced text) and for plain text (captions, data headers, messages)
  std::string label(const Point& p) const { return "μ = " + fmt(p.mu) + ", F_{app} = " + fmt(p.force); }
  std::string plain(const Point& p) const { return "mu = " + fmt(p.mu) + ", F_app = " + fmt(p.force); }

  // writes the data file NAME (a one-line # HEADER, then body) in the report directory; returns NAME
  std::string dat(const std::string& name, const std::string& header, const std::function<void(std::ostream&)>& body);

  // The width a figure is laid out to be printed at: a journal's single column (3.4 in) or its
  // double column (7 in). render scales the fonts (and lines) so that a font of F pt in the
  // script prints at F pt at that width.
  enum class Print { single_column, double_column };
  static double print_inches(Print p) { return p == Print::single_column ? 3.4 : 7.0; }
  // the png terminal's fontscale for a figure WIDTH px wide printed at P (render); its points are
  // drawn 0.6 times that larger than gnuplot's default
  static double png_scale(int width, Print p) { return width / (96.0 * print_inches(p)); }
  // the px of the terminal's 9 pt font in such a figure
  static double font_px(int width, Print p) { return 9 * 96.0 / 72 * png_scale(width, p); }

  // the svg terminal's fonts are set at this fraction of their size, and drawn at their size by its
  // fontscale (render): its line height over cairo's, so that the svg is laid out as the png
  static constexpr double svg_metric = 1.164 / 1.5;
 public:
  static constexpr double svg_metric_for_tests() { return svg_metric; }
 private:
  // writes NAME.gp (png and svg from the same commands) and runs gnuplot
  void render(Figure& f, int width, int height, Print print, const std::string& body);

  fs::path root_, out_;
  SweepSummary summary_;
  bool single_run_ = false;  // root_ is one run's directory (report RUN_DIR), not a sweep's
  bool combined_ = false;    // root_ is greenpack combine's output (combined.json): points under its inputs' points/
  std::vector<std::string> combined_inputs_;  // their names, as combined.json lists them
  std::size_t combined_points_ = 0;           // the summary's points (those found with their run.json are points_)
  std::vector<Point> summary_points_;         // a combine's every point, found or not (no run record where not found)
  void set_forces();                          // forces_ from points_
  std::vector<Point> points_;
  std::vector<double> forces_;
  std::vector<Figure> figures_;
  std::map<std::string, std::vector<std::string>> data_;  // figure name -> data files
  // the anisotropic/isotropic boundary of the phase diagrams (find_phase_boundary)
  double mu_floor_ = 1e-3;                          // where mu = 0 is drawn
  // per F_app whose series crosses: the last friction with xi_mu > 0 (0 for mu = 0) and the first with
  // xi_mu = 0; the boundary lies between them and is drawn at their geometric mean
  struct PhaseBracket {
    double force, mu_aniso, mu_iso;
    double drawn_at(double mu_floor) const { return std::sqrt((mu_aniso > 0 ? mu_aniso : mu_floor) * mu_iso); }
  };
  std::vector<PhaseBracket> boundary_;
  std::string boundary_file_, boundary_text_;
  // the brackets' midpoints (mu > 0) fitted as mu_c = C F_app^s (PowerLaw's exponent is -s), and
  // their geometric-mean mu_c / F_app: the boundary's x = mu / F_app if s = 1 (NaN without one)
  PowerLaw boundary_fit_;
  double boundary_x_ = 0;
  std::string collapse_caption_;
  // the response's name in labels (gnuplot) and captions: sigma_zz - <sigma_zz>, or sigma_zz where
  // every point was analysed with analysis.background = keep
  std::string zz_label_ = "σ_{zz} - <σ_{zz}>", zz_text_ = "sigma_zz - <sigma_zz>";  // Fig. 12's sentence on its collapse panel (fig12_collapse)
};

}  // namespace greenpack::report_detail
