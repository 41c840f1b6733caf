// Configuration: defaults, overrides and the errors for bad input; the CLI's exit codes.
#include <cstdio>
#include <fstream>
#include <regex>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "helpers.hpp"
#include "config/config.hpp"
#include "pipeline/setup.hpp"

using namespace greenpack;

namespace {

std::string error_of(const std::string& path, std::vector<std::string> sets) {
  try {
    Config::load(path, sets);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Config, DefaultsFollowTheDesign) {
  const Config c = Config::load("", {});
  EXPECT_EQ(c.packing.cells, 20);
  EXPECT_DOUBLE_EQ(c.packing.phi, 0.742);
  EXPECT_DOUBLE_EQ(c.integration.dt, 0.05);
  const EngineParams e = engine_params(c);
  EXPECT_NEAR(e.contact.gamman, 2.0 * std::sqrt(2.0), 1e-12);  // e = 0: critical
  EXPECT_NEAR(e.contact.gammat, std::sqrt(2.0), 1e-12);
  EXPECT_DOUBLE_EQ(e.contact.kt, 1.0);
}

TEST(Config, FileAndOverrides) {
  const std::string path = test::temp_dir("cfg") + "/c.toml";
  std::ofstream(path) << "[packing]\ncells = 6\nphi = 0.74\n[contact]\nfriction = 1\n";
  const Config c = Config::load(path, {"contact.friction=0.25", "packing.protocol=compress"});
  EXPECT_EQ(c.packing.cells, 6);
  EXPECT_DOUBLE_EQ(c.packing.phi, 0.74);
  EXPECT_DOUBLE_EQ(c.contact.friction, 0.25);
  EXPECT_EQ(c.packing.protocol, "compress");
}

TEST(Config, BadInputNamesTheKeyAndWhatIsAllowed) {
  std::string e = error_of("", {"packing.cellz=4"});
  EXPECT_NE(e.find("packing.cellz"), std::string::npos) << e;
  EXPECT_NE(e.find("packing.cells"), std::string::npos) << e;
  e = error_of("", {"packing.cells=\"many\""});
  EXPECT_NE(e.find("packing.cells"), std::string::npos) << e;
  EXPECT_NE(e.find("integer"), std::string::npos) << e;
  e = error_of("", {"packing.cells=2.5"});
  EXPECT_NE(e.find("integer"), std::string::npos) << e;
  e = error_of("", {"packing.phi=1.5"});
  EXPECT_NE(e.find("packing.phi"), std::string::npos) << e;
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
  EXPECT_NE(e.find("(0, 1)"), std::string::npos) << e;
  e = error_of("", {"contact.friction=-1"});
  EXPECT_NE(e.find("contact.friction"), std::string::npos) << e;
  e = error_of("", {"packing.protocol=squash"});
  EXPECT_NE(e.find("\"lattice\""), std::string::npos) << e;
  e = error_of("", {"nonsense"});
  EXPECT_NE(e.find("KEY=VALUE"), std::string::npos) << e;
  const std::string path = test::temp_dir("cfg_bad") + "/bad.toml";
  std::ofstream(path) << "[pakcing]\ncells = 6\n";
  e = error_of(path, {});
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("pakcing.cells"), std::string::npos) << e;
  std::ofstream(path) << "[packing\ncells = 6\n";
  e = error_of(path, {});
  EXPECT_NE(e.find(path + ":1"), std::string::npos) << e;
}

TEST(Config, AKeyGivenTwiceInTheOverridesIsRefusedLikeARepeatedTomlKey) {
  std::string e = error_of("", {"packing.cells=6", "contact.friction=1", "packing.cells = 8"});
  EXPECT_NE(e.find("--set packing.cells is given twice (packing.cells=6 and packing.cells=8)"), std::string::npos) << e;
  e = error_of("", {"sweep.force=0.1", "sweep.force=0.1"});  // the same value twice too
  EXPECT_NE(e.find("--set sweep.force is given twice"), std::string::npos) << e;
  // a --set over the file's key is what --set is for
  const std::string path = test::temp_dir("cfg_twice") + "/c.toml";
  std::ofstream(path) << "[packing]\ncells = 6\n";
  EXPECT_EQ(Config::load(path, {"packing.cells=8"}).packing.cells, 8);
  // as a repeated key of a file is refused
  std::ofstream(path) << "[packing]\ncells = 6\ncells = 8\n";
  EXPECT_NE(error_of(path, {}).find(path), std::string::npos);
}

TEST(Config, SweepListEntriesFollowTheRangesOfThePointKeys) {
  std::string e = error_of("", {"sweep.friction=0 0.05 20000"});
  EXPECT_NE(e.find("sweep.friction: the entry '20000' is out of range: each entry is one point's contact.friction, which allows a number in [0, 10000]"),
            std::string::npos) << e;
  Config c = Config::load("", {"sweep.friction=1e-320, 0", "sweep.force=5e-324"});
  EXPECT_EQ(sweep_frictions(c), (std::vector<double>{1e-320, 0}));
  EXPECT_EQ(sweep_forces(c), (std::vector<double>{5e-324}));
  EXPECT_EQ(Config::load("", {"contact.friction=1e-320"}).contact.friction, 1e-320);  // the point's own key takes it
  e = error_of("", {"sweep.force=2e-324"});
  EXPECT_NE(e.find("sweep.force: '2e-324' is below the smallest positive double"), std::string::npos) << e;
  e = error_of("", {"sweep.force=1e400"});
  EXPECT_NE(e.find("sweep.force: '1e400' is not a positive finite number"), std::string::npos) << e;
}

TEST(Cli, ASetKeyGivenTwiceIsAnError) {
  const std::string d = test::temp_dir("cli_twice");
  const test::Cli r = test::run_cli("run --dry-run -o " + d + "/r --set packing.cells=6 --set packing.cells=8");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("--set packing.cells is given twice (packing.cells=6 and packing.cells=8)"), std::string::npos) << r.out;
  const test::Cli s = test::run_cli("sweep --dry-run -o " + d + "/s --set sweep.friction=1 --set packing.cells=6 --set sweep.friction=2");
  EXPECT_EQ(s.rc, 2) << s.out;
  EXPECT_NE(s.out.find("--set sweep.friction is given twice"), std::string::npos) << s.out;
  EXPECT_FALSE(std::filesystem::exists(d + "/r"));
}

TEST(Cli, ErrorsExitNonZeroAndNameTheKey) {
  test::Cli r = test::run_cli("simulate --set packing.phi=2 -o " + test::temp_dir("cli_bad"));
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("packing.phi"), std::string::npos) << r.out;
  r = test::run_cli("simulate /nonexistent/config.toml");
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.out.find("/nonexistent/config.toml"), std::string::npos) << r.out;
  r = test::run_cli("--version");
  EXPECT_EQ(r.rc, 0);
  EXPECT_NE(r.out.find("greenpack 0."), std::string::npos);
  EXPECT_NE(r.out.find("(commit "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" build)"), std::string::npos) << r.out;
  // in a git checkout of its own (SRC/.git, as the build looks for it) the commit is one of the
  // repository's, HEAD or an ancestor of it (HEAD may have moved on since the build)
  const std::string src = GREENPACK_SOURCE_DIR;
  if (std::filesystem::exists(src + "/.git")) {
    const auto at = r.out.find("(commit ");
    ASSERT_NE(at, std::string::npos);
    std::string commit = r.out.substr(at + 8, r.out.find_first_of(",)", at) - at - 8);
    commit = commit.substr(0, commit.find("-dirty"));
    ASSERT_NE(commit, "unknown") << r.out;
    EXPECT_EQ(test::run_shell("git -C '" + src + "' merge-base --is-ancestor '" + commit + "' HEAD 2>&1").rc, 0) << r.out;
  }
  r = test::run_cli("simulate --help");
  EXPECT_EQ(r.rc, 0);
  EXPECT_NE(r.out.find("contact.friction"), std::string::npos);
}

TEST(Cli, SimulateRestartEqualsUnbrokenRunByteForByte) {
  const std::string d = test::temp_dir("cli_restart");
  const std::string common = " --set packing.cells=4 --set perturbation.swelling=0.02 --set perturbation.cluster_radius=1.2 --quiet";
  ASSERT_EQ(test::run_cli("simulate --set simulate.steps=80 -o " + d + "/full" + common).rc, 0);
  ASSERT_EQ(test::run_cli("simulate --set simulate.steps=40 -o " + d + "/half" + common).rc, 0);
  ASSERT_EQ(test::run_cli("simulate --set simulate.steps=40 --set simulate.restart=" + d + "/half/final.ckpt -o " + d + "/rest" + common).rc, 0);
  const std::string a = test::slurp(d + "/full/final.ckpt"), b = test::slurp(d + "/rest/final.ckpt");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == b) << "restarted checkpoint differs from the unbroken run's";
}

TEST(Cli, CmakeInstallPutsTheBinaryExamplesAndDocsInThePrefix) {
  const std::string prefix = test::temp_dir("install") + "/prefix";
  const std::string build = std::filesystem::path(GREENPACK_CLI).parent_path().string();
  const test::Cli r = test::run_shell("cmake --install '" + build + "' --prefix '" + prefix + "' 2>&1");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_EQ(test::run_shell("'" + prefix + "/bin/greenpack' --version").rc, 0);
  EXPECT_TRUE(std::filesystem::exists(prefix + "/share/greenpack/examples/demo.toml"));
  EXPECT_TRUE(std::filesystem::exists(prefix + "/share/doc/greenpack/docs/user-guide.md"));
  EXPECT_TRUE(std::filesystem::exists(prefix + "/share/doc/greenpack/docs/definitions.md"));
  // the installed README's relative links lead to installed files
  const std::string readme = test::slurp(prefix + "/share/doc/greenpack/README.md");
  const std::regex link(R"(\]\(([^)#:]+)\))");
  int links = 0;
  for (auto it = std::sregex_iterator(readme.begin(), readme.end(), link); it != std::sregex_iterator(); ++it, ++links)
    EXPECT_TRUE(std::filesystem::exists(prefix + "/share/doc/greenpack/" + (*it)[1].str())) << (*it)[1];
  EXPECT_GE(links, 4);
  // the Python package lands where Debian's python3 looks under the prefix, and imports from there
  const test::Cli py = test::run_shell("cd / && PYTHONPATH=$(ls -d '" + prefix + "'/lib/python3.*/dist-packages) /usr/bin/python3 -c "
                                       "'import greenpack, os; print(greenpack.__version__, os.path.dirname(greenpack.__file__))' 2>&1");
  EXPECT_EQ(py.rc, 0) << py.out;
  EXPECT_NE(py.out.find("0.2.0 " + prefix), std::string::npos) << py.out;
  EXPECT_TRUE(std::filesystem::exists(prefix + "/share/doc/greenpack/results/README.md"));
}

TEST(Cli, PrintConfigLoadsBackAndDryRunWritesNothing) {
  const std::string d = test::temp_dir("print_config");
  const test::Cli a = test::run_cli("run --print-config --set packing.cells=7 --set 'analysis.layer_names=a\"b c\\d e'");
  ASSERT_EQ(a.rc, 0) << a.out;
  std::ofstream(d + "/c.toml") << a.out;
  const Config c = Config::load(d + "/c.toml", {});
  EXPECT_EQ(c.packing.cells, 7);
  EXPECT_EQ(c.analysis.layer_names, "a\"b c\\d e");
  EXPECT_EQ(c.to_json(), Config::load("", {"packing.cells=7", "analysis.layer_names=a\"b c\\d e"}).to_json());
  EXPECT_EQ(test::run_cli("run --print-config " + d + "/c.toml").out, a.out);
  // dry runs say what would run and create nothing
  const test::Cli s = test::run_cli("sweep " + std::string(GREENPACK_SOURCE_DIR) + "/examples/paper.toml --dry-run -o " + d + "/sw");
  ASSERT_EQ(s.rc, 0) << s.out;
  EXPECT_NE(s.out.find("108 points (12 frictions x 9 forces): 0 finished"), std::string::npos) << s.out;
  EXPECT_NE(s.out.find("N = 256000 particles"), std::string::npos) << s.out;
  EXPECT_NE(s.out.find("disk for the points to run: about"), std::string::npos) << s.out;
  EXPECT_FALSE(std::filesystem::exists(d + "/sw"));
  // the N ~ 10^8 preset: one point on the wedge, its estimate (measured 8.82 GB; docs/validation.md)
  // between 7 and 11 GB
  const test::Cli hg = test::run_cli("sweep " + std::string(GREENPACK_SOURCE_DIR) + "/examples/paper_huge.toml --dry-run -o " + d + "/hg");
  ASSERT_EQ(hg.rc, 0) << hg.out;
  EXPECT_NE(hg.out.find("N = 99588352 particles"), std::string::npos) << hg.out;
  const std::size_t at = hg.out.find("peak memory: about ");
  ASSERT_NE(at, std::string::npos) << hg.out;
  const double gb = std::stod(hg.out.substr(at + 19));
  EXPECT_GT(gb, 7.0);
  EXPECT_LT(gb, 11.0);
  const test::Cli r = test::run_cli("run --dry-run -o " + d + "/r --set packing.cells=400");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("TOO MUCH"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(d + "/r"));
  // each command's help lists its own keys and the global flags
  const test::Cli h = test::run_cli("cg --help");
  EXPECT_NE(h.out.find("cg.width"), std::string::npos);
  EXPECT_EQ(h.out.find("packing.cells"), std::string::npos);
  EXPECT_NE(h.out.find("--progress"), std::string::npos);
  EXPECT_NE(test::run_cli("analyze --help").out.find("analysis.angle_bin"), std::string::npos);
  const test::Cli sw = test::run_cli("sweep --help");
  EXPECT_NE(sw.out.find("sweep.friction"), std::string::npos);
  EXPECT_NE(sw.out.find("--dry-run"), std::string::npos);
}
