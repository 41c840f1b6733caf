#include "dem/contact_list.hpp"

#include <algorithm>

#include "dem/hooke_history.hpp"

namespace greenpack {

void ContactHistory::lookup(std::int64_t id_i, std::int64_t id_j, double* s) const {
  s[0] = s[1] = s[2] = 0.0;
  if (id_i < 0 || std::size_t(id_i) + 1 >= offset.size()) return;
  for (std::int64_t e = offset[id_i]; e < offset[id_i + 1]; ++e) {
    if (partner_id[e] == id_j) {
      s[0] = shear[3 * e]; s[1] = shear[3 * e + 1]; s[2] = shear[3 * e + 2];
      return;
    }
  }
}

namespace {

// Calls fn(j) for every candidate partner j of i with id[j] > id[i] within cutoff.
template <class Fn>
void for_each_candidate(const CellList& cells, const std::vector<Vec3>& ref, const Particles& p,
                        const Box& box, double cut2, std::size_t i, Fn&& fn) {
  const Vec3 xi = ref[i];
  const std::int64_t idi = p.id[i];
  auto consider = [&](std::int32_t j) {
    if (p.id[j] <= idi) return;
    const Vec3 d = box.min_image(xi, ref[j]);
    if (dot(d, d) < cut2) fn(j);
  };
  const int nc = cells.cells_per_side;
  if (nc < 3) {  // a cell would be its own neighbour several times: scan all
    for (std::size_t j = 0; j < ref.size(); ++j) consider(std::int32_t(j));
    return;
  }
  const int c = cells.cell_of[i];
  const int cx = c % nc, cy = (c / nc) % nc, cz = c / (nc * nc);
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int k = cells.cell_index((cx + dx + nc) % nc, (cy + dy + nc) % nc, (cz + dz + nc) % nc);
        for (std::int32_t m = cells.start[k]; m < cells.start[k + 1]; ++m) consider(cells.members[m]);
      }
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
                        double cutoff, const ContactHistory& history) {
  const std::size_t n = p.size();
  reference_.assign(reference.begin(), reference.end());
  cells_.build(reference_, box, cutoff);
  const double cut2 = cutoff * cutoff;

  count_.assign(n + 1, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::int32_t c = 0;
    for_each_candidate(cells_, reference_, p, box, cut2, i, [&](std::int32_t) { ++c; });
    count_[i + 1] = c;
  }
  offset_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) offset_[i + 1] = offset_[i] + count_[i + 1];
  const std::size_t np = std::size_t(offset_[n]);
  partner_.resize(np);
  shear_.resize(3 * np);
  pair_force_.assign(6 * np, 0.0);

#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::int32_t k = offset_[i];
    for_each_candidate(cells_, reference_, p, box, cut2, i, [&](std::int32_t j) { partner_[k++] = j; });
    sort_row(&partner_[offset_[i]], &partner_[offset_[i + 1]], [&](std::int32_t j) { return p.id[j]; });
    for (k = offset_[i]; k < offset_[i + 1]; ++k) {
      double sk[3];
      history.lookup(p.id[i], p.id[partner_[k]], sk);
      for (int c = 0; c < 3; ++c) shear_[c * np + k] = sk[c];
    }
  }

  // Gather rows: each particle's pairs, ordered by partner id.
  gather_offset_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::int32_t k = offset_[i]; k < offset_[i + 1]; ++k) {
      ++gather_offset_[i + 1];
      ++gather_offset_[partner_[k] + 1];
    }
  for (std::size_t i = 0; i < n; ++i) gather_offset_[i + 1] += gather_offset_[i];
  gather_.resize(2 * np);
  count_.assign(gather_offset_.begin(), gather_offset_.end());  // fill cursors
  for (std::size_t i = 0; i < n; ++i)
    for (std::int32_t k = offset_[i]; k < offset_[i + 1]; ++k) {
      gather_[count_[i]++] = 2 * k;
      gather_[count_[partner_[k]]++] = 2 * k + 1;
    }
  owner_.resize(np);
  meff_.resize(np);
  for (std::size_t i = 0; i < n; ++i)
    for (std::int32_t k = offset_[i]; k < offset_[i + 1]; ++k) {
      owner_[k] = std::int32_t(i);
      meff_[k] = HookeHistory::effective_mass(p.mass[i], p.mass[partner_[k]]);
    }
#pragma omp parallel for schedule(static)
  for (std::size_t q = 0; q < n; ++q) {
    sort_row(&gather_[gather_offset_[q]], &gather_[gather_offset_[q + 1]], [&](std::int32_t e) {
      const std::int32_t k = e >> 1;
      return p.id[(e & 1) ? owner_[k] : partner_[k]];
    });
  }
  ++builds_;
}

void ContactList::history(const Particles& p, ContactHistory& h) const {
  const std::size_t n = p.size();
  h.offset.assign(n + 1, 0);
  auto nonzero = [&](std::int32_t k) { return shear(k, 0) != 0.0 || shear(k, 1) != 0.0 || shear(k, 2) != 0.0; };
  for (std::size_t i = 0; i < n && i + 1 < offset_.size(); ++i)
    for (std::int32_t k = offset_[i]; k < offset_[i + 1]; ++k)
      if (nonzero(k)) ++h.offset[p.id[i] + 1];
  for (std::size_t i = 0; i < n; ++i) h.offset[i + 1] += h.offset[i];
  h.partner_id.resize(std::size_t(h.offset[n]));
  h.shear.resize(3 * h.partner_id.size());
  for (std::size_t i = 0; i < n && i + 1 < offset_.size(); ++i) {
    std::int64_t e = h.offset[p.id[i]];
    for (std::int32_t k = offset_[i]; k < offset_[i + 1]; ++k)
      if (nonzero(k)) {
        h.partner_id[e] = p.id[partner_[k]];
        for (int c = 0; c < 3; ++c) h.shear[3 * e + c] = shear(k, c);
        ++e;
      }
  }
}

}  // namespace greenpack
