// The sweep report: a tiny real sweep renders every figure it has points
// for, says which it cannot draw, references only files that exist, and
// loads in headless Chromium (Debian chromium) with every image decoded.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "helpers.hpp"
#include "io/csv.hpp"
#include "io/json_file.hpp"
#include "report/report.hpp"
#include "report/report_figures.hpp"

using namespace greenpack;

namespace {

std::string figure_section(const std::string& html, int k);
std::vector<std::string> set_texts(const std::string& gp, const std::string& what);

// the numeric rows of a report .dat file's text (comment lines left out)
std::vector<std::vector<double>> dat_rows(const std::string& text) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') {
      std::istringstream l(line);
      rows.emplace_back(std::istream_iterator<double>(l), std::istream_iterator<double>());
    }
  return rows;
}

// Figure K drawn on the page, and the point its .dat DAT_NAME names ("; mu = M, F_app = F" in its
// header): the .dat's text, that point's analysis table CSV_NAME, and its measured F_app from the
// sweep D's summary
struct DrawnPoint {
  std::string dat;
  CsvTable table;
  double apparent_force = 0;
};
void drawn_point(const std::string& html, const std::string& d, int k, const std::string& dat_name, const std::string& csv_name,
                 DrawnPoint* out) {
  const std::string section = figure_section(html, k);
  ASSERT_FALSE(section.empty()) << "Figure " << k;
  EXPECT_EQ(section.find("Not drawn"), std::string::npos) << section;
  out->dat = test::slurp(d + "/report/" + dat_name);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out->dat, m, std::regex(R"(; mu = ([0-9.e-]+), F_app = ([0-9.e-]+))"))) << out->dat.substr(0, 300);
  out->table = read_csv(d + "/points/mu_" + m[1].str() + "_F_" + m[2].str() + "/analysis/" + csv_name);
  const CsvTable sum = read_csv(d + "/summary.csv");
  for (std::size_t i = 0; i < sum.rows(); ++i)
    if (sum["friction"][i] == std::stod(m[1]) && sum["force_target"][i] == std::stod(m[2])) out->apparent_force = sum["apparent_force"][i];
  ASSERT_GT(out->apparent_force, 0);
}

}  // namespace

TEST(Report, TinySweepRendersEveryFigureAndLoadsInChromium) {
  const std::string d = test::temp_dir("report") + "/sweep";
  std::filesystem::remove_all(d);
  const test::Cli r = test::run_cli("sweep --quiet -o " + d +
                                    " --jobs 2 --set packing.cells=6 --set perturbation.cluster_radius=1.2"
                                    " --set sweep.friction=0,0.1,1 --set sweep.force=0.01,0.05");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("report: "), std::string::npos) << r.out;
  const std::string html = test::slurp(d + "/report/index.html");
  // every figure 2..16 is there, drawn or explained
  for (int k = 2; k <= 23; ++k) EXPECT_NE(html.find("<h2>Figure " + std::to_string(k) + ":"), std::string::npos) << k;
  EXPECT_NE(html.find("Not drawn: no power-law fit qualifies"), std::string::npos);  // Fig. 12 on 2 mu > 0
  // Fig. 5: the profiles over their F_app, at a friction the caption names and argues for
  {
    const std::size_t a5 = html.find("<h2>Figure 5:");
    ASSERT_NE(a5, std::string::npos);
    const std::string f5 = html.substr(a5, html.find("</figure>", a5) - a5);
    EXPECT_EQ(f5.find("Not drawn"), std::string::npos) << f5;
    EXPECT_NE(f5.find("each over its F_app (sigma / F_app"), std::string::npos) << f5;
    EXPECT_TRUE(f5.find("at which the force changes the response") != std::string::npos ||
                f5.find("No friction of the sweep changes between a single and a twin peak") != std::string::npos) << f5;
    EXPECT_NE(test::slurp(d + "/report/fig05_profiles_force.gp").find("($2 / "), std::string::npos);
  }
  // Fig. 2 is shaded by r^2 |u| / <|u|>: its data say so, particle by particle
  {
    std::ifstream dat(d + "/report/fig02_snapshots_0.dat");
    std::string line;
    std::size_t rows = 0;
    while (std::getline(dat, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream in(line);
      double x, z, u, r, w;
      ASSERT_TRUE(in >> x >> z >> u >> r >> w) << line;
      EXPECT_NEAR(r, std::hypot(x, z), 1e-5 * (1 + r)) << line;
      EXPECT_NEAR(w, r * r * u, 1e-5 * (1 + std::fabs(w))) << line;
      ++rows;
    }
    EXPECT_GT(rows, 10u);
    EXPECT_NE(html.find("shaded by r^2 |u| / &lt;|u|&gt;"), std::string::npos);
  }
  // Fig. 3: every plane drawn at r_min or deeper (a shallower configured layer left out, and said so)
  {
    const std::string gp = test::slurp(d + "/report/fig03_xy_maps.gp"), f3 = figure_section(html, 3);
    ASSERT_FALSE(f3.empty());
    std::size_t planes = 0;
    for (const auto& e : std::filesystem::directory_iterator(d + "/report")) {
      const std::string n = e.path().filename().string();
      if (n.rfind("fig03_xy_maps_", 0) != 0 || n.size() < 4 || n.substr(n.size() - 4) != ".dat") continue;
      EXPECT_NE(gp.find(n), std::string::npos) << n;
      std::smatch m;
      const std::string head = test::slurp(e.path().string()).substr(0, 400);
      ASSERT_TRUE(std::regex_search(head, m, std::regex(R"(layer \(depth ([0-9.e+-]+) d\); mu = ([0-9.e-]+), F_app = ([0-9.e-]+))"))) << head;
      const auto run = nlohmann::json::parse(test::slurp(d + "/points/mu_" + m[2].str() + "_F_" + m[3].str() + "/run.json"));
      const double rmin = run["analysis"]["r_min"].get<double>();
      if (f3.find("Every layer lies inside r_min") == std::string::npos) EXPECT_GE(std::stod(m[1]) + 1e-6, rmin) << n;
      ++planes;
    }
    EXPECT_GT(planes, 0u);
  }
  // Fig. 6 in this small box: tics at least 1.8 lines of text apart (z), not gnuplot's default half-d steps
  {
    const std::string gp = test::slurp(d + "/report/fig06_rho_z_maps.gp");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(gp, m, std::regex(R"(set ytics ([0-9.e+-]+)\n)"))) << gp.substr(0, 2000);
    const double step = std::stod(m[1]);
    double zmax = 0;
    for (const auto& row : dat_rows(test::slurp(d + "/report/fig06_rho_z_maps_0.dat")))
      if (row.size() >= 2) zmax = std::max(zmax, row[1]);
    ASSERT_GT(zmax, 0);
    EXPECT_LE(zmax / step, 4.0) << "ytics " << step << " over a depth of " << zmax;
    EXPECT_GE(step, 1.0);
  }
  // the SVGs hold every axis label the PNGs do (the svg terminal once laid them out beyond the canvas)
  EXPECT_NE(test::slurp(d + "/report/fig04_profiles_mu.svg").find("ρ (d)"), std::string::npos);
  EXPECT_NE(test::slurp(d + "/report/fig06_rho_z_maps.svg").find("ρ (d)"), std::string::npos);
  // Fig. 23 (box size): one N in a sweep, said so
  EXPECT_NE(figure_section(html, 23).find("every point of a sweep has one N"), std::string::npos) << figure_section(html, 23);
  // Fig. 19: xi at Fig. 11's point read with the tolerance and r_min changed, the point's own xi_sensitivity.csv
  {
    DrawnPoint pt;
    ASSERT_NO_FATAL_FAILURE(drawn_point(html, d, 19, "fig19_sensitivity_tolerance.dat", "xi_sensitivity.csv", &pt));
    const CsvTable& t = pt.table;
    const std::vector<std::vector<double>> rows = dat_rows(pt.dat);
    ASSERT_EQ(rows.size(), 5u) << pt.dat;
    const double factors[] = {0.5, 0.75, 1, 1.5, 2};
    for (std::size_t k = 0; k < 5; ++k) {
      ASSERT_EQ(rows[k].size(), 5u);
      EXPECT_NEAR(rows[k][0], factors[k] * 0.05, 1e-12);
      EXPECT_NEAR(rows[k][1], t["xi_mu"][k], 1e-6 * (1 + t["xi_mu"][k]));
      EXPECT_NEAR(rows[k][3], t["xi_cross"][k], 1e-6 * (1 + t["xi_cross"][k]));
    }
  }
  // Fig. 20: r^2 (sigma - sigma_ref) / F_app from the point's rho_z_map.csv, the reference's column beside the measured one
  {
    DrawnPoint pt;
    ASSERT_NO_FATAL_FAILURE(drawn_point(html, d, 20, "fig20_dilatation_residual_0.dat", "rho_z_map.csv", &pt));
    const std::string& dat = pt.dat;
    const CsvTable& t = pt.table;
    const double F = pt.apparent_force;
    std::map<std::pair<double, double>, double> expected;
    for (std::size_t i = 0; i < t.rows(); ++i)
      expected[{t["rho"][i], t["z"][i]}] = (t["rho"][i] * t["rho"][i] + t["z"][i] * t["z"][i]) * (t["sigma_zz"][i] - t["dilatation_reference"][i]) / F;
    std::istringstream in(dat);
    std::size_t checked = 0;
    for (std::string line; std::getline(in, line);) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream l(line);
      double rho, z;
      std::string v;
      ASSERT_TRUE(l >> rho >> z >> v) << line;
      if (rho <= 0 || v == "nan" || v == "NaN" || v == "-nan") continue;
      double best = 1e300, want = 0;  // the csv row of this bin (the .dat prints 9 digits)
      for (const auto& [k, e] : expected)
        if (std::fabs(k.first - rho) + std::fabs(k.second - z) < best) best = std::fabs(k.first - rho) + std::fabs(k.second - z), want = e;
      ASSERT_LT(best, 1e-6) << line;
      EXPECT_NEAR(std::stod(v), want, 1e-6 * (1 + std::fabs(want))) << line;
      ++checked;
    }
    EXPECT_GT(checked, 10u);
  }
  // Fig. 21: F_rad R / (4 F_app P(R)) from the point's radial_force.csv
  {
    DrawnPoint pt;
    ASSERT_NO_FATAL_FAILURE(drawn_point(html, d, 21, "fig21_radial_load_0.dat", "radial_force.csv", &pt));
    const std::string& dat = pt.dat;
    const CsvTable& t = pt.table;
    const double F = pt.apparent_force;
    std::istringstream in(dat);
    std::size_t i = 0;
    for (std::string line; std::getline(in, line);) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream l(line);
      double R, fr, y;
      ASSERT_TRUE(l >> R >> fr >> y) << line;
      ASSERT_LT(i, t.rows());
      EXPECT_NEAR(R, t["R"][i], 1e-9);
      EXPECT_NEAR(y, t["F_rad_R_over_periodic_factor"][i] / (4 * F), 1e-7 * (1 + std::fabs(y))) << line;
      EXPECT_NEAR(t["F_rad_R"][i], t["F_rad"][i] * t["R"][i], 1e-12 * (1 + std::fabs(t["F_rad_R"][i])));
      ++i;
    }
    EXPECT_EQ(i, t.rows());
    EXPECT_GT(i, 5u);
  }
  // Fig. 22: the slid contacts over the (rho, z) map, in blocks of the point's rho_z_map.csv bins: the
  // blocks' counts are the table's, each circle's area its block's slid fraction; mu = 0 left out
  {
    DrawnPoint pt;
    ASSERT_NO_FATAL_FAILURE(drawn_point(html, d, 22, "fig22_slid_map_0_slid.dat", "rho_z_map.csv", &pt));
    const CsvTable& t = pt.table;
    double contacts = 0, slid = 0;
    for (std::size_t i = 0; i < t.rows(); ++i) contacts += t["final_contacts"][i], slid += t["slid_contacts"][i];
    std::smatch m;
    ASSERT_TRUE(std::regex_search(pt.dat, m, std::regex(R"(bins \(([0-9.e+-]+) d\))"))) << pt.dat.substr(0, 300);
    const double block = std::stod(m[1]);
    double c = 0, s = 0;
    for (const auto& row : dat_rows(pt.dat)) {
      ASSERT_EQ(row.size(), 6u);
      EXPECT_GT(row[4], 0);
      EXPECT_NEAR(row[3], row[5] / row[4], 1e-6);
      EXPECT_NEAR(row[2], 0.5 * block * std::sqrt(row[3]), 1e-5 * block);
      c += row[4], s += row[5];
    }
    EXPECT_DOUBLE_EQ(c, contacts);
    EXPECT_DOUBLE_EQ(s, slid);
    EXPECT_GT(s, 0);
    const std::string gp = test::slurp(d + "/report/fig22_slid_map.gp");
    EXPECT_NE(gp.find("'fig22_slid_map_0_slid.dat' u 1:($6 > 0 ? $2 : 1/0):3 with circles"), std::string::npos) << gp;
    EXPECT_NE(gp.find("'fig22_slid_map_0.dat' u 1:2:3 with image"), std::string::npos) << gp;
    const std::string f22 = figure_section(html, 22);
    EXPECT_NE(f22.find("mu = 0 is not drawn"), std::string::npos) << f22;
    for (int k = 0; std::filesystem::exists(d + "/report/fig22_slid_map_" + std::to_string(k) + "_slid.dat"); ++k)
      EXPECT_EQ(test::slurp(d + "/report/fig22_slid_map_" + std::to_string(k) + "_slid.dat").find("; mu = 0, "), std::string::npos) << k;
  }
  // Fig. 3's middle row is chosen by where its xi_mu ends against the layers, and says so
  {
    const std::size_t a3 = html.find("<h2>Figure 3:");
    ASSERT_NE(a3, std::string::npos);
    const std::string f3 = html.substr(a3, html.find("</figure>", a3) - a3);
    EXPECT_NE(f3.find("between the two deepest layers"), std::string::npos) << f3;
  }
  // Fig. 7 draws the periodic dilatation reference beside Boussinesq; Fig. 8 is unshifted, one series per F_app
  for (int k : {7, 8}) {
    const std::size_t a = html.find("<h2>Figure " + std::to_string(k) + ":");
    ASSERT_NE(a, std::string::npos) << k;
    const std::string fk = html.substr(a, html.find("</figure>", a) - a);
    if (fk.find("Not drawn") != std::string::npos) continue;  // (too few points of the kind in this tiny sweep)
    EXPECT_NE(fk.find(k == 7 ? "Dash-dotted: the parameter-free periodic dilatation reference" : "One series per F_app against friction, unshifted"),
              std::string::npos) << fk;
    if (k == 7) {
      EXPECT_TRUE(std::regex_search(test::slurp(d + "/report/fig07_boussinesq.gp"), std::regex(R"( u 1:\(\$4 / [0-9.e+-]+\) w l lw 1\.5 dt 4)")));
    }
  }
  // Figs. 15 and 16 draw mu = 0 apart (every contact free to slide: R_s is no friction's reach), and 16 shades r < r_min
  {
    const std::size_t a15 = html.find("<h2>Figure 15:"), a16 = html.find("<h2>Figure 16:");
    ASSERT_NE(a15, std::string::npos);
    ASSERT_NE(a16, std::string::npos);
    const std::string f15 = html.substr(a15, html.find("</figure>", a15) - a15), f16 = html.substr(a16, html.find("</figure>", a16) - a16);
    EXPECT_NE(f15.find("mu = 0 is drawn apart"), std::string::npos) << f15;
    EXPECT_EQ(f15.find("mu = 0: "), std::string::npos) << f15;  // not labelled among the friction series
    EXPECT_NE(f16.find("mu = 0 is drawn apart"), std::string::npos) << f16;
    EXPECT_NE(f16.find("Shaded: r &lt; r_min = "), std::string::npos) << f16;  // (as the page escapes it)
    const std::string gp = test::slurp(d + "/report/fig16_slid_fraction.gp");
    EXPECT_NE(gp.find("set object 1 rect from graph 0, graph 0 to first "), std::string::npos) << gp;
    EXPECT_NE(gp.find("fig16_slid_fraction_mu0_0.dat"), std::string::npos) << gp;
  }
  // Fig. 18, the mechanism, is drawn from the points' kept contact lists (output.contacts = true by default)
  const std::size_t f18 = html.find("<h2>Figure 18:");
  ASSERT_NE(f18, std::string::npos);
  EXPECT_EQ(html.substr(f18, html.find("</figure>", f18) - f18).find("Not drawn"), std::string::npos) << html.substr(f18, 600);
  {  // its R_s lines inside both panels' frames: on the r axis the two share
    const std::string gp = test::slurp(d + "/report/fig18_mechanism.gp");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(gp, m, std::regex(R"(set xrange \[([0-9.e+-]+):([0-9.e+-]+)\])"))) << gp;
    const double lo = std::stod(m[1]), hi = std::stod(m[2]);
    const std::regex mark(R"(set arrow from ([0-9.e+-]+), graph 0 to )");
    int marks = 0;
    for (auto it = std::sregex_iterator(gp.begin(), gp.end(), mark); it != std::sregex_iterator(); ++it, ++marks) {
      EXPECT_GT(std::stod((*it)[1]), lo);
      EXPECT_LT(std::stod((*it)[1]), hi);
    }
    EXPECT_GT(marks, 0);
    EXPECT_EQ(set_texts(gp, "ylabel").size(), 2u);  // one per panel
  }
  // the contents link every figure's section, and every section has its link
  const std::regex section(R"re(<figure id="([^"]+)">)re");
  int sections = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), section); it != std::sregex_iterator(); ++it, ++sections)
    EXPECT_NE(html.find("<li><a href=\"#" + (*it)[1].str() + "\">"), std::string::npos) << (*it)[1];
  EXPECT_GE(sections, 15);
  // the points' table has a title with units, and an isotropic point (mu = 1) shows no lengths: a dash, not 0
  EXPECT_NE(html.find("<caption>The points: lengths in d"), std::string::npos);
  EXPECT_NE(html.find("<tr><td>1</td><td>0.01</td>"), std::string::npos);
  const std::size_t iso = html.find("<tr><td>1</td><td>0.01</td>");
  if (iso != std::string::npos) {
    EXPECT_NE(html.substr(iso, html.find("</tr>", iso) - iso).find("&mdash;"), std::string::npos);
  }
  // the headline exponents' table: one row for x and one per F_app, each saying why it has no fit here
  EXPECT_NE(html.find("<caption>Headline exponents"), std::string::npos);
  EXPECT_NE(html.find("<td>against mu at F_app = 0.05</td><td>no fit</td>"), std::string::npos) << html.substr(html.find("Headline"), 2000);
  EXPECT_NE(html.find("<td>against x = mu/F_app (F_app &le; 0.05)</td>"), std::string::npos);
  EXPECT_EQ(html.find("{/Symbol"), std::string::npos) << "gnuplot markup in the page's text";
  // every referenced file exists and is not empty
  const std::regex ref(R"((?:src|href)=\"([^\"#][^\"]*)\")");  // files; the contents' #anchors are checked above
  std::set<std::string> refs;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), ref); it != std::sregex_iterator(); ++it) refs.insert((*it)[1]);
  int images = 0;
  for (const auto& f : refs) {
    const std::string path = d + "/report/" + f;
    ASSERT_TRUE(std::filesystem::exists(path)) << f;
    EXPECT_GT(std::filesystem::file_size(path), 0u) << f;
    images += f.size() > 4 && f.substr(f.size() - 4) == ".png";
  }
  EXPECT_GE(images, 13);
  // gnuplot scripts re-render from the kept data
  EXPECT_EQ(std::system(("cd " + d + "/report && gnuplot fig04_profiles_mu.gp").c_str()), 0);

  // headless Chromium: the page loads and every image decodes
  const std::string cmd = "timeout 120 chromium --headless=new --no-sandbox --disable-gpu --virtual-time-budget=5000 "
                          "--enable-logging=stderr --v=0 --dump-dom file://" + d + "/report/index.html 2>" + d + "/chromium.log";
  const test::Cli browser = test::run_shell(cmd);
  const std::string& dom = browser.out;
  ASSERT_EQ(browser.rc, 0) << "headless chromium failed (Debian package chromium; `make deps`)";
  EXPECT_NE(dom.find("data-images=\"" + std::to_string(images) + "\""), std::string::npos) << dom.substr(0, 400);
  EXPECT_NE(dom.find("data-broken-images=\"0\""), std::string::npos);
  const std::string log = test::slurp(d + "/chromium.log");
  EXPECT_EQ(log.find("Uncaught"), std::string::npos) << log;
  EXPECT_EQ(log.find("Failed to load resource"), std::string::npos) << log;

  // Fig. 17: the collapse on x = mu / F_app, x from summary.csv (mu / measured F_app, row by row)
  EXPECT_TRUE(std::filesystem::exists(d + "/report/fig17_collapse.png"));
  EXPECT_NE(html.find("against x = mu / F_app"), std::string::npos);
  {
    const CsvTable sum = read_csv(d + "/summary.csv");
    ASSERT_GT(sum.rows(), 0u);
    for (std::size_t i = 0; i < sum.rows(); ++i)
      EXPECT_DOUBLE_EQ(sum["mu_over_force"][i], sum["friction"][i] / sum["apparent_force"][i]) << i;
    EXPECT_TRUE(std::filesystem::exists(d + "/local_exponents.csv"));
  }

  // Fig. 11's caption is built from the recorded settings (the defaults here), not fixed numbers
  const auto fig11 = html.find("<h2>Figure 11:");
  ASSERT_NE(fig11, std::string::npos);
  const std::string f11 = html.substr(fig11, html.find("</figure>", fig11) - fig11);
  EXPECT_EQ(f11.find("Not drawn"), std::string::npos) << f11;
  EXPECT_NE(f11.find("layers of 0.5 d and angle bins of 4 degrees"), std::string::npos) << f11;
  EXPECT_NE(f11.find("max(2 combined standard errors, 0.05 sigma(r, theta_max))"), std::string::npos) << f11;
  EXPECT_NE(f11.find("xi_half = "), std::string::npos) << f11;
  EXPECT_NE(f11.find("xi_cross = "), std::string::npos) << f11;
  // its lower panel: D over sigma(r, theta_max) = sigma(r, theta_max) - sigma(r, 0) over it, beside the tolerance band
  EXPECT_NE(f11.find("Bottom, on a linear scale: D / sigma_max"), std::string::npos) << f11;
  {
    std::ifstream dat(d + "/report/fig11_xi.dat");
    std::string line;
    std::size_t rows = 0, ratios = 0;
    while (std::getline(dat, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream in(line);
      std::vector<double> v;
      std::string w;
      while (in >> w) v.push_back(w == "nan" ? std::nan("") : std::stod(w));
      ASSERT_EQ(v.size(), 10u) << line;
      ++rows;
      if (v[3] > 0) {
        // (the stresses are written to 6 digits, the ratio to 10)
        EXPECT_NEAR(v[6], (v[3] - v[2]) / v[3], 2e-6 * (1 + std::fabs(v[2] / v[3]))) << line;
        EXPECT_GT(v[7], 0) << line;  // the tolerance band over the same stress
        ++ratios;
      } else {
        EXPECT_TRUE(std::isnan(v[6])) << line;
      }
    }
    EXPECT_GT(rows, 0u);
    EXPECT_GT(ratios, 0u);
  }
  // the point shown has a finite xi_mu if the sweep has one (this box, 8.5 d wide, may not); the caption says which
  bool finite = false;
  const nlohmann::json summary = nlohmann::json::parse(test::slurp(d + "/summary.json"));  // held for the loop
  for (const auto& p : summary["points"])
    finite = finite || (p["xi_mu"].is_number() && p["xi_mu"].get<double>() > 0 && !p["spans_domain"].get<bool>());
  EXPECT_NE(f11.find(finite ? "the point with a finite xi_mu," : "no point of the sweep has a finite xi_mu"), std::string::npos) << f11;
}

namespace {

// A tiny sweep (mu = 0, 0.1, 1 at the given F_app) whose summary is given one valid fit per
// estimator and series -- the sweep has too few frictions for real ones -- and its report
// rendered from that summary, in *dir (call through ASSERT_NO_FATAL_FAILURE).
void report_with_valid_fits(const std::string& name, const std::string& forces, std::string* dir) {
  const std::string d = *dir = test::temp_dir(name) + "/sweep";
  std::filesystem::remove_all(d);
  const test::Cli r = test::run_cli("sweep --quiet -o " + d + " --jobs 2 --set packing.cells=6 --set perturbation.cluster_radius=1.2"
                                    " --set sweep.friction=0,0.1,1 --set sweep.force=" + forces);
  ASSERT_EQ(r.rc, 0) << r.out;
  auto s = nlohmann::json::parse(test::slurp(d + "/summary.json"));
  for (auto& p : s["points"])
    for (const char* k : {"xi_mu", "xi_half", "theta_mu"}) {
      if (p["friction"].get<double>() > 0) p[k] = 2.0 / std::sqrt(p["friction"].get<double>());
      p["in_fit"][k] = p["friction"].get<double>() > 0;
    }
  for (std::size_t i = 0; i < s["fits"]["per_force"].size(); ++i)
    for (const char* k : {"xi_mu", "xi_half", "theta_mu"})
      s["fits"]["per_force"][i][k] = {{"valid", true}, {"points", 2}, {"mu_lo", 0.1}, {"mu_hi", 1.0}, {"exponent", 0.5},
                                      {"exponent_error", 0.0123}, {"bootstrap_error", 0.0456}, {"bootstrap_resamples", 1000},
                                      {"prefactor", 2.0 + double(i)}, {"r_squared", 1.0}};
  write_json_file(d + "/summary.json", s);
  write_report(d);
}

}  // namespace

TEST(Report, PowerLawFigureDrawsTheFittedWindowsWithTheirErrors) {
  // the tiny sweep has too few frictions for a fit: give its summary one valid fit per estimator of
  // the F_app = 0.05 series and render the report from it
  std::string d;
  ASSERT_NO_FATAL_FAILURE(report_with_valid_fits("report_fits", "0.05", &d));
  const std::string html = test::slurp(d + "/report/index.html");
  const auto at = html.find("<h2>Figure 12:");
  ASSERT_NE(at, std::string::npos);
  const std::string f12 = html.substr(at, html.find("</figure>", at) - at);
  EXPECT_EQ(f12.find("Not drawn"), std::string::npos) << f12;
  EXPECT_NE(f12.find("xi_mu, F_app = 0.05: alpha = 0.5 +- 0.012 (bootstrap +- 0.046), 2 points, mu in [0.1, 1]"), std::string::npos) << f12;
  EXPECT_NE(f12.find("theta_mu, F_app = 0.05: beta = 0.5"), std::string::npos) << f12;
  EXPECT_NE(f12.find("xi_cross, F_app = 0.05: no fit"), std::string::npos) << f12;
  EXPECT_TRUE(std::filesystem::exists(d + "/report/fig12_power_laws.png"));
  // the fitted line spans exactly the window
  const std::string line = test::slurp(d + "/report/fig12_power_laws_xi_mu_fit_0.dat");
  std::istringstream in(line);
  std::string row;
  std::vector<double> mu;
  while (std::getline(in, row))
    if (!row.empty() && row[0] != '#') mu.push_back(std::stod(row));
  ASSERT_FALSE(mu.empty());
  EXPECT_NEAR(mu.front(), 0.1, 1e-12);
  EXPECT_NEAR(mu.back(), 1.0, 1e-12);
}

namespace {

// the <figure> of Figure k in the page
std::string figure_section(const std::string& html, int k) {
  const auto at = html.find("<h2>Figure " + std::to_string(k) + ":");
  if (at == std::string::npos) return "";
  return html.substr(at, html.find("</figure>", at) - at);
}

std::string g3(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

// a point as it was before the sliding record: no slid/opened/closed counts or radii in run.json,
// no slid_fraction column in shells.csv
// a point analysed before shells.csv had its slid_fraction column
void strip_slid_fraction(const std::string& point) {
  const CsvTable t = read_csv(point + "/analysis/shells.csv");
  std::vector<CsvColumn> cols;
  for (std::size_t k = 0; k < t.names.size(); ++k)
    if (t.names[k] != "slid_fraction") cols.push_back({t.names[k], &t.columns[k]});
  write_csv(point + "/analysis/shells.csv", "shells without the sliding record", cols);
}

}  // namespace

TEST(Report, SlidingFiguresShowTheRecordOrSayWhyNot) {
  const std::string d = test::temp_dir("report_sliding") + "/sweep";
  std::filesystem::remove_all(d);
  const test::Cli r = test::run_cli("sweep --quiet -o " + d + " --jobs 2 --set packing.cells=6 --set perturbation.cluster_radius=1.2"
                                    " --set sweep.friction=0.1,1 --set sweep.force=0.05");
  ASSERT_EQ(r.rc, 0) << r.out;
  // the end message names fits.txt and prints its lines
  EXPECT_NE(r.out.find("fits: " + std::filesystem::absolute(d + "/fits.txt").string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("xi_mu, F_app = 0.05:"), std::string::npos) << r.out;
  const auto s = nlohmann::json::parse(test::slurp(d + "/summary.json"));
  ASSERT_EQ(s["points"].size(), 2u);
  int slid = 0;
  for (const auto& p : s["points"]) {
    ASSERT_TRUE(p["slid_contacts"].is_number()) << p.dump();
    slid += p["R_s"].is_number();
  }
  ASSERT_GT(slid, 0) << "nothing slid at mu = 0.1, F_app = 0.05";
  std::string html = test::slurp(d + "/report/index.html");
  std::string f15 = figure_section(html, 15), f16 = figure_section(html, 16);
  EXPECT_EQ(f15.find("Not drawn"), std::string::npos) << f15;
  EXPECT_EQ(f16.find("Not drawn"), std::string::npos) << f16;
  for (const char* png : {"fig15_xi_vs_sliding_radius.png", "fig16_slid_fraction.png", "fig15_xi_vs_sliding_radius.svg"})
    EXPECT_GT(std::filesystem::file_size(d + "/report/" + png), 0u) << png;
  for (const char* ref : {"fig15_xi_vs_sliding_radius.dat", "fig16_slid_fraction_0.dat", "fig16_slid_fraction_1.dat"}) {
    EXPECT_NE(html.find(std::string("href=\"") + ref + "\""), std::string::npos) << ref;
    EXPECT_TRUE(std::filesystem::exists(d + "/report/" + ref)) << ref;
  }
  // the captions come from the recorded data
  EXPECT_NE(f15.find("at the " + std::to_string(slid) + " point(s) of the sweep where something slid"), std::string::npos) << f15;
  EXPECT_NE(f16.find("at F_app = 0.05 (the F_app with the most points that have a slid fraction: 2)"), std::string::npos) << f16;
  EXPECT_NE(f16.find("layers of 0.5 d"), std::string::npos) << f16;
  for (const auto& p : s["points"]) {
    const std::string mu = "mu = " + g3(p["friction"].get<double>()) + ": ";
    EXPECT_NE(f16.find(mu), std::string::npos) << mu << f16;
    if (p["R_s"].is_number()) {
      EXPECT_NE(f16.find("R_s = " + g3(p["R_s"].get<double>()) + " d"), std::string::npos) << f16;
    }
    EXPECT_NE(f16.find(std::to_string(p["slid_contacts"].get<long>()) + " slid contacts"), std::string::npos) << f16;
  }
  EXPECT_EQ(html.find("{/Symbol"), std::string::npos) << "gnuplot markup in the page's text";

  // one point whose shells.csv has no slid fraction: named as left out of Fig. 16
  std::string old_dir;
  for (const auto& p : s["points"])
    if (p["friction"] == 1.0) old_dir = d + "/points/" + p["dir"].get<std::string>();
  ASSERT_FALSE(old_dir.empty());
  strip_slid_fraction(old_dir);
  write_report(d);
  html = test::slurp(d + "/report/index.html");
  f16 = figure_section(html, 16);
  EXPECT_NE(f16.find("(the F_app with the most points that have a slid fraction: 1)"), std::string::npos) << f16;
  EXPECT_NE(f16.find("no slid fraction in shells.csv (analysed before the sliding record): mu = 1, F_app = 0.05"), std::string::npos) << f16;

  // a run.json without its sliding record is not a run record of this schema: the report names
  // the file and the key and leaves the point out
  {
    auto j = nlohmann::json::parse(test::slurp(old_dir + "/run.json"));
    j.erase("slid_contacts");
    write_json_file(old_dir + "/run.json", j);
    const test::Cli rr = test::run_cli("report " + d);
    EXPECT_NE(rr.out.find("warning: " + old_dir + "/run.json: \"slid_contacts\" is missing or not a count (an integer >= 0); the point is left out"),
              std::string::npos) << rr.out;
  }

  // no point with a slid fraction: Fig. 16 is not drawn, and says why
  for (const auto& p : s["points"]) strip_slid_fraction(d + "/points/" + p["dir"].get<std::string>());
  write_report(d);
  html = test::slurp(d + "/report/index.html");
  f16 = figure_section(html, 16);
  EXPECT_NE(f16.find("Not drawn: no point of the sweep has a slid fraction"), std::string::npos) << f16;
  EXPECT_EQ(f16.find("<img"), std::string::npos) << f16;

  // analysed with the box mean kept: the labels and captions say sigma_zz, not sigma_zz - <sigma_zz>
  for (const auto& p : s["points"]) {
    const std::string pd = d + "/points/" + p["dir"].get<std::string>();
    auto j = nlohmann::json::parse(test::slurp(pd + "/run.json"));
    if (!j.contains("slid_contacts")) j["slid_contacts"] = 0;  // restored: the record was cut above
    write_json_file(pd + "/run.json", j);
    const test::Cli a = test::run_cli("analyze " + pd + " --set analysis.background=keep");
    ASSERT_EQ(a.rc, 0) << a.out;
  }
  const test::Cli rk = test::run_cli("report " + d);
  ASSERT_EQ(rk.rc, 0) << rk.out;
  html = test::slurp(d + "/report/index.html");
  const std::string f4 = figure_section(html, 4);
  EXPECT_NE(f4.find("Circularly averaged sigma_zz (the box mean kept: analysis.background = keep) at the bottom layer"),
            std::string::npos) << f4;
  EXPECT_EQ(html.find("sigma_zz - &lt;sigma_zz&gt;"), std::string::npos);
  const std::string gp = test::slurp(d + "/report/fig04_profiles_mu.gp");
  // the axis in a power of ten of k/d, so that its tick labels stay short at print size
  EXPECT_TRUE(std::regex_search(gp, std::regex(R"(set ylabel 'σ_\{zz\} \(10\^\{-[0-9]+\} k/d\)')"))) << gp;
}

namespace {

// the .gp scripts of a report directory, by name, continuation lines joined
std::map<std::string, std::string> gnuplot_scripts(const std::string& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".gp") {
      const std::string s = test::slurp(e.path().string());
      std::string joined;
      for (std::size_t i = 0; i < s.size(); ++i)
        if (s[i] == '\\' && i + 1 < s.size() && s[i + 1] == '\n') {
          joined += ' ';
          ++i;
        } else {
          joined += s[i];
        }
      m[e.path().filename().string()] = joined;
    }
  return m;
}

// the quoted texts of `set WHAT '...'` (or "...") in a script
std::vector<std::string> set_texts(const std::string& gp, const std::string& what) {
  std::vector<std::string> v;
  const std::regex re("set " + what + R"re( (?:'([^']*)'|"([^"]*)"))re");
  for (auto it = std::sregex_iterator(gp.begin(), gp.end(), re); it != std::sregex_iterator(); ++it)
    v.push_back((*it)[1].matched ? (*it)[1].str() : (*it)[2].str());
  return v;
}

// the items of each plot command (split at the commas outside quotes and brackets)
std::vector<std::vector<std::string>> plot_items(const std::string& gp) {
  std::vector<std::vector<std::string>> plots;
  std::istringstream in(gp);
  for (std::string line; std::getline(in, line);) {
    const auto at = line.find_first_not_of(' ');
    if (at == std::string::npos || line.compare(at, 5, "plot ") != 0) continue;
    std::vector<std::string> items(1);
    int depth = 0;
    char quote = 0;
    for (char c : line.substr(at + 5)) {
      if (quote) {
        if (c == quote) quote = 0;
      } else if (c == '\'' || c == '"') {
        quote = c;
      } else if (c == '(' || c == '[' || c == '{') {
        ++depth;
      } else if (c == ')' || c == ']' || c == '}') {
        --depth;
      } else if (c == ',' && depth == 0) {
        items.emplace_back();
        continue;
      }
      items.back() += c;
    }
    plots.push_back(items);
  }
  return plots;
}

}  // namespace

TEST(Report, FiguresHaveUnitsColourBarTitlesDistinctSeriesKeysClearOfTheDataAndPaperFigures) {
  // the tiny sweep, and its summary given valid fits (as above) so that Fig. 12 is drawn too
  std::string d;
  ASSERT_NO_FATAL_FAILURE(report_with_valid_fits("report_journal", "0.01,0.05", &d));
  const auto s = nlohmann::json::parse(test::slurp(d + "/summary.json"));
  const std::string rd = d + "/report";
  const auto scripts = gnuplot_scripts(rd);
  ASSERT_GE(scripts.size(), 14u);
  ASSERT_TRUE(scripts.count("fig12_power_laws.gp"));
  for (const auto& [name, gp] : scripts) {
    // every axis label names a unit, in parentheses or brackets
    for (const char* axis : {"xlabel", "ylabel"})
      for (const auto& t : set_texts(gp, axis)) {
        EXPECT_FALSE(t.empty()) << name << ": empty " << axis;
        EXPECT_TRUE(std::regex_search(t, std::regex(R"(\(.*\S.*\)|\[.*\S.*\])"))) << name << ": " << axis << " '" << t << "' has no unit";
      }
    // a colour scale has a title naming the quantity and its unit
    if (gp.find("with image") != std::string::npos || gp.find("lc palette") != std::string::npos) {
      const auto cb = set_texts(gp, "cblabel");
      ASSERT_FALSE(cb.empty()) << name << ": a colour bar without set cblabel";
      for (const auto& t : cb) EXPECT_TRUE(std::regex_search(t, std::regex(R"(\(.*\S.*\))"))) << name << ": cblabel '" << t << "'";
      EXPECT_NE(gp.find("set palette defined"), std::string::npos) << name << ": not a defined (viridis or diverging) palette";
    }
    // the series of one plot (its titled items, a fit line sharing its points' colour) have distinct colours,
    // named by rgb, never a line-type number
    bool titled = false;
    for (const auto& items : plot_items(gp)) {
      std::set<std::string> colours;
      for (const auto& it : items) {
        std::smatch t, c;
        if (it.find("keyentry") != std::string::npos || !std::regex_search(it, t, std::regex(R"re(\b(?:t|title) ('[^']*'|"[^"]*"))re")))
          continue;
        titled = true;
        if (t[1].str().find("fit:") != std::string::npos) continue;
        ASSERT_TRUE(std::regex_search(it, c, std::regex(R"re(lc rgb ('[^']*'|"[^"]*"))re"))) << name << ": series without an rgb colour: " << it;
        EXPECT_TRUE(colours.insert(c[1]).second) << name << ": two series in " << c[1] << ": " << it;
      }
    }
    EXPECT_EQ(std::regex_search(gp, std::regex(R"(\blc [0-9])")), false) << name << ": a line-type colour";
    // a key is outside the frame or boxed
    std::smatch k;
    std::string rest = gp;
    int keys = 0;
    while (std::regex_search(rest, k, std::regex(R"((?:^|\n)[ \t]*set key([^\n]*))"))) {
      ++keys;
      const std::string opts = k[1];
      EXPECT_TRUE(opts.find("outside") != std::string::npos || opts.find("box") != std::string::npos) << name << ": set key" << opts;
      rest = k.suffix();
    }
    if (titled) {
      EXPECT_GT(keys, 0) << name << ": titled series in gnuplot's default key (inside, no box)";
    }
  }
  // signed maps: a diverging palette over a range symmetric about zero
  for (const char* name : {"fig03_xy_maps.gp", "fig06_rho_z_maps.gp", "fig09_angular_scan.gp"}) {
    const std::string& gp = scripts.at(name);
    EXPECT_NE(gp.find("'#f7f7f7'"), std::string::npos) << name << ": no white centre";
    const std::regex cbr(R"(set cbrange \[([-0-9.e+]+):([-0-9.e+]+)\])");
    int n = 0;
    for (auto it = std::sregex_iterator(gp.begin(), gp.end(), cbr); it != std::sregex_iterator(); ++it, ++n)
      EXPECT_DOUBLE_EQ(std::stod((*it)[1]), -std::stod((*it)[2])) << name << ": " << (*it)[0];
    EXPECT_GT(n, 0) << name;
  }
  // Fig. 12 keys its fits with their exponents and errors; the phase diagrams show mu = 0 as its own labelled column
  EXPECT_NE(scripts.at("fig12_power_laws.gp").find("'α = 0.5 ± 0.012'"), std::string::npos);
  for (const char* name : {"fig13_phase_xi.gp", "fig13_phase_theta.gp", "fig14_phase_ell.gp"}) {
    EXPECT_NE(scripts.at(name).find("set xtics ('0' "), std::string::npos) << name;
    EXPECT_EQ(scripts.at(name).find("at the left edge"), std::string::npos) << name;
  }
  EXPECT_NE(scripts.at("fig14_phase_ell.gp").find("ℓ_μ"), std::string::npos);

  // index.html: the header with N, the version and the sweep by a relative name; each figure names its paper figure
  const std::string html = test::slurp(rd + "/index.html");
  const auto run = nlohmann::json::parse(test::slurp(d + "/points/" + s["points"][0]["dir"].get<std::string>() + "/run.json"));
  EXPECT_NE(html.find("N = " + std::to_string(run["particles"].get<long>()) + " particles"), std::string::npos);
  EXPECT_NE(html.find("greenpack " + run["version"].get<std::string>()), std::string::npos);
  ASSERT_TRUE(run["commit"].is_string());  // run.json records the build's commit, and the header names it
  EXPECT_FALSE(run["commit"].get<std::string>().empty());
  EXPECT_NE(html.find("(commit " + run["commit"].get<std::string>() + ")"), std::string::npos);
  EXPECT_NE(html.find("<caption>Configuration</caption>"), std::string::npos);
  EXPECT_EQ(html.find(std::filesystem::absolute(d).string()), std::string::npos) << "the sweep's absolute path in the page";
  for (int k = 2; k <= 16; ++k) {
    const std::string f = figure_section(html, k);
    ASSERT_FALSE(f.empty()) << k;
    EXPECT_NE(f.find(k <= 14 ? "Paper Fig. " + std::to_string(k) : std::string("Not in the paper")), std::string::npos) << f;
    if (f.find("Not drawn") == std::string::npos) {
      EXPECT_NE(f.find("Reproduce: <code>greenpack report sweep</code>"), std::string::npos) << f;
    }
  }

  // the phase diagrams' boundary is drawn as a bracket per F_app, named in the caption, and a bracket
  // wider than a decade says so: F_app = 0.01 crosses between mu = 0.1 and 1, F_app = 0.05 between 0 and 0.1
  auto s2 = s;
  for (auto& p : s2["points"]) {
    const double mu = p["friction"].get<double>(), F = p["force_target"].get<double>();
    p["xi_mu"] = mu == 0 ? 5.0 : (F == 0.01 && mu == 0.1 ? 3.0 : 0.0);
  }
  write_json_file(d + "/summary.json", s2);
  write_report(d);
  const std::string bd = test::slurp(rd + "/phase_boundary.dat");
  const std::vector<std::vector<double>> rows = dat_rows(bd);
  ASSERT_EQ(rows.size(), 2u) << bd;
  EXPECT_EQ(rows[0][1], 0.01);
  EXPECT_NEAR(rows[0][0], std::sqrt(0.1), 1e-8);
  EXPECT_EQ(rows[0][2], 0.1);
  EXPECT_EQ(rows[0][3], 1.0);
  EXPECT_EQ(rows[1][1], 0.05);
  EXPECT_EQ(rows[1][3], 0.1);
  EXPECT_LT(rows[1][2], 0.1);  // mu = 0, at its drawn column
  const std::string f13 = figure_section(test::slurp(rd + "/index.html"), 13);
  EXPECT_NE(f13.find("between mu = 0.1 and 1 at F_app = 0.01; between mu = 0 and 0.1 at F_app = 0.05 (more than a decade apart"), std::string::npos)
      << f13;
  EXPECT_NE(test::slurp(rd + "/fig13_phase_xi.gp").find("u 1:2:3:4 w xerrorbars"), std::string::npos);
}

TEST(Report, OneRunDirectoryGetsTheFiguresOnePointAllowsAndOtherDirectoriesAreRefused) {
  const std::string d = test::temp_dir("report_run");
  std::filesystem::remove_all(d);
  const std::string run = d + "/run";
  const test::Cli r = test::run_cli("run --quiet -o " + run + " --set packing.cells=6 --set perturbation.cluster_radius=1.2 --set contact.friction=0.1");
  ASSERT_EQ(r.rc, 0) << r.out;
  const test::Cli rep = test::run_cli("report " + run);
  ASSERT_EQ(rep.rc, 0) << rep.out;
  const std::string html = test::slurp(run + "/report/index.html");
  for (int k : {2, 3, 6, 9, 10, 11, 16}) {
    const std::string f = figure_section(html, k);
    EXPECT_EQ(f.find("Not drawn"), std::string::npos) << k << ": " << f;
    EXPECT_NE(f.find("<img"), std::string::npos) << k;
  }
  EXPECT_NE(figure_section(html, 12).find("Not drawn: needs a sweep"), std::string::npos);
  // a fixed swelling has no target F_app: the figures name the one it measured, never "F_app = 0"
  EXPECT_EQ(html.find("F_app = 0 "), std::string::npos);
  EXPECT_EQ(html.find("F_app = 0,"), std::string::npos);
  const double measured = nlohmann::json::parse(test::slurp(run + "/run.json"))["apparent_force"].get<double>();
  char label[64];
  std::snprintf(label, sizeof label, "F_app = %.3g", measured);
  EXPECT_NE(html.find(label), std::string::npos) << label;
  EXPECT_NE(html.find("<p>Run <code>"), std::string::npos);
  EXPECT_NE(html.find("href=\"../run.json\""), std::string::npos);
  // a run directory gets no sweep files
  for (const char* f : {"summary.csv", "summary.json", "fits.txt"}) EXPECT_FALSE(std::filesystem::exists(run + "/" + f)) << f;
  // a directory that is neither is refused, and nothing is written into it
  const std::string other = d + "/other";
  std::filesystem::create_directories(other);
  const test::Cli bad = test::run_cli("report " + other);
  EXPECT_EQ(bad.rc, 2) << bad.out;
  EXPECT_NE(bad.out.find("is neither a sweep directory"), std::string::npos) << bad.out;
  EXPECT_TRUE(std::filesystem::is_empty(other));
}

// Friction series are coloured in log mu and rank: the ends of viridis (its light yellow end left
// out), distinct colours for distinct frictions in the order of the frictions, mu = 0 black, and
// frictions crowded into one decade (the demo's 0.001-0.008 beside 10) still apart.
TEST(Report, FrictionColoursAreSequentialInLogMuAndStayApart) {
  using greenpack::report_detail::friction_colour;
  const std::vector<double> wide = {0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 10.0};
  EXPECT_EQ(friction_colour(0.0, wide), " lc rgb '#000000'");
  EXPECT_EQ(friction_colour(0.001, wide), " lc rgb '#440154'");  // viridis' dark end
  auto channel = [](const std::string& c, int k) { return std::stoi(c.substr(c.find('#') + 1 + 2 * k, 2), nullptr, 16); };
  for (const auto& series : {wide, std::vector<double>{0.001, 0.0013, 0.0016, 0.002, 0.003, 0.005, 0.008, 10.0}}) {
    std::set<std::string> seen;
    int last = -1;
    std::string previous;
    for (double mu : series) {
      const std::string c = friction_colour(mu, series);
      EXPECT_TRUE(seen.insert(c).second) << mu << c;
      EXPECT_GT(channel(c, 1), last) << mu << c;  // viridis' green channel rises along the map
      last = channel(c, 1);
      if (!previous.empty()) {  // neighbours at least 15 apart in some channel (0-255)
        int d = 0;
        for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(channel(c, k) - channel(previous, k)));
        EXPECT_GE(d, 15) << mu << c << " after " << previous;
      }
      previous = c;
    }
    EXPECT_NE(friction_colour(series.back(), series), " lc rgb '#fde725'");  // the yellow end is not used
  }
}

// Print size: every figure says the width it is laid out for (3.4 in, one column, or 7 in, two
// columns), and at that width every text prints at 7 pt or more. pngcairo draws a font of F pt
// at 96/72 F px times its fontscale S, so a W px wide image printed P in wide shows it at
// 96 F S P / W pt; the svg terminal draws 1 pt as 1 px, so it needs 4/3 of the png's scale.
TEST(Report, EveryTextPrintsAtLeastSevenPointsAtTheWidthTheFigureIsLaidOutFor) {
  std::string d;
  ASSERT_NO_FATAL_FAILURE(report_with_valid_fits("report_print", "0.01,0.05", &d));
  const std::string rd = d + "/report";
  const auto scripts = gnuplot_scripts(rd);
  ASSERT_GE(scripts.size(), 14u);
  std::set<double> widths;
  for (const auto& [name, gp] : scripts) {
    std::smatch m;
    ASSERT_TRUE(std::regex_search(gp, m, std::regex(R"(# Laid out to be printed ([0-9.]+) in wide)"))) << name;
    const double inches = std::stod(m[1]);
    EXPECT_TRUE(inches == 3.4 || inches == 7.0) << name << ": " << inches;
    widths.insert(inches);
    ASSERT_TRUE(std::regex_search(gp, m, std::regex(R"re(set terminal pngcairo size ([0-9]+),([0-9]+) enhanced font "Sans,([0-9.]+)" fontscale ([0-9.]+))re")))
        << name;
    const double W = std::stod(m[1]), base = std::stod(m[3]), S = std::stod(m[4]);
    EXPECT_NEAR(S, W / (96 * inches), 1e-4) << name;
    // the svg: its fonts set at font_scale (their layout size) and drawn at fontscale times that,
    // which is the png's size in the svg's px (4/3 of the png's fontscale)
    std::smatch sv;
    ASSERT_TRUE(std::regex_search(
        gp, sv,
        std::regex(R"re(font_scale = ([0-9.]+); set terminal svg size ([0-9]+),([0-9]+) enhanced font sprintf\("Sans,%g", 9 \* font_scale\) fontscale ([0-9.]+))re")))
        << name;
    EXPECT_EQ(sv[2].str(), m[1].str()) << name;
    EXPECT_NEAR(std::stod(sv[1]) * std::stod(sv[4]), S * 4 / 3, 1e-3) << name;
    EXPECT_NEAR(std::stod(sv[1]), S * 4 / 3 * report_detail::Report::svg_metric_for_tests(), 1e-3) << name;
    // the smallest font of the script: the terminal's, every `font ',N'` / `font "Face,N"` and
    // every size variable font_N = sprintf(",%g", N * font_scale) the body's fonts use
    double smallest = base;
    const std::regex font(R"re(font ['"][^'",]*,([0-9.]+)['"])re");
    for (auto it = std::sregex_iterator(gp.begin(), gp.end(), font); it != std::sregex_iterator(); ++it)
      smallest = std::min(smallest, std::stod((*it)[1]));
    const std::regex sized(R"re(font_[0-9_]+ = sprintf\(",%g", ([0-9.]+) \* font_scale\))re");
    for (auto it = std::sregex_iterator(gp.begin(), gp.end(), sized); it != std::sregex_iterator(); ++it)
      smallest = std::min(smallest, std::stod((*it)[1]));
    EXPECT_EQ(gp.find("font ',"), std::string::npos) << name << ": a font size the svg would lay out unscaled";
    EXPECT_EQ(gp.find("{/="), std::string::npos) << name << ": an enhanced-text size change the check does not read";
    EXPECT_EQ(gp.find("{/*"), std::string::npos) << name << ": an enhanced-text size change the check does not read";
    EXPECT_GE(96 * smallest * S * inches / W, 7.0 - 1e-4) << name << ": a font of " << smallest << " pt";
    // the image is the size the script says
    const std::string png = rd + "/" + name.substr(0, name.size() - 3) + ".png";
    std::ifstream in(png, std::ios::binary);
    unsigned char h[24] = {};
    ASSERT_TRUE(in.read(reinterpret_cast<char*>(h), 24)) << png;
    EXPECT_EQ(double((h[16] << 24) | (h[17] << 16) | (h[18] << 8) | h[19]), W) << png;
  }
  EXPECT_EQ(widths.size(), 2u) << "both single- and double-column figures";
}

// Labels placed apart: where they fit, each at least a gap from the next in the order given, moved
// as little as it can (a crowd spreads about its middle), kept inside the range; a stack taller
// than the range is centred on it.
TEST(Report, CurveLabelsAreSpreadApartInTheirOrderByAsLittleAsTheyCan) {
  using greenpack::report_detail::spread_apart;
  auto near = [](const std::vector<double>& got, const std::vector<double>& want) {
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-12) << i;
  };
  near(spread_apart({0.1, 0.5, 0.9}, 0.1, 0, 1), {0.1, 0.5, 0.9});       // apart already: not moved
  near(spread_apart({0.5, 0.5, 0.5}, 0.1, 0, 1), {0.4, 0.5, 0.6});       // a crowd about its middle
  near(spread_apart({0.0, 0.01, 0.5}, 0.1, 0, 1), {0.0, 0.1, 0.5});      // the lowest kept in the range
  near(spread_apart({0.95, 1.0, 1.0}, 0.1, 0, 1), {0.8, 0.9, 1.0});      // and the highest
  near(spread_apart({0.2, 0.25, 0.7, 0.72}, 0.1, 0, 1), {0.175, 0.275, 0.66, 0.76});  // two crowds, each on its own
  const std::vector<double> tall = spread_apart(std::vector<double>(12, 0.3), 0.1, 0, 1);
  EXPECT_NEAR(tall.front() + tall.back(), 1.0, 1e-12);  // centred
  for (std::size_t i = 1; i < tall.size(); ++i) EXPECT_NEAR(tall[i] - tall[i - 1], 0.1, 1e-12);
  EXPECT_TRUE(spread_apart({}, 0.1, 0, 1).empty());
}

// The figures that draw one curve per friction (Figs. 4, 16, 21) or per F_app (Figs. 5, 7, 8)
// label each curve with its mu (or F_app), in the curve's colour, right of the frame (not on the
// data), and no two labels of a figure overlap: their centres at least a line of their font apart
// in the frame the script fixes. Where the labels replace the key, there is none.
TEST(Report, SeriesFiguresLabelEachCurveWithItsValueInItsColourAndNoTwoLabelsOverlap) {
  using greenpack::report_detail::fmt;
  const std::string d = test::temp_dir("report_labels") + "/sweep";
  std::filesystem::remove_all(d);
  const test::Cli r = test::run_cli("sweep --quiet -o " + d + " --jobs 2 --set packing.cells=6 --set perturbation.cluster_radius=1.2"
                                    " --set sweep.friction=0,0.1,1 --set sweep.force=0.01,0.05");
  ASSERT_EQ(r.rc, 0) << r.out;
  const std::string rd = d + "/report";
  const auto scripts = gnuplot_scripts(rd);
  struct Labelled {
    std::string script;
    bool by_mu;  // labelled by friction (else by F_app)
  };
  const std::vector<Labelled> figures = {{"fig04_profiles_mu.gp", true},     {"fig16_slid_fraction.gp", true}, {"fig21_radial_load.gp", true},
                                         {"fig05_profiles_force.gp", false}, {"fig07_boussinesq.gp", false},   {"fig08_fwhm.gp", false}};
  const std::regex label_re(R"re(set label ([0-9]+) '([^']*)' at screen ([-0-9.e]+), graph ([-0-9.e]+) left font font_([0-9_]+) tc rgb '([^']*)')re");  // font_N: N pt (N_M: N.M)
  int checked = 0;
  for (const auto& fig : figures) {
    if (!scripts.count(fig.script)) continue;  // not drawn in this sweep (the page says why)
    ++checked;
    const std::string& gp = scripts.at(fig.script);
    const std::string name = fig.script.substr(0, fig.script.size() - 3);
    // the frame: the png's size and font scale, and the margins the labels are placed in
    std::smatch m;
    ASSERT_TRUE(std::regex_search(gp, m, std::regex(R"(set terminal pngcairo size ([0-9]+),([0-9]+) enhanced font "Sans,[0-9.]+" fontscale ([0-9.]+))")))
        << name;
    const double W = std::stod(m[1]), H = std::stod(m[2]), S = std::stod(m[3]);
    double margin[3];
    const char* side[] = {"t", "b", "r"};
    for (int i = 0; i < 3; ++i) {
      ASSERT_TRUE(std::regex_search(gp, m, std::regex("set " + std::string(side[i]) + R"(margin at screen ([0-9.e-]+))"))) << name << side[i];
      margin[i] = std::stod(m[1]);
    }
    const double top = margin[0], bottom = margin[1], right = margin[2];
    ASSERT_GT(top - bottom, 0.3) << name;
    struct Label {
      std::string text, rgb;
      double x, y, px;
    };
    std::vector<Label> labels;
    for (auto it = std::sregex_iterator(gp.begin(), gp.end(), label_re); it != std::sregex_iterator(); ++it) {
      const auto& l = *it;
      std::string pt = l[5];
      std::replace(pt.begin(), pt.end(), '_', '.');
      labels.push_back({l[2], l[6], std::stod(l[3]), std::stod(l[4]), std::stod(pt) * 96 / 72 * S});
      EXPECT_GE(std::stod(pt), 7.0) << name;
    }
    // each curve: the first plot item of a point's .dat file (the simulation's curve; Fig. 8: of a
    // block of its one file), its colour, and the value its label must show
    std::vector<std::pair<std::string, std::string>> curves;  // expected label text, colour
    for (const auto& items : plot_items(gp))
      for (const auto& it : items) {
        std::smatch f, c;
        if (!std::regex_search(it, c, std::regex(R"re(lc rgb '([^']*)')re"))) continue;
        if (fig.script == "fig08_fwhm.gp") {
          if (!std::regex_search(it, f, std::regex(R"(index ([0-9]+) u 1:3 w l)"))) continue;
          // the block's F_app: column 2 of its rows
          const std::vector<std::vector<double>> rows = dat_rows(test::slurp(rd + "/fig08_fwhm.dat"));
          std::set<double> forces;
          for (const auto& row : rows) forces.insert(row[1]);
          ASSERT_LT(std::stoul(f[1]), forces.size()) << it;
          curves.push_back({"F_{app} = " + fmt(*std::next(forces.begin(), long(std::stoul(f[1])))), c[1]});
          continue;
        }
        if (!std::regex_search(it, f, std::regex("'(" + name + R"(_(?:mu0_)?[0-9]+\.dat)')"))) continue;
        if (std::any_of(curves.begin(), curves.end(), [&](const auto& e) { return e.first == f[1].str(); })) continue;
        curves.push_back({f[1], c[1]});
      }
    for (auto& [file, rgb] : curves) {
      if (file.rfind("F_{app}", 0) == 0) continue;  // (Fig. 8's, named above)
      const std::string header = test::slurp(rd + "/" + file).substr(0, 400);
      ASSERT_TRUE(std::regex_search(header, m, std::regex(R"(; mu = ([0-9.e-]+), F_app = ([0-9.e-]+))"))) << file;
      file = fig.by_mu ? "μ = " + fmt(std::stod(m[1])) : "F_{app} = " + fmt(std::stod(m[2]));
    }
    ASSERT_GE(curves.size(), 2u) << name;
    EXPECT_EQ(labels.size(), curves.size()) << name;
    for (const auto& [text, rgb] : curves) {
      const bool found = std::any_of(labels.begin(), labels.end(), [&](const Label& l) { return l.rgb == rgb && l.text == text; });
      EXPECT_TRUE(found) << name << ": no label '" << text << "' in " << rgb;
    }
    // right of the frame, inside the figure, and no two closer than a line of their font
    std::vector<double> ys;
    for (const Label& l : labels) {
      EXPECT_GT(l.x, right) << name << ": " << l.text;
      EXPECT_LE(l.x + 0.55 * l.px * greenpack::report_detail::visible_chars(l.text) / W, 1.0) << name << ": " << l.text;
      const double screen_y = bottom + l.y * (top - bottom);
      EXPECT_GE(screen_y, 0.0) << name << ": " << l.text;
      EXPECT_LE(screen_y, 1.0) << name << ": " << l.text;
      ys.push_back(l.y);
    }
    std::sort(ys.begin(), ys.end());
    for (std::size_t i = 1; i < ys.size(); ++i)
      EXPECT_GE((ys[i] - ys[i - 1]) * (top - bottom) * H, labels[0].px) << name << ": labels at graph " << ys[i - 1] << " and " << ys[i];
    // the labels replace the key (a legend of line styles or marks, where one is left, is drawn across the top)
    EXPECT_FALSE(std::regex_search(gp, std::regex(R"((^|\n)[ \t]*set key)"))) << name;
    for (const auto& items : plot_items(gp))
      for (const auto& it : items) EXPECT_NE(it.find(" notitle"), std::string::npos) << name << ": " << it;
  }
  EXPECT_GE(checked, 4) << "too few of the series figures drawn to check";
}

// greenpack combine of two sweeps at two box sizes: the report of the combined directory finds
// the points under the inputs, draws Fig. 23 from all_points.csv (the smaller box's point that
// summary.csv drops), its data the two boxes' values, and links it; without the inputs' points
// it still draws the figures of the summary alone.
TEST(Report, CombinedDirectoryDrawsTheBoxSizeFigureFromEveryInputsPoints) {
  const std::string base = test::temp_dir("report_combined");
  std::filesystem::remove_all(base);
  const std::string small = base + "/small", large = base + "/large", out = base + "/both";
  for (const auto& [dir, cells] : {std::pair{small, 6}, std::pair{large, 8}}) {
    const test::Cli r = test::run_cli("sweep --quiet -o " + dir + " --jobs 2 --set packing.cells=" + std::to_string(cells) +
                                      " --set perturbation.cluster_radius=1.2 --set sweep.friction=0.1 --set sweep.force=0.05");
    ASSERT_EQ(r.rc, 0) << r.out;
  }
  const test::Cli c = test::run_cli("combine " + small + " " + large + " -o " + out);
  ASSERT_EQ(c.rc, 0) << c.out;
  const CsvTable all = read_csv(out + "/all_points.csv");
  ASSERT_EQ(all.rows(), 2u);
  EXPECT_EQ(all["input"][0], 0);
  EXPECT_EQ(all["kept"][0], 0);  // the smaller box: not in summary.csv
  EXPECT_EQ(all["kept"][1], 1);
  EXPECT_EQ(read_csv(out + "/summary.csv").rows(), 1u);
  const test::Cli rep = test::run_cli("report " + out);
  ASSERT_EQ(rep.rc, 0) << rep.out;
  const std::string html = test::slurp(out + "/report/index.html");
  EXPECT_NE(html.find("1 of its 1 points were found with their run directories"), std::string::npos);
  const std::string f23 = figure_section(html, 23);
  ASSERT_FALSE(f23.empty());
  EXPECT_EQ(f23.find("Not drawn"), std::string::npos) << f23;
  EXPECT_NE(html.find("href=\"#fig23_box_size\""), std::string::npos);
  EXPECT_NE(f23.find("href=\"fig23_box_size.dat\""), std::string::npos) << f23;
  EXPECT_NE(f23.find("mu = 0.1, F_app = 0.05 at N = " + g3(all["particles"][0]).substr(0, 0)), std::string::npos);
  const auto rows = dat_rows(test::slurp(out + "/report/fig23_box_size.dat"));
  ASSERT_EQ(rows.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    ASSERT_EQ(rows[i].size(), 12u);
    EXPECT_NEAR(rows[i][0], all["box_length"][i], 1e-6 * all["box_length"][i]);
    EXPECT_EQ(rows[i][1], all["particles"][i]);
    if (all["xi_mu"][i] > 0) EXPECT_NEAR(rows[i][2], all["xi_mu"][i], 1e-6 * all["xi_mu"][i]);
    EXPECT_EQ(rows[i][3], all["box_limited"][i]);
    EXPECT_NEAR(rows[i][8], all["theta_mu"][i], 1e-6 * (1 + all["theta_mu"][i]));
  }
  EXPECT_LT(rows[0][0], rows[1][0]);
  EXPECT_TRUE(std::filesystem::exists(out + "/report/fig23_box_size.png"));
  EXPECT_TRUE(std::filesystem::exists(out + "/report/fig23_box_size.svg"));
  EXPECT_NE(figure_section(html, 6).find("<img"), std::string::npos);  // the point's own figures, from the input's points/
  // the inputs' points gone (a results/ directory keeps only summaries): the summary's figures and Fig. 23 still drawn
  std::filesystem::remove_all(small + "/points");
  std::filesystem::remove_all(large + "/points");
  const test::Cli rep2 = test::run_cli("report " + out);
  ASSERT_EQ(rep2.rc, 0) << rep2.out;
  const std::string html2 = test::slurp(out + "/report/index.html");
  EXPECT_NE(html2.find("0 of its 1 points were found"), std::string::npos);
  EXPECT_EQ(figure_section(html2, 23).find("Not drawn"), std::string::npos);
  EXPECT_NE(figure_section(html2, 6).find("Not drawn"), std::string::npos);
}
