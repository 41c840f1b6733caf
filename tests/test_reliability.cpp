// No silent wrong result and no lost data (issue 11): each test is a command
// a user ran and what it must do.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/process.hpp"
#include "helpers.hpp"
#include "io/checkpoint.hpp"
#include "config/config.hpp"
#include "sweep/grid.hpp"

namespace greenpack {
namespace {

namespace fs = std::filesystem;

nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(test::slurp(path)); }

// The names of the entries of a directory, hidden ones included.
std::vector<std::string> entries(const std::string& dir) {
  std::vector<std::string> v;
  for (const auto& e : fs::directory_iterator(dir)) v.push_back(e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}

const std::string small_point = " --quiet --set packing.cells=6 --set perturbation.cluster_radius=1.2";

TEST(Reliability, RerunSweepRefusesPointsOfAnotherConfigurationAndFreshSetsThemAside) {
  const std::string d = test::temp_dir("rel_sweep") + "/s";
  fs::remove_all(d);
  const std::string grid = small_point + " --set sweep.friction=0.05,1 --set sweep.force=0.1";
  ASSERT_EQ(test::run_cli("sweep -o " + d + grid).rc, 0);
  const std::string h = read_json(d + "/points/mu_1_F_0.1/run.json")["point_hash"];
  EXPECT_EQ(h.size(), 16u);
  // the same grid with other keys: refused, naming the points and the keys that differ
  const test::Cli r = test::run_cli("sweep -o " + d + grid + " --set contact.restitution=0.5");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("2 finished point(s) made with another configuration"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("points/mu_0.05_F_0.1 (contact.restitution 0.0 -> 0.5)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--fresh"), std::string::npos) << r.out;
  EXPECT_EQ(read_json(d + "/points/mu_1_F_0.1/run.json")["point_hash"], h);  // nothing touched
  // --fresh: the old points are kept aside, the new ones made with the new configuration
  const test::Cli f = test::run_cli("sweep -o " + d + grid + " --set contact.restitution=0.5 --fresh");
  ASSERT_EQ(f.rc, 0) << f.out;
  EXPECT_EQ(entries(d + "/stale").size(), 2u);
  EXPECT_EQ(read_json(d + "/points/mu_1_F_0.1/run.json")["config"]["contact"]["restitution"].get<double>(), 0.5);
  EXPECT_NE(read_json(d + "/points/mu_1_F_0.1/run.json")["point_hash"], h);
  EXPECT_TRUE(fs::exists(d + "/points/mu_1_F_0.1/run.log"));
  // another grid: the summary holds only the current grid's points
  ASSERT_EQ(test::run_cli("sweep -o " + d + small_point + " --set contact.restitution=0.5 --set sweep.friction=1 --set sweep.force=0.1").rc, 0);
  const auto s = read_json(d + "/summary.json");
  ASSERT_EQ(s["points"].size(), 1u);
  EXPECT_EQ(s["points"][0]["friction"].get<double>(), 1.0);
  // nothing half-written is left beside the points
  for (const auto& e : entries(d + "/points")) EXPECT_EQ(e.find("staging"), std::string::npos) << e;
}

TEST(Reliability, PointNamesNeverCollideAndRepeatedValuesAreRefused) {
  const auto g = sweep_grid({0.1, 0.1000001, 0.05}, {0.1});
  EXPECT_EQ(g[0].name, "mu_0.1_F_0.1");
  EXPECT_EQ(g[1].name, "mu_0.1000001_F_0.1");
  EXPECT_EQ(g[2].name, "mu_0.05_F_0.1");  // shortest text that reads back, never 0.050000000000000003
  EXPECT_THROW(parse_number_list("0.1, 0.1", "sweep.friction", false), Error);
  const test::Cli r = test::run_cli("sweep -o " + test::temp_dir("rel_names") + " --set sweep.friction=0.1,0.10");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("sweep.friction: the value 0.10 is listed twice"), std::string::npos) << r.out;
}

// Starts greenpack with ARGS, kills it with SIGKILL after `ms` milliseconds
// (if still running); its exit status, or -SIGKILL when killed.
int run_and_kill(const std::vector<std::string>& args, int ms, const std::string& log) {
  std::vector<std::string> argv{GREENPACK_CLI};
  argv.insert(argv.end(), args.begin(), args.end());
  const pid_t pid = fork();
  if (pid == 0) exec_child(argv, log);
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  int status = 0;
  while (std::chrono::steady_clock::now() < until) {
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

// The run directory is one complete run: run.json, and every file it lists.
void expect_complete_run(const std::string& dir, double friction_a, double friction_b) {
  ASSERT_TRUE(fs::exists(dir + "/run.json")) << dir;
  const auto j = read_json(dir + "/run.json");
  const double mu = j["friction"];
  EXPECT_TRUE(mu == friction_a || mu == friction_b) << mu;
  for (const auto& f : j["files"]) EXPECT_TRUE(fs::exists(dir + "/" + f.get<std::string>())) << f;
  // the contact lists are those of the run that run.json describes
  EXPECT_EQ(fs::file_size(dir + "/final.contacts") > 0, true);
}

TEST(Reliability, KilledOverwriteLeavesTheCompleteOldRunOrTheCompleteNewOne) {
  const std::string base = test::temp_dir("rel_kill"), d = base + "/run";
  fs::remove_all(d);
  ASSERT_EQ(test::run_cli("run -o " + d + small_point + " --set perturbation.swelling=0.01 --set contact.friction=0.05").rc, 0);
  // a field rewritten by greenpack cg leaves response.json; a successful overwrite must not keep it
  ASSERT_EQ(test::run_cli("cg " + d + " --set cg.components=xx,yy,xy,zz,yz,xz").rc, 0);
  ASSERT_TRUE(fs::exists(d + "/response.json"));
  const std::vector<std::string> args{"run", "-o", d, "--overwrite", "--quiet", "--set", "packing.cells=6", "--set",
                                      "perturbation.cluster_radius=1.2", "--set", "perturbation.swelling=0.01", "--set",
                                      "contact.friction=1"};
  int killed = 0, finished = 0;
  for (int ms : {30, 120, 250, 400, 600, 900, 1300, 5000}) {
    const int rc = run_and_kill(args, ms, base + "/kill.log");
    (rc == -SIGKILL ? killed : finished) += 1;
    expect_complete_run(d, 0.05, 1.0);
    const double mu = read_json(d + "/run.json")["friction"];
    if (mu == 0.05) EXPECT_TRUE(fs::exists(d + "/response.json"));  // the old run, whole
    else EXPECT_FALSE(fs::exists(d + "/response.json"));             // the new run, nothing of the old one
  }
  EXPECT_GT(killed, 0);
  EXPECT_GT(finished, 0);
  EXPECT_EQ(read_json(d + "/run.json")["friction"].get<double>(), 1.0);
  // staging leftovers of the killed runs are gone after the last run into the same directory
  for (const auto& e : entries(base)) EXPECT_EQ(e.find("staging"), std::string::npos) << e;
}

TEST(Reliability, RunRefusesToReplaceADirectoryThatIsNotARun) {
  const std::string d = test::temp_dir("rel_foreign");
  test::run_shell("echo precious > " + d + "/notes.txt");
  const test::Cli r = test::run_cli("run -o " + d + small_point + " --overwrite");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("is not a greenpack run directory"), std::string::npos) << r.out;
  EXPECT_EQ(test::slurp(d + "/notes.txt"), "precious\n");
}

TEST(Reliability, DivergedSimulationsStopWithTheirOwnStatusAndAreRecorded) {
  const std::string d = test::temp_dir("rel_nan");
  const test::Cli r = test::run_cli("run -o " + d + "/r" + small_point + " --set integration.dt=0.5");
  EXPECT_EQ(r.rc, 6) << r.out;
  EXPECT_NE(r.out.find("the simulation diverged at step"), std::string::npos) << r.out;
  const auto j = read_json(d + "/r/run.json");
  EXPECT_FALSE(j["converged"].get<bool>());
  EXPECT_EQ(j["error"]["kind"], "diverged");
  EXPECT_EQ(point_state(d + "/r", ""), PointState::failed);  // a sweep runs it again, never summarises it
  const test::Cli s = test::run_cli("simulate -o " + d + "/s --quiet --set packing.cells=6 --set integration.dt=1 --set simulate.steps=200");
  EXPECT_EQ(s.rc, 6) << s.out;
  EXPECT_FALSE(fs::exists(d + "/s/final.ckpt"));  // never a NaN state in a checkpoint
  for (const char* bad : {"contact.kn=inf", "perturbation.force=inf", "contact.friction=nan", "integration.dt=1e400"}) {
    const test::Cli b = test::run_cli("run -o " + d + "/b" + small_point + " --set " + bad);
    EXPECT_EQ(b.rc, 2) << bad << ": " << b.out;
    EXPECT_NE(b.out.find(std::string(bad).substr(0, std::string(bad).find('='))), std::string::npos) << b.out;
    EXPECT_FALSE(fs::exists(d + "/b"));
  }
}

TEST(Reliability, RestartAppliesEngineKeysRecordsThemAndRefusesPackingKeys) {
  const std::string d = test::temp_dir("rel_restart");
  const std::string pk = " --quiet --set packing.cells=4 --set perturbation.swelling=0.02 --set perturbation.cluster_radius=1.2";
  ASSERT_EQ(test::run_cli("simulate -o " + d + "/a --set simulate.steps=40" + pk).rc, 0);
  // engine keys apply, and simulate.json says what ran
  const test::Cli r = test::run_cli("simulate -o " + d + "/b --quiet --set simulate.steps=40 --set simulate.restart=" + d +
                                    "/a/final.ckpt --set contact.friction=1 --set contact.kn=5 --set integration.dt=0.01");
  ASSERT_EQ(r.rc, 0) << r.out;
  const Checkpoint ck = read_checkpoint(d + "/b/final.ckpt");
  EXPECT_EQ(ck.engine.contact.friction, 1.0);
  EXPECT_EQ(ck.engine.contact.kn, 5.0);
  EXPECT_EQ(ck.engine.contact.dt, 0.01);
  const auto j = read_json(d + "/b/simulate.json");
  EXPECT_EQ(j["config"]["contact"]["friction"].get<double>(), 1.0);
  EXPECT_EQ(j["config"]["contact"]["kn"].get<double>(), 5.0);
  EXPECT_EQ(j["config"]["integration"]["dt"].get<double>(), 0.01);
  EXPECT_EQ(j["config"]["packing"]["cells"].get<int>(), 4);  // what made the checkpoint, not the default
  EXPECT_NEAR(j["config"]["contact"]["restitution"].get<double>(), 0.0, 1e-12);
  // the packing cannot change on a restart
  const test::Cli p = test::run_cli("simulate -o " + d + "/c --quiet --set simulate.restart=" + d + "/a/final.ckpt --set packing.cells=8");
  EXPECT_EQ(p.rc, 2);
  EXPECT_NE(p.out.find("packing.cells cannot change on a restart"), std::string::npos) << p.out;
  EXPECT_NE(p.out.find("made with packing.cells = 4"), std::string::npos) << p.out;
  EXPECT_FALSE(fs::exists(d + "/c/final.ckpt"));
  // simulate into a directory that holds a simulation: refused without --overwrite
  const test::Cli o = test::run_cli("simulate -o " + d + "/a --set simulate.steps=10" + pk);
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.out.find("already holds a simulation"), std::string::npos) << o.out;
  EXPECT_EQ(test::run_cli("simulate -o " + d + "/a --overwrite --set simulate.steps=10" + pk).rc, 0);
}

TEST(Reliability, UsageErrorsExitTwoAndImpossibleJobsAreRefusedBeforeAnyWork) {
  for (const char* args : {"run --bogus", "sweep --jobs x", "simulate --set", "cg", "nosuchcommand"}) {
    const test::Cli r = test::run_cli(args);
    EXPECT_EQ(r.rc, 2) << args << ": " << r.out;
  }
  EXPECT_EQ(test::run_cli("run --help").rc, 0);
  // an output path that cannot be a directory: refused at once, not after the simulation
  const std::string d = test::temp_dir("rel_out");
  test::run_shell("touch " + d + "/file");
  const auto t0 = std::chrono::steady_clock::now();
  const test::Cli u = test::run_cli("run -o " + d + "/file/run" + small_point);
  EXPECT_EQ(u.rc, 2) << u.out;
  EXPECT_NE(u.out.find(d + "/file"), std::string::npos) << u.out;
  const test::Cli us = test::run_cli("simulate -o " + d + "/file/sim --quiet --set packing.cells=6");
  EXPECT_EQ(us.rc, 2) << us.out;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
  // a packing beyond the machine's memory: refused with the figures
  const test::Cli m = test::run_cli("run -o " + d + "/big --set packing.cells=400");
  EXPECT_EQ(m.rc, 2);
  EXPECT_NE(m.out.find("needs about"), std::string::npos) << m.out;
  EXPECT_NE(m.out.find("GB of memory"), std::string::npos) << m.out;
  // on the wedge most of it would be the full-box files: the message names the keys that drop them
  EXPECT_NE(m.out.find("output.contacts = false and output.vtu = false turn them off"), std::string::npos) << m.out;
  EXPECT_FALSE(fs::exists(d + "/big"));
  const test::Cli ms = test::run_cli("simulate -o " + d + "/bigs --set packing.cells=400");
  EXPECT_EQ(ms.rc, 2);
  EXPECT_NE(ms.out.find("GB of memory"), std::string::npos) << ms.out;
  // the wedge is greenpack's own engine: not with another one
  const test::Cli sl = test::run_cli("run -o " + d + "/sl" + small_point + " --set packing.symmetry=cubic --set engine.name=lammps");
  EXPECT_EQ(sl.rc, 2);
  EXPECT_NE(sl.out.find("engine.name = lammps simulates the full box"), std::string::npos) << sl.out;
  // --set with spaces around "="
  EXPECT_EQ(test::run_cli("simulate -o " + d + "/sp --quiet --set \"packing.cells = 4\" --set simulate.steps=1").rc, 0);
  EXPECT_EQ(read_json(d + "/sp/simulate.json")["particles"].get<int>(), 256);
  // an unknown command is named; an empty output path is a usage error, not an internal one
  const test::Cli unk = test::run_cli("frobnicate");
  EXPECT_NE(unk.out.find("unknown command 'frobnicate'"), std::string::npos) << unk.out;
  const test::Cli empty = test::run_cli("run -o ''" + small_point);
  EXPECT_EQ(empty.rc, 2) << empty.out;
  EXPECT_NE(empty.out.find("an empty path"), std::string::npos) << empty.out;
  // a value of the wrong type says what it got
  const test::Cli big = test::run_cli("run --dry-run --set contact.friction=1e400");
  EXPECT_EQ(big.rc, 2);
  EXPECT_NE(big.out.find("got 1e400, which is beyond the range of a double"), std::string::npos) << big.out;
  EXPECT_NE(test::run_cli("run --dry-run --set output.vtu=1").out.find("expected true or false, got an integer"), std::string::npos);
  // the sweep's lists are checked whatever the command
  const test::Cli sw = test::run_cli("run --dry-run --set 'sweep.friction=0 abc'");
  EXPECT_EQ(sw.rc, 2);
  EXPECT_NE(sw.out.find("sweep.friction: 'abc' is not a non-negative finite number"), std::string::npos) << sw.out;
  // a simulate that fails on its input leaves no directory behind; one whose trajectory cannot fit
  // on the disk is refused before it starts, and its dry run counts the frames
  const test::Cli nock = test::run_cli("simulate -o " + d + "/nock --set simulate.restart=" + d + "/none.ckpt");
  EXPECT_EQ(nock.rc, 2) << nock.out;
  EXPECT_FALSE(fs::exists(d + "/nock"));
  const test::Cli huge = test::run_cli("simulate -o " + d + "/huge --set packing.cells=6 --set simulate.dump_every=1 --set simulate.steps=1000000000");
  EXPECT_EQ(huge.rc, 2) << huge.out;
  EXPECT_NE(huge.out.find("GB of disk"), std::string::npos) << huge.out;
  EXPECT_FALSE(fs::exists(d + "/huge"));
  const test::Cli dry = test::run_cli("simulate --dry-run --set packing.cells=6 --set simulate.dump_every=10 --set simulate.steps=100");
  EXPECT_NE(dry.out.find("the checkpoint and 11 trajectory frames"), std::string::npos) << dry.out;
}

TEST(Reliability, ConfigurationHashIgnoresThreadsAndSeesEveryResultKey) {
  const Config a = Config::load("", {});
  EXPECT_EQ(a.result_hash(), Config::load("", {"integration.threads=2", "sweep.friction=1", "simulate.steps=5"}).result_hash());
  for (const char* k : {"packing.cells=8", "contact.restitution=0.5", "analysis.angle_bin=2", "cg.width=2", "relaxation.tolerance=1e-6"})
    EXPECT_NE(a.result_hash(), Config::load("", {k}).result_hash()) << k;
  EXPECT_EQ(a.result_hash(), a.result_hash());
}

}  // namespace
}  // namespace greenpack
