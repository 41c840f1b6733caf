// The contact law against analytic results: restitution of a head-on
// collision, sticking and sliding, torque and spin of an oblique one.
#include <cmath>

#include <gtest/gtest.h>

#include "core/constants.hpp"
#include "dem/hertz_history.hpp"
#include "dem/system.hpp"
#include "helpers.hpp"

using namespace greenpack;

namespace {


// Two unit spheres in a big box, approaching along x with relative speed vrel.
System two_particles(double vrel, double vtang, const EngineParams& e, double offset_y = 0.0) {
  Particles p;
  const double m = sphere_mass(0.5, unit_density);
  p.push_back({10.0, 10.0, 10.0}, 0.5, m, 0);
  p.push_back({11.001, 10.0 + offset_y, 10.0}, 0.5, m, 1);
  p.velocity[0] = {0.5 * vrel, 0.5 * vtang, 0.0};
  p.velocity[1] = {-0.5 * vrel, -0.5 * vtang, 0.0};
  return System(p, Box{20.0}, e);
}

}  // namespace

class Restitution : public ::testing::TestWithParam<double> {};

TEST_P(Restitution, HeadOnMatchesAnalytic) {
  const double e_target = GetParam();
  EngineParams e = test::default_engine(0.0, 1e-3);
  const double m = sphere_mass(0.5, unit_density);
  e.contact.gamman = ContactParams::gamman_for_restitution(e_target, 1.0, 0.5 * m);
  e.contact.gammat = 0.5 * e.contact.gamman;
  System s = two_particles(0.02, 0.0, e);
  const double v0 = s.particles().velocity[0].x - s.particles().velocity[1].x;
  s.run(8000);  // contact lasts pi / omega_d ~ 2.3 tau
  const double v1 = s.particles().velocity[0].x - s.particles().velocity[1].x;
  const double e_measured = -v1 / v0;
  // linear spring-dashpot: e = exp(-zeta pi / sqrt(1 - zeta^2)), zeta = gn / (2 sqrt(kn/meff))
  const double zeta = e.contact.gamman / (2.0 * std::sqrt(1.0 / (0.5 * m)));
  const double e_analytic = std::exp(-zeta * pi / std::sqrt(1.0 - zeta * zeta));
  EXPECT_NEAR(e_analytic, e_target, 1e-12);
  EXPECT_NEAR(e_measured, e_analytic, 2e-3) << "dt = 1e-3 resolves the contact in ~2300 steps";
  EXPECT_EQ(s.touching(), 0u);
}
INSTANTIATE_TEST_SUITE_P(ContactLaw, Restitution, ::testing::Values(0.3, 0.5, 0.9));

TEST(ContactLaw, CriticalDampingDoesNotRebound) {
  EngineParams e = test::default_engine(0.0, 1e-3);  // defaults: e = 0, gn = 2 sqrt(2)
  System s = two_particles(0.02, 0.0, e);
  s.run(20000);
  const double v1 = s.particles().velocity[0].x - s.particles().velocity[1].x;
  EXPECT_LE(std::fabs(v1), 1e-4 * 0.02);
}

// One evaluation of the law on a hand-made state, against the formulas.
TEST(ContactLaw, StickingBelowAndSlidingAtCoulombLimit) {
  ContactParams c;
  c.friction = 0.5;
  c.dt = 0.01;
  HookeHistory law{c};
  const double r = 0.99;  // along x, delta = 0.01
  const double meff = 0.5;
  // sticking: small tangential slip
  {
    const PairResult out = law.evaluate<true>(PairInput{r, 0, 0, r * r, 1.0, 0, 1e-4, 0, 0, 0, 0, meff, 0, 0, 0});
    const double ccel = (1.0 - r) / r;  // kn delta / r, no normal velocity
    const double st = 1e-4 * c.dt;   // s after one step
    const double ft = -(c.kt * st + meff * c.gammat * 1e-4);
    EXPECT_FALSE(out.sliding);
    EXPECT_DOUBLE_EQ(out.fx, r * ccel);
    EXPECT_DOUBLE_EQ(out.fy, ft);
    EXPECT_DOUBLE_EQ(out.s2, st);
    EXPECT_LT(std::fabs(out.fy), c.friction * std::fabs(out.fx));
    // torque c = (del x F_t)/r = x_hat x (0, ft, 0) = (0, 0, ft); torque_i = -R_i c
    EXPECT_DOUBLE_EQ(out.tz, ft);
  }
  // sliding: large slip, |F_t| = mu |F_n| exactly, history rescaled to match
  {
    const double vt = 0.1;
    const double s0 = 0.02;
    const PairResult out = law.evaluate<true>(PairInput{r, 0, 0, r * r, 1.0, 0, vt, 0, 0, 0, 0, meff, 0, s0, 0});
    EXPECT_TRUE(out.sliding);
    const double fn = c.friction * std::fabs(out.fx);
    EXPECT_NEAR(std::fabs(out.fy), fn, 1e-15);
    EXPECT_LT(out.fy, 0.0);  // opposes the slip
    // rescaled history reproduces the limited force: -(kt s + meff gt vt) = F_t
    EXPECT_NEAR(-(c.kt * out.s2 + meff * c.gammat * vt), out.fy, 1e-15);
  }
  // spin alone slips the contact: w_z of i gives vtr = -(R w/r) x del
  {
    const double w = 1e-4;  // small: the contact sticks
    const PairResult out = law.evaluate<true>(PairInput{r, 0, 0, r * r, 1.0, 0, 0, 0, 0, 0, 0.5 * w, meff, 0, 0, 0});
    // i sits at +x of j; spinning about +z its contact point moves along -y at R w:
    // the slip is (0, -R w, 0), and friction on i pushes +y
    EXPECT_NEAR(out.s2, -0.5 * w * c.dt, 1e-15);
    EXPECT_GT(out.fy, 0.0);
    EXPECT_GT(out.tz, 0.0);  // torque on i = -R c_z < 0: opposes the spin
  }
}

// An oblique collision: |F_t| <= mu |F_n| at every step, equality while
// sliding; spin and tangential momentum follow the tangential impulse.
TEST(ContactLaw, ObliqueCollisionTorqueAndSpin) {
  const double mu = 0.2;
  EngineParams e = test::default_engine(mu, 1e-3);
  e.contact.gamman = ContactParams::gamman_for_restitution(0.8, 1.0, 0.5);
  e.contact.gammat = 0.5 * e.contact.gamman;
  System s = two_particles(0.02, 0.05, e);  // strong tangential velocity: slides throughout
  const Particles& p = s.particles();
  const Vec3 v0 = p.velocity[0];
  double jn = 0, jt_mag = 0, spin_impulse = 0;
  Vec3 jf;
  std::size_t sliding_steps = 0, contact_steps = 0;
  const double R = 0.5;
  for (int k = 0; k < 6000; ++k) {
    s.step();
    const Vec3 f = p.force[0];
    const Vec3 del = s.box().min_image(p.position[0], p.position[1]);
    const Vec3 n = del * (1.0 / norm(del));
    const Vec3 fn = n * dot(f, n), ft = f - fn;
    jf += f * e.contact.dt;
    if (s.touching()) {
      ++contact_steps;
      sliding_steps += s.sliding();
      EXPECT_LE(norm(ft), mu * norm(fn) * (1 + 1e-12));
      if (s.sliding()) { EXPECT_NEAR(norm(ft), mu * norm(fn), 1e-12 * norm(fn)); }
      jn += norm(fn) * e.contact.dt;
      jt_mag += norm(ft) * e.contact.dt;
      spin_impulse += -R * cross(n, ft).z * e.contact.dt;
    }
  }
  EXPECT_GT(contact_steps, 1000u);
  EXPECT_EQ(sliding_steps, contact_steps);
  EXPECT_NEAR(jt_mag, mu * jn, 1e-9 * jn);
  // Spin: I dw = -R (n x F_t) dt; both spheres spin the same way; I = 0.4 m R^2
  const double m = p.mass[0], I = 0.4 * m * R * R;
  EXPECT_NEAR(p.omega[0].z, p.omega[1].z, 1e-15);
  EXPECT_NEAR(I * p.omega[0].z, spin_impulse, 1e-3 * std::fabs(spin_impulse));
  EXPECT_LT(p.omega[0].z * v0.y, 0.0);  // sliding along +y at the contact spins i about -z
  // Momentum change equals the impulse of the contact force
  EXPECT_NEAR(m * (p.velocity[0].y - v0.y), jf.y, 1e-3 * std::fabs(jf.y));
  EXPECT_NEAR(m * (p.velocity[0].x - v0.x), jf.x, 1e-3 * std::fabs(jf.x));
}

// Hertz-Mindlin: the linear law's forces times g = sqrt(delta R_eff), the Coulomb limit intact.
TEST(HertzLaw, ForcesAreTheLinearLawsScaledBySqrtOfOverlapTimesEffectiveRadius) {
  ContactParams c;
  c.friction = 0.5;
  c.dt = 0.01;
  const HookeHistory hooke{c};
  const HertzHistory hertz{c};
  const double meff = 0.5, R = 0.5, reff = R * R / (R + R);
  auto pair = [&](double r, double vt, double s0) {
    PairInput in{r, 0, 0, r * r, 2 * R, 0, vt, 0, 0, 0, 0, meff, 0, s0, 0};
    in.radi = in.radj = R;
    return in;
  };
  // F_n = kn sqrt(R_eff) delta^(3/2), for overlaps over two decades
  for (double delta : {1e-4, 1e-3, 1e-2}) {
    const PairResult out = hertz.evaluate<true>(pair(2 * R - delta, 0, 0));
    // (delta itself is Ri + Rj - r in floating point: relative 1e-12 at delta = 1e-4)
    EXPECT_NEAR(out.fx, c.kn * std::sqrt(reff) * std::pow(delta, 1.5), 1e-10 * c.kn * std::sqrt(reff) * std::pow(delta, 1.5)) << delta;
  }
  // sticking: both forces exactly g times Hooke's (the same history update)
  const double r = 0.99, g = std::sqrt((2 * R - r) * R * R / (2 * R));
  {
    const PairResult a = hooke.evaluate<true>(pair(r, 1e-4, 0)), b = hertz.evaluate<true>(pair(r, 1e-4, 0));
    EXPECT_FALSE(b.sliding);
    EXPECT_DOUBLE_EQ(b.fx, g * a.fx);
    EXPECT_DOUBLE_EQ(b.fy, g * a.fy);
    EXPECT_DOUBLE_EQ(b.s2, a.s2);
    EXPECT_DOUBLE_EQ(b.tz, g * a.tz);
  }
  // sliding: |F_t| = mu |F_n|, and the rescaled history gives that force back through the scaled spring
  {
    const double vt = 0.1, s0 = 0.02;
    const PairResult out = hertz.evaluate<true>(pair(r, vt, s0));
    EXPECT_TRUE(out.sliding);
    EXPECT_NEAR(std::fabs(out.fy), c.friction * std::fabs(out.fx), 1e-17);
    EXPECT_LT(out.fy, 0.0);
    EXPECT_NEAR(-g * (c.kt * out.s2 + meff * c.gammat * vt), out.fy, 1e-17);
  }
  // the screen's fast path gives the full law's bits where it answers
  {
    const PairResult full = hertz.evaluate<true>(pair(r, 1e-4, 0)), screened = hertz.evaluate<true, true>(pair(r, 1e-4, 0));
    EXPECT_TRUE(screened.exact);
    EXPECT_EQ(full.fx, screened.fx);
    EXPECT_EQ(full.fy, screened.fy);
    EXPECT_EQ(full.s2, screened.s2);
  }
}

// Its energy: dE/d delta = F_n, and the tangent stiffnesses the continuum references use
TEST(HertzLaw, EnergyAndTangentStiffnessesAreTheForcesDerivatives) {
  ContactParams c;
  c.kn = 2.0;
  c.kt = 3.0;
  const double reff = 0.25, delta = 4e-3, h = 1e-7;
  const double fn = c.kn * std::sqrt(reff) * std::pow(delta, 1.5);
  const double dE = (HertzScaling::elastic_energy(c, delta + h, reff, 0) - HertzScaling::elastic_energy(c, delta - h, reff, 0)) / (2 * h);
  EXPECT_NEAR(dE, fn, 1e-8 * fn);
  const double kn_tangent = (c.kn * std::sqrt(reff) * (std::pow(delta + h, 1.5) - std::pow(delta - h, 1.5))) / (2 * h);
  EXPECT_NEAR(HertzScaling::normal_stiffness(c, delta, reff), kn_tangent, 1e-8 * kn_tangent);
  EXPECT_DOUBLE_EQ(HertzScaling::tangential_stiffness(c, delta, reff), c.kt * std::sqrt(delta * reff));
  // the tangential spring at the present overlap: (1/2) kt g s^2
  EXPECT_DOUBLE_EQ(HertzScaling::elastic_energy(c, delta, reff, 1e-6) - HertzScaling::elastic_energy(c, delta, reff, 0),
                   0.5 * c.kt * std::sqrt(delta * reff) * 1e-6);
  EXPECT_DOUBLE_EQ(HookeScaling::elastic_energy(c, delta, reff, 1e-6), 0.5 * c.kn * delta * delta + 0.5 * c.kt * 1e-6);
}

// An undamped Hertzian head-on collision is elastic: the speed comes back, the energy (kinetic +
// the law's elastic energy) holds through the contact, and the contact lasts Hertz's time
// t_c = 2.9432 delta_max / v, delta_max = (5 m_eff v^2 / (4 k))^(2/5) for F = k delta^(3/2),
// k = kn sqrt(R_eff) (2.9432 = 2 times the integral of 1/sqrt(1 - x^(5/2)) over [0, 1]).
TEST(HertzLaw, UndampedHeadOnCollisionIsElasticAndLastsHertzsContactTime) {
  EngineParams e = test::default_engine(0.0, 1e-3);
  e.contact.law = ContactLaw::hertz;
  e.contact.gamman = e.contact.gammat = 0;
  const double vrel = 0.02;
  System s = two_particles(vrel, 0.0, e);
  const double e0 = s.kinetic_energy() + s.elastic_energy();
  double worst = 0;
  int contact_steps = 0;
  bool touched = false;
  for (int k = 0; k < 40000 && !(touched && s.touching() == 0); ++k) {
    s.step();
    touched = touched || s.touching() > 0;
    contact_steps += s.touching() > 0;
    worst = std::max(worst, std::fabs(s.kinetic_energy() + s.elastic_energy() - e0));
  }
  const Particles& p = s.particles();
  const double v1 = p.velocity[0].x - p.velocity[1].x;
  EXPECT_NEAR(-v1 / vrel, 1.0, 1e-5);
  EXPECT_LT(worst, 1e-5 * e0);
  const double meff = 0.5 * p.mass[0], k = e.contact.kn * std::sqrt(0.25);
  const double delta_max = std::pow(5 * meff * vrel * vrel / (4 * k), 0.4), tc = 2.9432 * delta_max / vrel;
  EXPECT_NEAR(contact_steps * e.contact.dt, tc, 2e-3 * tc);
}
