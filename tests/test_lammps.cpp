// Cross-check against LAMMPS gran/hooke/history + nve/sphere on the same state.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>

#include <gtest/gtest.h>

#include "cg/fft_stress.hpp"
#include "helpers.hpp"
#include "io/field_file.hpp"
#include "io/lammps.hpp"
#include "perturb/swelling.hpp"

using namespace greenpack;

namespace {

struct Agreement {
  double x = 0, v = 0, w = 0, f = 0, t = 0;  // max |a - b| / max |b| per quantity
};

Agreement compare_with_lammps(const Packing& start, const EngineParams& e, long steps, const std::string& name) {
  const std::string dir = test::temp_dir(name);
  const std::string data = dir + "/state.data", dump = dir + "/final.dump", input = dir + "/in.lmp";
  write_lammps_data(data, start.particles, start.box, unit_density);
  std::ofstream(input) << lammps_input(data, dump, e.contact, e.skin, steps);
  const std::string cmd = "cd " + dir + " && lmp -in in.lmp -log log.lammps -screen none";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << "LAMMPS failed (is the Debian package lammps installed? `make deps`): " << cmd;
  Particles ref = read_lammps_dump(dump);

  System sys(start.particles, start.box, e);
  std::size_t sliding = 0, builds_before = 0;
  for (long s = 0; s < steps; ++s) {
    sys.step();
    sliding += sys.sliding();
    if (s == 0) builds_before = std::size_t(sys.list_builds());
  }
  std::printf("[ LAMMPS   ] %s: %zu sliding contact-steps, %zu contacts at the end, %lld list rebuilds\n", name.c_str(),
              sliding, sys.touching(), (long long)(sys.list_builds() - std::int64_t(builds_before)));
  const Particles& p = sys.particles();
  EXPECT_EQ(ref.size(), p.size());
  Agreement a;
  auto rel = [&](auto get, bool is_position) {
    double num = 0, den = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const std::size_t k = std::size_t(p.id[i]);
      const Vec3 mine = get(p, i), theirs = get(ref, k);
      const Vec3 d = is_position ? start.box.min_image(mine, theirs) : mine - theirs;
      num = std::max({num, std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)});
      den = std::max({den, std::fabs(theirs.x), std::fabs(theirs.y), std::fabs(theirs.z)});
    }
    return num / den;
  };
  a.x = rel([](const Particles& q, std::size_t i) { return q.position[i]; }, true);
  a.v = rel([](const Particles& q, std::size_t i) { return q.velocity[i]; }, false);
  a.w = rel([](const Particles& q, std::size_t i) { return q.omega[i]; }, false);
  a.f = rel([](const Particles& q, std::size_t i) { return q.force[i]; }, false);
  a.t = rel([](const Particles& q, std::size_t i) { return q.torque[i]; }, false);
  std::printf("[ LAMMPS   ] %s: %ld steps, N = %zu: max relative difference x %.2e v %.2e w %.2e f %.2e t %.2e\n",
              name.c_str(), steps, p.size(), a.x, a.v, a.w, a.f, a.t);
  return a;
}

// Positions relative to the box-scale coordinates; the rest relative to their largest value.
void expect_round_off(const Agreement& a) {
  EXPECT_LT(a.x, 1e-13);
  EXPECT_LT(a.v, 1e-10);
  EXPECT_LT(a.w, 1e-10);
  EXPECT_LT(a.f, 1e-10);
  EXPECT_LT(a.t, 1e-10);
}

}  // namespace

TEST(Lammps, FccSwollenCentre200Steps) {
  Packing pk = make_fcc(6, 0.742);
  const std::size_t c0 = centre_particle(pk.particles, pk.box);
  const auto cluster = cluster_within(pk.particles, pk.box, c0, 1.2);
  ASSERT_EQ(cluster.size(), 13u);  // c0 and its 12 neighbours
  swell(pk.particles, cluster, 0.02, unit_density);
  const Agreement a = compare_with_lammps(pk, test::default_engine(0.05), 200, "fcc_swollen");
  expect_round_off(a);
}

TEST(Lammps, RandomPolydisperseSliding500Steps) {
  Packing pk = test::random_packing(5, 0.70, 0.08, 0.15, 42, 0.05, 0.2);
  const Agreement a = compare_with_lammps(pk, test::default_engine(0.3), 500, "random_sliding");
  expect_round_off(a);
}

// Hertz-Mindlin (contact.law = hertz) against gran/hertz/history on the same two cases
TEST(Lammps, HertzFccSwollenCentre200Steps) {
  Packing pk = make_fcc(6, 0.742);
  const std::size_t c0 = centre_particle(pk.particles, pk.box);
  swell(pk.particles, cluster_within(pk.particles, pk.box, c0, 1.2), 0.02, unit_density);
  EngineParams e = test::default_engine(0.05);
  e.contact.law = ContactLaw::hertz;
  expect_round_off(compare_with_lammps(pk, e, 200, "hertz_fcc_swollen"));
}

TEST(Lammps, HertzRandomPolydisperseSliding500Steps) {
  Packing pk = test::random_packing(5, 0.70, 0.08, 0.15, 42, 0.05, 0.2);
  EngineParams e = test::default_engine(0.3);
  e.contact.law = ContactLaw::hertz;
  expect_round_off(compare_with_lammps(pk, e, 500, "hertz_random_sliding"));
}

TEST(Lammps, ContactDumpImportGivesTheNativeField) {
  // a sliding packing, its history built over 100 steps, then brought to rest
  // and dumped by `run 0`: LAMMPS evaluates the dumped pair forces with the
  // velocities of the moment, but those of periodic ghosts date from the
  // last communication (half a step earlier), so a moving state would not be
  // reproduced exactly by any consistent evaluation; a state at rest (the
  // equilibria greenpack coarse-grains) is
  Packing pk = test::random_packing(4, 0.70, 0.08, 0.15, 41, 0.05, 0.2);
  const EngineParams e = test::default_engine(0.3);
  const long steps = 100;
  const std::string dir = test::temp_dir("lammps_cg");
  write_lammps_data(dir + "/state.data", pk.particles, pk.box, unit_density);
  std::string deck = lammps_input(dir + "/state.data", dir + "/final.dump", e.contact, e.skin, steps);
  deck += "velocity all set 0 0 0\nset group all omega 0 0 0\n" +
          lammps_contact_dumps(dir + "/atoms.dump", dir + "/contacts.dump", 1) + "run 0\n";
  std::ofstream(dir + "/in.lmp") << deck;
  ASSERT_EQ(std::system(("cd " + dir + " && lmp -in in.lmp -log log.lammps -screen none").c_str()), 0);

  Box box;
  const auto theirs = read_lammps_contacts(dir + "/atoms.dump", dir + "/contacts.dump", &box);
  System sys(pk.particles, pk.box, e);
  sys.run(steps);
  for (std::size_t i = 0; i < sys.particles().size(); ++i) sys.particles_mut().velocity[i] = sys.particles_mut().omega[i] = {};
  const auto mine = contact_forces(sys);
  EXPECT_NEAR(box.length, pk.box.length, 1e-15 * pk.box.length);
  ASSERT_EQ(theirs.size(), mine.size());
  ASSERT_GT(mine.size(), 500u);

  // the same contacts with the same forces (up to the pair's orientation)
  std::map<std::pair<std::int64_t, std::int64_t>, Vec3> force_on_lower;
  for (const auto& c : mine) force_on_lower[{std::min(c.id_i, c.id_j), std::max(c.id_i, c.id_j)}] = c.id_i < c.id_j ? c.force : -c.force;
  double worst = 0, scale = 0;
  for (const auto& c : theirs) {
    const auto it = force_on_lower.find({std::min(c.id_i, c.id_j), std::max(c.id_i, c.id_j)});
    ASSERT_NE(it, force_on_lower.end()) << c.id_i << "-" << c.id_j;
    const Vec3 d = (c.id_i < c.id_j ? c.force : -c.force) - it->second;
    worst = std::max({worst, std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)});
    scale = std::max(scale, norm(c.force));
  }
  EXPECT_LT(worst, 1e-9 * scale);

  const StressField a = fft_stress({{&mine, 1.0}}, pk.box, all_components());
  const StressField b = fft_stress({{&theirs, 1.0}}, box, all_components());
  double fworst = 0, fpeak = 0;
  for (std::size_t k = 0; k < 6; ++k)
    for (std::size_t i = 0; i < a.data[k].size(); ++i) {
      fworst = std::max(fworst, std::fabs(a.data[k][i] - b.data[k][i]));
      fpeak = std::max(fpeak, std::fabs(a.data[k][i]));
    }
  std::printf("[ LAMMPS   ] contact dump import: %zu contacts, forces agree to %.1e, field to %.1e of its maximum\n",
              mine.size(), worst / scale, fworst / fpeak);
  EXPECT_LT(fworst, 1e-9 * fpeak);

  // the same through the command line
  const test::Cli r = test::run_cli("cg --quiet --lammps " + dir + "/atoms.dump " + dir + "/contacts.dump -o " + dir +
                                    "/cg --set cg.precision=float64 --set cg.save_field=npy");
  ASSERT_EQ(r.rc, 0) << r.out;
  const std::vector<double> v = read_field_npy(dir + "/cg/stress.npy");
  ASSERT_EQ(v.size(), 6 * b.grid.points());
  for (std::size_t k = 0; k < 6; ++k)
    EXPECT_EQ(0, std::memcmp(v.data() + k * b.grid.points(), b.data[k].data(), b.grid.points() * sizeof(double))) << k;
}
