// Coarse graining, direct method: the closed-form line kernel against
// quadrature, a single contact's field and integral, a uniformly compressed
// lattice, translation and periodic-wrap invariance.
#include <cmath>

#include <gtest/gtest.h>

#include "cg/direct.hpp"
#include "cg/kernel.hpp"
#include "helpers.hpp"
#include "packing/disorder.hpp"

using namespace greenpack;

namespace {

constexpr double pi = 3.14159265358979323846;

double quadrature(Vec3 R, Vec3 b, double w) {
  // composite Simpson, 2000 intervals
  const int n = 2000;
  double s = 0;
  for (int k = 0; k <= n; ++k) {
    const double t = double(k) / n;
    const Vec3 p = R + b * t;
    const double f = std::exp(-dot(p, p) / (w * w)) / (pi * std::sqrt(pi) * w * w * w);
    s += f * (k == 0 || k == n ? 1 : (k % 2 ? 4 : 2));
  }
  return s / (3.0 * n);
}

}  // namespace

TEST(CoarseGraining, ClosedFormMatchesQuadrature) {
  Rng rng(5);
  double worst = 0;
  for (int k = 0; k < 200; ++k) {
    const Vec3 R{rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3)};
    const Vec3 b{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    const double w = rng.uniform(0.5, 1.5);
    const double exact = line_kernel(R, b, w), q = quadrature(R, b, w);
    const double peak = 1.0 / (pi * std::sqrt(pi) * w * w * w);
    worst = std::max(worst, std::fabs(exact - q) / std::max(q, 1e-13 * peak));
  }
  EXPECT_LT(worst, 1e-10);
}

TEST(CoarseGraining, SingleContactFieldAndIntegral) {
  // one contact along z in a large box: the field integrates to F (x) r over space
  ContactRecord c{0, 1, {10, 10, 10.5}, {10, 10, 9.5}, {0.1, 0.0, 0.3}, {0, 0, 0.3}};
  const Box box{20.0};
  DirectStress s({c}, box, {1.0, 6.0});
  // at the midpoint: kernel with R = (0, 0, -0.5), b = (0, 0, 1): erf(0.5) - erf(-0.5) over 2 sqrt(pi) / pi^{3/2}
  const StressTensor mid = s.at({10, 10, 10});
  const double k_mid = std::erf(0.5) / (pi * 1.0) ;  // (sqrt(pi)/2)(2 erf(0.5)) / pi^{3/2}
  EXPECT_NEAR(mid[8], 0.3 * 1.0 * k_mid, 1e-15);
  EXPECT_NEAR(mid[2], 0.1 * 1.0 * k_mid, 1e-15);  // xz: F_x r_z
  EXPECT_EQ(mid[0], 0.0);
  // integral over the box on a 0.1 grid
  double izz = 0, ixz = 0;
  const double h = 0.1;
  std::vector<Vec3> pts;
  for (double x = 5; x < 15; x += h)
    for (double y = 5; y < 15; y += h)
      for (double z = 4.5; z < 15.5; z += h) pts.push_back({x, y, z});
  for (const auto& t : s.at(pts)) { izz += t[8]; ixz += t[2]; }
  EXPECT_NEAR(izz * h * h * h, 0.3, 1e-6);
  EXPECT_NEAR(ixz * h * h * h, 0.1, 1e-6);
}

TEST(CoarseGraining, UniformlyCompressedLatticeGivesTheVirialStress) {
  Packing pk = make_fcc(4, 0.742);
  System sys(pk.particles, pk.box, test::default_engine(0.5));
  sys.setup();
  const auto contacts = contact_forces(sys);
  StressTensor virial{};
  for (const auto& c : contacts) {
    const Vec3 b = c.xi - c.xj;
    const double f[3] = {c.force.x, c.force.y, c.force.z}, br[3] = {b.x, b.y, b.z};
    for (int a = 0; a < 3; ++a)
      for (int e = 0; e < 3; ++e) virial[3 * a + e] += f[a] * br[e] / pk.box.volume();
  }
  EXPECT_GT(virial[8], 1e-3);
  DirectStress s(contacts, pk.box, {1.0, 6.0});
  Rng rng(3);
  for (int k = 0; k < 20; ++k) {
    const Vec3 r{rng.uniform(0, pk.box.length), rng.uniform(0, pk.box.length), rng.uniform(0, pk.box.length)};
    const StressTensor t = s.at(r);
    for (int c = 0; c < 9; ++c) EXPECT_NEAR(t[c], virial[c], 2e-6 * virial[8]) << "component " << c;
  }
}

TEST(CoarseGraining, TranslationAndPeriodicWrapInvariance) {
  Packing pk = test::random_packing(4, 0.70, 0.08, 0.15, 13, 0.05, 0.2);
  System sys(pk.particles, pk.box, test::default_engine(0.3));
  sys.run(50);
  const auto contacts = contact_forces(sys);
  const Vec3 shift{1.37, -2.2, 0.61};
  std::vector<ContactRecord> moved = contacts;
  for (auto& c : moved) {
    // shift and wrap i into the box; j keeps its image relative to i
    const Vec3 xi = c.xi + shift;
    const Vec3 wrapped{pk.box.wrap(xi.x), pk.box.wrap(xi.y), pk.box.wrap(xi.z)};
    c.xj = c.xj + (wrapped - c.xi);
    c.xi = wrapped;
  }
  DirectStress a(contacts, pk.box), b(moved, pk.box);
  Rng rng(4);
  double worst = 0, scale = 0;
  for (int k = 0; k < 30; ++k) {
    const Vec3 r{rng.uniform(0, pk.box.length), rng.uniform(0, pk.box.length), rng.uniform(0, pk.box.length)};
    const StressTensor ta = a.at(r), tb = b.at(r + shift + Vec3{pk.box.length, 0, 0});  // one period away too
    for (int c = 0; c < 9; ++c) {
      worst = std::max(worst, std::fabs(ta[c] - tb[c]));
      scale = std::max(scale, std::fabs(ta[c]));
    }
  }
  EXPECT_GT(scale, 0.0);
  EXPECT_LT(worst, 1e-10 * scale);  // round-off of the shifted position arithmetic
}
