// The second hostile table: broken inputs, interrupted writes and concurrent commands, each
// case of docs/validation.md's table run against the greenpack program. Every test here failed
// against the binary before its fix (GREENPACK_TEST_CLI=old/greenpack runs them against another
// build) and names, in its comment, the case it covers. Small packings (packing.cells = 6,
// N = 864, a run in under a second).
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "helpers.hpp"
#include "io/contacts_file.hpp"
#include "io/csv.hpp"
#include "perturb/sliding_record.hpp"

using namespace greenpack;
namespace fs = std::filesystem;

namespace {

const std::string small = " --quiet --set packing.cells=6";

nlohmann::json json_of(const std::string& path) { return nlohmann::json::parse(test::slurp(path)); }

// One finished run of the small packing, made once per test process and copied for each case.
const std::string& pristine_run() {
  static const std::string dir = [] {
    const std::string d = test::temp_dir("hostile_table_pristine") + "/run";
    const test::Cli r = test::run_cli("run -o " + d + small);
    EXPECT_EQ(r.rc, 0) << r.out;
    return d;
  }();
  return dir;
}

std::string copy_of_run(const std::string& name) {
  const std::string d = test::temp_dir("hostile_table") + "/" + name;
  fs::remove_all(d);
  fs::copy(pristine_run(), d, fs::copy_options::recursive);
  return d;
}

// every regular file under DIR with its bytes, by relative path
std::map<std::string, std::string> tree(const std::string& dir) {
  std::map<std::string, std::string> t;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) t[fs::relative(e.path(), dir).string()] = test::slurp(e.path().string());
  return t;
}

// names in DIR's parent that the commands on DIR leave behind: staging copies and temporary files
std::vector<std::string> leftovers_beside(const std::string& dir) {
  std::vector<std::string> out;
  const fs::path p = fs::path(dir).parent_path();
  for (const auto& e : fs::directory_iterator(p)) {
    const std::string n = e.path().filename().string();
    if (n.find(".staging-") != std::string::npos || n.ends_with(".tmp")) out.push_back(n);
  }
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().ends_with(".tmp")) out.push_back(e.path().string());
  return out;
}

bool have(const std::string& program) { return test::run_shell("command -v " + program + " >/dev/null 2>&1").rc == 0; }

// Waits (up to 20 s) until PATH exists: a background command has got that far.
bool wait_for(const std::string& path) {
  for (int k = 0; k < 400; ++k) {
    if (fs::exists(path)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

}  // namespace

// Case 1: one NaN node of response.npy, or one NaN force or a position of 1e300 in a contact
// list, used to give "single-peak, theta_mu = 0" with status 0.
TEST(HostileTable, NonFiniteFieldsAndContactsAreRefusedWithTheFileAndTheFirstBadIndex) {
  const std::string r = copy_of_run("nan_field");
  const test::Cli py = test::run_shell("/usr/bin/python3 -c \"import numpy as n; a = n.load('" + r +
                                       "/response.npy'); a[10, 10, 10, 2] = n.nan; n.save('" + r +
                                       "/response.npy', n.asfortranarray(a))\" 2>&1");
  ASSERT_EQ(py.rc, 0) << py.out;
  const test::Cli an = test::run_cli("analyze " + r);
  EXPECT_EQ(an.rc, 2) << an.out;
  EXPECT_NE(an.out.find("response.npy: the value at index [10, 10, 10, 2] is NaN"), std::string::npos) << an.out;

  for (const char* what : {"force", "position"}) {
    const std::string c = copy_of_run(std::string("bad_contacts_") + what);
    Box box;
    std::vector<ContactRecord> fin = read_contacts(c + "/final.contacts", &box);
    ASSERT_GT(fin.size(), 10u);
    if (std::string(what) == "force") fin[7].force.y = std::nan("");
    else fin[7].xi.x = 1e300;
    write_contacts(c + "/final.contacts", fin, box);
    for (const std::string cmd : {"analyze " + c, "cg " + c}) {
      const test::Cli x = test::run_cli(cmd);
      EXPECT_EQ(x.rc, 2) << cmd << "\n" << x.out;
      EXPECT_NE(x.out.find("final.contacts: record 7"), std::string::npos) << cmd << "\n" << x.out;
    }
  }
}

// Case 9: a contact position of 1e20 aborted analyze with munmap_chunk(): invalid pointer
// (status 134; the shell index of a 1e20 radius overflowed in slid_fraction), and cg accepted it.
TEST(HostileTable, AContactPositionOf1e20IsRefusedAndCannotCorruptTheShellCounts) {
  const std::string c = copy_of_run("far_contact");
  Box box;
  std::vector<ContactRecord> fin = read_contacts(c + "/final.contacts", &box);
  fin[3].xj.z = 1e20;
  write_contacts(c + "/final.contacts", fin, box);
  for (const std::string cmd : {"analyze " + c, "cg " + c}) {
    const test::Cli x = test::run_cli(cmd);
    EXPECT_EQ(x.rc, 2) << cmd << "\n" << x.out;
    EXPECT_NE(x.out.find("record 3"), std::string::npos) << x.out;
    EXPECT_NE(x.out.find("outside the box"), std::string::npos) << x.out;
  }
  // and the shell binning itself never indexes past its counts, whatever a radius holds
  SlidingRecord rec;
  rec.radius = {1.0, 1e20, std::nan(""), 2.2};
  rec.slid_flag = {1, 1, 1, 0};
  const std::vector<double> f = slid_fraction(rec, {1.25, 2.25}, 0.5);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_DOUBLE_EQ(f[0], 1.0);
  EXPECT_DOUBLE_EQ(f[1], 0.0);
}

// Case 2: a kill during an in-place cg left a new response.npy beside an old run.json, and
// analyze then read sigma_xx as sigma_zz (theta_mu = 81 deg). Killed at each rename in turn,
// the run directory is the old run or the new one, never a mixture, and no temporary is left.
TEST(HostileTable, AKillAtAnyRenameOfAnInPlaceCgLeavesTheOldRunOrTheNewOne) {
  ASSERT_TRUE(have("strace")) << "strace is installed by scripts/install-deps.sh";
  const std::string r = copy_of_run("killed_cg");
  const double before = json_of(r + "/run.json")["theta_mu"].get<double>();
  bool finished = false;
  for (int k = 1; k <= 40 && !finished; ++k) {
    const test::Cli x = test::run_shell("strace -f -o /dev/null -e inject=rename,renameat,renameat2:signal=SIGKILL:when=" +
                                        std::to_string(k) + " " + test::cli_path() + " cg " + r +
                                        " --set 'cg.components=zz yy xx xy yz xz' >/dev/null 2>&1");
    finished = x.rc == 0;
    // whatever the moment, run.json and the field's own header agree on the components ...
    const nlohmann::json run = json_of(r + "/run.json"), header = json_of(r + "/response.npy.json");
    ASSERT_EQ(run["cg"]["components"], header["components"]) << "killed at rename " << k;
    // ... and the analysis reads sigma_zz: theta_mu as before the field was rewritten (to the
    // float32 round-off of the stored field; reading sigma_xx instead gave 81 deg)
    const test::Cli an = test::run_cli("analyze " + r);
    ASSERT_EQ(an.rc, 0) << "killed at rename " << k << "\n" << an.out;
    EXPECT_NEAR(json_of(r + "/run.json")["theta_mu"].get<double>(), before, 1e-3) << "killed at rename " << k;
    EXPECT_TRUE(leftovers_beside(r).empty()) << "killed at rename " << k;
  }
  EXPECT_TRUE(finished) << "cg never ran to its end";
  EXPECT_EQ(json_of(r + "/response.npy.json")["components"][0], "zz");
}

// Case 3: two sweeps of different configurations on one directory at once both reported
// "8 of 8 points finished" with every point the other's. The second is refused with the
// holder's PID; so is a run into a directory another run is writing.
TEST(HostileTable, ASecondSweepOrRunIntoADirectoryBeingWrittenIsRefusedWithTheHoldersPid) {
  const std::string base = test::temp_dir("hostile_table_locks");
  const std::string sw = base + "/sweep";
  fs::remove_all(sw);
  // a sweep that takes a few seconds, in the background; its PID from the shell
  const test::Cli bg = test::run_shell("(" + test::cli_path() + " sweep --quiet --set packing.cells=12 --set 'sweep.friction=0 0.1 1' "
                                       "--set 'sweep.force=0.01 0.02 0.03' -o " + sw + " > " + base + "/a.log 2>&1 & echo $!)");
  const std::string pid = bg.out.substr(0, bg.out.find('\n'));
  ASSERT_TRUE(wait_for(sw + "/.greenpack-sweep.lock"));
  const test::Cli b = test::run_cli("sweep --set packing.cells=6 --set contact.restitution=0.5 -o " + sw);
  EXPECT_EQ(b.rc, 2) << b.out;
  EXPECT_NE(b.out.find("being written by another greenpack process (PID " + pid + ","), std::string::npos) << b.out;
  const test::Cli rp = test::run_cli("report " + sw);
  EXPECT_EQ(rp.rc, 2) << rp.out;
  test::run_shell("while kill -0 " + pid + " 2>/dev/null; do sleep 0.1; done");
  EXPECT_NE(test::slurp(base + "/a.log").find("9 of 9 points of this grid finished"), std::string::npos) << test::slurp(base + "/a.log");
  // a run into a directory that another process is writing: the lock held, with its PID, by a
  // stand-in that holds it until killed (a real run of a small packing ends too soon to race)
  const std::string rd = base + "/run", lock = base + "/.run.lock";
  const test::Cli holder = test::run_shell("sh -c 'echo $$ > " + lock + "; exec flock -o " + lock + " sleep 60' >/dev/null 2>&1 & echo $!");
  const std::string hpid = holder.out.substr(0, holder.out.find('\n'));
  for (int k = 0; k < 200 && test::run_shell("flock -n " + lock + " true").rc == 0; ++k) usleep(20000);  // until it is held
  const test::Cli r2 = test::run_cli("run -o " + rd + small);
  EXPECT_EQ(r2.rc, 2) << r2.out;
  EXPECT_NE(r2.out.find("(PID " + hpid + ","), std::string::npos) << r2.out;
  EXPECT_FALSE(fs::exists(rd));
  const test::Cli rp2 = test::run_cli("report " + pristine_run());  // another run's report is not held up
  EXPECT_EQ(rp2.rc, 0) << rp2.out;
  test::run_shell("pkill -P " + hpid + "; kill " + hpid + "; while kill -0 " + hpid + " 2>/dev/null; do sleep 0.05; done");
  const test::Cli r3 = test::run_cli("run -o " + rd + small);  // the lock goes with its holder
  EXPECT_EQ(r3.rc, 0) << r3.out;
}

// Case 4: a sweep written into a run directory, and run --overwrite on a sweep directory,
// deleted the sweep. --overwrite replaces only a run; anything else is refused with what it is.
TEST(HostileTable, OverwriteReplacesOnlyARunAndASweepNeverGoesIntoARun) {
  const std::string r = copy_of_run("run_not_sweep");
  const auto run_before = tree(r);
  const test::Cli s = test::run_cli("sweep --set packing.cells=6 --set sweep.friction=0 --set sweep.force=0.01 -o " + r);
  EXPECT_EQ(s.rc, 2) << s.out;
  EXPECT_NE(s.out.find("is a run directory"), std::string::npos) << s.out;
  EXPECT_EQ(tree(r), run_before);

  const std::string sw = test::temp_dir("hostile_table_sweep") + "/sweep";
  ASSERT_EQ(test::run_cli("sweep --quiet --set packing.cells=6 --set sweep.friction=0 --set sweep.force=0.01 -o " + sw).rc, 0);
  const auto sweep_before = tree(sw);
  const test::Cli o = test::run_cli("run --overwrite -o " + sw + small);
  EXPECT_EQ(o.rc, 2) << o.out;
  EXPECT_NE(o.out.find("sweep directory"), std::string::npos) << o.out;
  EXPECT_EQ(tree(sw), sweep_before);

  // a run directory with a file of the user's beside the run: --overwrite refuses, naming it
  std::ofstream(r + "/my_notes.txt") << "mine";
  const test::Cli n = test::run_cli("run --overwrite -o " + r + small);
  EXPECT_EQ(n.rc, 2) << n.out;
  EXPECT_NE(n.out.find("my_notes.txt"), std::string::npos) << n.out;
  EXPECT_EQ(test::slurp(r + "/my_notes.txt"), "mine");
}

// Case 5: an edited run.json (box_length: theta_mu 27.8 -> 72.8 deg; a reordered cg.components:
// theta_mu -> 81.3 deg) was trusted. Every fact stated twice is cross-checked.
TEST(HostileTable, EditedRunRecordsThatDisagreeWithTheFieldAreRefused) {
  struct Edit {
    std::string name, expect;
    std::function<void(nlohmann::json&)> apply;
  };
  const std::vector<Edit> edits = {
      {"box", "disagree on the box length", [](nlohmann::json& j) { j["box_length"] = 9.0; }},
      {"components", "disagree on the field's components",
       [](nlohmann::json& j) { j["cg"]["components"] = {"zz", "yy", "xx", "xy", "yz", "xz"}; }},
      {"grid", "disagree on the field's shape", [](nlohmann::json& j) { j["cg"]["grid"]["points_per_side"] = 40; }},
  };
  for (const Edit& e : edits) {
    const std::string r = copy_of_run("edited_" + e.name);
    nlohmann::json j = json_of(r + "/run.json");
    e.apply(j);
    std::ofstream(r + "/run.json") << j.dump(2);
    const test::Cli an = test::run_cli("analyze " + r);
    EXPECT_EQ(an.rc, 2) << e.name << "\n" << an.out;
    EXPECT_NE(an.out.find(e.expect), std::string::npos) << e.name << "\n" << an.out;
  }
}

// Case 6: a run with no contacts, a zero field, and kernels far below the grid spacing or above
// the box all ended "single-peak" with status 0.
TEST(HostileTable, FieldsThatHoldNoResponseAreSaidToAndImpossibleKernelsAreRefusedUpFront) {
  const std::string d = test::temp_dir("hostile_table_meaningless");
  const test::Cli phi = test::run_cli("run -o " + d + "/phi" + small + " --set packing.phi=0.5");
  EXPECT_EQ(phi.rc, 2) << phi.out;
  EXPECT_NE(phi.out.find("no contacts"), std::string::npos) << phi.out;
  EXPECT_FALSE(fs::exists(d + "/phi"));

  const test::Cli kn = test::run_cli("run -o " + d + "/kn" + small + " --set contact.kn=1e-300");
  EXPECT_EQ(kn.rc, 7) << kn.out;
  EXPECT_NE(kn.out.find("no response"), std::string::npos) << kn.out;
  EXPECT_EQ(json_of(d + "/kn/run.json")["error"]["kind"], "no_response");  // recorded, the field kept for a look
  EXPECT_TRUE(fs::exists(d + "/kn/response.npy"));
  // a failed point is rerun in place, its leftovers (states, field) replaced as a sweep's rerun does
  const test::Cli again = test::run_cli("run -o " + d + "/kn" + small + " --overwrite");
  EXPECT_EQ(again.rc, 0) << again.out;

  // a run's field set to zero: analyze says so, with its own status, and changes nothing
  const std::string z = copy_of_run("zero_field");
  ASSERT_EQ(test::run_shell("/usr/bin/python3 -c \"import numpy as n; a = n.load('" + z + "/response.npy'); a[:] = 0; n.save('" + z +
                            "/response.npy', n.asfortranarray(a))\"").rc, 0);
  const auto before = tree(z);
  const test::Cli an = test::run_cli("analyze " + z);
  EXPECT_EQ(an.rc, 7) << an.out;
  EXPECT_NE(an.out.find("zero everywhere"), std::string::npos) << an.out;
  EXPECT_EQ(tree(z), before);

  // a swelling that changes no diameter (1 + s = 1) is refused up front; a point force of
  // 1e-300 relaxes to the round-off of the unperturbed stress (the relaxation "converges" at a
  // loose tolerance) and is said to hold no response, not classified
  const test::Cli s0 = test::run_cli("run -o " + d + "/s0" + small + " --set perturbation.swelling=1e-300 --set relaxation.tolerance=0.5");
  EXPECT_EQ(s0.rc, 2) << s0.out;
  EXPECT_NE(s0.out.find("perturbation.swelling = 1e-300"), std::string::npos) << s0.out;
  EXPECT_FALSE(fs::exists(d + "/s0"));
  const test::Cli f0 = test::run_cli("run -o " + d + "/f0" + small +
                                     " --set perturbation.kind=point_force --set perturbation.force=1e-300 --set relaxation.tolerance=0.5");
  EXPECT_EQ(f0.rc, 7) << f0.out;
  EXPECT_NE(f0.out.find("round-off of the unperturbed stress"), std::string::npos) << f0.out;
  EXPECT_EQ(json_of(d + "/f0/run.json")["error"]["kind"], "no_response");

  // an angle bin too fine for the grid leaves no layer to scan: said so (exit 7), not "isotropic"
  const std::string nb = copy_of_run("no_layer");
  const auto nb_before = tree(nb);
  const test::Cli fine = test::run_cli("analyze " + nb + " --set analysis.angle_bin=2");
  EXPECT_EQ(fine.rc, 7) << fine.out;
  EXPECT_NE(fine.out.find("no layer scanned"), std::string::npos) << fine.out;
  EXPECT_NE(fine.out.find("analysis.angle_bin = 2"), std::string::npos) << fine.out;
  EXPECT_EQ(tree(nb), nb_before);
  // no layer centre between r_min and the scan limit (the window [2.6, 3.1] d, centres 2.5 and 3.5 d):
  // the message names the radial keys, not the angle bin
  const test::Cli window = test::run_cli("analyze " + nb + " --set analysis.shell_width=1 --set analysis.r_min_offset=" +
                                         std::to_string(2.6 - json_of(nb + "/run.json")["analysis"]["source_radius"].get<double>()) +
                                         " --set analysis.scan_limit=3.6");
  EXPECT_EQ(window.rc, 7) << window.out;
  EXPECT_NE(window.out.find("no layer centre"), std::string::npos) << window.out;
  EXPECT_EQ(tree(nb), nb_before);
  const test::Cli rn = test::run_cli("run -o " + d + "/nolayer" + small + " --set analysis.angle_bin=2");
  EXPECT_EQ(rn.rc, 7) << rn.out;
  EXPECT_EQ(json_of(d + "/nolayer/run.json")["error"]["kind"], "no_layer_scanned");
  EXPECT_EQ(json_of(pristine_run() + "/run.json")["analysis"]["layers_without_nodes"], 0);

  for (const auto& [w, expect] : {std::pair{"1e-6", "below cg.spacing"}, {"100", "above a quarter of the box length"}}) {
    const test::Cli r = test::run_cli("run -o " + d + "/w" + small + " --set cg.width=" + w);
    EXPECT_EQ(r.rc, 2) << r.out;
    EXPECT_NE(r.out.find(expect), std::string::npos) << r.out;
    const test::Cli c = test::run_cli("cg " + copy_of_run("width") + " --set cg.width=" + w);
    EXPECT_EQ(c.rc, 2) << c.out;
    EXPECT_NE(c.out.find(expect), std::string::npos) << c.out;
  }
  EXPECT_FALSE(fs::exists(d + "/w"));
}

// Case 7: a full disk during analyze replaced 8 of 13 tables and said "nothing was replaced".
// Here a file may not pass 245 kB (RLIMIT_FSIZE, SIGXFSZ ignored: writes fail as on a full disk):
// the layer tables of the new settings fit, the (rho, z) map at 0.02 d bins does not (the binary
// before the fix replaced 7 files this way, with a 0.25 deg angular scan, which now reads no layer
// of this grid); the run directory is left exactly as it was.
TEST(HostileTable, AFullDiskDuringAnalyzeLeavesTheRunDirectoryAsItWas) {
  const std::string r = copy_of_run("full_disk");
  const auto before = tree(r);
  const test::Cli x = test::run_shell("sh -c \"trap '' XFSZ; ulimit -f 490; exec " + test::cli_path() + " analyze " + r +
                                      " --set analysis.profile_bin=0.02 --set analysis.halves=upper\" 2>&1");
  EXPECT_NE(x.rc, 0) << x.out;
  EXPECT_NE(x.out.find("write failed"), std::string::npos) << x.out;
  EXPECT_EQ(tree(r), before);
  EXPECT_TRUE(leftovers_beside(r).empty());
}

// Case 8: analyze with new analysis.layer_names left the old layer tables and their metadata.
TEST(HostileTable, ReanalysingWithNewLayerNamesLeavesNoTableOfTheOldOnes) {
  const std::string r = copy_of_run("layer_names");
  ASSERT_TRUE(fs::exists(r + "/analysis/layer_top_map.csv"));
  const test::Cli an = test::run_cli("analyze " + r + " --set 'analysis.layer_names=near mid far'");
  ASSERT_EQ(an.rc, 0) << an.out;
  EXPECT_TRUE(fs::exists(r + "/analysis/layer_near_map.csv"));
  for (const auto& e : fs::directory_iterator(r + "/analysis"))
    EXPECT_EQ(e.path().filename().string().find("layer_top"), std::string::npos) << e.path();
  EXPECT_EQ(test::slurp(r + "/analysis/csv-metadata.json").find("layer_top"), std::string::npos);
  // run.json lists exactly the tables that are there
  const nlohmann::json run = json_of(r + "/run.json");  // held: a loop over a temporary's member would read freed memory
  for (const auto& f : run["analysis"]["files"]) EXPECT_TRUE(fs::exists(r + "/" + f.get<std::string>())) << f;
}

// Case 10: packing.symmetry = auto stopped with status 2 ("symmetry-reduced run needs a box")
// after calibrating a force the full box completes; it now runs the point on the full box.
// Case 12: an unreachable force target ended in list-cutoff or dt messages; now "not calibrated"
// (status 4) with the largest F_app reached.
TEST(HostileTable, AutoFallsBackToTheFullBoxAndAnUnreachableForceEndsNotCalibrated) {
  const std::string d = test::temp_dir("hostile_table_calibration");
  const test::Cli f1 = test::run_cli("run -o " + d + "/f1" + small + " --set perturbation.force=1");
  EXPECT_EQ(f1.rc, 0) << f1.out;
  const nlohmann::json j = json_of(d + "/f1/run.json");
  EXPECT_EQ(j["symmetry"], "full");
  EXPECT_TRUE(j["calibrated"].get<bool>());
  EXPECT_NE(j["symmetry_note"].get<std::string>().find("ran the point on the full box"), std::string::npos);

  const test::Cli far = test::run_cli("run -o " + d + "/far" + small + " --set perturbation.force=1000");
  EXPECT_EQ(far.rc, 4) << far.out;
  EXPECT_NE(far.out.find("NOT CALIBRATED"), std::string::npos) << far.out;
  const nlohmann::json k = json_of(d + "/far/run.json");
  EXPECT_FALSE(k["calibrated"].get<bool>());
  EXPECT_NE(k["calibration_note"].get<std::string>().find("the largest F_app reached is"), std::string::npos) << k["calibration_note"];
}

// Case 11: contact.kt_over_kn = 0, inside the allowed range, gave NaN at step 100 blamed on dt.
// Case 14: every divergence was blamed on dt; now the likely causes, in order, with their numbers.
TEST(HostileTable, ZeroTangentialStiffnessIsRefusedAndDivergencesNameTheirLikelyCauses) {
  const std::string d = test::temp_dir("hostile_table_divergence");
  const test::Cli kt = test::run_cli("run -o " + d + "/kt" + small + " --set contact.kt_over_kn=0");
  EXPECT_EQ(kt.rc, 2) << kt.out;
  EXPECT_NE(kt.out.find("contact.kt_over_kn"), std::string::npos) << kt.out;
  EXPECT_NE(kt.out.find("(0, inf)"), std::string::npos) << kt.out;
  EXPECT_FALSE(fs::exists(d + "/kt"));

  const test::Cli sw = test::run_cli("run -o " + d + "/sw" + small + " --set perturbation.swelling=10");
  EXPECT_EQ(sw.rc, 6) << sw.out;
  EXPECT_NE(sw.out.find("likely causes, most likely first: 1) the starting overlaps"), std::string::npos) << sw.out;
  const test::Cli rho = test::run_cli("run -o " + d + "/rho" + small + " --set contact.density=1e-300");
  EXPECT_EQ(rho.rc, 6) << rho.out;
  EXPECT_NE(rho.out.find("likely causes, most likely first: 1) the time step against the damping"), std::string::npos) << rho.out;
  EXPECT_NE(rho.out.find("contact.density"), std::string::npos) << rho.out;
}

// A Hertz divergence was blamed on the Hooke numbers (dt sqrt(kn/m) = 7.07 for a contact far softer
// at the packing's overlap), and a point force's divergence never named perturbation.force.
TEST(HostileTable, DivergenceHintsUseTheLawsStiffnessAndNameThePointForce) {
  const std::string d = test::temp_dir("hostile_table_divergence_law");
  const test::Cli h = test::run_cli("run -o " + d + "/hertz" + small + " --set contact.law=hertz --set contact.kn=1e4");
  ASSERT_EQ(h.rc, 6) << h.out;
  EXPECT_EQ(h.out.find("7.07"), std::string::npos) << h.out;
  EXPECT_EQ(h.out.find("28.3"), std::string::npos) << h.out;
  // the numbers: dt sqrt(k / m_eff), k = (3/2) kn sqrt(R_eff delta) at the mean overlap the message names
  double spring = 0, damping = 0, k = 0, delta = 0, reff = 0;
  const std::size_t at = h.out.find("integration.dt * sqrt(k / m_eff) = ");
  ASSERT_NE(at, std::string::npos) << h.out;
  ASSERT_EQ(std::sscanf(h.out.c_str() + at, "integration.dt * sqrt(k / m_eff) = %lf with k = %lf", &spring, &k), 2) << h.out;
  const std::size_t ov = h.out.find("at the packing's mean overlap ", at);
  ASSERT_NE(ov, std::string::npos) << h.out;
  ASSERT_EQ(std::sscanf(h.out.c_str() + ov, "at the packing's mean overlap %lf (R_eff %lf)", &delta, &reff), 2) << h.out;
  const std::size_t dm = h.out.find("integration.dt * gamma_n sqrt(R_eff delta) / m_eff = ");
  ASSERT_NE(dm, std::string::npos) << h.out;
  ASSERT_EQ(std::sscanf(h.out.c_str() + dm, "integration.dt * gamma_n sqrt(R_eff delta) / m_eff = %lf", &damping), 1) << h.out;
  EXPECT_NE(h.out.find("contact.law = hertz's normal tangent stiffness (3/2) kn sqrt(R_eff delta)"), std::string::npos) << h.out;
  EXPECT_NEAR(reff, 0.25, 1e-3);                         // unit spheres
  EXPECT_GT(delta, 5e-4);
  EXPECT_LT(delta, 2e-3);  // the lattice's overlap (0.00068), the swollen source's few contacts in the mean
  EXPECT_NEAR(k, 1.5e4 * std::sqrt(reff * delta), 0.01 * k);
  EXPECT_NEAR(spring, 0.05 * std::sqrt(k / 0.5), 0.01 * spring);  // m_eff: half the unit sphere's mass
  EXPECT_LT(spring, 2.0);
  EXPECT_LT(damping, 2.0);
  // a point force far above the contact forces is named first, by its key (from contact.kn on,
  // 10 and 1e10 here, it is refused before any work)
  for (const char* force : {"10", "1e+10"}) {
    const test::Cli p = test::run_cli("run -o " + d + "/refused" + force + small + " --set perturbation.kind=point_force --set perturbation.force=" + force);
    EXPECT_EQ(p.rc, 2) << p.out;
    EXPECT_NE(p.out.find("at least contact.kn"), std::string::npos) << p.out;
  }
  for (const char* force : {"0.9", "0.95"}) {
    const test::Cli p = test::run_cli("run -o " + d + "/point" + force + small + " --set perturbation.kind=point_force --set perturbation.force=" + force);
    ASSERT_EQ(p.rc, 6) << p.out;
    EXPECT_NE(p.out.find(std::string("likely causes, most likely first: 1) the point force: perturbation.force = ") + force + " is "), std::string::npos)
        << p.out;
    EXPECT_NE(p.out.find("times the packing's mean contact force"), std::string::npos) << p.out;
    EXPECT_NE(p.out.find("lower perturbation.force"), std::string::npos) << p.out;
  }
}

// Case 13: raw exception text with status 3 for a read-only sweep directory, -o onto an
// existing file, a loop of links, a directory given as response.npy.
TEST(HostileTable, FileSystemRefusalsAreClearMessagesWithStatusTwo) {
  const std::string d = test::temp_dir("hostile_table_fs");
  std::ofstream(d + "/a_file") << "x";
  fs::remove(d + "/loop1"), fs::remove(d + "/loop2");
  fs::create_symlink(d + "/loop2", d + "/loop1");
  fs::create_symlink(d + "/loop1", d + "/loop2");
  const std::string r = copy_of_run("npy_dir");
  fs::remove(r + "/response.npy");
  fs::create_directory(r + "/response.npy");
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"run -o " + d + "/a_file" + small, "a_file exists and is not"},
      {"sweep -o " + d + "/a_file" + small, "a_file exists and is not a directory"},
      {"cg " + pristine_run() + " -o " + d + "/a_file", "a_file exists and is not a directory"},
      {"run -o " + d + "/loop1" + small, "Too many levels of symbolic links"},
      {"sweep -o " + d + "/loop1/x" + small, "Too many levels of symbolic links"},
      {"analyze " + r, "response.npy is a directory, not a file"},
  };
  for (const Case& c : cases) {
    const test::Cli x = test::run_cli(c.args);
    EXPECT_EQ(x.rc, 2) << c.args << "\n" << x.out;
    EXPECT_NE(x.out.find(c.expect), std::string::npos) << c.args << "\n" << x.out;
    EXPECT_EQ(x.out.find("filesystem error"), std::string::npos) << c.args << "\n" << x.out;
    EXPECT_EQ(x.out.find("basic_filebuf"), std::string::npos) << c.args << "\n" << x.out;
  }
  // a sweep directory the user cannot write: as another user when the tests run as root
  const std::string sw = test::temp_dir("hostile_table_ro") + "/sweep";
  ASSERT_EQ(test::run_cli("sweep --quiet --set packing.cells=6 --set sweep.friction=0 --set sweep.force=0.01 -o " + sw).rc, 0);
  test::run_shell("chmod -R a-w " + sw + " && chmod a+rx " + fs::path(sw).parent_path().string());
  const std::string as_user = ::geteuid() == 0 ? "setpriv --reuid=nobody --regid=nogroup --clear-groups " : "";
  const test::Cli ro = test::run_shell(as_user + test::cli_path() + " report " + sw + " 2>&1");
  test::run_shell("chmod -R u+w " + sw);
  EXPECT_EQ(ro.rc, 2) << ro.out;
  EXPECT_NE(ro.out.find("Permission denied"), std::string::npos) << ro.out;
  EXPECT_EQ(ro.out.find("filesystem error"), std::string::npos) << ro.out;
}

// Case 15: `run --set k=v my.toml` let --set swallow the configuration's path.
// Case 19: `cells = 6.0` read "a number with a fraction"; convert -o overwrote a file silently.
TEST(HostileTable, TheConfigPathAfterSetIsReadIntegralFloatsAreIntegersAndConvertKeepsFiles) {
  const std::string d = test::temp_dir("hostile_table_cli");
  std::ofstream(d + "/six.toml") << "[packing]\ncells = 6.0\n";
  const test::Cli r = test::run_cli("run --quiet --set contact.friction=0.1 " + d + "/six.toml -o " + d + "/r");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("N = 864"), std::string::npos) << r.out;
  EXPECT_EQ(json_of(d + "/r/run.json")["friction"], 0.1);
  const test::Cli frac = test::run_cli("run --dry-run --set packing.cells=6.5");
  EXPECT_EQ(frac.rc, 2) << frac.out;

  ASSERT_EQ(test::run_cli("simulate --quiet --set packing.cells=4 --set simulate.steps=10 -o " + d + "/sim").rc, 0);
  std::ofstream(d + "/state.vtu") << "my file";
  const test::Cli c = test::run_cli("convert " + d + "/sim/final.ckpt -o " + d + "/state.vtu");
  EXPECT_EQ(c.rc, 2) << c.out;
  EXPECT_NE(c.out.find("--overwrite"), std::string::npos) << c.out;
  EXPECT_EQ(test::slurp(d + "/state.vtu"), "my file");
  EXPECT_EQ(test::run_cli("convert " + d + "/sim/final.ckpt -o " + d + "/state.vtu --overwrite").rc, 0);
  EXPECT_NE(test::slurp(d + "/state.vtu"), "my file");
}

// Case 16: cluster_radius = 100 ran 200 000 steps and labelled the result twin-peak.
// Case 17: --jobs 100000 passed the dry run and was refused for "7 050 GB for 100 000 points".
TEST(HostileTable, ASourceThatFillsTheBoxIsRefusedAndJobsAreCappedAtThePoints) {
  const std::string d = test::temp_dir("hostile_table_cluster");
  const test::Cli c = test::run_cli("run -o " + d + "/c" + small + " --set perturbation.cluster_radius=100");
  EXPECT_EQ(c.rc, 2) << c.out;
  EXPECT_NE(c.out.find("holds no layer"), std::string::npos) << c.out;
  EXPECT_FALSE(fs::exists(d + "/c"));

  const std::string grid = " --set packing.cells=6 --set sweep.friction=0 --set 'sweep.force=0.01 0.02' --jobs 100000";
  const test::Cli dry = test::run_cli("sweep --dry-run -o " + d + "/s" + grid);
  EXPECT_EQ(dry.rc, 0) << dry.out;
  EXPECT_NE(dry.out.find("--jobs 100000 is more than the 2 point(s) to run: 2 at a time"), std::string::npos) << dry.out;
  const test::Cli real = test::run_cli("sweep --quiet -o " + d + "/s" + grid);
  EXPECT_EQ(real.rc, 0) << real.out;
  EXPECT_NE(real.out.find("2 at a time"), std::string::npos) << real.out;
}

// Case 20: with engine.name = lammps as root, mpirun refused to run and the error only pointed
// at screen.txt. A stand-in launcher that answers as Open MPI does for root.
TEST(HostileTable, AFailedLammpsLaunchShowsItsOutputAndTheLauncherThatWorksAsRoot) {
  const std::string d = test::temp_dir("hostile_table_lammps");
  const std::string fake = d + "/mpirun";
  std::ofstream(fake) << "#!/bin/sh\necho '------'\necho 'mpirun has detected an attempt to run as root.'\n"
                         "echo 'Running as root is *strongly* discouraged'\nexit 1\n";
  fs::permissions(fake, fs::perms::owner_all);
  const test::Cli r = test::run_cli("run -o " + d + "/r" + small + " --set engine.name=lammps --set engine.ranks=2 --set engine.executable=" + fake + " --set 'engine.launcher=" +
                                    fake + " -np {ranks}'");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("mpirun has detected an attempt to run as root."), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("engine.launcher=mpirun --allow-run-as-root -np {ranks}"), std::string::npos) << r.out;
}

// Case 21: auto picked cubic for jitter 1e-12, where an explicit cubic refuses it.
TEST(HostileTable, AnyJitterRunsTheFullBoxUnderAutoAsAnExplicitGroupRefusesIt) {
  const std::string d = test::temp_dir("hostile_table_jitter");
  const test::Cli a = test::run_cli("run -o " + d + "/a" + small + " --set packing.jitter=1e-12");
  ASSERT_EQ(a.rc, 0) << a.out;
  EXPECT_EQ(json_of(d + "/a/run.json")["symmetry"], "full");
  const test::Cli c = test::run_cli("run -o " + d + "/c" + small + " --set packing.jitter=1e-12 --set packing.symmetry=cubic");
  EXPECT_EQ(c.rc, 2) << c.out;
  EXPECT_NE(c.out.find("packing.jitter = 1e-12 breaks the symmetry"), std::string::npos) << c.out;
}

// The review of the fixes above found these; each is covered here.
// - report RUN_DIR wrote into a run directory that analyze was about to swap (its report lost);
// - a run directory the user cannot write was replaced by a copy, its old contents left behind;
// - a link inside a run directory made analyze fail and leave its staging copy;
// - a run directory named through a link had the link replaced, and was locked by the link's name;
// - run --overwrite deleted files of the user's inside analysis/, report/ and lammps/;
// - sweep, cg and run wrote inside another run's directory;
// - analyze took settings that leave no layer to scan, and reported zeros;
// - a finite but huge contact force gave an infinite field, written to the file.
TEST(HostileTable, ReviewFindingsOnTheFixes) {
  const std::string d = test::temp_dir("hostile_table_review");
  {  // a link inside a run directory is kept as a link, and nothing is left behind
    const std::string r = copy_of_run("with_link");
    fs::create_directory(r + "/notes");
    fs::create_directory_symlink("notes", r + "/notes_link");
    const test::Cli an = test::run_cli("analyze " + r);
    EXPECT_EQ(an.rc, 0) << an.out;
    EXPECT_TRUE(fs::is_symlink(r + "/notes_link"));
    EXPECT_TRUE(leftovers_beside(r).empty());
  }
  {  // through a link: the directory it names is analysed and locked, the link stays a link
    const std::string r = copy_of_run("linked");
    fs::remove(d + "/link");
    fs::create_directory_symlink(r, d + "/link");
    const test::Cli an = test::run_cli("analyze " + d + "/link --set analysis.angle_bin=6");
    EXPECT_EQ(an.rc, 0) << an.out;
    EXPECT_TRUE(fs::is_symlink(d + "/link"));
    EXPECT_EQ(json_of(r + "/run.json")["analysis"]["settings"]["angle_bin"], 6.0);
  }
  {  // --overwrite refuses files of the user's inside the run's own folders
    const std::string r = copy_of_run("inner_files");
    fs::create_directories(r + "/report");
    std::ofstream(r + "/report/precious.txt") << "mine";
    std::ofstream(r + "/analysis/my_table.csv") << "mine";
    const test::Cli o = test::run_cli("run --overwrite -o " + r + small);
    EXPECT_EQ(o.rc, 2) << o.out;
    EXPECT_NE(o.out.find("report/precious.txt"), std::string::npos) << o.out;
    EXPECT_NE(o.out.find("analysis/my_table.csv"), std::string::npos) << o.out;
    EXPECT_EQ(test::slurp(r + "/report/precious.txt"), "mine");
  }
  {  // nothing goes inside another run's directory
    const std::string r = copy_of_run("host");
    const auto before = tree(r);
    for (const std::string cmd : {"sweep --set packing.cells=6 --set sweep.friction=0 --set sweep.force=0.01 -o " + r + "/points",
                                  "cg " + pristine_run() + " -o " + r + "/analysis/mine", "run -o " + r + "/sub" + small}) {
      const test::Cli x = test::run_cli(cmd);
      EXPECT_EQ(x.rc, 2) << cmd << "\n" << x.out;
      EXPECT_NE(x.out.find("lies inside the run directory"), std::string::npos) << cmd << "\n" << x.out;
    }
    EXPECT_EQ(tree(r), before);
  }
  {  // analyze refuses settings that leave nothing to scan, and a scan without bins each side
    const std::string r = copy_of_run("no_room");
    const test::Cli off = test::run_cli("analyze " + r + " --set analysis.r_min_offset=5");
    EXPECT_EQ(off.rc, 2) << off.out;
    EXPECT_NE(off.out.find("holds no layer"), std::string::npos) << off.out;
    EXPECT_EQ(test::run_cli("analyze " + r + " --set analysis.angle_bin=45").rc, 2);
  }
  {  // a huge finite force: the field would overflow, so it is not written
    const std::string r = copy_of_run("huge_force");
    Box box;
    std::vector<ContactRecord> fin = read_contacts(r + "/final.contacts", &box);
    fin[3].force = {1e300, 0, 0};
    write_contacts(r + "/final.contacts", fin, box);
    const test::Cli c = test::run_cli("cg " + r + " -o " + d + "/huge");
    EXPECT_EQ(c.rc, 2) << c.out;
    EXPECT_NE(c.out.find("the coarse-grained field overflows"), std::string::npos) << c.out;
    EXPECT_FALSE(fs::exists(d + "/huge/response.npy"));
  }
  if (::geteuid() == 0) {  // a run directory its user cannot write is refused, not replaced
    const std::string parent = d + "/owned";
    fs::remove_all(parent);
    fs::create_directories(parent);
    fs::copy(pristine_run(), parent + "/r", fs::copy_options::recursive);
    test::run_shell("chown -R nobody " + parent + " && chmod 555 " + parent + "/r && chmod a+rx " + d);
    const test::Cli an = test::run_shell("setpriv --reuid=nobody --regid=nogroup --clear-groups " + test::cli_path() + " analyze " +
                                         parent + "/r 2>&1");
    EXPECT_EQ(an.rc, 2) << an.out;
    EXPECT_NE(an.out.find("cannot write in"), std::string::npos) << an.out;
    EXPECT_TRUE(leftovers_beside(parent + "/r").empty());
    test::run_shell("chmod -R u+w " + parent);
  }
}
