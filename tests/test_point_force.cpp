// perturbation.kind = point_force: the engine's external force, the periodic Kelvin reference
// against its closed form, the lattice's no-slip response against that reference, and the
// inputs it refuses.
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "analysis/dilatation_reference.hpp"
#include "core/constants.hpp"
#include "helpers.hpp"
#include "dem/symmetry.hpp"
#include "perturb/point_force.hpp"
#include "perturb/swelling.hpp"

using namespace greenpack;

namespace {

double wrapped(double d, double L) { return d - L * std::round(d / L); }

nlohmann::json run_json(const std::string& dir) {
  std::ifstream in(dir + "/run.json");
  return nlohmann::json::parse(in);
}

const std::string point = " --quiet --set perturbation.cluster_radius=1.2 --set perturbation.kind=point_force";

}  // namespace

// The load and its balance: F on the centre particle, -F/N on each, zero in all; at rest the
// contacts carry it (the centre's contact forces sum to -F), and the net force stays zero.
TEST(PointForce, TheLoadIsBalancedAndTheRelaxedContactsCarryIt) {
  Packing pk = make_fcc(5, 0.742);
  const std::size_t c0 = centre_particle(pk.particles, pk.box);
  const std::int64_t id = pk.particles.id[c0];
  const double F = 1e-4;
  const ExternalForce e = point_force_load(F, id, pk.particles.size());
  EXPECT_DOUBLE_EQ(e.on_one.z + double(pk.particles.size()) * e.on_every.z, 0.0);
  EngineParams p = test::default_engine(10.0);
  p.contact.gamman = ContactParams::gamman_for_restitution(0.0, 1.0, 0.5);
  System s(pk.particles, pk.box, p);
  s.set_external_force(e);
  s.setup();
  EXPECT_NEAR(s.particles().force[c0].z, F - F / double(pk.particles.size()), 1e-9 * F) << "at rest on the lattice: the load alone";
  for (int k = 0; k < 40 && s.max_force() > 1e-9 * F; ++k) s.run(100);
  EXPECT_LT(s.max_force(), 1e-6 * F);
  Vec3 net;
  for (std::size_t i = 0; i < s.particles().size(); ++i) net += s.particles().force[i];
  EXPECT_LT(std::fabs(net.z), 1e-12);
  // the symmetric state moved the centre along +z only
  const std::size_t at = [&] {
    for (std::size_t i = 0; i < s.particles().size(); ++i)
      if (s.particles().id[i] == id) return i;
    return std::size_t(0);
  }();
  const Vec3 moved = s.box().min_image(s.particles().position[at], pk.particles.position[c0]);
  EXPECT_GT(moved.z, 0.0);
  EXPECT_LT(std::fabs(moved.x) + std::fabs(moved.y), 1e-12);
  // and the engine refuses the force on a wedge (its particles stand for their images)
  WedgeSetup ws = make_wedge_setup(pk.particles, pk.box, pk.particles.position[c0], SymmetryKind::cubic);
  System wedge(ws.owned, pk.box, p, ws.spec);
  EXPECT_THROW(wedge.set_external_force(e), Error);
}

// The reference against Kelvin's closed form for nu = 0 in an infinite medium,
//   sigma^cp_zz = F z (1 + 3 z^2 / r^2) / (8 pi r^3)  (force F along +z at the origin),
// smoothed by the Gaussian: exp(-k^2 w^2 / 4) = 1 - (w^2/4) k^2 + ..., and the Kelvin stress is
// biharmonic away from the source, so the smoothed field there is sigma + (w^2/4) lap sigma
// exactly (the Laplacian by finite differences of the closed form). In a box large enough that
// the images and the balancing body force are small at r = 4 .. 6.
TEST(PointForce, KelvinReferenceMatchesTheClosedFormNearTheSource) {
  const CgGrid g{160, 80.0};  // h = 0.5
  const Vec3 c0{40.1, 39.8, 40.3};
  const double F = 1e-3, w = 1.0, L = g.length;
  const std::vector<double> zz = point_force_reference(g, c0, w, F, StressComponent::zz, 2);
  auto kelvin = [&](double x, double y, double z) {
    const double r2 = x * x + y * y + z * z, r = std::sqrt(r2);
    return F * z * (1 + 3 * z * z / r2) / (8 * pi * r2 * r);
  };
  double worst = 0, worst_unsmoothed = 0;
  std::size_t used = 0;
  const double h = g.spacing(), e = 1e-3;
  for (int iz = 0; iz < g.n; ++iz)
    for (int iy = 0; iy < g.n; ++iy)
      for (int ix = 0; ix < g.n; ++ix) {
        const double dx = wrapped(ix * h - c0.x, L), dy = wrapped(iy * h - c0.y, L), dz = wrapped(iz * h - c0.z, L);
        const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
        if (r < 4 || r > 6) continue;
        const double s0 = kelvin(dx, dy, dz);
        const double lap = (kelvin(dx + e, dy, dz) + kelvin(dx - e, dy, dz) + kelvin(dx, dy + e, dz) + kelvin(dx, dy - e, dz) +
                            kelvin(dx, dy, dz + e) + kelvin(dx, dy, dz - e) - 6 * s0) / (e * e);
        const double scale = F / (2 * pi * r * r);  // the largest |closed| at this r
        const double v = zz[g.index(ix, iy, iz)];
        worst = std::max(worst, std::fabs(v - (s0 + w * w / 4 * lap)) / scale);
        worst_unsmoothed = std::max(worst_unsmoothed, std::fabs(v - s0) / scale);
        ++used;
      }
  EXPECT_GT(used, 5000u);
  EXPECT_LT(worst, 0.005) << "relative to F / (2 pi r^2)";
  EXPECT_GT(worst_unsmoothed, 0.02) << "without the Gaussian's term the comparison must fail";
  double total = 0;  // zero mean: the balancing body force takes the k = 0 mode
  for (double v : zz) total += v;
  EXPECT_LT(std::fabs(total) / double(zz.size()), 1e-15);
  std::printf("[ measured ] Kelvin reference against the smoothed closed form at r = 4 .. 6: max error %.3g of F/(2 pi r^2) "
              "(%.3g without the Gaussian's term) over %zu nodes\n",
              worst, worst_unsmoothed, used);
}

// The lattice's response in the no-slip limit (mu = 10, nothing slides) is the periodic Kelvin
// solution of the lambda = 0 continuum, with no free parameter: per shell beyond 3 d.
TEST(PointForce, NoSlipLatticeResponseIsTheKelvinSolution) {
  const std::string d = test::temp_dir("point_force") + "/noslip";
  const test::Cli r = test::run_cli("run -o " + d + point + " --set packing.cells=12 --set perturbation.force=0.001 --set contact.friction=10");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("point force 0.001"), std::string::npos) << r.out;
  const nlohmann::json j = run_json(d);
  EXPECT_EQ(j["perturbation"], "point_force");
  EXPECT_EQ(j["point_force"].get<double>(), 0.001);
  EXPECT_EQ(j["swelling"].get<double>(), 0.0);
  EXPECT_EQ(j["relaxations"].get<int>(), 1);
  EXPECT_EQ(j["symmetry"], "full");
  EXPECT_TRUE(j["apparent_force_target"].is_null());
  EXPECT_EQ(j["slid_contacts"].get<int>(), 0) << "the premise: nothing slides";
  EXPECT_GT(j["apparent_force"].get<double>(), 0.0) << "the load pushes into the lower hemisphere";
  const nlohmann::json& ref = j["analysis"]["dilatation_reference"];
  ASSERT_TRUE(ref["available"].get<bool>()) << ref.dump();
  EXPECT_EQ(ref["source"], "point_force");
  const auto shell_r = ref["shell_r"].get<std::vector<double>>();
  const auto l2 = ref["shell_l2"].get<std::vector<double>>();
  ASSERT_GE(l2.size(), 6u);
  for (std::size_t k = 0; k < l2.size(); ++k)
    if (shell_r[k] >= 3) EXPECT_LT(l2[k], 0.03) << "shell r = " << shell_r[k];
  EXPECT_NEAR(ref["diagnostic_fitted_scale"].get<double>(), 1.0, 0.01);
  std::printf("[ measured ] point force on N = 6 912, mu = 10: L2 against Kelvin %.4f overall, %.4f .. %.4f per shell from r = %.2f; "
              "fitted scale %.4f\n",
              ref["l2_error"].get<double>(), *std::min_element(l2.begin(), l2.end()), *std::max_element(l2.begin(), l2.end()),
              shell_r.front(), ref["diagnostic_fitted_scale"].get<double>());

  // The response is odd in z: analysed in the +z half the force points into (not folded, which
  // would cancel it), and the -z half mirrors it with the opposite sign
  EXPECT_EQ(j["config"]["analysis"]["halves"], "upper");
  EXPECT_EQ(j["analysis"]["settings"]["halves"], "upper");
  std::vector<double> upper;
  for (const auto& l : j["analysis"]["layers"]) upper.push_back(l["axis_value"].get<double>());
  const test::Cli lower = test::run_cli("analyze " + d + " --quiet --set analysis.halves=lower");
  ASSERT_EQ(lower.rc, 0) << lower.out;
  const nlohmann::json jl = run_json(d);
  ASSERT_EQ(jl["analysis"]["layers"].size(), upper.size());
  for (std::size_t k = 0; k < upper.size(); ++k) {
    const double lo = jl["analysis"]["layers"][k]["axis_value"].get<double>();
    EXPECT_GT(std::fabs(upper[k]), 1e-6) << "layer " << k;
    EXPECT_NEAR(lo / upper[k], -1.0, 0.1) << "layer " << k << ": " << upper[k] << " against " << lo;
  }
  const test::Cli fold = test::run_cli("analyze " + d + " --quiet --set analysis.halves=fold");
  EXPECT_EQ(fold.rc, 2) << fold.out;
  EXPECT_NE(fold.out.find("analysis.halves = fold"), std::string::npos) << fold.out;
}

// What the point force refuses, each naming the key; and its hash apart from the swelling's
TEST(PointForce, InputsThatDoNotApplyAreRefusedNamingTheKey) {
  const std::string d = test::temp_dir("point_force");
  struct Case { std::string extra, words; };
  for (const Case& c : {Case{" --set perturbation.force=0", "perturbation.force"},
                        Case{" --set perturbation.force=1e300", "at least contact.kn"},
                        Case{" --set perturbation.force=0.001 --set packing.symmetry=cubic", "packing.symmetry"},
                        Case{" --set perturbation.force=0.001 --set perturbation.swelling=0.01", "perturbation.swelling"},
                        Case{" --set perturbation.force=0.001 --set engine.name=lammps", "engine.name"},
                        Case{" --set perturbation.kind=pointforce", "\"swelling\" \"point_force\""}}) {
    // (a misspelt kind in place of point's, not after it: one --set per key)
    const std::string base = c.extra.find("perturbation.kind") == std::string::npos ? point : " --quiet --set perturbation.cluster_radius=1.2";
    const test::Cli r = test::run_cli("run -o " + d + "/bad" + base + " --set packing.cells=6" + c.extra);
    EXPECT_EQ(r.rc, 2) << c.extra << ": " << r.out;
    EXPECT_NE(r.out.find(c.words), std::string::npos) << c.extra << ": " << r.out;
  }
  EXPECT_FALSE(std::filesystem::exists(d + "/bad/run.json"));
  // the commands that would swell instead: refused, not silently swollen
  for (const std::string& cmd : {std::string("simulate --set simulate.steps=10"), std::string("export lammps")}) {
    const test::Cli r = test::run_cli(cmd + " -o " + d + "/other" + point + " --set packing.cells=6 --set perturbation.force=0.001");
    EXPECT_EQ(r.rc, 2) << cmd << ": " << r.out;
    EXPECT_NE(r.out.find("perturbation.kind = point_force"), std::string::npos) << cmd << ": " << r.out;
  }
  EXPECT_FALSE(std::filesystem::exists(d + "/other/final.ckpt"));
  EXPECT_FALSE(std::filesystem::exists(d + "/other/relax.in"));
}
