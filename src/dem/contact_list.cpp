#include "dem/contact_list.hpp"

#include <algorithm>

#include "dem/hooke_history.hpp"

namespace greenpack {

bool ContactHistory::lookup(std::int64_t id_i, std::int64_t id_j, double* s) const {
  s[0] = s[1] = s[2] = 0.0;
  // stored from the lower id; the other orientation is the exact negative
  const double sign = id_i < id_j ? 1.0 : -1.0;
  const std::int64_t lo = id_i < id_j ? id_i : id_j, hi = id_i < id_j ? id_j : id_i;
  if (lo < 0 || std::size_t(lo) + 1 >= offset.size()) return false;
  for (std::int64_t e = offset[lo]; e < offset[lo + 1]; ++e) {
    if (partner_id[e] == hi) {
      s[0] = sign * shear[3 * e]; s[1] = sign * shear[3 * e + 1]; s[2] = sign * shear[3 * e + 2];
      return std::size_t(e) < slid.size() && slid[e] != 0;
    }
  }
  return false;
}

namespace {

// Calls fn(j) for every candidate partner j > i within cutoff.
template <class Fn>
void for_each_candidate(const CellList& cells, const std::vector<Vec3>& ref,
                        const Box& box, double cut2, std::size_t i, Fn&& fn) {
  const Vec3 xi = ref[i];
  auto consider = [&](std::int32_t j) {
    if (std::size_t(j) <= i) return;
    const Vec3 d = box.min_image(xi, ref[j]);
    if (dot(d, d) < cut2) fn(j);
  };
  const int nc = cells.cells_per_side;
  if (nc < 3) {  // a cell would be its own neighbour several times: scan all
    for (std::size_t j = 0; j < ref.size(); ++j) consider(std::int32_t(j));
    return;
  }
  cells.for_each_near(cells.cell_of[i], consider);
}

// Sorts a short row by key (insertion sort: rows hold ~6-20 entries).
template <class Key>
void sort_row(std::int32_t* first, std::int32_t* last, Key key) {
  for (std::int32_t* a = first + 1; a < last; ++a) {
    const std::int32_t v = *a;
    const auto kv = key(v);
    std::int32_t* b = a;
    while (b > first && key(*(b - 1)) > kv) { *b = *(b - 1); --b; }
    *b = v;
  }
}

}  // namespace

void ContactList::build(const Particles& p, const std::vector<Vec3>& reference, const Box& box,
                        double cutoff, const ContactHistory& history, int threads, std::size_t owned) {
  const std::size_t n = p.size();
  const std::size_t no = std::min(n, owned);
  owned_ = std::int32_t(no);
  reference_.assign(reference.begin(), reference.end());
  cells_.build(reference_, box, cutoff);
  const double cut2 = cutoff * cutoff;

  count_.assign(n + 1, 0);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t i = 0; i < n; ++i) {
    std::int32_t c = 0;
    if (i >= no) { count_[i + 1] = 0; continue; }
    for_each_candidate(cells_, reference_, box, cut2, i, [&](std::int32_t) { ++c; });
    count_[i + 1] = c;
  }
  offset_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) offset_[i + 1] = offset_[i] + count_[i + 1];
  const std::size_t np = std::size_t(offset_[n]);
  partner_.resize(np);
  shear_.resize(3 * np);
  slid_.resize(np);

#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t i = 0; i < no; ++i) {
    std::int32_t k = offset_[i];
    for_each_candidate(cells_, reference_, box, cut2, i, [&](std::int32_t j) { partner_[k++] = j; });
    sort_row(&partner_[offset_[i]], &partner_[offset_[i + 1]], [](std::int32_t j) { return j; });
    for (k = offset_[i]; k < offset_[i + 1]; ++k) {
      double sk[3];
      slid_[k] = history.lookup(p.id[i], p.id[partner_[k]], sk) ? 1 : 0;
      for (int c = 0; c < 3; ++c) shear_[c * np + k] = sk[c];
    }
  }

  owner_.resize(np);
  meff_.resize(np);
  for (std::size_t i = 0; i < n; ++i)
    for (std::int32_t k = offset_[i]; k < offset_[i + 1]; ++k) {
      owner_[k] = std::int32_t(i);
      meff_[k] = HookeHistory::effective_mass(p.mass[i], p.mass[partner_[k]]);
    }

  // Blocks of a size fixed by N; each block's halo spans the partners beyond it.
  const std::size_t bs = block_size(n);
  blocks_.clear();
  std::int64_t pool = 0;
  for (std::size_t first = 0; first < n; first += bs) {
    ForceBlock b;
    b.first = std::int32_t(first);
    b.last = std::int32_t(std::min(n, first + bs));
    std::int32_t reach = b.last - 1;
    for (std::int32_t k = offset_[b.first]; k < offset_[b.last]; ++k)
      if (partner_[k] < owned_) reach = std::max(reach, partner_[k]);
    b.halo_first = b.last;
    b.halo_len = reach - b.last + 1;
    b.halo_at = pool;
    pool += b.halo_len;
    blocks_.push_back(b);
  }
  halo_.resize(std::size_t(6 * pool));
  halo_member_offset_.assign(blocks_.size() + 1, 0);
  halo_members_.clear();
  for (std::size_t t = 0; t < blocks_.size(); ++t) {
    const ForceBlock& b = blocks_[t];
    const std::size_t at = halo_members_.size();
    for (std::int32_t k = offset_[b.first]; k < offset_[b.last]; ++k)
      if (partner_[k] >= b.last && partner_[k] < owned_) halo_members_.push_back(partner_[k]);
    std::sort(halo_members_.begin() + std::ptrdiff_t(at), halo_members_.end());
    halo_members_.erase(std::unique(halo_members_.begin() + std::ptrdiff_t(at), halo_members_.end()), halo_members_.end());
    halo_member_offset_[t + 1] = std::int32_t(halo_members_.size());
  }
  incoming_offset_.assign(blocks_.size() + 1, 0);
  incoming_.clear();
  for (std::size_t t = 0; t < blocks_.size(); ++t) {
    for (std::size_t s = 0; s < t; ++s) {
      const ForceBlock& b = blocks_[s];
      if (b.halo_len > 0 && b.halo_first < blocks_[t].last && b.halo_first + b.halo_len > blocks_[t].first)
        incoming_.push_back(std::int32_t(s));
    }
    incoming_offset_[t + 1] = std::int32_t(incoming_.size());
  }
  ++builds_;
}

void ContactList::history(const Particles& p, ContactHistory& h) const {
  const std::size_t n = p.size();
  h.offset.assign(n + 1, 0);
  // an entry for every pair with a history or the flag: a contact at the
  // limit with zero shear (F_t = 0, only damping) keeps its flag too
  auto nonzero = [&](std::int32_t k) {
    return shear(k, 0) != 0.0 || shear(k, 1) != 0.0 || shear(k, 2) != 0.0 || slid_[k] != 0;
  };
  auto lower = [&](std::int32_t k) { return std::min(p.id[owner_[k]], p.id[partner_[k]]); };
  const std::size_t np = pair_count();
  for (std::size_t k = 0; k < np; ++k)
    if (nonzero(std::int32_t(k))) ++h.offset[lower(std::int32_t(k)) + 1];
  for (std::size_t i = 0; i < n; ++i) h.offset[i + 1] += h.offset[i];
  h.partner_id.resize(std::size_t(h.offset[n]));
  h.shear.resize(3 * h.partner_id.size());
  h.slid.resize(h.partner_id.size());
  count_.assign(n, 0);  // fill cursor per row
  for (std::size_t k = 0; k < np; ++k) {
    if (!nonzero(std::int32_t(k))) continue;
    const std::int64_t a = p.id[owner_[k]], b = p.id[partner_[k]];
    const std::int64_t lo = std::min(a, b);
    const double sign = a < b ? 1.0 : -1.0;
    const std::int64_t e = h.offset[lo] + count_[lo]++;
    h.partner_id[e] = std::max(a, b);
    for (int c = 0; c < 3; ++c) h.shear[3 * e + c] = sign * shear(k, c);
    h.slid[e] = slid_[k];
  }
}

}  // namespace greenpack
