// Cross-check against LAMMPS gran/hooke/history + nve/sphere on the same state.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>

#include "helpers.hpp"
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
