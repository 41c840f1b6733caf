#pragma once
// Verlet half list of candidate contacts with per-contact tangential history.
//
// Pairs are oriented by particle id (the lower id is "i"), stored in CSR rows by
// the index of i. Each particle also has a gather row: its pairs sorted by the
// partner's id. Forces are summed per particle along that row, so the sum
// order depends only on ids -- not on threads, on when the list was built, or
// on how particles are ordered in memory -- and results are bit-identical
// across all three.
#include <cstdint>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"
#include "dem/cell_list.hpp"

namespace greenpack {

// Tangential history keyed by particle ids, independent of memory order:
// row `id` lists the partners with larger id that carry a non-zero history.
struct ContactHistory {
  std::vector<std::int64_t> offset;      // N + 1
  std::vector<std::int64_t> partner_id;
  std::vector<double> shear;             // 3 per entry

  // Copies the history of (id_i < id_j) into s, or zero if there is none.
  void lookup(std::int64_t id_i, std::int64_t id_j, double* s) const;
  std::size_t size() const { return partner_id.size(); }
};

class ContactList {
 public:
  // Build from reference positions (the list's "xhold"), carrying history over.
  // cutoff = largest contact distance + skin.
  void build(const Particles& p, const std::vector<Vec3>& reference, const Box& box,
             double cutoff, const ContactHistory& history);
  // The current history keyed by ids (fills out, reusing its capacity).
  void history(const Particles& p, ContactHistory& out) const;

  std::size_t pair_count() const { return partner_.size(); }

  // CSR rows by particle index: pairs k in [offset[i], offset[i+1]) are
  // (owner[k] = i, partner[k]). Per-pair arrays are component-major
  // (component c of pair k at c * pair_count() + k) so the pair loop reads
  // and writes them contiguously.
  std::vector<std::int32_t> offset_, owner_, partner_;
  std::vector<double> meff_;        // effective mass of each pair, fixed between builds
  std::vector<double> shear_;       // 3 components per pair
  std::vector<double> pair_force_;  // 6 per pair: force on i, then (del x F_t)/r
  double shear(std::size_t k, int c) const { return shear_[c * partner_.size() + k]; }
  // gather rows: entry = 2*pair + (1 if the particle is the pair's j)
  std::vector<std::int32_t> gather_offset_, gather_;
  std::vector<Vec3> reference_;     // positions at build (for the skin check)
  std::int64_t builds_ = 0;

 private:
  CellList cells_;
  std::vector<std::int32_t> count_;  // build scratch, kept to reuse capacity
};

}  // namespace greenpack
