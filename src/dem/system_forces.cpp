// System's force pass: the pair loop by blocks (vectorised law, forces summed in pair order),
// the halos and the half kicks.
#include "dem/system.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "dem/pair_gather.hpp"

namespace greenpack {

namespace {

constexpr int chunk = 2048;  // pairs evaluated together (vector lanes x unroll), then summed in order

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

// One block: evaluate its pairs chunk by chunk with the branch-free law
// (vectorised), then add each pair's force, in pair order, to its owner, to
// its partner if the block owns it, else to the block's halo slot. Law is an
// evaluator (dem/hooke_history.hpp is the model): a value type with
// `PairResult evaluate<ShearUpdate>(const PairInput&) const`; this loop knows
// nothing of its formula (HOOMD's PotentialPair<Evaluator> pattern).
template <class Law, bool ShearUpdate>
void block_forces(const Law& law, const Box& box, const ContactList& L, const ForceBlock& b,
                  const Vec3* x, const Vec3* v, const Vec3* w, const double* rad, double* shear,
                  std::uint8_t* slid, Vec3* force, Vec3* torque, double* halo, std::size_t& touching,
                  std::size_t& sliding) {
  const std::size_t np = L.pair_count();
  const std::int32_t* owner = L.owner().data();
  const std::int32_t* partner = L.partner().data();
  const double* meff = L.meff().data();
  double* s1 = shear;
  double* s2 = shear + np;
  double* s3 = shear + 2 * np;
  std::fill(&force[b.first].x, &force[b.last].x, 0.0);
  std::fill(&torque[b.first].x, &torque[b.last].x, 0.0);
  std::fill(halo, halo + 6 * std::size_t(b.halo_len), 0.0);
  alignas(64) double F[6][chunk];
  alignas(64) std::int64_t state[chunk];  // 0: open, 1: closed, 2: closed at the Coulomb limit
  const std::size_t k_end = std::size_t(L.offset()[b.last]);
  for (std::size_t k0 = std::size_t(L.offset()[b.first]); k0 < k_end; k0 += chunk) {
    const int m = int(std::min<std::size_t>(chunk, k_end - k0));
    std::size_t slide = 0, touch = 0;
#pragma omp simd reduction(+ : slide, touch)
    for (int c = 0; c < m; ++c) {
      const std::size_t k = k0 + std::size_t(c);
      PairInput in = gather_pair(box, x, v, w, rad, owner[k], partner[k], meff[k], s1[k], s2[k], s3[k]);
      const double radsum = in.radi + in.radj;
      const bool in_contact = in.rsq < radsum * radsum;
      // lanes out of contact are evaluated at a harmless separation, then discarded
      in.rsq = in_contact ? in.rsq : radsum * radsum;
      const PairResult r = law.template evaluate<ShearUpdate>(in);
      s1[k] = in_contact ? r.s1 : 0.0;
      s2[k] = in_contact ? r.s2 : 0.0;
      s3[k] = in_contact ? r.s3 : 0.0;
      // the pair's state for the slid record, in a lane as wide as the doubles': a byte store
      // here makes the vectorised loop pack lanes and cost ~20 %; the byte loop below is cheap
      state[c] = in_contact ? (r.sliding ? 2 : 1) : 0;
      // a pair out of contact adds zeros (x + 0 == x, up to the sign of a zero)
      F[0][c] = in_contact ? r.fx : 0.0; F[1][c] = in_contact ? r.fy : 0.0; F[2][c] = in_contact ? r.fz : 0.0;
      F[3][c] = in_contact ? r.tx : 0.0; F[4][c] = in_contact ? r.ty : 0.0; F[5][c] = in_contact ? r.tz : 0.0;
      touch += in_contact ? 1 : 0;
      slide += (in_contact && r.sliding) ? 1 : 0;
    }
    // the slid record: set at the limit, kept while closed, cleared on opening (as the history)
    std::uint8_t* flag = slid + k0;
    for (int c = 0; c < m; ++c) flag[c] = state[c] == 0 ? std::uint8_t(0) : std::uint8_t(flag[c] | (state[c] >> 1));
    sliding += slide;
    touching += touch;
    accumulate(F, m, k0, owner, partner, rad, b, &force->x, &torque->x, halo, L.owned());
  }
}

}  // namespace

void System::compute_forces(bool shear_update) {
  const ContactList& L = list_;
  const std::size_t nb = L.blocks_.size();
  std::size_t touching = 0, sliding = 0;
  double* shear = list_.shear_.data();
  std::uint8_t* slid = list_.slid_.data();
  double* halo = list_.halo_.data();
  const HookeHistory law = this->law();
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : touching, sliding) num_threads(nthreads())
  for (std::size_t bi = 0; bi < nb; ++bi) {
    const ForceBlock& b = L.blocks_[bi];
    auto* fn = shear_update ? &block_forces<HookeHistory, true> : &block_forces<HookeHistory, false>;
    fn(law, box_, L, b, p_.position.data(), p_.velocity.data(), p_.omega.data(), p_.radius.data(), shear,
       slid, p_.force.data(), p_.torque.data(), halo + 6 * b.halo_at, touching, sliding);
  }
  touching_ = touching;
  sliding_ = sliding;
}

void System::add_halos_and_kick(bool final_kick) {
  // Add the halo sums of earlier blocks, in block order, then the final half kick.
  const ContactList& L = list_;
  const NveSphere nve = this->nve();
  const std::size_t nb = L.blocks_.size();
#pragma omp parallel for schedule(static) num_threads(nthreads())
  for (std::size_t bi = 0; bi < nb; ++bi) {
    const ForceBlock& b = L.blocks_[bi];
    for (std::int32_t e = L.incoming_offset_[bi]; e < L.incoming_offset_[bi + 1]; ++e) {
      const ForceBlock& from = L.blocks_[L.incoming_[e]];
      const std::int32_t lo = std::max(b.first, from.halo_first);
      const std::int32_t hi = std::min(b.last, from.halo_first + from.halo_len);
      const double* h = L.halo_.data() + 6 * from.halo_at;
      for (std::int32_t q = lo; q < hi; ++q) {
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
      for (std::int32_t q = b.first; q < own_end; ++q)
        nve.kick(p_.velocity[q], p_.omega[q], p_.force[q], p_.torque[q], p_.mass[q], p_.radius[q]);
  }
}

}  // namespace greenpack
