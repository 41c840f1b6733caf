// The Green-function protocol: source symmetry, linear response, F_app
// calibration, flagged non-convergence, FIRE against damped dynamics, and the
// background stress against LAMMPS.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "helpers.hpp"
#include "io/contacts_file.hpp"
#include "io/lammps.hpp"
#include "perturb/protocol.hpp"
#include "perturb/swelling.hpp"
#include "pipeline/run_progress.hpp"

using namespace greenpack;

namespace {

ProtocolParams linear_params(double mu, double s) {
  ProtocolParams p;
  p.engine = test::default_engine(mu);
  p.swelling = s;
  p.cluster_fraction = 13.0 / 2048.0 + 1e-9;  // c0 and its 12 neighbours
  p.relax = {1e-7, true, 200000, 100};
  return p;
}

// displacement of every particle, by its lattice site relative to c0 (in half lattice constants)
std::map<std::array<long, 3>, Vec3> displacement_by_site(const ProtocolResult& r) {
  const double h = 0.5 * fcc_lattice_constant(0.742);
  std::map<std::array<long, 3>, Vec3> out;
  const Vec3 c0 = r.initial.particles.position[r.c0];
  for (std::size_t i = 0; i < r.initial.particles.size(); ++i) {
    const Vec3 d = r.box.min_image(r.initial.particles.position[i], c0) * (1.0 / h);
    const Vec3 u = r.box.min_image(r.final_state.particles.position[i], r.initial.particles.position[i]);
    out[{std::lround(d.x), std::lround(d.y), std::lround(d.z)}] = u;
  }
  return out;
}

}  // namespace

TEST(Protocol, LinearResponseIsSymmetricAndProportional) {
  const Packing pk = make_fcc(8, 0.742);
  const ProtocolResult a = run_protocol(pk, linear_params(1.0, 1e-4));
  const ProtocolResult b = run_protocol(pk, linear_params(1.0, 2e-4));
  ASSERT_TRUE(a.converged());
  ASSERT_TRUE(b.converged());
  EXPECT_EQ(a.cluster_ids.size(), 13u);
  EXPECT_GT(a.apparent.apparent_force, 0.0);
  // F_app proportional to s in the linear regime
  EXPECT_NEAR(b.apparent.apparent_force / a.apparent.apparent_force, 2.0, 0.02);
  // x <-> y <-> z and z <-> -z symmetry of the displacement field
  const auto u = displacement_by_site(a);
  double umax = 0, worst = 0;
  for (const auto& [site, v] : u) umax = std::max(umax, norm(v));
  ASSERT_GT(umax, 0.0);
  for (const auto& [s, v] : u) {
    const auto lx = s[0], ly = s[1], lz = s[2];
    // sites on the faces at +-L/2 have their mirror image under the other sign: skip them
    auto check = [&](std::array<long, 3> key, Vec3 expected) {
      const auto it = u.find(key);
      if (it != u.end()) worst = std::max(worst, norm(it->second - expected));
    };
    check({ly, lx, lz}, {v.y, v.x, v.z});
    check({lz, ly, lx}, {v.z, v.y, v.x});
    check({lx, ly, -lz}, {v.x, v.y, -v.z});
  }
  EXPECT_LT(worst, 1e-9 * umax) << "symmetry broken beyond round-off";
  // the F_app samples over the shell are all of one sign and similar size
  for (double f : a.apparent.hemisphere_force) EXPECT_GT(f, 0.0);
}

TEST(Protocol, CalibrationReachesTheTargetForce) {
  const Packing pk = make_fcc(8, 0.742);
  ProtocolParams p = linear_params(0.05, 1e-3);
  const double f1 = run_protocol(pk, p).apparent.apparent_force;
  p.force_target = 3.0 * f1;  // sliding makes F_app(s) nonlinear
  const ProtocolResult r = run_protocol(pk, p);
  EXPECT_TRUE(r.calibrated);
  EXPECT_TRUE(r.converged());
  EXPECT_NEAR(r.apparent.apparent_force, p.force_target, p.force_tolerance * p.force_target);
  ASSERT_GE(r.calibration.size(), 2u);  // every iterate recorded
  EXPECT_DOUBLE_EQ(r.calibration.front().swelling, 1e-3);
  EXPECT_DOUBLE_EQ(r.calibration.back().swelling, r.swelling);
  for (const auto& it : r.calibration) EXPECT_TRUE(it.converged);
}

TEST(Protocol, StepLimitIsFlaggedNotAccepted) {
  const Packing pk = make_fcc(6, 0.742);
  ProtocolParams p = linear_params(0.05, 1e-2);
  p.cluster_radius = 1.2;
  p.relax.max_steps = 50;
  const ProtocolResult r = run_protocol(pk, p);
  EXPECT_FALSE(r.relax.converged);
  EXPECT_FALSE(r.converged());
  EXPECT_EQ(r.relax.steps, 50);
  EXPECT_GT(r.relax.residual, r.relax.threshold);
}

TEST(Protocol, FireReachesTheDampedEquilibriumWithoutSliding) {
  const Packing pk = make_fcc(8, 0.742);
  ProtocolParams p = linear_params(10.0, 1e-4);
  p.relax.tolerance = 1e-8;
  p.relax.max_steps = 20000;
  const ProtocolResult damped = run_protocol(pk, p);
  p.method = RelaxMethod::fire;
  const ProtocolResult fire = run_protocol(pk, p);
  ASSERT_TRUE(damped.converged());
  ASSERT_TRUE(fire.converged());
  EXPECT_LT(2 * fire.relax.steps, damped.relax.steps);  // much faster
  std::printf("[ fire     ] steps to 1e-8 F0: damped %lld, FIRE %lld\n", (long long)damped.relax.steps,
              (long long)fire.relax.steps);
  // same contacts, same forces: difference relative to the response (final - initial)
  std::map<std::pair<std::int64_t, std::int64_t>, Vec3> f0, fd;
  for (const auto& c : damped.initial.contacts) f0[{c.id_i, c.id_j}] = c.force;
  for (const auto& c : damped.final_state.contacts) fd[{c.id_i, c.id_j}] = c.force;
  ASSERT_EQ(fire.final_state.contacts.size(), damped.final_state.contacts.size());
  double dmax = 0, rmax = 0;
  for (const auto& c : fire.final_state.contacts) {
    const auto key = std::make_pair(c.id_i, c.id_j);
    ASSERT_TRUE(fd.count(key));
    dmax = std::max(dmax, norm(c.force - fd[key]));
    rmax = std::max(rmax, norm(fd[key] - f0[key]));
  }
  std::printf("[ fire     ] max contact-force difference FIRE vs damped: %.3e of the largest response %.3e\n",
              dmax / rmax, rmax);
  EXPECT_LT(dmax, 1e-3 * rmax);
  EXPECT_NEAR(fire.apparent.apparent_force, damped.apparent.apparent_force, 1e-3 * damped.apparent.apparent_force);
}

TEST(Protocol, ContactsFileRoundTrip) {
  const Packing pk = make_fcc(4, 0.742);
  System s(pk.particles, pk.box, test::default_engine(0.5));
  s.setup();
  const auto cs = contact_forces(s);
  ASSERT_EQ(cs.size(), 6 * pk.particles.size());
  const std::string path = test::temp_dir("contacts") + "/c.contacts";
  write_contacts(path, cs, pk.box);
  Box b;
  const auto back = read_contacts(path, &b);
  EXPECT_EQ(b.length, pk.box.length);
  ASSERT_EQ(back.size(), cs.size());
  for (std::size_t k = 0; k < cs.size(); ++k) {
    EXPECT_EQ(back[k].id_i, cs[k].id_i);
    EXPECT_EQ(back[k].xj, cs[k].xj);
    EXPECT_EQ(back[k].force, cs[k].force);
  }
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 10);
  EXPECT_THROW(read_contacts(path), Error);
}

// Background stress (the uniform part of the response, Delta virial_zz / V)
// against LAMMPS's pressure tensor on the same swollen state and step count.
TEST(Protocol, BackgroundStressMatchesLammps) {
  const Packing pk = make_fcc(6, 0.742);
  ProtocolParams p = linear_params(0.05, 0.01);
  p.cluster_radius = 1.2;
  const ProtocolResult r = run_protocol(pk, p);
  ASSERT_TRUE(r.converged());
  // LAMMPS: the same packing swollen the same way, the same number of steps
  Particles swollen = pk.particles;
  std::vector<std::size_t> idx;
  for (std::int64_t id : r.cluster_ids) idx.push_back(std::size_t(id));
  swell(swollen, idx, 0.01, unit_density);
  const std::string dir = test::temp_dir("background");
  write_lammps_data(dir + "/s.data", swollen, pk.box, unit_density);
  write_lammps_data(dir + "/u.data", pk.particles, pk.box, unit_density);
  auto deck = [&](const std::string& name, long steps) {  // prints Pzz with full precision
    std::string d = lammps_input(dir + "/" + name + ".data", dir + "/" + name + ".dump", p.engine.contact, p.engine.skin, steps);
    d.replace(d.find("thermo "), 0, "thermo_style custom step pzz\nthermo_modify format float %.17g\n");
    std::ofstream(dir + "/" + name + ".lmp") << d;
  };
  deck("s", r.relax.steps);
  deck("u", 0);
  auto last_pzz = [&](const std::string& in) {
    const std::string cmd = "cd " + dir + " && lmp -in " + in + " -log none -screen out.txt";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::ifstream f(dir + "/out.txt");
    std::string line;
    double v = NAN;
    bool table = false;
    while (std::getline(f, line)) {
      if (line.find("Step") != std::string::npos && line.find("Pzz") != std::string::npos) { table = true; continue; }
      if (line.rfind("Loop time", 0) == 0) table = false;
      long step;
      double pz;
      if (table && std::sscanf(line.c_str(), "%ld %lf", &step, &pz) == 2) v = pz;
    }
    return v;
  };
  const double lammps = last_pzz("s.lmp") - last_pzz("u.lmp");
  std::printf("[ LAMMPS   ] background stress after %lld steps: greenpack %.12e, LAMMPS %.12e\n",
              (long long)r.relax.steps, r.background_stress_zz(), lammps);
  EXPECT_NEAR(r.background_stress_zz(), lammps, 1e-8 * std::fabs(lammps));
}

// F_app on a synthetic contact set with a known answer: six radial spokes
// crossing the whole averaging shell, force f outward on each outer particle.
TEST(Protocol, ApparentForceOnKnownContacts) {
  const Box box{40.0};
  const Vec3 c0{20, 20, 20};
  const double rc = 2.0, f = 0.3;
  auto spokes = [&](double mag) {
    std::vector<ContactRecord> out;
    for (Vec3 u : {Vec3{1, 0, 0}, Vec3{-1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, -1, 0}, Vec3{0, 0, 1}, Vec3{0, 0, -1}}) {
      const Vec3 inner = c0 + u * (rc + 0.5), outer = c0 + u * (rc + 3.5);
      // i = outer particle: force on i from j (the inner one) is outward
      out.push_back({1, 2, outer, inner, u * mag, u * mag});
    }
    return out;
  };
  const ApparentForce af = measure_apparent_force(spokes(0.5 * f), spokes(f), c0, box, rc);
  ASSERT_EQ(af.radius.size(), 21u);
  EXPECT_DOUBLE_EQ(af.radius.front(), rc + 1.0);
  EXPECT_NEAR(af.radius.back(), rc + 3.0, 1e-12);
  // only the +z spoke has its outer particle in the lower half (z > z0)
  for (double fh : af.hemisphere_force) EXPECT_NEAR(fh, 0.5 * f, 1e-15);
  EXPECT_NEAR(af.apparent_force, 0.5 * f, 1e-15);
  EXPECT_NEAR(af.radial_force_per_contact, 0.5 * f, 1e-15);
  // the full-shell radial force: all six spokes, 6 x 0.5 f at every R
  ASSERT_EQ(af.full_shell_radial_force.size(), af.radius.size());
  for (double fr : af.full_shell_radial_force) EXPECT_NEAR(fr, 3 * f, 1e-14);
  EXPECT_NEAR(af.radial_force, 3 * f, 1e-14);
  // the same with i and j swapped (force on i is then inward): identical result
  auto swap = [](std::vector<ContactRecord> v) {
    for (auto& c : v) { std::swap(c.xi, c.xj); c.force = -c.force; c.normal_force = -c.normal_force; }
    return v;
  };
  const ApparentForce sw = measure_apparent_force(swap(spokes(0.5 * f)), swap(spokes(f)), c0, box, rc);
  EXPECT_NEAR(sw.apparent_force, af.apparent_force, 1e-15);
  EXPECT_NEAR(sw.radial_force, af.radial_force, 1e-15);
  // a tangential force adds nothing radial; a radial one on the contact force (not its normal part) counts
  auto tangential = [&](std::vector<ContactRecord> v) {
    for (auto& c : v) c.force = c.force + Vec3{c.force.y, c.force.z, c.force.x};  // perpendicular to the spoke
    return v;
  };
  const ApparentForce tg = measure_apparent_force(tangential(spokes(0.5 * f)), tangential(spokes(f)), c0, box, rc);
  EXPECT_NEAR(tg.radial_force, 3 * f, 1e-14);
}

// The ETA follows the decay of the later half: a residual that fell fast (e^-1/s for 10 s) and
// now falls slowly (e^-0.1/s) is e^-3 from its target after 40 s: 30 s to go, not the 8 s the
// mean rate since the start would say. A residual that does not fall has no ETA.
TEST(Protocol, RelaxationEtaFollowsTheLaterDecay) {
  std::vector<std::pair<double, double>> decay;
  double lnr = 0;
  for (int t = 0; t <= 40; ++t) {
    decay.push_back({double(t), lnr});
    lnr -= t < 10 ? 1.0 : 0.1;
  }
  const double now = decay.back().second;  // -13
  const double eta = relaxation_eta(decay, std::exp(now - 3));
  EXPECT_NEAR(eta, 30.0, 1e-9);
  std::vector<std::pair<double, double>> flat{{0, 1.0}, {10, 1.0}, {20, 1.0}};
  EXPECT_EQ(relaxation_eta(flat, 1e-3), -1);
  EXPECT_EQ(relaxation_eta({}, 1e-3), -1);
  EXPECT_EQ(relaxation_eta(decay, std::exp(now + 1)), -1);  // already below the target
}
