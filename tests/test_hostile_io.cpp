// Hostile input (issue 11): .npy files in either order or of the wrong
// shape or dtype, sweep paths and layer names full of shell, gnuplot and HTML
// metacharacters, run.json files without their keys, a corrupt packing
// cache, damaged LAMMPS dumps, failed writes, and 200 random corruptions of
// the files greenpack reads. Each gives exactly the right result or a
// greenpack::Error naming the file; nothing runs a shell, nothing crashes and
// no temporary file is left behind.
#include <signal.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <tuple>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "core/process.hpp"
#include "helpers.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "config/config.hpp"
#include "io/contacts_file.hpp"
#include "io/csv.hpp"
#include "io/field_file.hpp"
#include "io/json_file.hpp"
#include "io/lammps.hpp"
#include "io/vtk.hpp"
#include "report/escape.hpp"
#include "report/report.hpp"
#include "pipeline/setup.hpp"
#include "sweep/summary.hpp"

using namespace greenpack;
namespace fs = std::filesystem;

namespace {

void put(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

// A field whose every value tells where it belongs: a[ix, iy, iz, c] = 1000 c + ix + 10 iy + 100 iz + 0.25.
StressField labelled_field(int n, int comps) {
  StressField f;
  f.grid = {n, 2.0 * n};
  const StressComponent all[] = {StressComponent::zz, StressComponent::xy, StressComponent::xx};
  for (int c = 0; c < comps; ++c) {
    f.components.push_back(all[c % 3]);  // the writer does not look at the names
    f.data.emplace_back(f.grid.points());
    for (int iz = 0; iz < n; ++iz)
      for (int iy = 0; iy < n; ++iy)
        for (int ix = 0; ix < n; ++ix) f.data[c][f.grid.index(ix, iy, iz)] = 1000.0 * c + ix + 10.0 * iy + 100.0 * iz + 0.25;
  }
  return f;
}

// The field's values with the first index fastest (the layout read_field_npy returns).
std::vector<double> first_fastest(const StressField& f) {
  std::vector<double> v;
  for (const auto& c : f.data) v.insert(v.end(), c.begin(), c.end());
  return v;
}

// The field as a C-order float64 .npy, header and data made here, not by write_field_npy.
std::string c_order_npy(const StressField& f) {
  const int n = f.grid.n;
  const std::size_t nc = f.components.size();
  std::string dict = "{'descr': '<f8', 'fortran_order': False, 'shape': (" + std::to_string(n) + ", " + std::to_string(n) + ", " +
                     std::to_string(n) + ", " + std::to_string(nc) + "), }";
  dict.append((64 - (10 + dict.size() + 1) % 64) % 64, ' ');
  dict += '\n';
  std::string s = std::string("\x93NUMPY\x01\x00", 8);
  s += char(dict.size() & 0xff);
  s += char(dict.size() >> 8);
  s += dict;
  for (int ix = 0; ix < n; ++ix)
    for (int iy = 0; iy < n; ++iy)
      for (int iz = 0; iz < n; ++iz)
        for (std::size_t c = 0; c < nc; ++c) {
          const double v = f.data[c][f.grid.index(ix, iy, iz)];
          s.append(reinterpret_cast<const char*>(&v), 8);
        }
  return s;
}

// The greenpack binary with this argument vector, no shell; exit status and output.
test::Cli run_greenpack(const std::vector<std::string>& args, const std::string& log, const std::string& cwd = "") {
  std::vector<std::string> argv{GREENPACK_CLI};
  argv.insert(argv.end(), args.begin(), args.end());
  const int rc = run_program(argv, log, cwd);
  return {rc, test::slurp(log)};
}

// Every file under `root` whose name starts with PWNED.
std::vector<std::string> pwned_files(const std::string& root) {
  std::vector<std::string> v;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.path().filename().string().rfind("PWNED", 0) == 0) v.push_back(e.path().string());
  return v;
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// A finished one-point sweep (the report's Figs. 2, 3, 6, 8, 9, 11 drawn).
std::string tiny_sweep(const std::string& dir, const std::vector<std::string>& extra = {}) {
  fs::remove_all(dir);
  std::vector<std::string> args{"sweep", "--quiet", "-o", dir, "--set", "packing.cells=6", "--set", "perturbation.cluster_radius=1.2",
                                "--set", "sweep.friction=0.1", "--set", "sweep.force=0.05"};
  args.insert(args.end(), extra.begin(), extra.end());
  const std::string parent = fs::path(dir).parent_path().string();  // also its working directory
  const test::Cli r = run_greenpack(args, parent + "/sweep.log", parent);
  EXPECT_EQ(r.rc, 0) << r.out;
  return dir + "/points/mu_0.1_F_0.05";
}

// A small LAMMPS atoms dump and contacts dump (ids 1..8 on a 2 x 2 x 2 lattice in a box of side 4).
std::pair<std::string, std::string> lammps_dumps() {
  std::string atoms = "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n8\nITEM: BOX BOUNDS pp pp pp\n0 4\n0 4\n0 4\nITEM: ATOMS id x y z radius\n";
  for (int k = 0; k < 8; ++k)
    atoms += std::to_string(k + 1) + " " + std::to_string(1 + 2 * (k & 1)) + ".125 " + std::to_string(1 + (k & 2)) + ".25 " +
             std::to_string(1 + (k & 4) / 2) + ".5 0.5\n";
  std::string contacts = "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ENTRIES\n6\nITEM: BOX BOUNDS pp pp pp\n0 4\n0 4\n0 4\n"
                         "ITEM: ENTRIES c_gp_ids[1] c_gp_ids[2] c_gp_force[1] c_gp_force[2] c_gp_force[3]\n"
                         "1 2 -0.5 0.125 0.25\n1 3 0.0625 -0.75 1e-05\n2 4 0.5 -0.25 0.125\n3 4 -0.375 0.5 0.25\n"
                         "5 6 1.5 0.25 -0.125\n7 8 -0.25 0.125 0.0625\n";
  return {atoms, contacts};
}

// `s` with `from` replaced by `to`; inside an .npy header the padding takes up the change in
// length, so the header length field stays right and only the edit itself is wrong.
std::string npy_edit(std::string s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at == std::string::npos) return s;
  s.replace(at, from.size(), to);
  if (at < 10) return s;
  const std::size_t end = 10 + (static_cast<unsigned char>(s[8]) | std::size_t(static_cast<unsigned char>(s[9])) << 8) - 1;
  const std::size_t moved = end + to.size() - from.size();  // where the header's final newline is now
  if (to.size() > from.size() && s.substr(moved - (to.size() - from.size()), to.size() - from.size()).find_first_not_of(' ') == std::string::npos)
    s.erase(moved - (to.size() - from.size()), to.size() - from.size());
  else if (to.size() < from.size())
    s.insert(moved, from.size() - to.size(), ' ');
  return s;
}

bool same_contacts(const std::vector<ContactRecord>& a, const std::vector<ContactRecord>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k].id_i != b[k].id_i || a[k].id_j != b[k].id_j || !(a[k].xi == b[k].xi) || !(a[k].xj == b[k].xj) ||
        !(a[k].force == b[k].force) || !(a[k].normal_force == b[k].normal_force))
      return false;
  return true;
}

}  // namespace

// ---------------------------------------------------------------- item 4: .npy order

TEST(HostileIo, NpyInCAndFortranOrderReadAsTheSameField) {
  const std::string d = test::temp_dir("npy_order");
  const StressField f = labelled_field(5, 2);
  write_field_npy(d + "/fortran.npy", f, FieldPrecision::float64);
  put(d + "/c.npy", c_order_npy(f));
  std::vector<std::size_t> shape;
  const std::vector<double> expect = first_fastest(f);
  EXPECT_EQ(read_field_npy(d + "/fortran.npy", &shape), expect);
  EXPECT_EQ(shape, (std::vector<std::size_t>{5, 5, 5, 2}));
  EXPECT_EQ(read_field_npy(d + "/c.npy", {5, 5, 5, 2}), expect);
  // the same from numpy's own writer, in both orders, float32 and float64
  const std::string script = d + "/save.py";
  std::ofstream(script) << "import sys, numpy as np\n"
                           "a = np.load(sys.argv[1] + '/fortran.npy')\n"
                           "np.save(sys.argv[1] + '/np_c.npy', np.ascontiguousarray(a))\n"
                           "np.save(sys.argv[1] + '/np_f.npy', np.asfortranarray(a))\n"
                           "np.save(sys.argv[1] + '/np_c32.npy', np.ascontiguousarray(a, dtype='<f4'))\n"
                           "print(a.flags['C_CONTIGUOUS'], a[1, 2, 3, 1])\n";
  const test::Cli py = test::run_shell("/usr/bin/python3 " + script + " " + d + " 2>&1");
  ASSERT_EQ(py.rc, 0) << py.out;
  EXPECT_EQ(py.out, "False 1321.25\n");  // a[ix, iy, iz, c] = 1000 c + ix + 10 iy + 100 iz + 0.25
  EXPECT_EQ(read_field_npy(d + "/np_c.npy", {5, 5, 5, 2}), expect);
  EXPECT_EQ(read_field_npy(d + "/np_f.npy", {5, 5, 5, 2}), expect);
  EXPECT_EQ(read_field_npy(d + "/np_c32.npy", {5, 5, 5, 2}), expect);  // every value is exact in float32
}

TEST(HostileIo, NpyOfAnotherShapeOrDtypeIsAClearErrorNamingTheFile) {
  const std::string d = test::temp_dir("npy_bad");
  const StressField f = labelled_field(4, 1);
  write_field_npy(d + "/f.npy", f, FieldPrecision::float64);
  const std::string good = test::slurp(d + "/f.npy");
  auto error_of = [&](const std::string& bytes) {
    put(d + "/x.npy", bytes);
    try {
      read_field_npy(d + "/x.npy", {4, 4, 4, 1}, "the grid of run.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  auto edited = [&](const std::string& from, const std::string& to) { return npy_edit(good, from, to); };
  // another grid, consistent with its own data: the shape error names the file and both shapes
  StressField other = labelled_field(2, 8);
  write_field_npy(d + "/other.npy", other, FieldPrecision::float64);
  const std::string wrong = error_of(test::slurp(d + "/other.npy"));
  EXPECT_NE(wrong.find(d + "/x.npy: shape (2, 2, 2, 8) in the header, expected (4, 4, 4, 1) (the grid of run.json)"), std::string::npos) << wrong;
  for (const auto& [from, to, why] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"'<f8'", "'<i8'", "dtype '<i8' is not read"},
           {"'<f8'", "'>f8'", "dtype '>f8' is not read"},
           {"True", "Trux", "'fortran_order' is neither True nor False"},
           {"'shape'", "'shapo'", "unexpected key 'shapo'"},
           {"(4, 4, 4, 1)", "(4, 4, 4, -1)", "non-negative integers"},
           {"(4, 4, 4, 1)", "(4, 4, 4, 2)", "is truncated"},
           {"(4, 4, 4, 1)", "(4, 4, 2, 1)", "bytes after the data"},
           {"(4, 4, 4, 1)", "(999999, 999999, 999999, 9)", "absurdly large"},
           {"}", "x", "expected"},
           {"NUMPY\x01", "NUMPY\x07", "format version 7.0 is not read"},
       }) {
    const std::string e = error_of(edited(from, to));
    EXPECT_NE(e.find(d + "/x.npy"), std::string::npos) << e;
    EXPECT_NE(e.find(why), std::string::npos) << from << " -> " << to << ": " << e;
  }
  EXPECT_NE(error_of(good.substr(0, good.size() - 3)).find("is truncated"), std::string::npos);
  EXPECT_NE(error_of("hello").find("is not a .npy file"), std::string::npos);
  EXPECT_EQ(error_of(good), "no error");
}

// ------------------------------------------- items 4 and 11: `greenpack analyze` on the .npy

TEST(HostileIo, AnalyzeReadsACOrderNpyAsTheSameFieldAndRefusesAnotherGrid) {
  const std::string base = test::temp_dir("analyze_npy"), d = base + "/run";
  fs::remove_all(d);
  const test::Cli r = run_greenpack({"run", "--quiet", "-o", d, "--set", "packing.cells=6", "--set", "perturbation.cluster_radius=1.2",
                                 "--set", "cg.precision=float64"},
                                base + "/run.log");
  ASSERT_EQ(r.rc, 0) << r.out;
  const auto before = nlohmann::json::parse(test::slurp(d + "/run.json"))["analysis"];
  const std::string profile = test::slurp(d + "/analysis/bottom_references.csv");
  // the same field as a C-order file (numpy's default): the same analysis, to the last digit
  std::vector<std::size_t> shape;
  const std::vector<double> v = read_field_npy(d + "/response.npy", &shape);
  ASSERT_EQ(shape.size(), 4u);
  StressField f;
  f.grid = {int(shape[0]), 1.0};
  for (std::size_t c = 0; c < shape[3]; ++c) {
    f.components.push_back(StressComponent::zz);
    f.data.emplace_back(v.begin() + c * f.grid.points(), v.begin() + (c + 1) * f.grid.points());
  }
  put(d + "/response.npy", c_order_npy(f));
  fs::remove(d + "/analysis/bottom_references.csv");
  const test::Cli a = run_greenpack({"analyze", d}, base + "/analyze.log");
  ASSERT_EQ(a.rc, 0) << a.out;
  const auto after = nlohmann::json::parse(test::slurp(d + "/run.json"))["analysis"];
  for (const char* k : {"response", "theta_mu", "xi_mu", "theta_mu_left", "theta_mu_right", "fwhm_ratio"})
    EXPECT_EQ(after[k], before[k]) << k;
  {  // the measured columns to the last digit; the periodic dilatation reference is computed on the
     // field's layout (the run's octant, the file's whole grid), so to round-off
    const std::string again = d + "/analysis/bottom_references.csv";
    put(base + "/before.csv", profile);
    const CsvTable t0 = read_csv(base + "/before.csv"), t1 = read_csv(again);
    ASSERT_EQ(t0.names, t1.names);
    ASSERT_EQ(t0.rows(), t1.rows());
    for (const std::string& c : t0.names) {
      double scale = 0;
      for (double x : t0[c]) scale = std::max(scale, std::fabs(x));
      for (std::size_t i = 0; i < t0.rows(); ++i) {
        if (c == "dilatation_reference") EXPECT_NEAR(t1[c][i], t0[c][i], 1e-12 * scale) << c << " " << i;
        else EXPECT_EQ(t1[c][i], t0[c][i]) << c << " " << i;
      }
    }
  }

  // a field of another grid (its header consistent with its data): a clear error, no crash
  const std::size_t n = shape[0];
  StressField small = labelled_field(int(n) / 2, int(shape[3]));
  write_field_npy(d + "/response.npy", small, FieldPrecision::float64);
  const test::Cli bad = run_greenpack({"analyze", d}, base + "/bad.log");
  EXPECT_EQ(bad.rc, 2) << bad.out;
  const std::string m = std::to_string(n / 2), full = std::to_string(n);
  EXPECT_NE(bad.out.find(d + "/response.npy: shape (" + m + ", " + m + ", " + m + ", " + std::to_string(shape[3]) +
                         ") in the header, expected (" + full + ", " + full + ", " + full + ", " + std::to_string(shape[3]) + ")"),
            std::string::npos) << bad.out;
  // the header's shape says more than the file holds
  std::string cut = test::slurp(d + "/response.npy");
  const std::size_t at = cut.find("'shape': (" + m);
  ASSERT_NE(at, std::string::npos);
  cut.replace(at, 10 + m.size(), "'shape': (" + full);
  put(d + "/response.npy", cut);
  const test::Cli trunc = run_greenpack({"analyze", d}, base + "/trunc.log");
  EXPECT_EQ(trunc.rc, 2) << trunc.out;
  EXPECT_NE(trunc.out.find(d + "/response.npy is truncated"), std::string::npos) << trunc.out;
}

// ------------------------------------------------------------- item 9: no shell

TEST(HostileIo, ProgramsRunWithoutAShell) {
  const std::string d = test::temp_dir("no_shell");
  const std::vector<std::string> nasty{"a'; touch PWNED1; echo '", "$(touch PWNED2)", "`touch PWNED3`", "x > PWNED4", "&& touch PWNED5"};
  std::vector<std::string> argv{"printf", "[%s]\\n"};
  argv.insert(argv.end(), nasty.begin(), nasty.end());
  EXPECT_EQ(run_program(argv, d + "/log", d), 0);
  std::string expect;
  for (const auto& s : nasty) expect += "[" + s + "]\n";
  EXPECT_EQ(test::slurp(d + "/log"), expect);  // every argument reached the program as it was
  EXPECT_TRUE(pwned_files(d).empty());
  // the working directory is set in the child; exit statuses are passed on
  EXPECT_EQ(run_program({"pwd"}, d + "/pwd.log", d), 0);
  EXPECT_EQ(test::slurp(d + "/pwd.log"), fs::canonical(d).string() + "\n");
  EXPECT_EQ(run_program({"/bin/sh", "-c", "exit 7"}, d + "/7.log"), 7);
  EXPECT_EQ(run_program({"no-such-program-greenpack"}, d + "/none.log"), 127);
  EXPECT_EQ(run_program({"true"}, d + "/dir.log", d + "/no/such/dir"), 127);
}

// ------------------------------------------------------ item 10: escaping per language

TEST(HostileIo, HtmlAndGnuplotEscapingHoldsEveryCharacter) {
  EXPECT_EQ(html_escape("<script>a&b\"c'd</script>"), "&lt;script&gt;a&amp;b&quot;c&#39;d&lt;/script&gt;");
  EXPECT_EQ(gnuplot_quote("`x`\n@m"), "'`x` @m'");
  EXPECT_EQ(gnuplot_quote("'it's'"), "(''.\"'\".'it'.\"'\".'s'.\"'\".'')");
  EXPECT_EQ(gnuplot_plain_text("a_b^c@d{e}"), "a\\_b\\^c\\@d\\{e\\}");
  // gnuplot itself reads each quoted string back as exactly the text, running nothing
  const std::string d = test::temp_dir("gnuplot_quote");
  const std::vector<std::string> texts{"`touch PWNED1`", "'; system('touch PWNED2'); '", "@m", "\"`touch PWNED3`\"", "a''b\\'", "${x} $(y)"};
  std::string script = "m = 'touch PWNED4'\n";
  for (const auto& t : texts) script += "print " + gnuplot_quote(t) + "\n";
  put(d + "/t.gp", script);
  ASSERT_EQ(run_program({"gnuplot", "t.gp"}, d + "/t.log", d), 0) << test::slurp(d + "/t.log");
  std::string expect;
  for (const auto& t : texts) expect += t + "\n";
  EXPECT_EQ(test::slurp(d + "/t.log"), expect);
  EXPECT_TRUE(pwned_files(d).empty());
}

TEST(HostileIo, HostileSweepPathAndLayerNamesReachNoShellAndAreEscapedInTheReport) {
  const std::string base = test::temp_dir("hostile_report");
  fs::remove_all(base + "/cwd");
  fs::create_directories(base + "/cwd");
  const std::string dir = base + "/sw'; touch PWNED; echo '`touch PWNED_b` <script>&\"x";
  const std::vector<std::string> layers{"<script>", "a&b\"c'd", "`touch${IFS}PWNED_layer`@x"};
  // (the planes beyond r_min, so that Fig. 3 draws every layer and its script quotes every name)
  tiny_sweep(dir, {"--set", "analysis.layer_names=" + layers[0] + " " + layers[1] + " " + layers[2], "--set", "analysis.layers=0.85 0.9 0.95"});
  // the report again, by `greenpack report`, from a working directory of its own
  const test::Cli r = run_greenpack({"report", dir}, base + "/report.log", base + "/cwd");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_TRUE(pwned_files(base).empty()) << pwned_files(base)[0];
  const std::string html = test::slurp(dir + "/report/index.html");
  EXPECT_NE(html.find("sw&#39;; touch PWNED; echo &#39;`touch PWNED_b` &lt;script&gt;&amp;&quot;x"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt; ("), std::string::npos);  // Fig. 3's caption names the layers
  EXPECT_NE(html.find("a&amp;b&quot;c&#39;d ("), std::string::npos);
  EXPECT_NE(html.find("`touch${IFS}PWNED_layer`@x ("), std::string::npos);
  EXPECT_EQ(count_of(html, "<script"), 1u);  // the page's own script only
  EXPECT_EQ(count_of(html, "<h2>Figure 3:"), 1u);
  EXPECT_NE(html.find("fig03_xy_maps.png"), std::string::npos) << "Figure 3 was not drawn";
  // the kept script quotes the names for gnuplot, and rerunning it runs nothing either
  const std::string gp = test::slurp(dir + "/report/fig03_xy_maps.gp");
  EXPECT_NE(gp.find("a\\&b\"c'.\"'\".'d"), std::string::npos) << gp;
  EXPECT_EQ(gp.find("\"`"), std::string::npos) << gp;
  ASSERT_EQ(run_program({"gnuplot", "fig03_xy_maps.gp"}, base + "/rerun.log", dir + "/report"), 0) << test::slurp(base + "/rerun.log");
  EXPECT_TRUE(pwned_files(base).empty());
  // a name that would be a path, or one given twice, is refused before any work
  for (const auto& [names, why] : std::vector<std::pair<std::string, std::string>>{
           {"top ../../x bottom", "'../../x' cannot name a file"}, {"top a top", "'top' is given twice"}}) {
    const test::Cli bad = run_greenpack({"run", "-o", base + "/refused", "--set", "analysis.layer_names=" + names}, base + "/refused.log");
    EXPECT_EQ(bad.rc, 2) << bad.out;
    EXPECT_NE(bad.out.find("analysis.layer_names: " + why), std::string::npos) << bad.out;
  }
}

// ------------------------------------------------------ item 12: poor errors

TEST(HostileIo, SummaryAndReportLeaveOutARunJsonWithoutItsKeysNamingTheFile) {
  const std::string base = test::temp_dir("bare_run_json"), dir = base + "/s";
  const std::string good = tiny_sweep(dir);
  fs::create_directories(dir + "/points/mu_1_F_0.05");
  put(dir + "/points/mu_1_F_0.05/run.json", "{\"schema\":1,\"converged\":true}");
  // a record from before the schema: refused, saying to run the point again
  fs::create_directories(dir + "/points/mu_2_F_0.05");
  put(dir + "/points/mu_2_F_0.05/run.json", "{\"converged\":true,\"friction\":2}");
  // a point whose analysis lacks what the report draws: left out, the key named
  auto j = nlohmann::json::parse(test::slurp(good + "/run.json"));
  j["friction"] = 0.5;
  j["analysis"].erase("layers");
  fs::create_directories(dir + "/points/mu_0.5_F_0.05");
  for (const char* f : {"initial.contacts", "final.contacts"}) fs::copy_file(good + "/" + f, dir + "/points/mu_0.5_F_0.05/" + f);
  write_json_file(dir + "/points/mu_0.5_F_0.05/run.json", j);
  // all belong to the sweep's grid (the summary takes only the points sweep.json lists)
  auto plan = nlohmann::json::parse(test::slurp(dir + "/sweep.json"));
  for (const char* p : {"points/mu_1_F_0.05", "points/mu_2_F_0.05", "points/mu_0.5_F_0.05"}) plan["points"].push_back({{"dir", p}});
  write_json_file(dir + "/sweep.json", plan);
  const test::Cli r = run_greenpack({"report", dir}, base + "/report.log");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("warning: " + dir + "/points/mu_1_F_0.05/run.json: \"version\" is missing or not a text; the point is left out of the summary"),
            std::string::npos) << r.out;
  EXPECT_NE(r.out.find("warning: " + dir + "/points/mu_2_F_0.05/run.json has no \"schema\": it was written by a greenpack before 0.2.0"),
            std::string::npos) << r.out;
  EXPECT_NE(r.out.find("run the point again (greenpack run --overwrite; greenpack sweep reruns it); the point is left out of the summary"),
            std::string::npos) << r.out;
  EXPECT_NE(r.out.find("warning: " + dir + "/points/mu_0.5_F_0.05/run.json: \"analysis.layers\" is missing or not a list; the point is left out of the summary"),
            std::string::npos) << r.out;
  const auto s = nlohmann::json::parse(test::slurp(dir + "/summary.json"));
  EXPECT_EQ(s["points"].size(), 1u);
  EXPECT_NE(test::slurp(dir + "/report/index.html").find(", 1 analysed point."), std::string::npos);
}

TEST(HostileIo, CorruptPackingCacheIsReportedByNameAndComputedAgain) {
  const std::string d = test::temp_dir("packing_cache") + "/cache";
  fs::remove_all(d);
  const Config c = Config::load("", {"packing.cells=4", "packing.protocol=compress", "packing.compression_stages=2", "packing.jitter=0.02"});
  std::string source;
  const Packing first = make_packing_cached(c, d, &source);
  EXPECT_EQ(source, "computed");
  std::string ckpt, key;
  for (const auto& e : fs::directory_iterator(d)) (e.path().extension() == ".ckpt" ? ckpt : key) = e.path().string();
  ASSERT_FALSE(ckpt.empty());
  ASSERT_FALSE(key.empty());
  const std::string whole = test::slurp(ckpt);
  for (const auto& [file, bytes] : std::vector<std::pair<std::string, std::string>>{
           {ckpt, whole.substr(0, whole.size() / 2)}, {key, "{\"packing\": 1"}}) {
    const std::string kept = test::slurp(file);
    put(file, bytes);
    testing::internal::CaptureStderr();
    const Packing again = make_packing_cached(c, d, &source);
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_EQ(source, "computed");
    EXPECT_NE(err.find("warning: packing cache file " + file + " is unreadable"), std::string::npos) << err;
    EXPECT_NE(err.find("computing the packing again"), std::string::npos) << err;
    EXPECT_EQ(again.particles.position, first.particles.position);
    EXPECT_EQ(test::slurp(file), kept);  // made again, whole
    make_packing_cached(c, d, &source);
    EXPECT_EQ(source, "cache");
  }
}

TEST(HostileIo, NonNumericCountInALammpsDumpNamesTheFileAndLine) {
  const std::string d = test::temp_dir("lammps_count");
  auto [atoms, contacts] = lammps_dumps();
  put(d + "/atoms.dump", atoms);
  put(d + "/contacts.dump", contacts);
  Box box;
  EXPECT_EQ(read_lammps_contacts(d + "/atoms.dump", d + "/contacts.dump", &box).size(), 6u);
  auto error_of = [&](const std::string& a, const std::string& c) {
    put(d + "/atoms.dump", a);
    put(d + "/contacts.dump", c);
    try {
      read_lammps_contacts(d + "/atoms.dump", d + "/contacts.dump", &box);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  auto swap = [](std::string s, const std::string& from, const std::string& to) { return s.replace(s.find(from), from.size(), to); };
  EXPECT_EQ(error_of(swap(atoms, "ATOMS\n8\n", "ATOMS\neight\n"), contacts),
            "LAMMPS dump " + d + "/atoms.dump, line 4: 'eight' is not the number of atoms (a non-negative integer)");
  EXPECT_EQ(error_of(atoms, swap(contacts, "ENTRIES\n6\n", "ENTRIES\n6x\n")),
            "LAMMPS dump " + d + "/contacts.dump, line 4: '6x' is not the number of entries (a non-negative integer)");
  EXPECT_EQ(error_of(swap(atoms, "TIMESTEP\n100\n", "TIMESTEP\n1e2\n"), contacts),
            "LAMMPS dump " + d + "/atoms.dump, line 2: '1e2' is not a timestep (a non-negative integer)");
  EXPECT_NE(error_of(atoms, swap(contacts, "ENTRIES\n6\n", "ENTRIES\n99999999999\n")).find("line 4: the number of entries 99999999999 is more than the file can hold"),
            std::string::npos);
  EXPECT_NE(error_of(atoms, swap(contacts, "ENTRIES\n6\n", "ENTRIES\n5\n")).find("line 15: unexpected line"), std::string::npos);
  // box bounds: exactly 'lo hi', orthogonal boxes only
  EXPECT_EQ(error_of(swap(atoms, "0 4\n0 4\n0 4\n", "0 4\n0 4 7\n0 4\n"), contacts),
            "LAMMPS dump " + d + "/atoms.dump, line 7: more than 2 values in the line: 0 4 7");
  EXPECT_NE(error_of(swap(atoms, "BOX BOUNDS pp pp pp", "BOX BOUNDS xy xz yz pp pp pp"), contacts).find("line 5: a triclinic box"),
            std::string::npos);
  // the dump written for the LAMMPS cross-check (read_lammps_dump) too
  put(d + "/final.dump", "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n1O\n");
  try {
    read_lammps_dump(d + "/final.dump");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "LAMMPS dump " + d + "/final.dump, line 4: '1O' is not the number of atoms (a non-negative integer)");
  }
}

// cg --lammps: a non-periodic box, and a contact listed twice, refused naming the file and line
TEST(HostileIo, NonPeriodicLammpsDumpsAndDuplicatedContactRowsAreRefused) {
  const std::string d = test::temp_dir("lammps_periodic");
  auto [atoms, contacts] = lammps_dumps();
  auto error_of = [&](const std::string& a, const std::string& c) {
    put(d + "/atoms.dump", a);
    put(d + "/contacts.dump", c);
    try {
      Box box;
      read_lammps_contacts(d + "/atoms.dump", d + "/contacts.dump", &box);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  auto swap = [](std::string s, const std::string& from, const std::string& to) { return s.replace(s.find(from), from.size(), to); };
  ASSERT_EQ(error_of(atoms, contacts), "no error");
  const std::string allowed = "the box is not periodic in every direction; greenpack reads periodic boxes only, "
                              "'ITEM: BOX BOUNDS pp pp pp' (LAMMPS's boundary p p p)";
  for (const std::string flags : {"ff ff ff", "ff pp pp", "pp pp fm", "pp pp", "pp pp pp pp", ""}) {
    const std::string line = "ITEM: BOX BOUNDS" + std::string(flags.empty() ? "" : " ") + flags;
    EXPECT_EQ(error_of(swap(atoms, "ITEM: BOX BOUNDS pp pp pp", line), contacts),
              "LAMMPS dump " + d + "/atoms.dump, line 5: '" + line + "': " + allowed);
    EXPECT_EQ(error_of(atoms, swap(contacts, "ITEM: BOX BOUNDS pp pp pp", line)),
              "LAMMPS dump " + d + "/contacts.dump, line 5: '" + line + "': " + allowed);
  }
  // a contact row twice (the count raised with it), or its pair the other way round
  EXPECT_EQ(error_of(atoms, swap(swap(contacts, "ENTRIES\n6\n", "ENTRIES\n7\n"), "3 4 -0.375 0.5 0.25\n", "3 4 -0.375 0.5 0.25\n3 4 -0.375 0.5 0.25\n")),
            "LAMMPS dump " + d + "/contacts.dump, line 14: the pair of atoms 3 and 4 is listed again (first at line 13); each pair "
            "may appear once in a snapshot, as compute pair/local writes it");
  EXPECT_EQ(error_of(atoms, swap(swap(contacts, "ENTRIES\n6\n", "ENTRIES\n7\n"), "7 8 -0.25 0.125 0.0625\n", "7 8 -0.25 0.125 0.0625\n2 1 0.5 -0.125 -0.25\n")),
            "LAMMPS dump " + d + "/contacts.dump, line 16: the pair of atoms 2 and 1 is listed again (first at line 10); each pair "
            "may appear once in a snapshot, as compute pair/local writes it");
  // the atoms dump of greenpack's own LAMMPS engine too
  put(d + "/final.dump", swap(atoms, "pp pp pp", "ff ff ff"));
  try {
    read_lammps_dump(d + "/final.dump");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "LAMMPS dump " + d + "/final.dump, line 5: 'ITEM: BOX BOUNDS ff ff ff': " + allowed);
  }
}

TEST(HostileIo, FailedWritesLeaveNoTempFileAndTheOldFileWhole) {
  const std::string d = test::temp_dir("failed_writes");
  const Packing pk = test::random_packing(3, 0.6, 0.05, 0.1, 3);
  Checkpoint ck;
  ck.box = pk.box;
  ck.particles = pk.particles;
  ck.reference = pk.particles.position;
  std::vector<double> col(2000, 0.5);
  std::vector<ContactRecord> contacts(100);
  const StressField field = labelled_field(8, 1);
  const std::vector<std::pair<std::string, std::function<void(const std::string&)>>> writers{
      {"json", [&](const std::string& p) { write_json_file(p, nlohmann::json(col)); }},
      {"checkpoint", [&](const std::string& p) { write_checkpoint(p, ck); }},
      {"csv", [&](const std::string& p) { write_csv(p, "c", {{"a", &col}}); }},
      {"contacts", [&](const std::string& p) { write_contacts(p, contacts, pk.box); }},
      {"npy", [&](const std::string& p) { write_field_npy(p, field, FieldPrecision::float64); }},
      {"vti", [&](const std::string& p) { write_field_vti(p, field, FieldPrecision::float64); }},
      {"vtu", [&](const std::string& p) { write_vtu(p, pk.particles.position, {}); }},
      {"lammps data", [&](const std::string& p) { write_lammps_data(p, pk.particles, pk.box, 1.0); }},
      {"body throws", [&](const std::string& p) {
         write_file_atomically(p, [](std::ostream& o) { o << "half"; throw Error("the body failed"); });
       }},
  };
  // a full disk, as the file size limit makes it: every write fails part way
  signal(SIGXFSZ, SIG_IGN);
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  for (const auto& [name, write] : writers) {
    const std::string p = d + "/" + name + ".out";
    put(p, "OLD");
    rlimit small = old;
    small.rlim_cur = 1024;
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
    bool failed = false;
    try {
      write(p);
    } catch (const Error& e) {
      failed = true;
      if (name != "body throws") {
        EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
      }
    }
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &old), 0);
    EXPECT_TRUE(failed) << name;
    EXPECT_EQ(test::slurp(p), "OLD") << name;
    EXPECT_FALSE(fs::exists(p + ".tmp")) << name;
    // the rename fails (a non-empty directory is in the way)
    const std::string blocked = d + "/" + name + ".dir";
    fs::create_directories(blocked + "/inside");
    EXPECT_THROW(write(blocked), Error) << name;
    EXPECT_FALSE(fs::exists(blocked + ".tmp")) << name;
    // and without a limit the write succeeds
    if (name != "body throws") {
      write(p);
      EXPECT_GT(fs::file_size(p), 1024u) << name;
    }
  }
  signal(SIGXFSZ, SIG_DFL);
}

// ------------------------------------------------------------- 200 random corruptions

TEST(HostileIo, TwoHundredRandomCorruptionsGiveTheRightResultOrAClearError) {
  const std::string base = test::temp_dir("fuzz");
  std::mt19937_64 rng(20261214);
  auto pick = [&](std::size_t n) { return std::size_t(rng() % n); };
  int errors = 0, accepted = 0;
  // truncation, a changed byte, or an edit of the header/keys: kind 0, 1, 2
  auto truncate = [&](const std::string& s) { return s.substr(0, pick(s.size())); };
  auto change_byte = [&](std::string s, std::size_t from, std::size_t to, const std::string& alphabet) {
    const std::size_t at = from + pick(to - from);
    char c;
    do c = alphabet.empty() ? char(rng() & 0xff) : alphabet[pick(alphabet.size())];
    while (c == s[at]);
    s[at] = c;
    return s;
  };

  // 1. a checkpoint: every corruption is an error (header checks, size and checksum)
  {
    Packing pk = test::random_packing(3, 0.70, 0.08, 0.15, 9, 0.05, 0.2);
    System sys(pk.particles, pk.box, test::default_engine(0.3));
    sys.run(20);
    const std::string path = base + "/state.ckpt";
    write_checkpoint(path, Checkpoint::capture(sys));
    const std::string good = test::slurp(path);
    ASSERT_NO_THROW(read_checkpoint(path));
    for (int k = 0; k < 50; ++k) {
      std::string bad;
      switch (k % 3) {
        case 0: bad = truncate(good); break;
        case 1: bad = change_byte(good, 0, good.size(), ""); break;
        default: {  // a header field: version, byte order, payload size or checksum
          bad = good;
          const std::size_t field = 8 + 4 * pick(6);
          bad[field + pick(4)] ^= char(1 + pick(255));
        }
      }
      put(path, bad);
      try {
        read_checkpoint(path);
        ADD_FAILURE() << "checkpoint corruption " << k << " was accepted";
      } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
        ++errors;
      }
    }
  }

  // 2. an .npy (no checksum: the header is corrupted, and the data cut): the data exactly, or an error
  {
    const StressField f = labelled_field(4, 2);
    const std::string path = base + "/f.npy";
    write_field_npy(path, f, FieldPrecision::float64);
    const std::string good = test::slurp(path);
    const std::size_t data_at = good.size() - 8 * f.grid.points() * 2;
    const std::vector<double> expect = first_fastest(f);
    // the same bytes read as C order, independently: file position p holds a[ix, iy, iz, c] with
    // p = ((ix n + iy) n + iz) C + c when fortran_order is False
    std::vector<double> as_c(expect.size());
    {
      const int n = 4;
      std::size_t p = 0;
      for (int ix = 0; ix < n; ++ix)
        for (int iy = 0; iy < n; ++iy)
          for (int iz = 0; iz < n; ++iz)
            for (int c = 0; c < 2; ++c, ++p) as_c[std::size_t(c) * 64 + f.grid.index(ix, iy, iz)] = expect[p];
    }
    const std::vector<std::pair<std::string, std::string>> edits{
        {"True", "False"}, {"True", "1"}, {"'<f8'", "'<f4'"}, {"'<f8'", "'<c16'"}, {"'<f8'", "'|u1'"}, {"(4, 4, 4, 2)", "(4, 4, 4)"},
        {"(4, 4, 4, 2)", "(8, 4, 4, 2)"}, {"(4, 4, 4, 2)", "(4, 4, 4, 2, 1)"}, {"(4, 4, 4, 2)", "(128,)"}, {"'shape'", "'Shape'"},
        {"'descr': '<f8', ", ""}, {"{", "["}, {", }", ", 'x': 1}"}, {"NUMPY\x01", "NUMPY\x02"}, {"NUMPY", "NUMPZ"}};
    for (int k = 0; k < 50; ++k) {
      std::string bad = good;
      bool c_order = false;
      switch (k % 3) {
        case 0: bad = truncate(good); break;
        case 1: bad = change_byte(good, 0, data_at, ""); break;
        default: {
          const auto& [from, to] = edits[pick(edits.size())];
          bad = npy_edit(good, from, to);
          c_order = from == "True" && to == "False";
        }
      }
      put(path, bad);
      try {
        const std::vector<double> v = read_field_npy(path, {4, 4, 4, 2});
        EXPECT_EQ(v, c_order ? as_c : expect) << "npy corruption " << k << " read as other values";
        ++accepted;
      } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
        ++errors;
      }
    }
  }

  // 3. a LAMMPS dump pair (text, no checksum): bytes changed to characters no number holds, cuts,
  // edited counts and lines; the original contacts exactly, or an error
  {
    const auto [atoms, contacts] = lammps_dumps();
    const std::string a = base + "/atoms.dump", c = base + "/contacts.dump";
    put(a, atoms);
    put(c, contacts);
    Box box;
    const auto expect = read_lammps_contacts(a, c, &box);
    ASSERT_EQ(expect.size(), 6u);
    const std::vector<std::pair<std::string, std::string>> edits{
        {"ATOMS\n8\n", "ATOMS\nabc\n"}, {"ATOMS\n8\n", "ATOMS\n-8\n"}, {"ATOMS\n8\n", "ATOMS\n7\n"}, {"ATOMS\n8\n", "ATOMS\n9\n"},
        {"ENTRIES\n6\n", "ENTRIES\n6.0\n"}, {"ENTRIES\n6\n", "ENTRIES\n\n"}, {"ENTRIES\n6\n", "ENTRIES\n5\n"},
        {"ENTRIES\n6\n", "ENTRIES\n1e9\n"}, {"TIMESTEP\n100\n", "TIMESTEP\n101\n"}, {"ITEM: TIMESTEP\n", ""},
        {"0 4\n0 4\n0 4\n", "0 4\n0 4\n"}, {"0 4\n", "4 0\n"}, {"\n2 4 ", "\n2 2 "}, {"\n2 3.125", "\n1 3.125"},
        {"\n1 2 ", "\n1 9 "}, {"0.5\n", "0.5\njunk\n"}};
    for (int k = 0; k < 50; ++k) {
      bool on_atoms = k % 2;
      std::string bad = on_atoms ? atoms : contacts;
      switch (k % 3) {
        case 0: bad = truncate(bad); break;
        case 1: bad = change_byte(bad, 0, bad.size(), "qQ#@!,;:x"); break;
        default: {  // in the file that holds the edited text
          const auto& [from, to] = edits[pick(edits.size())];
          if (bad.find(from) == std::string::npos) on_atoms = !on_atoms, bad = on_atoms ? atoms : contacts;
          bad.replace(bad.find(from), from.size(), to);
        }
      }
      put(on_atoms ? a : c, bad);
      put(on_atoms ? c : a, on_atoms ? contacts : atoms);
      try {
        const auto got = read_lammps_contacts(a, c, &box);
        EXPECT_TRUE(same_contacts(got, expect)) << "dump corruption " << k << " read as other contacts:\n" << bad;
        ++accepted;
      } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(on_atoms ? a : c), std::string::npos) << e.what();
        ++errors;
      }
    }
  }

  // 4. a point's run.json through the summary (and every fifth through the report): the point
  // left out with a warning naming the file, a clear error, or the row what the file says
  {
    const std::string dir = base + "/sweep";
    const std::string point = tiny_sweep(dir);
    const std::string path = point + "/run.json", good = test::slurp(path);
    const auto original = nlohmann::json::parse(good);
    const std::vector<std::string> keys{"friction", "apparent_force", "converged", "particles", "box_length", "calibrated",
                                        "swelling", "timings", "config", "analysis", "centre_position"};
    const std::vector<std::string> analysis_keys{"response", "layers", "theta_mu", "xi_mu", "spans_domain", "r_min", "isotropic"};
    for (int k = 0; k < 50; ++k) {
      std::string bad;
      switch (k % 3) {
        case 0: bad = truncate(good); break;
        case 1: bad = change_byte(good, 0, good.size(), "\"{}[],:0123456789.-eEtrufalsn x\\"); break;
        default: {
          nlohmann::json j = original;
          const nlohmann::json values[] = {nullptr, "text", -1, 1.5, true, nlohmann::json::array(), nlohmann::json::object()};
          nlohmann::json& where = pick(2) ? j : j["analysis"];
          const std::string key = &where == &j ? keys[pick(keys.size())] : analysis_keys[pick(analysis_keys.size())];
          if (pick(3) == 0) where.erase(key);
          else where[key] = values[pick(7)];
          bad = j.dump(2);
        }
      }
      put(path, bad);
      nlohmann::json parsed;
      bool valid = true;
      try {
        parsed = nlohmann::json::parse(bad);
      } catch (const std::exception&) {
        valid = false;
      }
      testing::internal::CaptureStderr();
      try {
        const nlohmann::json s = summarize_sweep(dir).to_json();
        const std::string err = testing::internal::GetCapturedStderr();
        if (s["points"].empty()) {
          EXPECT_NE(err.find("warning: " + path + ": "), std::string::npos) << "run.json corruption " << k << " left out silently";
          ++errors;
        } else if (!valid) {
          ADD_FAILURE() << "invalid JSON accepted: " << bad;
        } else {
          const auto& row = s["points"][0];
          EXPECT_EQ(row["friction"], parsed["friction"]);
          EXPECT_EQ(row["force_target"], parsed["config"]["perturbation"]["force"]);
          EXPECT_EQ(row["apparent_force"], parsed["apparent_force"]);
          EXPECT_EQ(row["converged"], parsed["converged"]);
          EXPECT_EQ(row["particles"], parsed["particles"]);
          ++accepted;
        }
        if (k % 5 == 0) {
          testing::internal::CaptureStderr();
          try {
            write_report(dir);
          } catch (const Error& e) {
            ++errors;
          }
          testing::internal::GetCapturedStderr();
        }
      } catch (const Error& e) {
        testing::internal::GetCapturedStderr();
        EXPECT_NE(std::string(e.what()).find(dir), std::string::npos) << e.what();
        ++errors;
      } catch (const std::exception& e) {
        testing::internal::GetCapturedStderr();
        ADD_FAILURE() << "run.json corruption " << k << ": a raw exception: " << e.what() << "\n" << bad;
      }
    }
  }
  std::printf("[ FUZZ     ] 200 corruptions: %d clear errors or warnings, %d read exactly as the file says\n", errors, accepted);
  EXPECT_GE(errors, 150);
}
