// The engine's full final state against a stored reference: any change to the force pass, the
// integrator or the list must give the same bits (positions, velocities, omega, F, T, every
// history entry and slid flag), whatever it does to the speed, with the AVX-512 kernel and with
// the plain loops. The digests below were recorded with the engine of 69f6cca (before the kernel
// work of issue 26); they are IEEE results
// (no FMA contraction, no reassociation), so they hold on any x86-64 build.
// To re-record after a deliberate change of the arithmetic: GREENPACK_PRINT_DIGESTS=1.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dem/pair_chunk.hpp"
#include "dem/pair_gather.hpp"
#include "dem/simd_avx512.hpp"
#include "dem/symmetry.hpp"
#include "helpers.hpp"
#include "io/checkpoint.hpp"
#include "perturb/swelling.hpp"

using namespace greenpack;

namespace {

// FNV-1a over the bytes: +0.0 and -0.0 differ, as they should for "bit for bit".
template <class T>
std::uint64_t digest(const std::vector<T>& v) {
  std::uint64_t h = 1469598103934665603ull;
  const auto* b = reinterpret_cast<const unsigned char*>(v.data());
  for (std::size_t k = 0; k < v.size() * sizeof(T); ++k) h = (h ^ b[k]) * 1099511628211ull;
  return h;
}

struct Digests {
  std::uint64_t position, velocity, omega, force, torque, id, partner_id, shear, slid;
};

Digests digests_of(const System& s) {
  const Particles& p = s.particles();
  const ContactHistory h = s.history();
  return {digest(p.position), digest(p.velocity), digest(p.omega),      digest(p.force), digest(p.torque),
          digest(p.id),       digest(h.partner_id), digest(h.shear), digest(h.slid)};
}

void expect_digests(const System& s, const Digests& want, const char* name) {
  const Digests got = digests_of(s);
  if (std::getenv("GREENPACK_PRINT_DIGESTS"))
    std::printf("%s: {0x%016llxull, 0x%016llxull, 0x%016llxull, 0x%016llxull, 0x%016llxull, 0x%016llxull, "
                "0x%016llxull, 0x%016llxull, 0x%016llxull}\n",
                name, (unsigned long long)got.position, (unsigned long long)got.velocity,
                (unsigned long long)got.omega, (unsigned long long)got.force, (unsigned long long)got.torque,
                (unsigned long long)got.id, (unsigned long long)got.partner_id, (unsigned long long)got.shear,
                (unsigned long long)got.slid);
  SCOPED_TRACE(name);
  EXPECT_EQ(got.position, want.position) << "positions";
  EXPECT_EQ(got.velocity, want.velocity) << "velocities";
  EXPECT_EQ(got.omega, want.omega) << "angular velocities";
  EXPECT_EQ(got.force, want.force) << "forces";
  EXPECT_EQ(got.torque, want.torque) << "torques";
  EXPECT_EQ(got.id, want.id) << "particle order";
  EXPECT_EQ(got.partner_id, want.partner_id) << "history pairs";
  EXPECT_EQ(got.shear, want.shear) << "tangential history";
  EXPECT_EQ(got.slid, want.slid) << "slid flags";
}

// Jittered, polydisperse, spinning: contacts open, close and slide; a small skin rebuilds the list
// often and the spatial re-sort permutes the particles every other build.
EngineParams disordered_engine(int threads, bool simd = true) {
  EngineParams e = test::default_engine(0.3);
  e.simd = simd;
  e.skin = 0.05;
  e.sort_every = 2;
  e.threads = threads;
  return e;
}

// FCC with the centre cluster swollen 2 %: mu = 0.05 on the full box and the cubic wedge, mu = 0 on the full box.
struct Swollen {
  Packing packing;
  Vec3 c0;
};
Swollen swollen_fcc(int cells) {
  Swollen s{make_fcc(cells, 0.742), {}};
  const std::size_t c0 = centre_particle(s.packing.particles, s.packing.box);
  s.c0 = s.packing.particles.position[c0];
  swell(s.packing.particles, cluster_within(s.packing.particles, s.packing.box, c0, 1.5), 0.02, unit_density);
  return s;
}

const Digests disordered_want = {
    0xfff8074213b7d972ull, 0xbd22111957acbfd2ull, 0xad4f2b1f5be96466ull,
    0x4ecad9623746d4ebull, 0xb545f22309477b87ull, 0x774e8eeffa302a27ull,
    0x8800592facaf5f61ull, 0x475edade2563cbceull, 0xc61fb1795d76ad21ull};
const Digests swollen_full_want = {
    0x4e5d7be1ed5bd2deull, 0x552c1d786db00210ull, 0xfb0f0ffef2541981ull,
    0xa35b66d12c830646ull, 0xa4e04d553562e03full, 0x4d55f741e386f983ull,
    0xfc8a7e280d281203ull, 0xe3e26c5b185bbfaaull, 0x6b9c8b67960ebe59ull};
const Digests swollen_wedge_want = {
    0xcb23cc59de168a17ull, 0x030d9d11576008a6ull, 0x589cde447a6d36b7ull,
    0x18d717e3a3da452aull, 0x983d0d7619c2f448ull, 0xca3e9b609b94b5cfull,
    0x2d6377a85497d6a3ull, 0x55a521f9361c82c2ull, 0xf216602442261a65ull};
// mu = 0: every contact slides, the pair loop takes the unscreened law chunk after chunk
const Digests frictionless_full_want = {
    0x74d97372af4fb017ull, 0x4bc061455f31357full, 0xb1c3695b6c660383ull,
    0x244738863ac55398ull, 0xb1c3695b6c660383ull, 0x4d55f741e386f983ull,
    0x982d0abebe6da527ull, 0x3b7019c37b36dd27ull, 0x66d0df6aed9886cbull};

}  // namespace

TEST(EngineReference, DisorderedRunWithRebuildsAndResortsEqualsTheStoredState) {
  // 13 500 particles, four force blocks: 1 and 2 threads split the pair loop differently
  const Packing pk = test::random_packing(15, 0.70, 0.08, 0.15, 31, 0.05, 0.2);
  for (const bool simd : {true, false})  // the AVX-512 kernel (where built) and the plain loops
    for (int threads : {1, 2}) {
      System s(pk.particles, pk.box, disordered_engine(threads, simd));
      s.run(160);
      EXPECT_GT(s.list_builds(), 3);
      EXPECT_GT(s.sliding(), 0u) << "the case is meant to slide";
      expect_digests(s, disordered_want,
                     ("disordered, threads " + std::to_string(threads) + (simd ? "" : ", plain loops")).c_str());
    }
  // and across a checkpoint at step 80, resumed on another thread count
  System first(pk.particles, pk.box, disordered_engine(2));
  first.run(80);
  const std::string path = test::temp_dir("engine_ref") + "/state.ckpt";
  write_checkpoint(path, Checkpoint::capture(first));
  System second = read_checkpoint(path).resume(1);
  second.run(80);
  expect_digests(second, disordered_want, "disordered, restarted at step 80");
}

TEST(EngineReference, SwollenFccOnTheFullBoxAndTheWedgeAndFrictionlessEqualsTheStoredState) {
  const Swollen s = swollen_fcc(8);
  EngineParams e = test::default_engine(0.05);
  for (const bool simd : {true, false}) {
    e.simd = simd;
    System full(s.packing.particles, s.packing.box, e);
    full.run(200);
    EXPECT_GT(full.sliding(), 0u) << "the case is meant to slide";
    expect_digests(full, swollen_full_want, simd ? "swollen FCC, full box" : "swollen FCC, full box, plain loops");
  }
  e.contact.friction = 0.0;
  for (const bool simd : {true, false}) {
    e.simd = simd;
    System full(s.packing.particles, s.packing.box, e);
    full.run(200);
    EXPECT_EQ(full.sliding(), full.touching()) << "at mu = 0 every contact slides";
    expect_digests(full, frictionless_full_want, simd ? "swollen FCC, mu = 0" : "swollen FCC, mu = 0, plain loops");
  }
  e.contact.friction = 0.05;
  e.simd = true;
  WedgeSetup ws = make_wedge_setup(s.packing.particles, s.packing.box, s.c0, SymmetryKind::cubic);
  for (int threads : {1, 2}) {
    e.threads = threads;
    System wedge(ws.owned, s.packing.box, e, ws.spec);
    wedge.run(200);
    expect_digests(wedge, swollen_wedge_want, ("swollen FCC, cubic wedge, threads " + std::to_string(threads)).c_str());
  }
}

// The AVX-512 kernel's gather of eight pairs (simd::gather8) against gather_pair, lane by lane, bit
// for bit, on pairs that cross the periodic boundary in every direction, with signed zeros: random
// owners (the transposing path) and rows of ascending owners (the owners' contiguous span), up to
// the last particle.
TEST(EngineReference, EightLaneGatherEqualsThePairGatherBitForBit) {
#ifndef __AVX512F__
  GTEST_SKIP() << "this build has no AVX-512 kernel (pair_kernel_kind = " << pair_kernel_kind << ")";
#else
  const Packing pk = test::random_packing(4, 0.70, 0.08, 0.15, 41, 0.05, 0.2);
  const Particles& p = pk.particles;
  const std::size_t n = p.size();
  std::vector<Vec3> w = p.omega;
  w[3] = {-0.0, 0.0, -0.0};  // signed zeros must come through as they are
  std::vector<std::int32_t> owner, partner;
  Rng rng(5);
  for (int k = 0; k < 2 * pair_chunk; ++k) {
    owner.push_back(std::int32_t(rng.uniform(0, double(n)) * 0.999));
    partner.push_back(std::int32_t(rng.uniform(0, double(n)) * 0.999));
  }
  const std::size_t rows_from = owner.size();
  for (std::int32_t i = std::int32_t(n) - 200; i < std::int32_t(n); ++i)
    for (int r = 0, len = 1 + int(rng.uniform(0, 7)); r < len; ++r) {
      owner.push_back(i);
      partner.push_back(std::int32_t(rng.uniform(0, double(n)) * 0.999));
    }
  owner[10] = 3;
  partner[10] = 3;
  int crossing = 0;
  for (std::size_t k = 0; k < owner.size(); ++k)
    crossing += std::fabs(p.position[owner[k]].x - p.position[partner[k]].x) > 0.5 * pk.box.length;
  EXPECT_GT(crossing, 10) << "the case must cross the boundary";
  int spans = 0;  // groups the owners' contiguous span serves
  for (std::size_t k0 = 0; k0 + 8 <= owner.size(); k0 += (k0 < rows_from ? 8 : 3)) {
    spans += k0 >= rows_from && owner[k0 + 7] - owner[k0] <= 4;
    const simd::Gathered8 g =
        simd::gather8(pk.box, p.position.data(), p.velocity.data(), w.data(), p.radius.data(), &owner[k0], &partner[k0]);
    alignas(64) double lanes[11][8];
    const simd::D8* parts[11] = {&g.delx, &g.dely, &g.delz, &g.rsq, &g.radsum, &g.vr1, &g.vr2, &g.vr3, &g.rw1, &g.rw2, &g.rw3};
    for (int e = 0; e < 11; ++e) simd::store(lanes[e], *parts[e]);
    for (int l = 0; l < 8; ++l) {
      const PairInput in = gather_pair(pk.box, p.position.data(), p.velocity.data(), w.data(), p.radius.data(),
                                       owner[k0 + l], partner[k0 + l], 0.0, 0.0, 0.0, 0.0);
      const double want[11] = {in.delx, in.dely, in.delz, in.rsq, in.radsum, in.vr1, in.vr2, in.vr3, in.rw1, in.rw2, in.rw3};
      for (int e = 0; e < 11; ++e)
        EXPECT_EQ(0, std::memcmp(&lanes[e][l], &want[e], sizeof(double))) << "pair " << k0 + l << " component " << e;
    }
  }
  EXPECT_GT(spans, 50) << "the case must exercise the owners' span";
#endif
}
