// The report's infrastructure: reading the sweep (summary.json, each point's run.json), writing the .dat files and
// .gp scripts and running gnuplot, and index.html (header, table, one entry per figure); the figures are in fig_*.cpp.
#include "report/report.hpp"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/process.hpp"
#include "io/atomic_file.hpp"
#include "io/json_file.hpp"
#include "report/escape.hpp"
#include "report/report_figures.hpp"
#include "greenpack_version.hpp"

namespace greenpack {

namespace report_detail {

Report::Report(const fs::path& root) : Report(root, read_sweep_summary(root.string()), false) {}

Report::Report(const fs::path& root, SweepSummary summary, bool single_run)
    : root_(root), out_(root / "report"), summary_(std::move(summary)), single_run_(single_run) {
  // greenpack combine's output: each point's dir is INPUT/its dir, its run directory INPUT's
  // points/ as combined.json records the input (path, absolute; dir, as it was named)
  std::map<std::string, std::vector<fs::path>> input_roots;
  if (!single_run && fs::exists(root / "combined.json")) {
    combined_ = true;
    try {
      const json c = read_json_file((root / "combined.json").string(), "combined.json");
      if (c.contains("inputs") && c["inputs"].is_array())
        for (const json& in : c["inputs"]) {
          if (!in.is_object() || !in.contains("name") || !in["name"].is_string()) continue;
          auto& roots = input_roots[in["name"].get<std::string>()];
          // path: relative to this directory (or absolute); dir: as given to combine, from where it ran
          if (in.contains("path") && in["path"].is_string() && !in["path"].get<std::string>().empty()) {
            const fs::path p = in["path"].get<std::string>();
            roots.push_back(p.is_absolute() ? p : root / p);
          }
          if (in.contains("dir") && in["dir"].is_string() && !in["dir"].get<std::string>().empty()) roots.push_back(in["dir"].get<std::string>());
          combined_inputs_.push_back(in["name"].get<std::string>());
        }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "greenpack: warning: %s; the points' run directories are not looked for\n", e.what());
    }
  }
  auto plain_name = [](const std::string& d) { return !d.empty() && d.find('/') == std::string::npos && d.rfind('.', 0) != 0; };
  for (const SummaryPoint& r : summary_.points) {
    Point p;
    p.mu = r.friction;
    // the F_app a point is labelled and grouped by: its target, or, at a fixed swelling (no
    // target), the F_app it measured
    p.force = r.force_target > 0 || !std::isfinite(r.apparent_force) ? r.force_target : r.apparent_force;
    p.row = r;
    if (combined_) {
      const std::size_t slash = r.dir.find('/');
      if (slash == std::string::npos || !plain_name(r.dir.substr(0, slash)) || !plain_name(r.dir.substr(slash + 1)))
        throw Error((root / "summary.json").string() + ": a point whose dir is not INPUT/a plain directory name");
      ++combined_points_;
      const auto it = input_roots.find(r.dir.substr(0, slash));
      if (it == input_roots.end()) {
        summary_points_.push_back(std::move(p));  // drawn by the figures of the summary alone
        continue;
      }
      for (const fs::path& in : it->second)
        if (fs::exists(in / "points" / r.dir.substr(slash + 1) / "run.json")) {
          p.dir = in / "points" / r.dir.substr(slash + 1);
          break;
        }
      if (p.dir.empty()) {
        summary_points_.push_back(std::move(p));  // drawn by the figures of the summary alone
        continue;
      }
    } else {
      if (!single_run && !plain_name(r.dir)) throw Error((root / "summary.json").string() + ": a point whose dir is not a plain directory name");
      p.dir = single_run ? root : root / "points" / r.dir;
    }
    if (!fs::exists(p.dir / "run.json")) continue;
    try {
      p.run = read_run_record(p.dir.string());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "greenpack: warning: %s; the point is left out of the report\n", e.what());
      if (combined_) summary_points_.push_back(Point{p.mu, p.force, {}, p.row, {}});
      continue;
    }
    if (!p.run.analysis) {  // not analysed
      if (combined_) summary_points_.push_back(Point{p.mu, p.force, {}, p.row, {}});
      continue;
    }
    if (combined_) summary_points_.push_back(p);
    points_.push_back(std::move(p));
  }
  fs::create_directories(out_);
  std::set<std::string> background;
  for (const auto& p : points_) {
    const json& st = p.analysis().detail.contains("settings") ? p.analysis().detail["settings"] : json();
    background.insert(st.is_object() ? st.value("background", std::string("subtract")) : std::string("subtract"));
  }
  if (background.size() == 1 && *background.begin() == "keep") {
    zz_label_ = "σ_{zz}";
    zz_text_ = "sigma_zz (the box mean kept: analysis.background = keep)";
  } else if (background.size() > 1) {
    zz_label_ = "σ_{zz} (- <σ_{zz}> where subtracted)";
    zz_text_ = "sigma_zz (less its box mean <sigma_zz> at the points analysed with analysis.background = subtract)";
  }
  set_forces();
}

void Report::set_forces() {
  forces_.clear();
  for (const auto& p : points_) forces_.push_back(p.force);
  std::sort(forces_.begin(), forces_.end());
  forces_.erase(std::unique(forces_.begin(), forces_.end()), forces_.end());
}

std::string Report::dat(const std::string& name, const std::string& header, const std::function<void(std::ostream&)>& body) {
  write_file_atomically((out_ / name).string(), [&](std::ostream& o) {
    std::string h = header;  // one comment line, whatever the text holds
    for (char& c : h)
      if (c == '\n' || c == '\r') c = ' ';
    o << "# " << h << "\n";
    o.precision(9);
    body(o);
  });
  return name;
}

// writes NAME.gp (png and svg from the same commands) and runs gnuplot
void Report::render(Figure& f, int width, int height, Print print, const std::string& body) {
  const std::string gp = f.name + ".gp";
  // pngcairo draws 1 pt as 96/72 px, so a W px wide image printed P in wide shows a font of F pt
  // at 96 F P / W pt: fontscale W / (96 P) makes that F. The svg terminal draws 1 pt as 1 px (its
  // font-size is in the viewBox's units), so it takes 4/3 of that. Lines scale by the same
  // factor times 2/3, so a width-1 line prints at 0.5 pt, and the png's points by 0.6 of it (the svg
  // terminal has no point scale).
  const double inches = print_inches(print);
  const double png_scale = Report::png_scale(width, print), svg_scale = png_scale * 4.0 / 3.0;
  char term[256];
  std::ostringstream o;
  o << "# greenpack report, Figure " << f.number << ": " << f.title << "\n"
    << "# Laid out to be printed " << fmt(inches, 2) << " in wide (" << (print == Print::single_column ? "single" : "double")
    << " column): at that width a font of F pt in this script prints at F pt.\n"
    << "# Made from the .dat files beside this script; edit and run `gnuplot " << gp << "` to restyle.\n"
    << "do for [fmt in \"png svg\"] {\n";
  // The svg terminal's fontscale scales the text it writes but not the sizes gnuplot lays the
  // figure out by (the margins, the offsets of sub- and superscripts), and its line height is
  // 1.5 times the font size where cairo's is 1.164 times: so there the fonts are set at
  // svg_metric = 1.164 / 1.5 of their size, which lays the figure out as the png is, and fontscale
  // 1 / svg_metric draws their text at its size. Every `font ',N'` of the body goes through
  // font_scale (1 for the png, whose fontscale scales both).
  std::snprintf(term, sizeof term,
                "  if (fmt eq \"png\") { font_scale = 1; set terminal pngcairo size %d,%d enhanced font \"Sans,9\" fontscale %.6f linewidth %.4f pointscale %.4f } ",
                width, height, png_scale, png_scale * 2.0 / 3.0, png_scale * 0.6);
  o << term;
  std::snprintf(term, sizeof term,
                "else { font_scale = %.6f; set terminal svg size %d,%d enhanced font sprintf(\"Sans,%%g\", 9 * font_scale) fontscale %.6f linewidth %.4f background rgb \"white\" }\n",
                svg_scale * svg_metric, width, height, 1 / svg_metric, png_scale * 2.0 / 3.0);
  // (a string variable per size: `set tics font` takes a variable, not an expression)
  static const std::regex font_size(R"(font ',([0-9]+)(\.[0-9]+)?')");
  std::set<std::string> sizes;
  for (auto it = std::sregex_iterator(body.begin(), body.end(), font_size); it != std::sregex_iterator(); ++it)
    sizes.insert((*it)[1].str() + (*it)[2].str());
  o << term;
  for (const std::string& n : sizes) {
    std::string var = "font_" + n;
    std::replace(var.begin(), var.end(), '.', '_');
    o << "  " << var << " = sprintf(\",%g\", " << n << " * font_scale)\n";
  }
  std::string scaled = body;
  for (const std::string& n : sizes) {
    std::string var = "font_" + n;
    std::replace(var.begin(), var.end(), '.', '_');
    const std::string from = "font '," + n + "'";
    for (std::size_t at = scaled.find(from); at != std::string::npos; at = scaled.find(from, at + var.size()))
      scaled.replace(at, from.size(), "font " + var);
  }
  o << "  set output sprintf(\"" << f.name << ".%s\", fmt)\n"
    << "  reset\n" << scaled << "\n  unset multiplot\n  unset output\n}\n";
  write_file_atomically((out_ / gp).string(), [&](std::ostream& out) { out << o.str(); });
  // no shell: gnuplot runs with this argument vector in the report directory
  const int rc = run_program({"gnuplot", gp}, (out_ / (f.name + ".log")).string(), out_.string());
  if (rc != 0) {
    std::ifstream log(out_ / (f.name + ".log"));
    std::stringstream s;
    s << log.rdbuf();
    throw Error("gnuplot failed on " + (out_ / gp).string() + " (is Debian gnuplot-nox installed?): " + s.str());
  }
  fs::remove(out_ / (f.name + ".log"));
}

namespace {

// the paper's figure a report figure reproduces (Cakir & Silbert numbering)
std::string paper_figure(int number) { return number >= 2 && number <= 14 ? "Paper Fig. " + std::to_string(number) : "Not in the paper"; }

}  // namespace

std::string Report::sweep_name() const {
  fs::path p = root_.lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p.is_relative() ? p.string() : p.filename().string();
}

void Report::write_header(std::ostream& h) const {
  std::set<std::string> n, versions, box;
  for (const auto& p : points_) {
    n.insert(fmt(double(p.run.particles), 12));
    box.insert(fmt(p.run.box_length, 4) + " d");
    versions.insert(p.run.version + (p.run.commit.empty() ? "" : " (commit " + p.run.commit + ")"));
  }
  auto join = [](const std::set<std::string>& v) {
    std::string o;
    for (const auto& x : v) o += (o.empty() ? "" : ", ") + x;
    return o.empty() ? std::string("not recorded") : o;
  };
  char date[32] = "";
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  h << "<p>" << (single_run_ ? "Run" : "Sweep") << " <code>" << html_escape(sweep_name()) << "</code>, " << points_.size()
    << (points_.size() == 1 ? " analysed point" : " analysed points") << ". N = " << html_escape(join(n))
    << " particles in a periodic cube of side L = " << html_escape(join(box)) << "; points computed by greenpack " << html_escape(join(versions)) << "; report written by greenpack " << version << " (commit " << html_escape(build_commit()) << ") on " << date
    << ". Figures follow the numbering of Cakir &amp; Silbert (each caption names the paper's figure); each is rendered by gnuplot from the "
       ".dat files and the .gp script linked under it. "
    << (single_run_ ? "The run's record: <a href=\"../run.json\">run.json</a>; the figures that need several points (a sweep) say so.</p>\n"
                    : "Summary table: <a href=\"../summary.csv\">summary.csv</a>, <a href=\"../summary.json\">summary.json</a>.</p>\n");
  if (combined_) {
    std::string inputs;
    for (const auto& n : combined_inputs_) inputs += (inputs.empty() ? "" : ", ") + n;
    h << "<p>A combined summary (<code>greenpack combine</code>, <a href=\"../combined.json\">combined.json</a>) of " << html_escape(inputs)
      << ": per (mu, F_app) the point of the largest box. " << points_.size() << " of its " << combined_points_
      << " points were found with their run directories (under the inputs' <code>points/</code>); the figures drawn from a point's fields "
         "show those only, the others say what they lack."
      << (fs::exists(root_ / "all_points.csv") ? " Every input's points, the smaller boxes' too: <a href=\"../all_points.csv\">all_points.csv</a> (Figure 23)." : "")
      << "</p>\n";
  }
  // the configuration: the sweep's (sweep.json), else the first point's
  json cfg;
  std::ifstream in(root_ / "sweep.json");
  try {
    json sj;
    if (in) in >> sj;
    if (sj.is_object() && sj.contains("config") && sj["config"].is_object()) cfg = sj["config"];
  } catch (const std::exception&) {
  }
  if (cfg.is_null() && !points_.empty()) cfg = points_.front().run.config;
  if (!cfg.is_object()) return;
  if (single_run_)
    h << "<p>The point comes from <code>greenpack run -o " << html_escape(sweep_name()) << "</code> with this configuration:</p>\n"
                                                                                          "<table><caption>Configuration</caption>\n";
  else if (combined_)
    h << "<p>The configuration of the first point found (the inputs' may differ in their packing, grid and sweep):</p>\n"
         "<table><caption>Configuration</caption>\n";
  else
    h << "<p>The points come from <code>greenpack sweep CONFIG.toml -o " << html_escape(sweep_name())
      << "</code> with this configuration (each point's friction and F_app from sweep.friction and sweep.force):</p>\n"
         "<table><caption>Configuration</caption>\n";
  for (const char* sect : {"packing", "perturbation", "contact", "sweep", "relaxation", "cg", "analysis"}) {
    if (!cfg.contains(sect) || !cfg[sect].is_object()) continue;
    std::string row;
    for (const auto& [k, v] : cfg[sect].items()) {
      // each point's own friction and F_app come from sweep.friction and sweep.force, not these
      if (!v.is_primitive() ||
          (!single_run_ && ((std::string(sect) == "contact" && k == "friction") || (std::string(sect) == "perturbation" && k == "force"))))
        continue;
      row += (row.empty() ? "" : ", ") + k + " = " + (v.is_string() ? v.get<std::string>() : v.is_number() ? fmt(v.get<double>(), 6) : v.dump());
    }
    h << "<tr><th>" << sect << "</th><td>" << html_escape(row) << "</td></tr>\n";
  }
  h << "</table>\n";
}

// The headline exponents (docs/definitions.md, "Headline estimators"): value +- statistical +-
// estimator spread, with the window and the box, against x and per F_app series.
void Report::write_headline(std::ostream& h) const {
  if (single_run_) return;
  std::vector<std::pair<std::string, const std::map<std::string, HeadlineRecord>*>> rows;
  rows.push_back({"against x = mu/F_app (F_app &le; " + fmt(summary_.collapse.force_max) + ")", &summary_.collapse.headline});
  for (const auto& s : summary_.per_force) rows.push_back({"against mu at F_app = " + fmt(s.force), &s.headline});
  h << "<table><caption>Headline exponents: xi_cross (alpha) and theta_mu (beta), &plusmn; statistical &plusmn; the spread of the "
       "other xi estimators over the same window (theta_mu has no other estimator) (the paper: alpha = 0.5 &plusmn; 0.06, beta = 0.37 &plusmn; 0.07)</caption>\n"
       "<tr><th>fit</th><th>alpha</th><th>window</th><th>beta</th><th>window</th></tr>\n";
  auto cell = [](const std::map<std::string, HeadlineRecord>& m, const char* k, bool value) {
    const auto it = m.find(k);
    if (it == m.end()) return std::string("&ndash;");
    const HeadlineRecord& r = it->second;
    if (!r.fit.valid) return value ? std::string("no fit") : html_escape(r.fit.reason);
    if (!value) return fmt(r.fit.mu_lo, 3) + " &ndash; " + fmt(r.fit.mu_hi, 3) + ", " + std::to_string(r.fit.points) + " points, N = " + fmt(r.particles_lo, 8) +
                       (r.particles_hi != r.particles_lo ? " to " + fmt(r.particles_hi, 8) : "");
    char b[128];
    if (std::isfinite(r.spread)) std::snprintf(b, sizeof b, "%.3f &plusmn; %.3f &plusmn; %.3f", r.fit.exponent, r.fit.exponent_error, r.spread);
    else std::snprintf(b, sizeof b, "%.3f &plusmn; %.3f", r.fit.exponent, r.fit.exponent_error);
    return std::string(b);
  };
  for (const auto& [what, m] : rows)
    h << "<tr><td>" << what << "</td><td>" << cell(*m, "alpha", true) << "</td><td>" << cell(*m, "alpha", false) << "</td><td>"
      << cell(*m, "beta", true) << "</td><td>" << cell(*m, "beta", false) << "</td></tr>\n";
  h << "</table>\n";
}

ReportResult Report::write_index() {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>greenpack report</title>\n"
       "<style>body{font-family:sans-serif;max-width:1200px;margin:2em auto;color:#222}figure{margin:2em 0;border-top:1px solid #ccc;padding-top:1em}"
       "img{max-width:100%}figcaption{font-size:0.95em}.missing{color:#a33}table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 6px;font-size:0.85em}"
       ".paper{font-weight:bold}code{background:#f4f4f4}</style>\n</head><body>\n<h1>greenpack report</h1>\n";
  write_header(h);
  // the points: a title and units, "&mdash;" where a length or angle does not exist (an isotropic
  // response has no crossover), box-limited values marked
  h << "<table><caption>The points: lengths in d, F_app in k d, angles in degrees; &mdash;: isotropic from r_min on (no cone, "
       "no crossover); *: box-limited (a box 8&times; larger would move it by more than 1 %); spans: the cone reaches the scan limit</caption>\n"
       "<tr><th>mu</th><th>F_app target</th><th>F_app</th><th>x = mu/F_app</th><th>response</th><th>xi_mu (d)</th><th>xi_cross (d)</th>"
       "<th>theta_mu (deg)</th><th>R_s (d)</th><th>Delta/Delta_B</th></tr>\n";
  for (const auto& p : points_) {
    auto cell = [](double v) { return std::isfinite(v) ? fmt(v, 4) : std::string("&ndash;"); };
    const bool isotropic = p.row.xi_mu == 0;
    auto length = [&](double v, const char* flag) {
      if (isotropic) return std::string("&mdash;");
      return cell(v) + (row_flag(p, flag) ? "*" : "");
    };
    h << "<tr><td>" << fmt(p.mu) << "</td><td>" << fmt(p.force) << "</td><td>" << cell(p.row.apparent_force) << "</td><td>"
      << cell(p.row.mu_over_force) << (p.row.in_collapse_window.value_or(true) ? "" : " (outside the collapse window)") << "</td><td>"
      << (p.row.response ? html_escape(*p.row.response) : "") << "</td><td>"
      << (p.row.spans_domain.value_or(false) ? "spans (" + cell(p.row.xi_mu) + ")" : length(p.row.xi_mu, "box_limited")) << "</td><td>"
      << length(p.row.xi_cross, "xi_cross_box_limited") << "</td><td>" << length(p.row.theta_mu, "theta_box_limited") << "</td><td>"
      << (p.slid_not_recorded() ? std::string("not recorded") : cell(p.row.R_s)) << (row_flag(p, "R_s_box_limited") ? "*" : "") << "</td><td>" << cell(p.row.fwhm_ratio) << "</td></tr>\n";
  }
  h << "</table>\n";
  // the contents: every figure by its heading, drawn or not
  h << "<nav><h2>Figures</h2><ul class=\"toc\">\n";
  for (const auto& f : figures_)
    h << "<li><a href=\"#" << html_escape(f.name) << "\">Figure " << f.number << ": " << html_escape(f.title) << "</a>"
      << (f.missing.empty() ? "" : " (not drawn)") << "</li>\n";
  h << "</ul></nav>\n";
  write_headline(h);
  ReportResult res;
  for (const auto& f : figures_) {
    h << "<figure id=\"" << html_escape(f.name) << "\">\n<h2>Figure " << f.number << ": " << html_escape(f.title) << "</h2>\n";
    if (!f.missing.empty()) {
      h << "<p class=\"missing\">" << html_escape(paper_figure(f.number)) << ". Not drawn: " << html_escape(f.missing) << ".</p>\n</figure>\n";
      ++res.missing;
      continue;
    }
    ++res.figures;
    const std::string n = html_escape(f.name);
    h << "<img src=\"" << n << ".png\" alt=\"Figure " << f.number << "\">\n<figcaption><span class=\"paper\">" << html_escape(paper_figure(f.number))
      << ".</span> " << html_escape(f.caption) << "<br>Reproduce: <code>greenpack report " << html_escape(sweep_name()) << "</code> (from the points), "
      << "or <code>gnuplot " << n << ".gp</code> in this directory (from the .dat files)"
      << "<br>Files: <a href=\"" << n << ".svg\">SVG</a>, <a href=\"" << n << ".gp\">" << n << ".gp</a>";
    for (const auto& d : data_[f.name]) h << ", <a href=\"" << html_escape(d) << "\">" << html_escape(d) << "</a>";
    h << "</figcaption>\n</figure>\n";
  }
  // records whether every figure loaded (read by the headless-browser test)
  h << "<script>window.addEventListener('load', () => { let n = 0, broken = 0; for (const i of document.images) { n++; "
       "if (!i.complete || i.naturalWidth === 0) broken++; } document.body.setAttribute('data-images', n); "
       "document.body.setAttribute('data-broken-images', broken); });</script>\n";
  h << "</body></html>\n";
  const fs::path index = out_ / "index.html";
  write_file_atomically(index.string(), [&](std::ostream& o) { o << h.str(); });
  res.index = fs::absolute(index).string();
  return res;
}

ReportResult Report::build() {
  fig02_snapshots();
  fig03_xy_maps();
  fig04_profiles_mu();
  fig05_profiles_force();
  fig06_rho_z_maps();
  fig07_boussinesq();
  fig08_fwhm();
  fig09_angular_scan();
  fig10_theta_profile();
  fig11_xi();
  // the figures drawn from the summary's rows alone: in a combined directory, every point of its
  // summary (points_ holds those found with their run directories), the rest from points_
  const bool rows_only = combined_ && summary_points_.size() > points_.size();
  auto from_summary = [&](const std::function<void()>& draw) {
    if (rows_only) std::swap(points_, summary_points_), set_forces();
    draw();
    if (rows_only) std::swap(points_, summary_points_), set_forces();
  };
  from_summary([&] {
    fig12_power_laws();
    if (points_.size() >= 2) find_phase_boundary();  // the phase diagrams need two points; one run has none
    fig13_14_phase({13, "fig13_phase_xi", "phase diagram: xi_mu / L", "", ""}, "xi_mu_over_L", "ξ_μ/L (dimensionless)",
                   "xi_mu / L", true);
    fig13_14_phase({13, "fig13_phase_theta", "phase diagram: theta_mu", "", ""}, "theta_mu", "θ_μ (degrees)",
                   "theta_mu (degrees)", false);
    fig13_14_phase({14, "fig14_phase_ell", "phase diagram: ell_mu = (xi_mu / L) sin theta_mu", "", ""}, "ell_mu",
                   "ℓ_μ (dimensionless)", "ell_mu = (xi_mu / L) sin theta_mu", true);
  });
  fig15_xi_vs_sliding_radius();
  fig16_slid_fraction();
  from_summary([&] { fig17_collapse(); });
  fig18_mechanism();
  fig19_sensitivity();
  fig20_dilatation_residual();
  fig21_radial_load();
  fig22_slid_map();
  fig23_box_size();
  return write_index();
}

}  // namespace report_detail

ReportResult write_report(const std::string& sweep_dir) {
  try {
    return report_detail::Report(sweep_dir).build();
  } catch (const nlohmann::json::exception& e) {  // the checks above missed a key: still an error naming where, never a raw one
    throw Error("report of " + sweep_dir + ": a point's run.json or the summary.json has unexpected content (" + e.what() + ")");
  }
}

ReportResult write_run_report(const std::string& run_dir, const SweepSummary& one) {
  try {
    return report_detail::Report(run_dir, one, true).build();
  } catch (const nlohmann::json::exception& e) {
    throw Error("report of " + run_dir + ": its run.json has unexpected content (" + e.what() + ")");
  }
}

}  // namespace greenpack
