// engine.name = lammps against the native engine, and the exported deck run
// unchanged in LAMMPS: one point of N = 2 048 (FCC, 8 cells), the 13-particle
// source (cluster_radius 1.2) swollen by s = 0.01, which slides at mu = 0.05.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "helpers.hpp"
#include "io/csv.hpp"
#include "io/field_file.hpp"
#include "records/run_record.hpp"
#include "sweep/summary.hpp"

using namespace greenpack;
namespace fs = std::filesystem;

namespace {

const std::string point = "--quiet --set packing.cells=8 --set perturbation.cluster_radius=1.2 --set perturbation.swelling=0.01 "
                          "--set integration.threads=1 --set cg.precision=float64 --set cg.save_field=npy";
// as root, OpenMPI's mpirun needs --allow-run-as-root; this box has fewer cores than some runs ask for
const std::string launcher = "'engine.launcher=mpirun --allow-run-as-root --oversubscribe -np {ranks}'";

bool have(const std::string& program) { return test::run_shell("command -v " + program + " >/dev/null 2>&1").rc == 0; }

bool mpirun_works() {
  static const bool ok = have("mpirun") && test::run_shell("mpirun --allow-run-as-root --oversubscribe -np 2 true >/dev/null 2>&1").rc == 0;
  return ok;
}

nlohmann::json run_json(const std::string& dir) {
  std::ifstream in(dir + "/run.json");
  return nlohmann::json::parse(in);
}

// A finished run directory of this point; `extra` more --set options.
std::string run_point(const std::string& name, const std::string& extra, int expect_rc = 0) {
  const std::string dir = test::temp_dir("lmp_engine") + "/" + name;
  fs::remove_all(dir);
  const test::Cli r = test::run_cli("run " + point + " " + extra + " -o " + dir);
  EXPECT_EQ(r.rc, expect_rc) << r.out;
  return dir;
}

double rel(double a, double b) { return a == b ? 0.0 : std::fabs(a - b) / std::max(std::fabs(a), std::fabs(b)); }

// the largest |a - b| over the largest |a|, for two .npy fields
double field_difference(const std::string& a_npy, const std::string& b_npy) {
  const std::vector<double> a = read_field_npy(a_npy), b = read_field_npy(b_npy);
  EXPECT_EQ(a.size(), b.size());
  double worst = 0, peak = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    worst = std::max(worst, std::fabs(a[i] - b[i]));
    peak = std::max(peak, std::fabs(a[i]));
  }
  return peak > 0 ? worst / peak : worst;
}

// LAW: contact.law (the default, hooke, when empty)
void compare_engines(double mu, int ranks, const std::string& law = "") {
  if (!have("lmp")) GTEST_SKIP() << "lmp (LAMMPS) is not installed: `make deps` installs it";
  if (ranks > 1 && !mpirun_works()) GTEST_SKIP() << "mpirun cannot start " << ranks << " ranks here";
  char tag[64];
  std::snprintf(tag, sizeof tag, "mu%g_r%d%s", mu, ranks, law.c_str());
  const std::string m = " --set contact.friction=" + std::to_string(mu) + (law.empty() ? "" : " --set contact.law=" + law);
  const std::string native = run_point(std::string("native_") + tag, m);
  const std::string lammps = run_point(std::string("lammps_") + tag, m + " --set engine.name=lammps --set engine.ranks=" +
                                                                         std::to_string(ranks) + (ranks > 1 ? " --set " + launcher : ""));
  const nlohmann::json a = run_json(native), b = run_json(lammps);
  ASSERT_EQ(b["engine"]["name"], "lammps");
  EXPECT_EQ(b["engine"]["ranks"], ranks);
  EXPECT_FALSE(b["engine"]["lammps_version"].get<std::string>().empty());
  EXPECT_TRUE(b["converged"].get<bool>());
  const double f = rel(a["apparent_force"], b["apparent_force"]), bg = rel(a["background_stress"], b["background_stress"]);
  const double th = rel(a["theta_mu"], b["theta_mu"]), xi = rel(a["xi_mu"], b["xi_mu"]);
  const double field = field_difference(native + "/response.npy", lammps + "/response.npy");
  const long long sa = a["steps"], sb = b["steps"];
  std::printf("[ LAMMPS   ] engine %s mu = %g, %d rank(s): F_app %.3e, background %.3e, theta_mu %.3e, xi_mu %.3e (relative), "
              "field %.3e of its maximum, steps %lld vs %lld; contacts %zu/%zu\n",
              law.empty() ? "hooke" : law.c_str(), mu, ranks, f, bg, th, xi, field, sa, sb, a["contacts"]["final"].get<std::size_t>(),
              b["contacts"]["final"].get<std::size_t>());
  EXPECT_LT(f, 1e-6);
  EXPECT_LT(bg, 1e-6);
  EXPECT_LT(th, 1e-6);
  EXPECT_LT(xi, 1e-6);
  EXPECT_LT(field, 1e-6);
  EXPECT_LE(std::llabs(sa - sb), a["config"]["relaxation"]["check_every"].get<long long>());
  EXPECT_EQ(a["contacts"], b["contacts"]);
  EXPECT_EQ(a["response"], b["response"]);
  EXPECT_EQ(a["point_hash"] == b["point_hash"], false);  // the engine is part of what a result is
}

}  // namespace

TEST(LammpsEngine, MatchesNativeMu005OneRank) { compare_engines(0.05, 1); }
TEST(LammpsEngine, MatchesNativeMu1OneRank) { compare_engines(1.0, 1); }
TEST(LammpsEngine, MatchesNativeMu005TwoRanks) { compare_engines(0.05, 2); }
TEST(LammpsEngine, MatchesNativeMu1TwoRanks) { compare_engines(1.0, 2); }
TEST(LammpsEngine, HertzMatchesNativeMu005OneRank) { compare_engines(0.05, 1, "hertz"); }

TEST(LammpsEngine, CalibrationThroughRepeatedRuns) {
  if (!have("lmp")) GTEST_SKIP() << "lmp (LAMMPS) is not installed";
  const std::string target = " --set perturbation.force=0.06";
  const nlohmann::json a = run_json(run_point("cal_native", target));
  const nlohmann::json b = run_json(run_point("cal_lammps", target + " --set engine.name=lammps"));
  ASSERT_EQ(a["calibration"].size(), b["calibration"].size());
  EXPECT_EQ(b["engine"]["lammps_runs"], b["calibration"].size());
  EXPECT_TRUE(b["calibrated"].get<bool>());
  EXPECT_LT(rel(a["swelling"], b["swelling"]), 1e-6);
  EXPECT_LT(rel(a["apparent_force"], b["apparent_force"]), 1e-6);
  std::printf("[ LAMMPS   ] calibration to F_app = 0.06: %zu LAMMPS runs, s %.3e, F_app %.3e (relative)\n",
              b["calibration"].size(), rel(a["swelling"], b["swelling"]), rel(a["apparent_force"], b["apparent_force"]));
}

namespace {

// greenpack export lammps (with EXTRA options) into DIR, the deck run as a user would on RANKS,
// the dumps coarse-grained by greenpack cg --lammps: the field's largest difference from NATIVE's
double exported_deck_field_difference(const std::string& native, const std::string& extra, int ranks, const std::string& dir) {
  fs::remove_all(dir);
  test::Cli r = test::run_cli("export lammps " + point + extra + " -o " + dir);
  EXPECT_EQ(r.rc, 0) << r.out;
  for (const char* f : {"packing.data", "relax.in", "README.txt"}) EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  const std::string readme = test::slurp(dir + "/README.txt");
  EXPECT_NE(readme.find("mpirun -np R lmp -in relax.in"), std::string::npos);
  EXPECT_NE(readme.find("greenpack cg --lammps"), std::string::npos);
  const std::string mpi = ranks > 1 ? "mpirun --allow-run-as-root --oversubscribe -np 2 " : "";
  r = test::run_shell("cd " + dir + " && " + mpi + "lmp -in relax.in > screen.txt 2>&1");
  EXPECT_EQ(r.rc, 0) << test::slurp(dir + "/screen.txt");
  EXPECT_NE(test::slurp(dir + "/log.lammps").find("GREENPACK relax steps"), std::string::npos);
  r = test::run_cli("cg --quiet --lammps " + dir + "/final_atoms.dump " + dir + "/final_contacts.dump --lammps-initial " + dir +
                    "/initial_atoms.dump " + dir + "/initial_contacts.dump -o " + dir +
                    "/cg --set cg.precision=float64 --set cg.save_field=npy");
  EXPECT_EQ(r.rc, 0) << r.out;
  return field_difference(native + "/response.npy", dir + "/cg/response.npy");
}

}  // namespace

TEST(LammpsEngine, ExportedDeckRunsUnchangedAndItsDumpsImport) {
  if (!have("lmp")) GTEST_SKIP() << "lmp (LAMMPS) is not installed";
  const std::string base = test::temp_dir("lmp_export");
  const std::string native = run_point("export_native", "");
  for (int ranks : {1, 2}) {
    if (ranks == 2 && !mpirun_works()) {
      std::printf("[ LAMMPS   ] mpirun cannot start 2 ranks here: the exported deck is run on 1 rank only\n");
      continue;
    }
    const double d = exported_deck_field_difference(native, "", ranks, base + "/deck" + std::to_string(ranks));
    std::printf("[ LAMMPS   ] exported deck on %d rank(s), imported by greenpack cg --lammps: field %.3e of its maximum\n", ranks, d);
    EXPECT_LT(d, 1e-6);
  }
}

// the Hertz law's deck names gran/hertz/history, and gives the native Hertz field
TEST(LammpsEngine, HertzExportedDeckRunsAndItsDumpsImport) {
  if (!have("lmp")) GTEST_SKIP() << "lmp (LAMMPS) is not installed";
  const std::string dir = test::temp_dir("lmp_export") + "/hertz";
  const std::string native = run_point("export_native_hertz", "--set contact.law=hertz");
  const double d = exported_deck_field_difference(native, " --set contact.law=hertz", 1, dir);
  EXPECT_NE(test::slurp(dir + "/relax.in").find("\npair_style gran/hertz/history "), std::string::npos);
  EXPECT_NE(test::slurp(dir + "/README.txt").find("gran/hertz/history + nve/sphere"), std::string::npos);
  std::printf("[ LAMMPS   ] exported Hertz deck, imported by greenpack cg --lammps: field %.3e of its maximum\n", d);
  EXPECT_LT(d, 1e-6);
}

TEST(LammpsEngine, FailuresAreClear) {
  if (!have("lmp")) GTEST_SKIP() << "lmp (LAMMPS) is not installed";
  const std::string base = test::temp_dir("lmp_fail");
  auto run = [&](const std::string& name, const std::string& extra) {
    fs::remove_all(base + "/" + name);
    return test::run_cli("run " + point + " --set engine.name=lammps " + extra + " -o " + base + "/" + name);
  };
  // LAMMPS missing
  test::Cli r = run("missing", "--set engine.executable=" + base + "/no-such-lmp");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("cannot find the program"), std::string::npos) << r.out;
  // a LAMMPS error: its ERROR line is shown
  const std::string fake = base + "/fake-lmp";
  {
    std::ofstream(fake) << "#!/bin/sh\necho 'LAMMPS (fake)'\necho 'ERROR: Unrecognized pair style (src/force.cpp:271)'\nexit 1\n";
  }
  fs::permissions(fake, fs::perms::owner_all);
  r = run("error", "--set engine.executable=" + fake);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("ERROR: Unrecognized pair style"), std::string::npos) << r.out;
  {  // the failed run is kept with LAMMPS's own output, which the message points to
    const nlohmann::json e = run_json(base + "/error");
    EXPECT_EQ(e["error"]["kind"], "engine_failed");
    EXPECT_FALSE(e["converged"].get<bool>());
    EXPECT_NE(test::slurp(base + "/error/lammps/run_0/screen.txt").find("Unrecognized pair style"), std::string::npos);
  }
  // a run that ends without its dumps
  const std::string nodumps = base + "/nodumps-lmp";
  {
    std::ofstream(nodumps) << "#!/bin/sh\necho 'LAMMPS (fake)' > log.lammps\n"
                              "echo 'GREENPACK initial steps 0 F0 0 residual 0 threshold 1e-10' >> log.lammps\n"
                              "echo 'GREENPACK relax steps 100 F0 1 residual 0 threshold 1e-5' >> log.lammps\n";
  }
  fs::permissions(nodumps, fs::perms::owner_all);
  r = run("nodumps", "--set engine.executable=" + nodumps);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("left no dump"), std::string::npos) << r.out;
  // FIRE is greenpack's own
  r = run("fire", "--set relaxation.method=fire");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("damped relaxation only"), std::string::npos) << r.out;
  // the step limit: finished, recorded as not converged, exit 4
  r = run("limit", "--set relaxation.max_steps=200");
  EXPECT_EQ(r.rc, 4) << r.out;
  const nlohmann::json j = run_json(base + "/limit");
  EXPECT_FALSE(j["converged"].get<bool>());
  EXPECT_EQ(j["steps"], 200);
  // export refuses a calibration
  r = test::run_cli("export lammps " + point + " --set perturbation.force=0.06 -o " + base + "/cal");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("engine.name=lammps"), std::string::npos) << r.out;
}

// LAMMPS keeps no record of which contacts reached the Coulomb limit during the relaxation (and at
// rest its final contacts are all below it): the run says the sliding was not recorded -- null in
// run.json, NaN in the tables and the summary, "not recorded" in the report -- never 0 slid. The
// parts of the record the end states give (opened and closed contacts, the final contacts per
// bin) are compared with the native engine's, the reference, on the same point.
TEST(LammpsEngine, SlidingIsRecordedAsNotRecordedNeverAsZero) {
  if (!have("lmp")) GTEST_SKIP() << "lmp (LAMMPS) is not installed: `make deps` installs it";
  const std::string base = test::temp_dir("lmp_sliding");
  const std::string p = "run --quiet --set packing.cells=6 --set contact.friction=0.01 --set integration.threads=1 ";
  const std::string native = base + "/native", lammps = base + "/lammps";
  for (const auto& [dir, extra] : {std::pair{native, std::string()}, {lammps, std::string("--set engine.name=lammps ")}}) {
    fs::remove_all(dir);
    const test::Cli r = test::run_cli(p + extra + "-o " + dir);
    ASSERT_EQ(r.rc, 0) << r.out;
  }
  const nlohmann::json a = run_json(native), b = run_json(lammps);
  // the reference: this point slides (the native engine's record)
  ASSERT_TRUE(a["slid_contacts"].is_number());
  EXPECT_GT(a["slid_contacts"].get<long>(), 1000);
  EXPECT_TRUE(a["R_s"].is_number());
  EXPECT_GT(a["sliding"]["slid_fraction"].get<double>(), 0.5);
  EXPECT_FALSE(a["sliding"].contains("slid_note"));
  // LAMMPS: unknown, not zero
  EXPECT_TRUE(b["slid_contacts"].is_null()) << b["slid_contacts"];
  EXPECT_TRUE(b["R_s"].is_null());
  EXPECT_TRUE(b["R_s50"].is_null());
  EXPECT_TRUE(b["sliding"]["slid_fraction"].is_null());
  EXPECT_TRUE(b["sliding"]["slid_radius_max"].is_null());
  ASSERT_TRUE(b["sliding"]["slid_note"].is_string());
  EXPECT_EQ(b["sliding"]["slid_note"].get<std::string>().rfind("not recorded (engine.name = lammps)", 0), 0u);
  EXPECT_TRUE(!b["analysis"].contains("R_s_box_limited") || b["analysis"]["R_s_box_limited"].is_null());
  // what the end states give agrees with the reference
  EXPECT_EQ(a["opened_contacts"], b["opened_contacts"]);
  EXPECT_EQ(a["closed_contacts"], b["closed_contacts"]);
  EXPECT_EQ(a["sliding"]["contacts_initial"], b["sliding"]["contacts_initial"]);
  EXPECT_EQ(a["sliding"]["contacts_final"], b["sliding"]["contacts_final"]);
  // the tables, as run wrote them and as analyze writes them again
  auto check_tables = [&](const std::string& when) {
    const CsvTable sa = read_csv(native + "/analysis/shells.csv"), sb = read_csv(lammps + "/analysis/shells.csv");
    ASSERT_EQ(sa.rows(), sb.rows()) << when;
    int finite_native = 0;
    for (std::size_t i = 0; i < sb.rows(); ++i) {
      finite_native += std::isfinite(sa["slid_fraction"][i]) && sa["slid_fraction"][i] > 0;
      EXPECT_TRUE(std::isnan(sb["slid_fraction"][i])) << when << ": shells.csv row " << i << ": " << sb["slid_fraction"][i];
    }
    EXPECT_GT(finite_native, 0) << when;
    const CsvTable ma = read_csv(native + "/analysis/rho_z_map.csv"), mb = read_csv(lammps + "/analysis/rho_z_map.csv");
    ASSERT_EQ(ma.rows(), mb.rows()) << when;
    double slid_native = 0;
    for (std::size_t i = 0; i < mb.rows(); ++i) {
      EXPECT_EQ(ma["final_contacts"][i], mb["final_contacts"][i]) << when << ": rho_z_map.csv row " << i;
      EXPECT_TRUE(std::isnan(mb["slid_contacts"][i])) << when << ": rho_z_map.csv row " << i;
      slid_native += ma["slid_contacts"][i];
    }
    EXPECT_GT(slid_native, 0) << when;
  };
  check_tables("run");
  ASSERT_EQ(test::run_cli("analyze " + lammps).rc, 0);
  check_tables("analyze");
  EXPECT_TRUE(run_json(lammps)["slid_contacts"].is_null());
  EXPECT_TRUE(run_json(lammps)["R_s"].is_null());
  // the summary: NaN; the report: says so
  const SummaryPoint row = summary_point(read_run_record(lammps), lammps);
  EXPECT_TRUE(std::isnan(row.slid_contacts));
  EXPECT_TRUE(std::isnan(row.R_s));
  EXPECT_EQ(row.opened_contacts, a["opened_contacts"].get<double>());
  EXPECT_EQ(summary_point(read_run_record(native), native).slid_contacts, a["slid_contacts"].get<double>());
  const test::Cli rep = test::run_cli("report " + lammps);
  ASSERT_EQ(rep.rc, 0) << rep.out;
  std::ifstream html(lammps + "/report/index.html");
  const std::string page((std::istreambuf_iterator<char>(html)), std::istreambuf_iterator<char>());
  EXPECT_NE(page.find("sliding not recorded (engine.name = lammps"), std::string::npos);
  EXPECT_NE(page.find("<td>not recorded</td>"), std::string::npos);
}

// a sweep whose points run in LAMMPS, two at a time, each calibrated through its own LAMMPS runs
TEST(LammpsEngine, SweepPointsRunInLammps) {
  if (!have("lmp")) GTEST_SKIP() << "lmp (LAMMPS) is not installed";
  const std::string dir = test::temp_dir("lmp_sweep") + "/sweep";
  fs::remove_all(dir);
  const test::Cli r = test::run_cli("sweep --quiet --set packing.cells=8 --set perturbation.cluster_radius=1.2 "
                                    "--set 'sweep.friction=0.05 1' --set sweep.force=0.06 --set engine.name=lammps "
                                    "--set cg.save_field=npy --jobs 2 -o " + dir);
  ASSERT_EQ(r.rc, 0) << r.out;
  for (const char* p : {"mu_0.05_F_0.06", "mu_1_F_0.06"}) {
    const nlohmann::json j = run_json(dir + "/points/" + p);
    EXPECT_EQ(j["engine"]["name"], "lammps") << p;
    EXPECT_GE(j["engine"]["lammps_runs"].get<int>(), 2) << p;
    EXPECT_TRUE(j["calibrated"].get<bool>()) << p;
  }
}

// a sweep that would start more LAMMPS processes than there are cores says so before it starts
TEST(LammpsEngine, SweepWarnsWhenJobsTimesRanksExceedTheCores) {
  const std::string base = test::temp_dir("lmp_oversubscribe");
  const std::string fake = base + "/fake-lmp";
  std::ofstream(fake) << "#!/bin/sh\nexit 1\n";
  fs::permissions(fake, fs::perms::owner_all);
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  const test::Cli r = test::run_cli("sweep --quiet --set packing.cells=6 --set perturbation.cluster_radius=1 --set sweep.friction=0.05"
                                    " --set 'sweep.force=0.01 0.02' --set engine.name=lammps --set engine.executable=" + fake +
                                    " --set engine.launcher=" + fake + " --set engine.ranks=" + std::to_string(cores) +
                                    " --jobs 2 -o " + base + "/sweep");
  EXPECT_NE(r.rc, 0);  // the fake LAMMPS fails every point
  EXPECT_NE(r.out.find("warning: --jobs 2 x engine.ranks " + std::to_string(cores) + " = " + std::to_string(2 * cores) +
                       " LAMMPS processes at once on " + std::to_string(cores) + " cores"),
            std::string::npos)
      << r.out;
}
