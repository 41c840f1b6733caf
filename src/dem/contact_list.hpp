#pragma once
// Verlet half list of candidate contacts with per-contact tangential history,
// and the fixed block decomposition that makes force sums deterministic.
//
// Pairs (i, j) have i < j by index and sit in CSR rows by i, partners
// ascending. Particles are cut into blocks of a size that depends on N only.
// A block owns the rows of its particles: it sums the pair forces of its
// rows, in row order, straight into its own particles and into a halo buffer
// for partners beyond the block. A particle's force is then its block's sum
// plus the halo sums of earlier blocks, in block order. That expression does
// not depend on the number of threads, so results are bit-identical for any
// thread count, and a list rebuilt from the same reference positions (a
// restart) gives the same sums bit for bit.
#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"
#include "dem/cell_list.hpp"

namespace greenpack {

// Tangential history keyed by particle ids, independent of memory order:
// row `id` lists the partners with larger id that carry a non-zero history
// or the slid flag, each oriented from the lower id to the higher.
struct ContactHistory {
  std::vector<std::int64_t> offset;      // N + 1
  std::vector<std::int64_t> partner_id;
  std::vector<double> shear;             // 3 per entry
  std::vector<std::uint8_t> slid;        // 1 per entry: reached the Coulomb limit since last cleared

  // The history of the pair oriented from id_i to id_j (either order), or
  // zero; returns its slid flag (false when the pair has no entry).
  bool lookup(std::int64_t id_i, std::int64_t id_j, double* s) const;
  std::size_t size() const { return partner_id.size(); }
};

struct ForceBlock {
  std::int32_t first, last;          // particles [first, last), rows of pairs [offset[first], offset[last])
  std::int32_t halo_first = 0;       // halo covers particles [halo_first, halo_first + halo_len)
  std::int32_t halo_len = 0;
  std::int64_t halo_at = 0;          // start of its slots in the halo pool
};

class ContactList {
 public:
  // Build from reference positions (the list's "xhold"), carrying history over.
  // cutoff = largest contact distance + skin.
  // Only the first `owned` particles have rows (all when owned >= N): the
  // others (a wedge's images) are partners only, and no force is summed on them.
  void build(const Particles& p, const std::vector<Vec3>& reference, const Box& box,
             double cutoff, const ContactHistory& history, int threads, std::size_t owned = SIZE_MAX);
  // The current history keyed by ids (fills out, reusing its capacity).
  void history(const Particles& p, ContactHistory& out) const;

  std::size_t pair_count() const { return partner_.size(); }
  static std::size_t block_size(std::size_t n) { return n / 16 + 1 > 4096 ? n / 16 + 1 : 4096; }

  // CSR rows by particle index: pairs k in [offset[i], offset[i+1]) are
  // (owner[k] = i, partner[k] > i). Per-pair arrays are component-major
  // (component c of pair k at c * pair_count() + k) so the pair loop reads
  // them contiguously. Read-only here; the engine (System) updates them in place.
  const std::vector<std::int32_t>& offset() const { return offset_; }
  const std::vector<std::int32_t>& owner() const { return owner_; }
  const std::vector<std::int32_t>& partner() const { return partner_; }
  const std::vector<double>& meff() const { return meff_; }  // effective mass of each pair, fixed between builds
  double shear(std::size_t k, int c) const { return shear_[c * partner_.size() + k]; }
  // Pair k has been at the Coulomb limit in a force evaluation since it closed (or since
  // clear_slid()); cleared when it opens, like the shear history.
  bool slid(std::size_t k) const { return slid_[k] != 0; }
  void clear_slid() { std::fill(slid_.begin(), slid_.end(), std::uint8_t(0)); }
  const std::vector<ForceBlock>& blocks() const { return blocks_; }
  const std::vector<Vec3>& reference() const { return reference_; }  // positions at build (for the skin check)
  std::int32_t owned() const { return owned_; }   // particles [0, owned) have rows and receive forces
  std::int64_t builds() const { return builds_; }
  std::span<const std::int32_t> halo_members(std::size_t block) const {
    return {halo_members_.data() + halo_member_offset_[block], halo_members_.data() + halo_member_offset_[block + 1]};
  }
  // the halo slots the blocks' pairs write (a block's halo spans every particle beyond it up to its
  // farthest partner, one slot each; only these are zeroed and added)
  std::size_t halo_slots_written() const { return halo_members_.size(); }

 private:
  friend class System;  // the force pass writes the history, the slid flags and the halos in place
  std::vector<std::int32_t> offset_, owner_, partner_;
  std::vector<double> meff_;
  std::vector<double> shear_;       // 3 components per pair
  std::vector<std::uint8_t> slid_;  // 1 per pair
  std::vector<ForceBlock> blocks_;
  std::vector<double> halo_;        // 6 per slot: force, then torque
  // for each block, the slots its pairs write (ascending particle indices): only those are
  // zeroed and added, the others would only ever hold +0.0 (and F + 0.0 == F, F never being -0.0)
  std::vector<std::int32_t> halo_member_offset_, halo_members_;
  // for each block, the earlier blocks whose halos reach into it (ascending)
  std::vector<std::int32_t> incoming_offset_, incoming_;
  std::vector<Vec3> reference_;
  std::int32_t owned_ = 0;
  std::int64_t builds_ = 0;
  CellList cells_;
  mutable std::vector<std::int32_t> count_;  // scratch, kept to reuse capacity
};

}  // namespace greenpack
