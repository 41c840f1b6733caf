// Without damping and friction the dynamics is Hamiltonian: energy is
// conserved to O(dt^2), linear and angular momentum to round-off.
#include <cmath>

#include <gtest/gtest.h>

#include "helpers.hpp"

using namespace greenpack;

namespace {

EngineParams elastic(double dt) {
  EngineParams e = test::default_engine(0.0, dt);
  e.contact.gamman = 0.0;
  e.contact.gammat = 0.0;
  return e;
}

double max_energy_error(double dt, double time) {
  Packing pk = test::random_packing(3, 0.70, 0.05, 0.1, 7, 0.05, 0.1);
  System s(pk.particles, pk.box, elastic(dt));
  s.setup();
  const double e0 = s.kinetic_energy() + s.elastic_energy();
  double worst = 0;
  const long steps = std::lround(time / dt);
  for (long k = 0; k < steps; ++k) {
    s.step();
    worst = std::max(worst, std::fabs(s.kinetic_energy() + s.elastic_energy() - e0));
  }
  return worst / e0;
}

}  // namespace

TEST(Conservation, EnergyErrorScalesAsDtSquared) {
  const double e1 = max_energy_error(0.04, 40.0);
  const double e2 = max_energy_error(0.02, 40.0);
  const double e3 = max_energy_error(0.01, 40.0);
  std::printf("[ energy   ] max relative energy error: dt 0.04 %.3e, 0.02 %.3e, 0.01 %.3e\n", e1, e2, e3);
  EXPECT_LT(e1, 1e-2);
  EXPECT_GT(e1 / e2, 3.0);
  EXPECT_LT(e1 / e2, 5.5);
  EXPECT_GT(e2 / e3, 3.0);
  EXPECT_LT(e2 / e3, 5.5);
}

TEST(Conservation, LinearAndAngularMomentum) {
  // A free cluster (no periodic images within reach) in a large box.
  Packing pk = test::random_packing(3, 0.70, 0.05, 0.1, 11, 0.05, 0.1);
  const double shift = pk.box.length;
  for (Vec3& x : pk.particles.position) x += Vec3{shift, shift, shift};
  pk.box.length *= 3.0;
  EngineParams e = elastic(0.02);
  System s(pk.particles, pk.box, e);
  auto angular = [&]() {
    Vec3 L;
    const Particles& p = s.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      L += cross(p.position[i], p.velocity[i] * p.mass[i]) + p.omega[i] * (0.4 * p.mass[i] * p.radius[i] * p.radius[i]);
    return L;
  };
  s.setup();
  const Vec3 p0 = s.momentum(), L0 = angular();
  double pscale = 0;
  for (std::size_t i = 0; i < s.particles().size(); ++i) pscale += s.particles().mass[i] * norm(s.particles().velocity[i]);
  std::size_t contact_steps = 0;
  for (int k = 0; k < 1000; ++k) {
    s.step();
    contact_steps += s.touching();
  }
  EXPECT_GT(contact_steps, 10000u);
  const Vec3 dp = s.momentum() - p0, dL = angular() - L0;
  EXPECT_LT(norm(dp), 1e-13 * pscale);
  EXPECT_LT(norm(dL), 1e-12 * pscale * shift * 3.0);
}
