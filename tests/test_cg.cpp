// Coarse graining, direct method: the closed-form line kernel against
// quadrature, a single contact's field and integral, a uniformly compressed
// lattice, translation and periodic-wrap invariance.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <gtest/gtest.h>

#include <tuple>

#include "core/constants.hpp"
#include "cg/direct.hpp"
#include "cg/fft_stress.hpp"
#include "cg/kernel.hpp"
#include "cg/quadrature.hpp"
#include "helpers.hpp"
#include "packing/disorder.hpp"
#include "perturb/swelling.hpp"

using namespace greenpack;

namespace {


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

// ---------------------------------------------------------------- FFT method

namespace {

// The response sigma_f - sigma_i of a small swollen packing: the lattice
// state and the state a few hundred damped steps after swelling the centre.
struct SmallResponse {
  Box box;
  std::vector<ContactRecord> initial, final_;
};

SmallResponse small_response() {
  // few contacts keep the direct reference on every grid point cheap
  Packing pk = make_fcc(2, 0.742);
  SmallResponse r;
  r.box = pk.box;
  EngineParams e = test::default_engine(0.3);
  {
    System s(pk.particles, pk.box, e);
    s.setup();
    r.initial = contact_forces(s);
  }
  Particles p = pk.particles;
  swell(p, {centre_particle(p, pk.box)}, 0.03, unit_density);
  System s(p, pk.box, e);
  s.set_damping(0.05, 0.0);
  s.run(300);
  r.final_ = contact_forces(s);
  return r;
}

double symmetric(const StressTensor& t, StressComponent c) {
  switch (c) {
    case StressComponent::xx: return t[0];
    case StressComponent::yy: return t[4];
    case StressComponent::zz: return t[8];
    case StressComponent::xy: return 0.5 * (t[1] + t[3]);
    case StressComponent::yz: return 0.5 * (t[5] + t[7]);
    case StressComponent::xz: return 0.5 * (t[2] + t[6]);
  }
  return 0;
}

std::vector<Vec3> grid_nodes(const CgGrid& g) {
  std::vector<Vec3> pts(g.points());
  for (int z = 0; z < g.n; ++z)
    for (int y = 0; y < g.n; ++y)
      for (int x = 0; x < g.n; ++x) pts[g.index(x, y, z)] = g.node(x, y, z);
  return pts;
}

}  // namespace

TEST(CoarseGraining, FftMatchesDirectOnEveryGridPoint) {
  const SmallResponse r = small_response();
  FftParams fp;
  fp.width = 0.5;  // w / spacing = 5, as at w = d on the 0.2 d grid
  fp.spacing = 0.1;
  const StressField f = fft_stress({{&r.final_, +1.0}, {&r.initial, -1.0}}, r.box, all_components(), fp);
  const auto pts = grid_nodes(f.grid);
  DirectStress df(r.final_, r.box, {fp.width, 5.0}), di(r.initial, r.box, {fp.width, 5.0});
  const auto tf = df.at(pts), ti = di.at(pts);
  for (StressComponent c : all_components()) {
    double worst = 0, peak = 0;
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const double direct = symmetric(tf[k], c) - symmetric(ti[k], c);
      peak = std::max(peak, std::fabs(direct));
      worst = std::max(worst, std::fabs(f[c][k] - direct));
    }
    SCOPED_TRACE("component " + component_name(c));
    EXPECT_GT(peak, 1e-4);
    EXPECT_LT(worst, 1e-6 * peak) << "worst " << worst << " peak " << peak;
    std::printf("  %s: max |fft - direct| / max |direct| = %.2e (n = %d)\n", component_name(c).c_str(),
                worst / peak, f.grid.n);
  }
}

TEST(CoarseGraining, FftBoxIntegralIsTheVirialSum) {
  const SmallResponse r = small_response();
  const StressField f = fft_stress({{&r.final_, +1.0}, {&r.initial, -1.0}}, r.box, all_components());
  const double cell = std::pow(f.grid.spacing(), 3);
  for (std::size_t k = 0; k < f.components.size(); ++k) {
    double virial = 0, integral = 0, scale = 0;
    for (const auto& c : r.final_) virial += contact_moment(c.force, c.xi - c.xj, f.components[k]);
    for (const auto& c : r.initial) virial -= contact_moment(c.force, c.xi - c.xj, f.components[k]);
    for (const auto& c : r.final_) scale = std::max(scale, std::fabs(contact_moment(c.force, c.xi - c.xj, f.components[k])));
    for (double v : f.data[k]) integral += v * cell;
    EXPECT_NEAR(integral, virial, 1e-12 * scale * r.final_.size()) << component_name(f.components[k]);
  }
}

TEST(CoarseGraining, FftUniformLatticeIsTheVirialStressEverywhere) {
  Packing pk = make_fcc(4, 0.742);
  System sys(pk.particles, pk.box, test::default_engine(0.5));
  sys.setup();
  const auto contacts = contact_forces(sys);
  const StressField f = fft_stress({{&contacts, 1.0}}, pk.box, {StressComponent::zz, StressComponent::xy});
  double virial = 0;
  for (const auto& c : contacts) virial += contact_moment(c.force, c.xi - c.xj, StressComponent::zz);
  virial /= pk.box.volume();
  // uniform up to the lattice's own ripple, exp(-|G|^2 w^2 / 4) ~ 3e-6 at the
  // shortest reciprocal vector, which the direct method shows as well
  const auto [lo, hi] = std::minmax_element(f[StressComponent::zz].begin(), f[StressComponent::zz].end());
  EXPECT_NEAR(*lo, virial, 5e-6 * virial);
  EXPECT_NEAR(*hi, virial, 5e-6 * virial);
  for (double v : f[StressComponent::xy]) ASSERT_LT(std::fabs(v), 5e-6 * virial);
  const DirectStress d(contacts, pk.box);
  for (int k = 0; k < 50; ++k) {
    const int x = (7 * k) % f.grid.n, y = (11 * k + 3) % f.grid.n, z = (5 * k + 1) % f.grid.n;
    EXPECT_NEAR(f[StressComponent::zz][f.grid.index(x, y, z)], d.at(f.grid.node(x, y, z))[8], 1e-7 * virial);
  }
}

TEST(CoarseGraining, FftSingleContactMatchesTheClosedForm) {
  // two particles in contact in a box large enough that images do not reach
  const ContactRecord c{0, 1, {6.13, 5.92, 6.41}, {5.71, 6.3, 5.83}, {0.021, -0.017, 0.034}, {}};
  const Box box{12.0};
  const std::vector<ContactRecord> one{c};
  const StressField f = fft_stress({{&one, 1.0}}, box, all_components());
  const Vec3 b = c.xi - c.xj;
  double worst = 0, peak = 0;
  for (int z = 0; z < f.grid.n; ++z)
    for (int y = 0; y < f.grid.n; ++y)
      for (int x = 0; x < f.grid.n; ++x) {
        const double k = line_kernel(box.min_image(f.grid.node(x, y, z), c.xi), b, 1.0);
        for (std::size_t m = 0; m < 6; ++m) {
          const double exact = contact_moment(c.force, b, f.components[m]) * k;
          peak = std::max(peak, std::fabs(exact));
          worst = std::max(worst, std::fabs(f.data[m][f.grid.index(x, y, z)] - exact));
        }
      }
  EXPECT_LT(worst, 1e-6 * peak) << worst / peak;
}

TEST(CoarseGraining, FftLongBranchAcrossTheBoundaryMatchesDirect) {
  // a branch of 6.6 d (split into pieces for deposition) and one crossing x = L
  const std::vector<ContactRecord> two{{0, 1, {9.5, 6.0, 6.0}, {3.0, 7.0, 5.5}, {0.02, 0.01, -0.03}, {}},
                                       {2, 3, {11.8, 2.1, 0.3}, {12.6, 1.5, -0.4}, {-0.01, 0.02, 0.015}, {}}};
  const Box box{12.0};
  const StressField f = fft_stress({{&two, 1.0}}, box, {StressComponent::zz, StressComponent::xy});
  const DirectStress d(two, box, {1.0, 6.0});
  double worst = 0, peak = 0;
  for (int z = 0; z < f.grid.n; z += 3)
    for (int y = 0; y < f.grid.n; y += 2)
      for (int x = 0; x < f.grid.n; ++x) {
        const StressTensor t = d.at(f.grid.node(x, y, z));
        const std::size_t k = f.grid.index(x, y, z);
        peak = std::max({peak, std::fabs(t[8]), std::fabs(symmetric(t, StressComponent::xy))});
        worst = std::max({worst, std::fabs(f.data[0][k] - t[8]),
                          std::fabs(f.data[1][k] - symmetric(t, StressComponent::xy))});
      }
  EXPECT_LT(worst, 1e-6 * peak) << worst / peak;
}

TEST(CoarseGraining, FftBitIdenticalForAnyThreadCount) {
  // box 8.5 d on a 0.1 d grid: 90 planes, z slabs of 18, so four slabs are
  // deposited by different threads
  Packing pk = test::random_packing(6, 0.70, 0.08, 0.15, 31, 0.05, 0.2);
  System sys(pk.particles, pk.box, test::default_engine(0.3));
  sys.run(20);
  const auto contacts = contact_forces(sys);
  FftParams fp;
  fp.spacing = 0.1;
  fp.threads = 1;
  const StressField a = fft_stress({{&contacts, 1.0}}, pk.box, {StressComponent::zz, StressComponent::xy}, fp);
  for (int t : {2, 3, 4}) {
    fp.threads = t;
    const StressField b = fft_stress({{&contacts, 1.0}}, pk.box, {StressComponent::zz, StressComponent::xy}, fp);
    for (int c = 0; c < 2; ++c)
      EXPECT_EQ(0, std::memcmp(a.data[c].data(), b.data[c].data(), a.data[c].size() * sizeof(double))) << t;
  }
}

TEST(CoarseGraining, FftBadParametersNameTheKey) {
  const std::vector<ContactRecord> none;
  const Box box{5.0};
  FftParams fp;
  fp.spline_order = 5;
  EXPECT_THROW(
      try { fft_stress({{&none, 1.0}}, box, {StressComponent::zz}, fp); } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("cg.spline_order"), std::string::npos);
        throw;
      },
      Error);
  fp = {};
  fp.spacing = -1;
  EXPECT_THROW(fft_stress({{&none, 1.0}}, box, {StressComponent::zz}, fp), Error);
  EXPECT_THROW(parse_component("zx"), Error);
}

TEST(CoarseGraining, GaussLegendreIntegratesPolynomialsOfDegree2QMinus1Exactly) {
  for (int q : {1, 2, 5, 6, 12}) {
    const QuadratureRule r = gauss_legendre(q);
    for (int k = 0; k <= 2 * q - 1; ++k) {
      double s = 0;
      for (int i = 0; i < q; ++i) s += r.weight[i] * std::pow(r.s[i], k);
      EXPECT_NEAR(s, 1.0 / (k + 1), 1e-14) << "q = " << q << ", x^" << k;
    }
    // and not one degree more: the error on x^2q is (q!)^4 / ((2q+1) ((2q)!)^2) (1.4e-6 at q = 5)
    if (q > 5) continue;
    double s = 0;
    for (int i = 0; i < q; ++i) s += r.weight[i] * std::pow(r.s[i], 2 * q);
    double fq = 1, f2q = 1;
    for (int k = 2; k <= q; ++k) fq *= k;
    for (int k = 2; k <= 2 * q; ++k) f2q *= k;
    EXPECT_NEAR(1.0 / (2 * q + 1) - s, std::pow(fq, 4) / ((2 * q + 1) * f2q * f2q), 1e-12) << q;
  }
}

// The deposit's tie-break rank of a contact: ordered as (state, id_i, id_j), and the ids read back from it.
TEST(Cg, PairRankOrdersByStateThenPairAndDecodes) {
  const std::int64_t big = rank_id_limit - 1;
  const std::vector<std::tuple<std::uint64_t, std::int64_t, std::int64_t>> in_order = {
      {0, 0, 1}, {0, 0, big}, {0, 1, 0}, {0, big, big}, {1, 0, 0}, {1, 5, 7}, {1, big, 0}};
  for (std::size_t k = 0; k < in_order.size(); ++k) {
    const auto [s, i, j] = in_order[k];
    ASSERT_TRUE(rankable(i, j));
    const std::uint64_t r = pair_rank(s, i, j);
    EXPECT_EQ(rank_id_i(r), i);
    EXPECT_EQ(rank_id_j(r), j);
    if (k) {
      const auto [s0, i0, j0] = in_order[k - 1];
      EXPECT_LT(pair_rank(s0, i0, j0), r) << k;
    }
  }
  EXPECT_FALSE(rankable(-1, 0));
  EXPECT_FALSE(rankable(0, rank_id_limit));
}
