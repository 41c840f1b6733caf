// System's force pass: the pair loop by blocks (vectorised law, forces summed in pair order),
// the halos and the half kicks.
#include "dem/system.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "dem/contact_law.hpp"
#include "dem/pair_chunk.hpp"
#include "dem/pair_gather.hpp"
#include "dem/simd_avx512.hpp"

namespace greenpack {

namespace {

constexpr int chunk = pair_chunk;

// Sums a chunk's pair forces in pair order. Scalar on purpose: each force
// component is read and written as one double, so stores forward to later
// loads (mixing 16-byte and 8-byte accesses to the same particle stalls).
__attribute__((optimize("no-tree-slp-vectorize"), noinline)) void accumulate(
    const double (*F)[chunk], int m, std::size_t k0, const std::int32_t* owner,
    const std::int32_t* partner, const double* rad, const ForceBlock& b, double* force, double* torque,
    double* halo, std::int32_t owned) {
  double sink[6];  // reactions on a wedge's images: never used
  // Rows are contiguous: the owner's running sum stays in registers (the same
  // additions in the same order as through memory, without the store chain).
  std::int32_t cur = owner[k0];
  double fx = force[3 * cur], fy = force[3 * cur + 1], fz = force[3 * cur + 2];
  double tx = torque[3 * cur], ty = torque[3 * cur + 1], tz = torque[3 * cur + 2];
  double ri = rad[cur];
  for (int c = 0; c < m; ++c) {
    const std::size_t k = k0 + std::size_t(c);
    const std::int32_t i = owner[k], j = partner[k];
    if (i != cur) {
      force[3 * cur] = fx; force[3 * cur + 1] = fy; force[3 * cur + 2] = fz;
      torque[3 * cur] = tx; torque[3 * cur + 1] = ty; torque[3 * cur + 2] = tz;
      cur = i;
      fx = force[3 * i]; fy = force[3 * i + 1]; fz = force[3 * i + 2];
      tx = torque[3 * i]; ty = torque[3 * i + 1]; tz = torque[3 * i + 2];
      ri = rad[i];
    }
    fx += F[0][c]; fy += F[1][c]; fz += F[2][c];
    tx -= ri * F[3][c]; ty -= ri * F[4][c]; tz -= ri * F[5][c];
    double* fj;
    double* tj;
    if (j < b.last) {
      fj = force + 3 * std::size_t(j);
      tj = torque + 3 * std::size_t(j);
    } else if (j < owned) {
      fj = halo + 6 * std::size_t(j - b.halo_first);
      tj = fj + 3;
    } else {
      fj = sink;
      tj = sink + 3;
    }
    const double rj = rad[j];
    fj[0] -= F[0][c]; fj[1] -= F[1][c]; fj[2] -= F[2][c];
    tj[0] -= rj * F[3][c]; tj[1] -= rj * F[4][c]; tj[2] -= rj * F[5][c];
  }
  force[3 * cur] = fx; force[3 * cur + 1] = fy; force[3 * cur + 2] = fz;
  torque[3 * cur] = tx; torque[3 * cur + 1] = ty; torque[3 * cur + 2] = tz;
}

// The law over a chunk, vectorised, branch-free. Screen: the screened law (evaluate<_, true>),
// which leaves out the Coulomb limit's square root and divisions and hands the pairs near the
// limit back as state 3, their history untouched. Returns the number of those.
template <class Law, bool ShearUpdate, bool Screen>
__attribute__((noinline)) int law_chunk(const Law& law, const GatheredPairs& g, int from, int m, const double* meff,
                                        double* s1, double* s2, double* s3, double (*F)[chunk], std::int64_t* state) {
  int full = 0;
#pragma omp simd reduction(+ : full)
  for (int c = from; c < m; ++c) {
    const double radsum = g.radsum[c];
    const bool in_contact = g.rsq[c] < radsum * radsum;
    PairInput in = g.input(c, meff[c], s1[c], s2[c], s3[c]);
    // lanes out of contact are evaluated at a harmless separation, then discarded
    in.rsq = in_contact ? in.rsq : radsum * radsum;
    const PairResult r = law.template evaluate<ShearUpdate, Screen>(in);
    const bool keep = in_contact & !r.exact;  // (& not &&: no branch) its history stays as it came, for the full evaluation
    s1[c] = in_contact ? (keep ? s1[c] : r.s1) : 0.0;
    s2[c] = in_contact ? (keep ? s2[c] : r.s2) : 0.0;
    s3[c] = in_contact ? (keep ? s3[c] : r.s3) : 0.0;
    // the pair's state for the slid record, in a lane as wide as the doubles': a byte store
    // here makes the vectorised loop pack lanes and cost ~20 %; the byte loop after is cheap
    state[c] = in_contact ? (keep ? 3 : (r.sliding ? 2 : 1)) : 0;
    // a pair out of contact adds zeros (x + 0 == x, up to the sign of a zero)
    F[0][c] = in_contact ? r.fx : 0.0; F[1][c] = in_contact ? r.fy : 0.0; F[2][c] = in_contact ? r.fz : 0.0;
    F[3][c] = in_contact ? r.tx : 0.0; F[4][c] = in_contact ? r.ty : 0.0; F[5][c] = in_contact ? r.tz : 0.0;
    full += keep ? 1 : 0;
  }
  return full;
}

#ifdef __AVX512F__
// The gather and the law fused over eight pairs at a time, in registers (the gather's shuffles
// and the law's arithmetic run on different ports): the same lane-by-lane operations as
// gather_chunk + law_chunk, so the same bits. Pairs [0, m8) of the chunk, m8 a multiple of 8.
template <class Law, bool ShearUpdate, bool Screen>
int fused_chunk(const Law& law, const Box& box, const Vec3* x, const Vec3* v, const Vec3* w, const double* rad,
                const std::int32_t* owner, const std::int32_t* partner, int m8, const double* meff, double* s1,
                double* s2, double* s3, double (*F)[chunk], std::int64_t* state) {
  using simd::D8;
  using simd::load;
  using simd::store;
  int full = 0;
  for (int c = 0; c < m8; c += 8) {
    const simd::Gathered8 g = simd::gather8(box, x, v, w, rad, owner + c, partner + c);
    const D8 contact2 = g.radsum * g.radsum;
    const simd::Mask8 in_contact = g.rsq < contact2;
    PairInputT<D8> in = g.input(load(meff + c), load(s1 + c), load(s2 + c), load(s3 + c));
    // lanes out of contact are evaluated at a harmless separation, then discarded
    in.rsq = select(in_contact, g.rsq, contact2);
    const PairResultT<D8> r = law.template evaluate<ShearUpdate, Screen>(in);
    const simd::Mask8 keep = in_contact & !r.exact;  // history kept as it came, for the full evaluation
    store(s1 + c, select(in_contact, select(keep, in.s1, r.s1), 0.0));
    store(s2 + c, select(in_contact, select(keep, in.s2, r.s2), 0.0));
    store(s3 + c, select(in_contact, select(keep, in.s3, r.s3), 0.0));
    if constexpr (Screen) simd::store_select(state + c, in_contact, 1, keep, 3);  // nothing slides here
    else simd::store_select(state + c, in_contact, 1, in_contact & r.sliding, 2);
    store(F[0] + c, select(in_contact, r.fx, 0.0)); store(F[1] + c, select(in_contact, r.fy, 0.0));
    store(F[2] + c, select(in_contact, r.fz, 0.0)); store(F[3] + c, select(in_contact, r.tx, 0.0));
    store(F[4] + c, select(in_contact, r.ty, 0.0)); store(F[5] + c, select(in_contact, r.tz, 0.0));
    full += simd::count(keep);
  }
  return full;
}

// The pairs the screen handed back (state 3), eight at a time through the full law: their
// owners, partners, masses and histories collected, gathered and evaluated as fused_chunk does.
template <class Law, bool ShearUpdate>
void full_law_avx512(const Law& law, const Box& box, const Vec3* x, const Vec3* v, const Vec3* w, const double* rad,
                     const std::int32_t* owner, const std::int32_t* partner, int m, const double* meff, double* s1,
                     double* s2, double* s3, double (*F)[chunk], std::int64_t* state) {
  using simd::D8;
  using simd::load;
  alignas(64) int lane_pair[chunk];
  int nf = 0;
  for (int c = 0; c < m; ++c)
    if (state[c] == 3) lane_pair[nf++] = c;
  for (int q = 0; q < nf; q += 8) {
    alignas(64) std::int32_t oi[8], pj[8];
    alignas(64) double mm[8], a1[8], a2[8], a3[8];
    for (int l = 0; l < 8; ++l) {  // a short last group repeats its last pair (the same result twice)
      const int c = lane_pair[std::min(q + l, nf - 1)];
      oi[l] = owner[c]; pj[l] = partner[c]; mm[l] = meff[c];
      a1[l] = s1[c]; a2[l] = s2[c]; a3[l] = s3[c];
    }
    const PairResultT<D8> r = law.template evaluate<ShearUpdate, false>(
        simd::gather8(box, x, v, w, rad, oi, pj).input(load(mm), load(a1), load(a2), load(a3)));
    alignas(64) double out[9][8];
    const D8* parts[9] = {&r.fx, &r.fy, &r.fz, &r.tx, &r.ty, &r.tz, &r.s1, &r.s2, &r.s3};
    for (int e = 0; e < 9; ++e) simd::store(out[e], *parts[e]);
    for (int l = 0; l < 8 && q + l < nf; ++l) {
      const int c = lane_pair[q + l];
      for (int e = 0; e < 6; ++e) F[e][c] = out[e][l];
      s1[c] = out[6][l]; s2[c] = out[7][l]; s3[c] = out[8][l];
      state[c] = (r.sliding.m >> l) & 1 ? 2 : 1;
    }
  }
}
#endif

// One block: evaluate its pairs chunk by chunk (gather, then the branch-free law vectorised
// over the chunk), then add each pair's force, in pair order, to its owner, to its partner if
// the block owns it, else to the block's halo slot. Law is an evaluator
// (dem/hooke_history.hpp is the model): a value type with
// `PairResult evaluate<ShearUpdate, Screen>(const PairInput&) const`; this loop knows
// nothing of its formula (HOOMD's PotentialPair<Evaluator> pattern).
template <class Law, bool ShearUpdate>
void block_forces(const Law& law, const Box& box, const ContactList& L, std::size_t bi, const ForceBlock& b,
                  const Vec3* x, const Vec3* v, const Vec3* w, const double* rad, double* shear,
                  std::uint8_t* slid, Vec3* force, Vec3* torque, double* halo, std::size_t& touching,
                  std::size_t& sliding, [[maybe_unused]] bool simd, bool profile, double& t_law, double& t_acc) {
  const std::size_t np = L.pair_count();
  const std::int32_t* owner = L.owner().data();
  const std::int32_t* partner = L.partner().data();
  const double* meff = L.meff().data();
  double* s1 = shear;
  double* s2 = shear + np;
  double* s3 = shear + 2 * np;
  std::fill(&force[b.first].x, &force[b.last].x, 0.0);
  std::fill(&torque[b.first].x, &torque[b.last].x, 0.0);
  for (const std::int32_t q : L.halo_members(bi)) std::fill_n(halo + 6 * std::size_t(q - b.halo_first), 6, 0.0);
  alignas(64) double F[6][chunk];
  alignas(64) std::int64_t state[chunk];  // 0: open, 1: closed, 2: closed at the Coulomb limit, 3: to evaluate in full
  GatheredPairs g;
  // Where most pairs are at the limit (mu = 0: all of them) the screen only adds work: the next
  // chunk takes the full law in the vector loop instead. Either way the same bits.
  bool screen = true;
  const std::size_t k_end = std::size_t(L.offset()[b.last]);
  for (std::size_t k0 = std::size_t(L.offset()[b.first]); k0 < k_end; k0 += chunk) {
    const int m = int(std::min<std::size_t>(chunk, k_end - k0));
    const double t0 = phase_clock(profile);
    double* c1 = s1 + k0;
    double* c2 = s2 + k0;
    double* c3 = s3 + k0;
    const double* cm = meff + k0;
    int full = 0;
#ifdef __AVX512F__
    if (simd) {
      const int m8 = m & ~7;  // the last pairs of a block through the plain gather and the vector loop
      full = screen ? fused_chunk<Law, ShearUpdate, true>(law, box, x, v, w, rad, owner + k0, partner + k0, m8, cm, c1, c2, c3, F, state)
                    : fused_chunk<Law, ShearUpdate, false>(law, box, x, v, w, rad, owner + k0, partner + k0, m8, cm, c1, c2, c3, F, state);
      if (m8 < m) {
        gather_chunk(box, x, v, w, rad, owner, partner, k0, m, g, m8);
        full += screen ? law_chunk<Law, ShearUpdate, true>(law, g, m8, m, cm, c1, c2, c3, F, state)
                       : law_chunk<Law, ShearUpdate, false>(law, g, m8, m, cm, c1, c2, c3, F, state);
      }
      if (full > 0) full_law_avx512<Law, ShearUpdate>(law, box, x, v, w, rad, owner + k0, partner + k0, m, cm, c1, c2, c3, F, state);
    } else
#endif
    {
      gather_chunk(box, x, v, w, rad, owner, partner, k0, m, g);
      full = screen ? law_chunk<Law, ShearUpdate, true>(law, g, 0, m, cm, c1, c2, c3, F, state)
                    : law_chunk<Law, ShearUpdate, false>(law, g, 0, m, cm, c1, c2, c3, F, state);
      // the pairs at or near the Coulomb limit, in full, from the input they came with
      if (full > 0)
        for (int c = 0; c < m; ++c) {
          if (state[c] != 3) continue;
          const std::size_t k = k0 + std::size_t(c);
          const PairResult r = law.template evaluate<ShearUpdate>(
              gather_pair(box, x, v, w, rad, owner[k], partner[k], cm[c], c1[c], c2[c], c3[c]));
          c1[c] = r.s1; c2[c] = r.s2; c3[c] = r.s3;
          state[c] = r.sliding ? 2 : 1;
          F[0][c] = r.fx; F[1][c] = r.fy; F[2][c] = r.fz;
          F[3][c] = r.tx; F[4][c] = r.ty; F[5][c] = r.tz;
        }
    }
    // the slid record: set at the limit, kept while closed, cleared on opening (as the history)
    std::uint8_t* flag = slid + k0;
    std::size_t slide = 0, touch = 0;
    for (int c = 0; c < m; ++c) {
      flag[c] = state[c] == 0 ? std::uint8_t(0) : std::uint8_t(flag[c] | (state[c] >> 1));
      slide += state[c] == 2;
      touch += state[c] != 0;
    }
    // the next chunk is screened unless an eighth of this one was at or near the limit
    screen = 8 * (screen ? std::size_t(full) : slide) < std::size_t(m);
    sliding += slide;
    touching += touch;
    const double t1 = phase_clock(profile);
    accumulate(F, m, k0, owner, partner, rad, b, &force->x, &torque->x, halo, L.owned());
    const double t2 = phase_clock(profile);
    t_law += t1 - t0;
    t_acc += t2 - t1;
  }
}

}  // namespace

void System::compute_forces(bool shear_update) {
  const ContactList& L = list_;
  const std::size_t nb = L.blocks_.size();
  const bool profile = params_.profile;
  double* shear = list_.shear_.data();
  std::uint8_t* slid = list_.slid_.data();
  double* halo = list_.halo_.data();
  // the law chosen once per pass, each law's block loop compiled for it
  with_contact_law(params_.contact, [&](const auto law) {
    using Law = decltype(law);
    auto* fn = shear_update ? &block_forces<Law, true> : &block_forces<Law, false>;
    std::size_t touching = 0, sliding = 0;  // locals: OpenMP reduces variables, not a lambda's captures
    double t_law = 0, t_acc = 0;
    const int threads = nthreads();
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : touching, sliding, t_law, t_acc) num_threads(threads)
    for (std::size_t bi = 0; bi < nb; ++bi) {
      const ForceBlock& b = L.blocks_[bi];
      fn(law, box_, L, bi, b, p_.position.data(), p_.velocity.data(), p_.omega.data(), p_.radius.data(), shear,
         slid, p_.force.data(), p_.torque.data(), halo + 6 * b.halo_at, touching, sliding, params_.simd, profile, t_law, t_acc);
    }
    times_.law += t_law;
    times_.accumulate += t_acc;
    touching_ = touching;
    sliding_ = sliding;
  });
  if (external_) {  // after the pair sums, before the halos: the same order for any thread count
    const ExternalForce& e = *external_;
    for (std::size_t i = 0; i < p_.size(); ++i) {
      p_.force[i] += e.on_every;
      if (p_.id[i] == e.one_id) p_.force[i] += e.on_one;
    }
  }
}

void System::set_external_force(std::optional<ExternalForce> f) {
  if (f && wedge_) throw Error("an external force needs the full box: a symmetry-reduced run's particles stand for their images");
  external_ = f;
}

double System::add_halos_and_kick(bool final_kick, bool drift_next) {
  // Add the halo sums of earlier blocks, in block order, then the final half kick.
  const ContactList& L = list_;
  const NveSphere nve = this->nve();
  const std::size_t nb = L.blocks_.size();
  double maxd = 0.0;
#pragma omp parallel for schedule(static) reduction(max : maxd) num_threads(nthreads())
  for (std::size_t bi = 0; bi < nb; ++bi) {
    const ForceBlock& b = L.blocks_[bi];
    for (std::int32_t e = L.incoming_offset_[bi]; e < L.incoming_offset_[bi + 1]; ++e) {
      const ForceBlock& from = L.blocks_[L.incoming_[e]];
      // the slots the earlier block wrote that fall in this one, ascending as before
      const auto members = L.halo_members(std::size_t(L.incoming_[e]));
      const double* h = L.halo_.data() + 6 * from.halo_at;
      for (auto it = std::lower_bound(members.begin(), members.end(), b.first); it != members.end() && *it < b.last; ++it) {
        const std::int32_t q = *it;
        const double* c = h + 6 * std::size_t(q - from.halo_first);
        Vec3& f = p_.force[q];
        Vec3& t = p_.torque[q];
        f.x += c[0]; f.y += c[1]; f.z += c[2];
        t.x += c[3]; t.y += c[4]; t.z += c[5];
      }
    }
    const std::int32_t own_end = std::min(b.last, std::int32_t(owned_));
    if (wedge_)
      for (std::int32_t q = b.first; q < own_end; ++q) symmetrise(std::size_t(q));
    if (final_kick)
      nve.for_each_kick(p_.mass.data(), p_.radius.data(), std::size_t(b.first), std::size_t(std::max(b.first, own_end)),
                        [&](std::size_t q, double a, double c) {
                          nve.kick_with(p_.velocity[q], p_.omega[q], p_.force[q], p_.torque[q], a, c);
                          // the next step's first half kick (the same force and factors) and drift
                          if (drift_next) maxd = std::max(maxd, kick_and_drift(nve, q, a, c));
                        });
  }
  return maxd;
}

}  // namespace greenpack
