// `greenpack run` end to end: the run directory, VTK files read back by VTK's
// own XML reader, no overwriting of finished runs, flagged non-convergence.
#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "helpers.hpp"
#include "io/csv.hpp"
#include "io/checkpoint.hpp"
#include "io/lammps.hpp"
#include "config/config.hpp"
#include "pipeline/setup.hpp"

using namespace greenpack;

namespace {
const std::string small = " --quiet --set packing.cells=6 --set perturbation.cluster_radius=1.2 --set perturbation.swelling=0.01";
}

TEST(RunCli, WritesACompleteRunDirectory) {
  const std::string d = test::temp_dir("run_cli") + "/point";
  const test::Cli r = test::run_cli("run -o " + d + small);
  ASSERT_EQ(r.rc, 0) << r.out;
  const auto j = nlohmann::json::parse(test::slurp(d + "/run.json"));
  for (const char* key : {"converged", "steps", "swelling", "cluster_size", "cluster_radius", "apparent_force", "friction",
                          "background_stress", "xi_mu", "theta_mu", "response", "fwhm_ratio", "timings", "config",
                          "version", "relaxation", "calibration"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_EQ(j["cluster_size"].get<int>(), 13);
  EXPECT_GT(j["apparent_force"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j["config"]["contact"]["friction"].get<double>(), 0.05);
  for (const char* f : {"initial.vtu", "final.vtu", "initial.contacts", "final.contacts"})
    EXPECT_TRUE(std::filesystem::exists(d + "/" + f)) << f;

  // VTK's own reader (Debian python3-vtk9) opens the files with the right arrays and values
  const std::string script = d + "/check.py";
  std::ofstream(script) << R"(import sys, vtk
from vtk.util.numpy_support import vtk_to_numpy as np_
def load(name):
    r = vtk.vtkXMLUnstructuredGridReader(); r.SetFileName(sys.argv[1] + '/' + name); r.Update()
    g = r.GetOutput(); pd = g.GetPointData()
    return g, {pd.GetArrayName(i): np_(pd.GetArray(i)) for i in range(pd.GetNumberOfArrays())}
g, a = load('initial.vtu')
print('points', g.GetNumberOfPoints(), 'cells', g.GetNumberOfCells())
print('arrays', ' '.join(sorted(a)))
print('initial_contacts_min', int(a['contacts'].min()), 'max', int(a['contacts'].max()))
print('initial_disp_max', abs(a['displacement']).max())
g, b = load('final.vtu')
big = b['radius'] > 0.5
print('swollen', int(big.sum()), 'radius', b['radius'].max())
print('final_disp_max', abs(b['displacement']).max(), 'rel_mean', b['displacement_relative'].mean())
print('types id', a['id'].dtype, 'contacts', a['contacts'].dtype, 'ids', sorted(a['id'].tolist()) == list(range(g.GetNumberOfPoints())))
print('box_length %.6f' % g.GetFieldData().GetArray('box_length').GetValue(0))
import numpy as np
s = np.genfromtxt(sys.argv[1] + '/displacement_slab.csv', delimiter=',', names=True)
ids = s['id'].astype(int)
same = np.array_equal(b['displacement'][ids], np.stack([s['u_x'], s['u_y'], s['u_z']], axis=1)) and \
       np.array_equal(b['displacement_relative'][ids], s['u_rel'])
print('slab', len(ids), 'equals_vtu', same)
import xml.etree.ElementTree as ET, os
sets = ET.parse(sys.argv[1] + '/states.pvd').getroot().find('Collection').findall('DataSet')
print('pvd', ' '.join(e.get('timestep') + ':' + e.get('file') for e in sets), all(os.path.exists(sys.argv[1] + '/' + e.get('file')) for e in sets))
)";
  const std::string cmd = "/usr/bin/python3 " + script + " " + d;
  const test::Cli py = test::run_shell(cmd);
  const std::string& out = py.out;
  ASSERT_EQ(py.rc, 0) << "python3-vtk9 could not read the files: " << out;
  EXPECT_NE(out.find("points 864 cells 864"), std::string::npos) << out;
  EXPECT_NE(out.find("arrays contacts displacement displacement_relative force id normal_force_sum radius"), std::string::npos) << out;
  EXPECT_NE(out.find("initial_contacts_min 12 max 12"), std::string::npos) << out;
  EXPECT_NE(out.find("initial_disp_max 0.0"), std::string::npos) << out;
  EXPECT_NE(out.find("swollen 13 radius 0.505"), std::string::npos) << out;
  EXPECT_NE(out.find("rel_mean 1.0"), std::string::npos) << out;  // |u| / <|u|> averages to 1
  EXPECT_NE(out.find("types id int64 contacts int64 ids True"), std::string::npos) << out;
  char box[64];
  std::snprintf(box, sizeof box, "box_length %.6f", j["box_length"].get<double>());
  EXPECT_NE(out.find(box), std::string::npos) << out;
  EXPECT_NE(out.find("pvd 0:initial.vtu 1:final.vtu True"), std::string::npos) << out;
  // the Fig. 2 slab (displacement_slab.csv) read by numpy equals the .vtu's values for its particles
  EXPECT_NE(out.find("equals_vtu True"), std::string::npos) << out;
  EXPECT_EQ(out.find("slab 0 "), std::string::npos) << out;
}

// log.txt: numpy reads the thermo table; its rows are the run.json's checks, relaxation by relaxation
TEST(RunCli, LogHoldsTheThermoTableOfEveryRelaxation) {
  const std::string d = test::temp_dir("run_cli_log") + "/point";
  const test::Cli r = test::run_cli("run -o " + d + small + " --set perturbation.force=0.05");
  ASSERT_EQ(r.rc, 0) << r.out;
  const std::string script = d + "/check_log.py";
  std::ofstream(script) << R"(import sys, json, numpy as np
d = sys.argv[1]
j = json.load(open(d + '/run.json'))
t = np.loadtxt(d + '/log.txt')
names = [l for l in open(d + '/log.txt') if l.startswith('# relaxation step')][0][2:].split()
c = {n: t[:, k] for k, n in enumerate(names)}
cal = j['calibration']
rel = c['relaxation'].astype(int)
print('relaxations', sorted(set(rel.tolist())) == list(range(len(cal) + 1)), len(cal))
print('steps', all(c['step'][rel == k].max() == cal[k - 1]['steps'] for k in range(1, len(cal) + 1)))
h = np.array(j['relaxation']['final']['history'])
last = rel == len(cal)
print('history', np.array_equal(c['step'][last], h[:, 0]), np.allclose(c['residual'][last], h[:, 1], rtol=1e-6, atol=0))
print('ratio', np.allclose(c['residual/F0'][last], h[:, 1] / j['relaxation']['final']['initial_residual'], rtol=1e-6))
print('contacts0', int(c['contacts'][rel == 0][0]), 'slid0', int(c['slid'][rel == 0].max()))
print('ke_end', c['kinetic_energy'][last][-1] < c['kinetic_energy'][last].max())
print('comments', sum(1 for l in open(d + '/log.txt') if l.startswith('# relaxation ') and 'gave F_app' in l))
print('listed', 'log.txt' in j['files'])
)";
  const test::Cli py = test::run_shell("/usr/bin/python3 " + script + " " + d);
  ASSERT_EQ(py.rc, 0) << py.out;
  const auto j = nlohmann::json::parse(test::slurp(d + "/run.json"));
  const std::size_t n = j["calibration"].size();
  ASSERT_GE(n, 2u);  // the fixed first swelling misses F_app = 0.05: the calibration is logged
  EXPECT_NE(py.out.find("relaxations True " + std::to_string(n)), std::string::npos) << py.out;
  EXPECT_NE(py.out.find("steps True"), std::string::npos) << py.out;
  EXPECT_NE(py.out.find("history True True"), std::string::npos) << py.out;
  EXPECT_NE(py.out.find("ratio True"), std::string::npos) << py.out;
  EXPECT_NE(py.out.find("contacts0 5184 slid0 0"), std::string::npos) << py.out;  // 6 N contacts of the FCC lattice
  EXPECT_NE(py.out.find("ke_end True"), std::string::npos) << py.out;
  EXPECT_NE(py.out.find("comments " + std::to_string(n)), std::string::npos) << py.out;
  EXPECT_NE(py.out.find("listed True"), std::string::npos) << py.out;
}

TEST(RunCli, FinishedRunIsNotOverwritten) {
  const std::string d = test::temp_dir("run_cli_keep") + "/point";
  ASSERT_EQ(test::run_cli("run -o " + d + small).rc, 0);
  const std::string before = test::slurp(d + "/run.json");
  const test::Cli again = test::run_cli("run -o " + d + small + " --set contact.friction=1");
  EXPECT_EQ(again.rc, 2);
  EXPECT_NE(again.out.find("--overwrite"), std::string::npos) << again.out;
  EXPECT_EQ(test::slurp(d + "/run.json"), before);
  EXPECT_EQ(test::run_cli("run --overwrite -o " + d + small + " --set contact.friction=1").rc, 0);
  EXPECT_NE(test::slurp(d + "/run.json"), before);
}

TEST(RunCli, NonConvergenceIsFlaggedInRunJsonAndExitStatus) {
  const std::string d = test::temp_dir("run_cli_limit") + "/point";
  const test::Cli r = test::run_cli("run -o " + d + small + " --set relaxation.max_steps=30");
  EXPECT_EQ(r.rc, 4);
  EXPECT_NE(r.out.find("NOT CONVERGED"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(test::slurp(d + "/run.json"));
  EXPECT_FALSE(j["converged"].get<bool>());
  EXPECT_FALSE(j["relaxation"]["final"]["converged"].get<bool>());
  EXPECT_EQ(j["steps"].get<int>(), 30);
}

TEST(ConvertCli, CheckpointAsVtuForVtkAndAsDataFileForLammpsAndTrajectory) {
  const std::string d = test::temp_dir("convert");
  std::filesystem::remove_all(d + "/sim");
  ASSERT_EQ(test::run_cli("simulate -o " + d + "/sim --quiet --set packing.cells=4 --set perturbation.cluster_radius=1.2 "
                          "--set simulate.steps=100 --set simulate.dump_every=40").rc, 0);
  // the trajectory: frames at steps 0, 40, 80, listed in trajectory.pvd
  for (const char* f : {"step_000000000000.vtu", "step_000000000040.vtu", "step_000000000080.vtu"})
    EXPECT_TRUE(std::filesystem::exists(d + "/sim/trajectory/" + f)) << f;
  EXPECT_NE(test::slurp(d + "/sim/trajectory.pvd").find("timestep=\"80\" part=\"0\" file=\"trajectory/step_000000000080.vtu\""), std::string::npos);
  ASSERT_EQ(test::run_cli("convert " + d + "/sim/final.ckpt -o " + d + "/state.vtu").rc, 0);
  ASSERT_EQ(test::run_cli("convert " + d + "/sim/final.ckpt -o " + d + "/state.data").rc, 0);
  const test::Cli bad = test::run_cli("convert " + d + "/sim/final.ckpt -o " + d + "/state.txt");
  EXPECT_EQ(bad.rc, 2);
  EXPECT_NE(bad.out.find("allowed: .vtu (ParaView) or .data (LAMMPS data file)"), std::string::npos) << bad.out;
  const Checkpoint ck = read_checkpoint(d + "/sim/final.ckpt");
  std::vector<Vec3> x(ck.particles.size()), v(ck.particles.size());
  for (std::size_t i = 0; i < ck.particles.size(); ++i) {
    const Vec3 p = ck.particles.position[i];
    x[std::size_t(ck.particles.id[i])] = {ck.box.wrap(p.x), ck.box.wrap(p.y), ck.box.wrap(p.z)};
    v[std::size_t(ck.particles.id[i])] = ck.particles.velocity[i];
  }
  // LAMMPS reads the data file: run 0 and dump; the same positions and velocities
  std::ofstream(d + "/in.lmp") << lammps_input("state.data", "state.dump", ck.engine.contact, ck.engine.skin, 0);
  ASSERT_EQ(test::run_shell("cd " + d + " && lmp -in in.lmp -log log.lammps -screen none").rc, 0);
  const Particles ref = read_lammps_dump(d + "/state.dump");
  ASSERT_EQ(ref.size(), x.size());
  double dx = 0, dv = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    dx = std::max(dx, norm(ck.box.min_image(ref.position[i], x[i])));
    dv = std::max(dv, norm(ref.velocity[i] - v[i]));
  }
  EXPECT_LT(dx, 1e-12);
  EXPECT_LT(dv, 1e-12);
  // VTK reads the .vtu: N points sorted by id, the same positions, the box and the step
  std::ofstream(d + "/check.py") << R"(import sys, vtk
from vtk.util.numpy_support import vtk_to_numpy as np_
r = vtk.vtkXMLUnstructuredGridReader(); r.SetFileName(sys.argv[1] + '/state.vtu'); r.Update()
g = r.GetOutput(); pd = g.GetPointData(); fd = g.GetFieldData()
ids = np_(pd.GetArray('id')); x = np_(g.GetPoints().GetData())
print('n', g.GetNumberOfPoints(), 'sorted', bool((ids == range(len(ids))).all()), ids.dtype, 'step', int(fd.GetArray('step').GetValue(0)))
print('x5 %.12f %.12f %.12f' % tuple(x[5]), 'arrays', ' '.join(sorted(pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays()))))
)";
  const test::Cli py = test::run_shell("/usr/bin/python3 " + d + "/check.py " + d + " 2>&1");
  ASSERT_EQ(py.rc, 0) << py.out;
  char x5[128];
  std::snprintf(x5, sizeof x5, "x5 %.12f %.12f %.12f", x[5].x, x[5].y, x[5].z);
  EXPECT_NE(py.out.find("n 256 sorted True int64 step 100"), std::string::npos) << py.out;
  EXPECT_NE(py.out.find(x5), std::string::npos) << py.out;
  EXPECT_NE(py.out.find("arrays force id mass omega radius torque velocity"), std::string::npos) << py.out;
}

// output.contacts / output.vtu choose the files a run keeps: run.json lists only those, the point
// hash is the same, greenpack cg / analyze RUN_DIR refuse a run without contact lists, naming the
// key, and the disk estimate drops by what is not written.
TEST(RunCli, OutputKeysChooseTheFilesARunKeeps) {
  namespace fs = std::filesystem;
  const std::string base = test::temp_dir("run_outputs");
  const std::string keep = base + "/keep", lean = base + "/lean";
  fs::remove_all(keep);
  fs::remove_all(lean);
  ASSERT_EQ(test::run_cli("run -o " + keep + small).rc, 0);
  const test::Cli r = test::run_cli("run -o " + lean + small + " --set output.contacts=false --set output.vtu=false");
  ASSERT_EQ(r.rc, 0) << r.out;
  for (const char* f : {"initial.contacts", "final.contacts", "initial.vtu", "final.vtu", "states.pvd"}) {
    EXPECT_FALSE(fs::exists(lean + "/" + f)) << f;
    EXPECT_TRUE(fs::exists(keep + "/" + f)) << f;
  }
  const auto jl = nlohmann::json::parse(test::slurp(lean + "/run.json"));
  const auto jk = nlohmann::json::parse(test::slurp(keep + "/run.json"));
  ASSERT_TRUE(jl["files"].is_array());
  EXPECT_FALSE(jl["files"].empty());
  for (const auto& f : jl["files"]) EXPECT_TRUE(fs::exists(lean + "/" + f.get<std::string>())) << f;
  for (const auto& f : jk["files"]) EXPECT_TRUE(fs::exists(keep + "/" + f.get<std::string>())) << f;
  EXPECT_EQ(jk["files"].size(), jl["files"].size() + 5);
  EXPECT_FALSE(jl["config"]["output"]["contacts"].get<bool>());
  // which files are kept does not change the results: the same point, the same numbers
  EXPECT_EQ(jl["point_hash"], jk["point_hash"]);
  EXPECT_EQ(jl["apparent_force"], jk["apparent_force"]);
  EXPECT_EQ(test::slurp(lean + "/response.npy"), test::slurp(keep + "/response.npy"));

  const test::Cli cg = test::run_cli("cg " + lean);
  EXPECT_EQ(cg.rc, 2) << cg.out;
  EXPECT_NE(cg.out.find("output.contacts = false"), std::string::npos) << cg.out;
  // analyze reads the field (npy with zz), as the guide says: without the contact lists only
  // shells.csv's slid_fraction is missing (NaN), and the estimates are those of the run
  const std::string xi_before = nlohmann::json::parse(test::slurp(lean + "/run.json"))["xi_mu"].dump();
  const test::Cli an = test::run_cli("analyze " + lean);
  EXPECT_EQ(an.rc, 0) << an.out;
  EXPECT_NE(an.out.find("output.contacts = false"), std::string::npos) << an.out;
  EXPECT_NE(an.out.find("slid_fraction is NaN"), std::string::npos) << an.out;
  EXPECT_EQ(nlohmann::json::parse(test::slurp(lean + "/run.json"))["xi_mu"].dump(), xi_before);
  const CsvTable shells = read_csv(lean + "/analysis/shells.csv");
  ASSERT_GT(shells.rows(), 0u);
  for (double v : shells["slid_fraction"]) EXPECT_TRUE(std::isnan(v));
  for (double v : read_csv(lean + "/analysis/rho_z_map.csv")["slid_contacts"]) EXPECT_TRUE(std::isnan(v));  // (so is the map's)
  // from the kept contact lists analyze makes the map's contacts again, as the run made them
  const std::vector<double> slid_by_run = read_csv(keep + "/analysis/rho_z_map.csv")["slid_contacts"];
  EXPECT_EQ(test::run_cli("analyze " + keep).rc, 0);
  EXPECT_EQ(read_csv(keep + "/analysis/rho_z_map.csv")["slid_contacts"], slid_by_run);

  // the estimate follows the keys: 2 x 6N contacts of 89 B, 2 x 130 B per particle
  const Config all = Config::load("", {"packing.cells=6"});
  const Config no_c = Config::load("", {"packing.cells=6", "output.contacts=false"});
  const Config none = Config::load("", {"packing.cells=6", "output.contacts=false", "output.vtu=false"});
  const double n = 864;
  EXPECT_NEAR(double(estimated_disk(all)) - double(estimated_disk(no_c)), 2 * 6 * n * 89, 1.0);
  EXPECT_NEAR(double(estimated_disk(no_c)) - double(estimated_disk(none)), 2 * 130 * n, 1.0);
  EXPECT_EQ(all.result_hash(), none.result_hash());
  // the sweep's dry run prints the smaller figure
  const Config paper = Config::load(std::string(GREENPACK_SOURCE_DIR) + "/examples/paper.toml", {"output.contacts=false", "output.vtu=false"});
  const test::Cli dry = test::run_cli("sweep " + std::string(GREENPACK_SOURCE_DIR) +
                                      "/examples/paper.toml --dry-run --set output.contacts=false --set output.vtu=false -o " + base + "/sw");
  ASSERT_EQ(dry.rc, 0) << dry.out;
  char line[96];
  std::snprintf(line, sizeof line, "disk for the points to run: about %.3g GB", 108.0 * double(estimated_disk(paper)) / 1e9);
  EXPECT_NE(dry.out.find(line), std::string::npos) << dry.out;
}

// contact.law = hertz through the command line: a run with its record, the lattice's reference
// where the tangent stiffnesses agree (kt/kn = 1.5) and a note where they do not, the point hash
// that tells it from Hooke (and the Hooke hash unchanged by naming the default), a restart that
// keeps the checkpoint's law when a stiffness key is given, and a clear refusal of an unknown law.
TEST(RunCli, HertzLawRunsRecordsItsReferenceRestartsAndIsRefusedWhenUnknown) {
  const std::string d = test::temp_dir("run_cli_hertz");
  auto json_of = [&](const std::string& dir, const char* file = "run.json") {
    return nlohmann::json::parse(test::slurp(d + "/" + dir + "/" + file));
  };
  ASSERT_EQ(test::run_cli("run -o " + d + "/hooke" + small).rc, 0);
  ASSERT_EQ(test::run_cli("run -o " + d + "/hooke_named" + small + " --set contact.law=hooke").rc, 0);
  test::Cli r = test::run_cli("run -o " + d + "/hertz" + small + " --set contact.law=hertz");
  ASSERT_EQ(r.rc, 0) << r.out;
  ASSERT_EQ(test::run_cli("run -o " + d + "/hertz15" + small + " --set contact.law=hertz --set contact.kt_over_kn=1.5").rc, 0);
  const auto hooke = json_of("hooke"), named = json_of("hooke_named"), hertz = json_of("hertz"), hertz15 = json_of("hertz15");
  EXPECT_EQ(hooke["point_hash"], named["point_hash"]);
  EXPECT_NE(hooke["point_hash"], hertz["point_hash"]);
  EXPECT_EQ(hertz["config"]["contact"]["law"], "hertz");
  EXPECT_TRUE(hertz["converged"].get<bool>());
  EXPECT_GT(hertz["apparent_force"].get<double>(), 0);
  // a softer law: the same swelling loads the packing less than Hooke's kn = 1 does
  EXPECT_LT(hertz["apparent_force"].get<double>(), hooke["apparent_force"].get<double>());
  const auto& ref = hertz["analysis"]["dilatation_reference"], ref15 = hertz15["analysis"]["dilatation_reference"];
  EXPECT_TRUE(ref["shear_modulus"].is_null());
  EXPECT_NE(ref["note"].get<std::string>().find("contact.kt_over_kn = 1.5"), std::string::npos) << ref.dump();
  ASSERT_TRUE(ref15["shear_modulus"].is_number()) << ref15.dump();
  // G = 2 k_t' / a with the tangent stiffness (3/2) kn sqrt(R_eff delta_0) of the lattice's overlap
  const double a = hertz15["box_length"].get<double>() / 6, delta0 = 1 - a / std::sqrt(2.0);
  EXPECT_NEAR(ref15["shear_modulus"].get<double>(), 2 * 1.5 * std::sqrt(0.25 * delta0) / a, 1e-12);
  // a restart with a stiffness key keeps the checkpoint's law; naming the law changes it
  const std::string sim = " --quiet --set packing.cells=4 --set perturbation.swelling=0.02 --set perturbation.cluster_radius=1.2";
  ASSERT_EQ(test::run_cli("simulate --set simulate.steps=20 --set contact.law=hertz -o " + d + "/s" + sim).rc, 0);
  EXPECT_EQ(read_checkpoint(d + "/s/final.ckpt").engine.contact.law, ContactLaw::hertz);
  const std::string restart = " --set simulate.steps=10 --set simulate.restart=" + d + "/s/final.ckpt";
  ASSERT_EQ(test::run_cli("simulate -o " + d + "/s_kn --quiet --set contact.kn=2" + restart).rc, 0);
  EXPECT_EQ(read_checkpoint(d + "/s_kn/final.ckpt").engine.contact.law, ContactLaw::hertz);
  EXPECT_EQ(json_of("s_kn", "simulate.json")["config"]["contact"]["law"], "hertz");
  ASSERT_EQ(test::run_cli("simulate -o " + d + "/s_hooke --quiet --set contact.law=hooke" + restart).rc, 0);
  EXPECT_EQ(read_checkpoint(d + "/s_hooke/final.ckpt").engine.contact.law, ContactLaw::hooke);
  // an unknown law: the key, the value and the laws there are
  r = test::run_cli("run -o " + d + "/bad" + small + " --set contact.law=hertzian");
  EXPECT_EQ(r.rc, 2);
  for (const char* w : {"contact.law", "hertzian", "hooke", "hertz"}) EXPECT_NE(r.out.find(w), std::string::npos) << w << ": " << r.out;
  EXPECT_FALSE(std::filesystem::exists(d + "/bad/run.json"));
}
