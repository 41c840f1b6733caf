// Coarse-grained fields on disk and `greenpack cg`: the .vti read back by
// VTK's own reader and the .npy by numpy with identical values; the command
// on a run directory reproduces the run's response field; bad input is a
// clear error.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "cg/fft_stress.hpp"
#include "helpers.hpp"
#include "io/contacts_file.hpp"
#include "io/field_file.hpp"

using namespace greenpack;

namespace {

std::string run_python(const std::string& script, const std::string& args) {
  const test::Cli r = test::run_shell("/usr/bin/python3 " + script + " " + args + " 2>&1");
  EXPECT_EQ(r.rc, 0) << r.out;
  return r.out;
}

StressField small_field() {
  Packing pk = test::random_packing(4, 0.70, 0.08, 0.15, 17, 0.05, 0.2);
  System sys(pk.particles, pk.box, test::default_engine(0.3));
  sys.run(30);
  static std::vector<ContactRecord> contacts;
  contacts = contact_forces(sys);
  return fft_stress({{&contacts, 1.0}}, pk.box, {StressComponent::zz, StressComponent::xy, StressComponent::xx});
}

}  // namespace

TEST(FieldFiles, VtiAndNpyAreReadBackWithIdenticalValues) {
  const StressField f = small_field();
  const std::string d = test::temp_dir("field_files");
  write_field_vti(d + "/f64.vti", f, FieldPrecision::float64);
  write_field_npy(d + "/f64.npy", f, FieldPrecision::float64);
  write_field_vti(d + "/f32.vti", f, FieldPrecision::float32);
  write_field_npy(d + "/f32.npy", f, FieldPrecision::float32);
  const std::string script = d + "/check.py";
  // numpy and VTK read the files; the VTK arrays, reshaped to the numpy
  // layout, must equal the .npy exactly; the float64 values go back to C++
  std::ofstream(script) << R"(import sys, numpy as np, vtk
from vtk.util.numpy_support import vtk_to_numpy
d = sys.argv[1]
for prec in ('f64', 'f32'):
    a = np.load(d + '/' + prec + '.npy')
    r = vtk.vtkXMLImageDataReader(); r.SetFileName(d + '/' + prec + '.vti'); r.Update()
    img = r.GetOutput(); pd = img.GetPointData()
    n = a.shape[0]
    names = [pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())]
    same = all(np.array_equal(vtk_to_numpy(pd.GetArray(k)).reshape((n, n, n), order='F'), a[..., k])
               for k in range(a.shape[3]))
    print(prec, 'shape', a.shape, 'dtype', a.dtype, 'dims', img.GetDimensions(), 'spacing %.12f' % img.GetSpacing()[0],
          'arrays', ' '.join(names), 'vti_equals_npy', same)
a = np.load(d + '/f64.npy')
a.ravel(order='F').tofile(d + '/f64.raw')
)";
  const std::string out = run_python(script, d);
  const std::string n = std::to_string(f.grid.n);
  EXPECT_NE(out.find("f64 shape (" + n + ", " + n + ", " + n + ", 3) dtype float64 dims (" + n + ", " + n + ", " + n + ")"),
            std::string::npos) << out;
  EXPECT_NE(out.find("f32 shape (" + n + ", " + n + ", " + n + ", 3) dtype float32"), std::string::npos) << out;
  EXPECT_NE(out.find("arrays sigma_zz sigma_xy sigma_xx vti_equals_npy True"), std::string::npos) << out;
  char spacing[32];
  std::snprintf(spacing, sizeof spacing, "spacing %.12f", f.grid.spacing());
  EXPECT_NE(out.find(spacing), std::string::npos) << out;
  EXPECT_EQ(out.find("False"), std::string::npos) << out;
  // what numpy read is, bit for bit, the field in memory
  std::ifstream raw(d + "/f64.raw", std::ios::binary);
  for (std::size_t c = 0; c < 3; ++c) {
    std::vector<double> v(f.grid.points());
    raw.read(reinterpret_cast<char*>(v.data()), std::streamsize(v.size() * 8));
    ASSERT_TRUE(raw);
    EXPECT_EQ(0, std::memcmp(v.data(), f.data[c].data(), v.size() * 8)) << c;
  }
  // and the float32 file holds the rounded values
  std::vector<std::size_t> shape;
  const std::vector<double> v32 = read_field_npy(d + "/f32.npy", &shape);
  ASSERT_EQ(shape.size(), 4u);
  for (std::size_t c = 0; c < 3; ++c)
    for (std::size_t i = 0; i < f.grid.points(); i += 97) ASSERT_EQ(v32[c * f.grid.points() + i], double(float(f.data[c][i])));
}

TEST(FieldFiles, AllSixComponentsAreOneTensorArrayAndEveryFileStatesItsGrid) {
  Packing pk = test::random_packing(4, 0.70, 0.08, 0.15, 17, 0.05, 0.2);
  System sys(pk.particles, pk.box, test::default_engine(0.3));
  sys.run(30);
  const std::vector<ContactRecord> contacts = contact_forces(sys);
  const StressField f = fft_stress({{&contacts, 1.0}}, pk.box, {StressComponent::zz, StressComponent::xy, StressComponent::xx,
                                                                 StressComponent::yz, StressComponent::yy, StressComponent::xz});
  const std::string d = test::temp_dir("field_tensor");
  write_field_vti(d + "/t.vti", f, FieldPrecision::float64, "test field");
  write_field_npy(d + "/t.npy", f, FieldPrecision::float64);
  std::ofstream(d + "/t.npy.json") << field_file_metadata(f, FieldPrecision::float64, "test field").dump(2);
  // ParaView's reader (VTK) sees one tensor array in VTK's component order and the metadata;
  // numpy places the field from the .npy and its .npy.json alone
  const std::string script = d + "/check.py";
  std::ofstream(script) << R"(import sys, json, numpy as np, vtk
from vtk.util.numpy_support import vtk_to_numpy
d = sys.argv[1]
r = vtk.vtkXMLImageDataReader(); r.SetFileName(d + '/t.vti'); r.Update()
img = r.GetOutput(); pd = img.GetPointData(); fd = img.GetFieldData()
t = pd.GetTensors()
print('tensor', t.GetName(), t.GetNumberOfComponents(), ' '.join(t.GetComponentName(i) for i in range(6)), 'arrays', pd.GetNumberOfArrays())
print('meta', fd.GetAbstractArray('units').GetValue(0).split(';')[0], '|', fd.GetAbstractArray('sign_convention').GetValue(0), '|',
      fd.GetAbstractArray('field').GetValue(0), '|', fd.GetAbstractArray('component_order').GetValue(0), '| w', fd.GetArray('cg_width').GetValue(0))
a = np.load(d + '/t.npy'); m = json.load(open(d + '/t.npy.json'))
n = a.shape[0]
v = vtk_to_numpy(t)
comp = m['components']
same = all(np.array_equal(v[:, ['xx', 'yy', 'zz', 'xy', 'yz', 'xz'].index(c)].reshape((n, n, n), order='F'), a[..., k]) for k, c in enumerate(comp))
x = np.array(m['origin'][0]) + m['spacing'] * np.arange(n)
print('npy', list(a.shape) == m['shape'], 'x_last %.12f' % x[-1], 'L %.12f' % m['box_length'], 'tensor_equals_npy', same)
print('writer', fd.GetAbstractArray('written_by').GetValue(0) == m['written_by'], m['written_by'].startswith('greenpack '), '(commit ' in m['written_by'])
print('mercury', 'MercuryCG' in m['kernel'] and 'w/sqrt(2)' in fd.GetAbstractArray('kernel').GetValue(0))
)";
  const std::string out = run_python(script, d);
  EXPECT_NE(out.find("tensor sigma 6 XX YY ZZ XY YZ XZ arrays 1"), std::string::npos) << out;
  EXPECT_NE(out.find("meta stress in k/d (k: contact stiffness kn, d: particle diameter) | compression positive | test field | "
                     "xx yy zz xy yz xz | w 1"), std::string::npos) << out;
  char xl[64];
  std::snprintf(xl, sizeof xl, "x_last %.12f L %.12f", f.grid.spacing() * (f.grid.n - 1), f.grid.length);
  EXPECT_NE(out.find(std::string("npy True ") + xl + " tensor_equals_npy True"), std::string::npos) << out;
  // both files say what wrote them and the kernel's MercuryCG equivalent
  EXPECT_NE(out.find("writer True True True"), std::string::npos) << out;
  EXPECT_NE(out.find("mercury True"), std::string::npos) << out;
}

TEST(CgCli, RunDirectoryFieldIsReproducedByGreenpackCg) {
  const std::string d = test::temp_dir("cg_cli") + "/point";
  const std::string small = " --quiet --set packing.cells=6 --set perturbation.cluster_radius=1.2 --set perturbation.swelling=0.01";
  const test::Cli r = test::run_cli("run -o " + d + small + " --set cg.precision=float64 --set cg.components=zz,xz");
  ASSERT_EQ(r.rc, 0) << r.out;
  const auto j = nlohmann::json::parse(test::slurp(d + "/run.json"));
  ASSERT_TRUE(j.contains("cg"));
  EXPECT_EQ(j["cg"]["components"], nlohmann::json({"zz", "xz"}));
  EXPECT_EQ(j["cg"]["grid"]["points_per_side"].get<int>(), 48);  // 8.48 d / 0.2 -> 43 -> 48
  for (const char* f : {"response.vti", "response.npy", "response.npy.json"}) EXPECT_TRUE(std::filesystem::exists(d + "/" + f)) << f;
  EXPECT_EQ(nlohmann::json::parse(test::slurp(d + "/response.npy.json"))["field"], "sigma_f - sigma_i (stress response)");

  // the response field's mean is the change of the virial over the volume
  Box box;
  const auto fin = read_contacts(d + "/final.contacts", &box), ini = read_contacts(d + "/initial.contacts");
  double dvirial = 0;
  for (const auto& c : fin) dvirial += contact_moment(c.force, c.xi - c.xj, StressComponent::zz);
  for (const auto& c : ini) dvirial -= contact_moment(c.force, c.xi - c.xj, StressComponent::zz);
  EXPECT_NEAR(j["cg"]["stats"]["zz"]["mean"].get<double>(), dvirial / box.volume(), 1e-12 * std::fabs(j["cg"]["stats"]["zz"]["max"].get<double>()));
  EXPECT_GT(j["cg"]["stats"]["zz"]["max"].get<double>(), 0.0);

  // greenpack cg recomputes the same field from the contact lists
  const std::string o = test::temp_dir("cg_cli") + "/again";
  const test::Cli c = test::run_cli("cg " + d + " -o " + o + " --set cg.precision=float64 --set cg.components=zz,xz");
  ASSERT_EQ(c.rc, 0) << c.out;
  EXPECT_EQ(test::slurp(d + "/response.npy"), test::slurp(o + "/response.npy"));
  const auto k = nlohmann::json::parse(test::slurp(o + "/response.json"));
  EXPECT_EQ(k["field"], "sigma_f - sigma_i");

  // one state's own stress: its mean is that state's virial over the volume
  const test::Cli s = test::run_cli("cg " + d + " -o " + o + " --state initial --set cg.components=zz --set cg.save_field=npy");
  ASSERT_EQ(s.rc, 0) << s.out;
  double virial = 0;
  for (const auto& c2 : ini) virial += contact_moment(c2.force, c2.xi - c2.xj, StressComponent::zz);
  const auto st = nlohmann::json::parse(test::slurp(o + "/stress_initial.json"));
  EXPECT_NEAR(st["stats"]["zz"]["mean"].get<double>(), virial / box.volume(), 1e-12 * virial / box.volume());
  EXPECT_FALSE(std::filesystem::exists(o + "/stress_initial.vti"));

  // cg.method = direct gives the same field through the command line (a coarse 0.5 d grid
  // keeps the reference cheap; the FFT's window error is larger there than at 0.2 d)
  const std::string coarse = " --set cg.spacing=0.5 --set cg.components=zz --set cg.save_field=npy --set cg.precision=float64";
  ASSERT_EQ(test::run_cli("cg " + d + " -o " + o + "/fft" + coarse).rc, 0);
  const test::Cli dr = test::run_cli("cg " + d + " -o " + o + "/direct" + coarse + " --set cg.method=direct");
  ASSERT_EQ(dr.rc, 0) << dr.out;
  const std::vector<double> vf = read_field_npy(o + "/fft/response.npy"), vd = read_field_npy(o + "/direct/response.npy");
  ASSERT_EQ(vf.size(), vd.size());
  double worst = 0, peak = 0;
  for (std::size_t i = 0; i < vf.size(); ++i) worst = std::max(worst, std::fabs(vf[i] - vd[i])), peak = std::max(peak, std::fabs(vd[i]));
  EXPECT_LT(worst, 5e-4 * peak) << worst / peak;  // measured 2.0e-4 at w / spacing = 2 (1.4e-7 at the default 5)
  EXPECT_EQ(nlohmann::json::parse(test::slurp(o + "/direct/response.json"))["method"], "direct");
}

TEST(CgCli, BadInputIsAClearError) {
  const std::string d = test::temp_dir("cg_bad");
  struct Case {
    std::string args, expect;
  };
  for (const Case& k : {Case{"cg " + d, "has no initial.contacts"},
                        Case{"cg " + d + " --set cg.components=zx", "cg.components"},
                        Case{"cg " + d + " --set cg.save_field=png", "cg.save_field"},
                        Case{"cg " + d + " --set cg.precision=half", "cg.precision"},
                        Case{"cg " + d + " --set cg.spline_order=5", "cg.spline_order"},
                        Case{"cg", "give either a run directory or --lammps"},
                        Case{"cg --lammps " + d + "/a.dump " + d + "/c.dump", "a.dump does not exist"}}) {
    const test::Cli r = test::run_cli(k.args);
    EXPECT_NE(r.rc, 0) << k.args;
    EXPECT_NE(r.out.find(k.expect), std::string::npos) << k.args << "\n" << r.out;
  }
}

// output.field_components: the field files keep only the components named,
// numpy reads them with the shape the record states, and greenpack analyze
// RUN_DIR works from them alone; a component not computed is refused.
TEST(CgCli, FieldFilesKeepOnlyTheComponentsAsked) {
  const std::string d = test::temp_dir("field_components");
  const std::string common = "run --set packing.cells=6 --set perturbation.cluster_radius=1 --set cg.spacing=0.4"
                             " --set cg.save_field=npy,vti --set cg.precision=float64 --set output.vtu=false";
  auto r = test::run_cli(common + " --set output.field_components=zz -o " + d + "/zz");
  ASSERT_EQ(r.rc, 0) << r.out;
  auto all = test::run_cli(common + " -o " + d + "/all");
  ASSERT_EQ(all.rc, 0) << all.out;
  const auto j = nlohmann::json::parse(test::slurp(d + "/zz/run.json"));
  EXPECT_EQ(j["cg"]["components"], nlohmann::json::array({"zz"}));
  EXPECT_EQ(j["cg"]["computed_components"].size(), 6u);
  const std::string script = d + "/check.py";
  std::ofstream(script) << R"(import sys, json, numpy as np, vtk
d = sys.argv[1]
a = np.load(d + '/zz/response.npy'); b = np.load(d + '/all/response.npy')
meta = json.load(open(d + '/zz/response.npy.json'))
r = vtk.vtkXMLImageDataReader(); r.SetFileName(d + '/zz/response.vti'); r.Update()
pd = r.GetOutput().GetPointData()
names = [pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())]
print('shape', a.shape, 'meta', meta['components'], 'vti', ' '.join(names), 'same_zz', np.array_equal(a[..., 0], b[..., 2]))
)";
  const std::string out = run_python(script, d);
  const std::string n = std::to_string(j["cg"]["grid"]["points_per_side"].get<int>());
  EXPECT_NE(out.find("shape (" + n + ", " + n + ", " + n + ", 1) meta ['zz'] vti sigma_zz same_zz True"), std::string::npos) << out;
  auto an = test::run_cli("analyze " + d + "/zz");
  ASSERT_EQ(an.rc, 0) << an.out;
  const auto k = nlohmann::json::parse(test::slurp(d + "/zz/run.json"));
  EXPECT_EQ(k["xi_mu"], j["xi_mu"]);
  EXPECT_EQ(k["theta_mu"], j["theta_mu"]);
  auto bad = test::run_cli(common + " --set cg.components=zz --set output.field_components=xy -o " + d + "/bad");
  EXPECT_EQ(bad.rc, 2) << bad.out;
  EXPECT_NE(bad.out.find("output.field_components names xy, which cg.components = \"zz\" does not compute"), std::string::npos)
      << bad.out;
}
