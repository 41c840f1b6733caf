#include "perturb/sliding_record.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "perturb/apparent_force.hpp"

namespace greenpack {
namespace {

using Pair = std::pair<std::int64_t, std::int64_t>;

// the source's pairs with their weights, sorted and unique; COUNT: how many contacts it stands for
struct WeightedPair {
  Pair pair;
  std::uint32_t weight;
  bool operator<(const WeightedPair& o) const { return pair < o.pair; }
};
std::vector<WeightedPair> sorted_pairs(const WeightedContactSource& cs, std::size_t* count) {
  std::vector<WeightedPair> out;
  *count = 0;
  cs([&](const ContactRecord& c, std::uint32_t w) {
    out.push_back({{std::min(c.id_i, c.id_j), std::max(c.id_i, c.id_j)}, w});
    *count += w;
  });
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end(), [](const WeightedPair& a, const WeightedPair& b) { return a.pair == b.pair; }),
            out.end());
  return out;
}
// The radial shells of slid_fraction and tangential_change_per_shell, as the angular scan bins:
// index floor(radius / width). A radius is a minimum-image distance (at most the half diagonal);
// the guard keeps a corrupt one from becoming an index beyond any vector (false: no shell).
bool shell_of(double radius, double width, std::size_t* index) {
  if (!(radius >= 0 && radius < 1e9 * width)) return false;
  *index = std::size_t(radius / width);
  return true;
}
// the index whose centre is (i + 1/2) w, if a table of COUNT shells has it
bool shell_at_centre(double centre, double width, std::size_t count, std::size_t* index) {
  const long i = std::lround(centre / width - 0.5);
  if (i < 0 || std::size_t(i) >= count) return false;
  *index = std::size_t(i);
  return true;
}

// the contacts of a whose pairs are not in b (both sorted, unique)
std::size_t count_missing(const std::vector<WeightedPair>& a, const std::vector<WeightedPair>& b) {
  std::size_t n = 0;
  auto ib = b.begin();
  for (const WeightedPair& p : a) {
    while (ib != b.end() && ib->pair < p.pair) ++ib;
    if (ib == b.end() || ib->pair != p.pair) n += p.weight;
  }
  return n;
}

}  // namespace

namespace {

// a contact's tangential force and normal magnitude, oriented from the lower id to the higher
struct PairForce {
  Pair pair;
  double ft[3];
  float fn;
};
PairForce pair_force(const ContactRecord& c) {
  const double s = c.id_i < c.id_j ? 1.0 : -1.0;  // the force on the lower id from the higher
  const Vec3 t = (c.force - c.normal_force) * s;
  return {{std::min(c.id_i, c.id_j), std::max(c.id_i, c.id_j)}, {t.x, t.y, t.z}, float(norm(c.normal_force))};
}

// Adds W * (f . r_hat on the outer particle) of contact C to F_rad at every sample radius
// R = k * step it crosses (min(|r_i|, |r_j|) < R <= max, as "one centre inside R, the other not"),
// its centres seen from c0 as measure_apparent_force sees them.
void add_radial_force(std::vector<double>& acc, const ContactRecord& c, double w, Vec3 c0, const Box& box) {
  const double step = SlidingRecord::radial_force_step;
  const auto [ri, rj, di, dj] = about_centre(c, c0, box);
  if (di == dj) return;
  const bool i_inner = di < dj;
  const Vec3 r_out = i_inner ? rj : ri;
  const Vec3 f_out = i_inner ? -c.force : c.force;  // c.force acts on i
  const double f = w * dot(f_out, r_out) / norm(r_out);
  const double lo = std::min(di, dj), hi = std::max(di, dj);
  if (!(hi < 1e9)) return;
  const std::size_t k0 = std::size_t(std::floor(lo / step)) + 1, k1 = std::size_t(std::floor(hi / step));
  if (k1 >= acc.size()) acc.resize(k1 + 1, 0.0);
  for (std::size_t k = k0; k <= k1; ++k)
    if (double(k) * step > lo && double(k) * step <= hi) acc[k] += f;
}

}  // namespace

SlidingRecord sliding_record(const ContactSource& initial, const ContactSource& final_state, Vec3 c0, const Box& box, bool with_forces) {
  SlidingRecord r = sliding_record(weighted(initial), weighted(final_state), c0, box, with_forces);
  r.weight.clear();  // every entry 1
  r.slid_weight.clear();
  return r;
}

SlidingRecord sliding_record(const WeightedContactSource& initial, const WeightedContactSource& final_state, Vec3 c0,
                             const Box& box, bool with_forces, const SymmetryGroup* group) {
  SlidingRecord r;
  if (group) r.images = group->ops;
  std::vector<PairForce> before;
  if (with_forces) {
    initial([&](const ContactRecord& c, std::uint32_t) { before.push_back(pair_force(c)); });
    std::sort(before.begin(), before.end(), [](const PairForce& a, const PairForce& b) { return a.pair < b.pair; });
  }
  {
    const std::vector<WeightedPair> a = sorted_pairs(initial, &r.contacts_initial), b = sorted_pairs(final_state, &r.contacts_final);
    r.opened = count_missing(a, b);
    r.closed = count_missing(b, a);
  }
  std::vector<std::pair<double, std::uint32_t>> slid;
  std::vector<double> radial_initial;
  initial([&](const ContactRecord& c, std::uint32_t w) { add_radial_force(radial_initial, c, double(w), c0, box); });
  final_state([&](const ContactRecord& c, std::uint32_t w) {
    add_radial_force(r.radial_force, c, double(w), c0, box);
    // xj is j's image nearest i: the midpoint of the branch, then its image nearest c0
    const Vec3 mid = (c.xi + c.xj) * 0.5;
    const Vec3 u = box.min_image(mid, c0);
    const double d = norm(u);
    r.radius.push_back(d);
    r.midpoint.push_back(u);
    r.slid_flag.push_back(c.slid ? 1 : 0);
    r.weight.push_back(w);
    if (c.slid) slid.push_back({d, w});
    if (with_forces) {
      const PairForce now = pair_force(c);
      const auto it = std::lower_bound(before.begin(), before.end(), now.pair, [](const PairForce& a, const Pair& p) { return a.pair < p; });
      const bool found = it != before.end() && it->pair == now.pair;
      const float nan = std::numeric_limits<float>::quiet_NaN();
      float dt = nan;
      if (found) {
        const double a = now.ft[0] - it->ft[0], b = now.ft[1] - it->ft[1], e = now.ft[2] - it->ft[2];
        dt = float(std::sqrt(a * a + b * b + e * e));
      }
      r.tangential_change.push_back(dt);
      r.normal_initial.push_back(found ? it->fn : nan);
    }
  });
  if (radial_initial.size() > r.radial_force.size()) r.radial_force.resize(radial_initial.size(), 0.0);
  for (std::size_t k = 0; k < radial_initial.size(); ++k) r.radial_force[k] -= radial_initial[k];
  std::sort(slid.begin(), slid.end());
  r.slid = 0;
  for (const auto& [d, w] : slid) r.slid_radius.push_back(d), r.slid_weight.push_back(w), r.slid += w;
  r.R_s = slid_radius_quantile(r, 9, 10);
  r.R_s50 = slid_radius_quantile(r, 1, 2);
  return r;
}

void mark_slid_not_recorded(SlidingRecord& r, const std::string& why) {
  r.slid_not_recorded = why.empty() ? "not recorded" : why;
  r.slid = 0;
  r.R_s = r.R_s50 = std::numeric_limits<double>::quiet_NaN();
  std::fill(r.slid_flag.begin(), r.slid_flag.end(), std::uint8_t(0));
  r.slid_radius.clear();
  r.slid_weight.clear();
}

double slid_radius_quantile(const SlidingRecord& r, std::size_t num, std::size_t den) {
  if (!r.slid_not_recorded.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t n = r.slid_weight.empty() ? r.slid_radius.size() : r.slid;
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t k = std::max<std::size_t>(1, (num * n + den - 1) / den);  // ceil(n num / den), exact
  // the k-th smallest slid radius, each entry counted by its weight
  std::size_t seen = 0;
  for (std::size_t e = 0; e < r.slid_radius.size(); ++e) {
    seen += r.slid_weight.empty() ? 1 : r.slid_weight[e];
    if (seen >= k) return r.slid_radius[e];
  }
  return r.slid_radius.back();
}

std::vector<double> slid_fraction(const SlidingRecord& r, const std::vector<double>& shell_centres, double width) {
  // contacts and slid contacts per shell index floor(radius / width), as the angular scan bins
  std::vector<std::size_t> all, slid;
  std::size_t i = 0;
  for (std::size_t k = 0; k < r.radius.size(); ++k) {
    if (!shell_of(r.radius[k], width, &i)) continue;
    if (i >= all.size()) all.resize(i + 1, 0), slid.resize(i + 1, 0);
    const std::size_t w = r.weight.empty() ? 1 : r.weight[k];
    all[i] += w;
    slid[i] += w * r.slid_flag[k];
  }
  std::vector<double> out;
  out.reserve(shell_centres.size());
  for (double centre : shell_centres) {
    const bool any = shell_at_centre(centre, width, all.size(), &i) && all[i] > 0;
    out.push_back(any && r.slid_not_recorded.empty() ? double(slid[i]) / double(all[i]) : std::numeric_limits<double>::quiet_NaN());
  }
  return out;
}

namespace {

// the row of RhoZBins that offset U falls in, if any (the field's binning, response_field.cpp's histogram_pass)
bool rho_z_bin(Vec3 u, const RhoZBins& b, std::size_t* row) {
  // (a wedge row's images on that plane have both signs of u_z, the full box's contacts either)
  const bool lower = u.z < 0 || (b.length > 0 && u.z >= 0.5 * b.length - 1e-9);
  if (b.half >= 0 && (lower ? 1 : 0) != b.half) return false;
  const double rho = std::sqrt(u.x * u.x + u.y * u.y), depth = std::fabs(u.z);
  // (compared as doubles first: a corrupt offset must not become an index)
  if (!(rho / b.width < b.nrho && depth / b.width + 0.5 < b.nz)) return false;
  *row = std::size_t(int(rho / b.width)) * std::size_t(b.nz) + std::size_t(int(depth / b.width + 0.5));
  return true;
}

}  // namespace

void contacts_per_rho_z_bin(const SlidingRecord& r, const RhoZBins& b, std::vector<double>* contacts, std::vector<double>* slid) {
  const std::size_t n = std::size_t(std::max(b.nrho, 0)) * std::size_t(std::max(b.nz, 0));
  // counted in 1/|G| of a contact: integers, so that the counts are exact
  std::vector<std::uint64_t> all(n, 0), hit(n, 0);
  const std::vector<SymOp> identity(1);
  const std::vector<SymOp>& ops = r.images.empty() ? identity : r.images;
  std::size_t k = 0;
  for (std::size_t e = 0; e < r.midpoint.size() && b.width > 0; ++e) {
    const std::uint64_t w = r.weight.empty() ? 1 : r.weight[e];
    for (const SymOp& g : ops)
      if (rho_z_bin(g.apply(r.midpoint[e]), b, &k)) all[k] += w, hit[k] += w * r.slid_flag[e];
  }
  const double order = double(ops.size());
  contacts->assign(n, 0.0);
  slid->assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) (*contacts)[i] = double(all[i]) / order, (*slid)[i] = double(hit[i]) / order;
  if (!r.slid_not_recorded.empty()) slid->assign(n, std::numeric_limits<double>::quiet_NaN());
}

void tangential_change_per_shell(const SlidingRecord& r, const std::vector<double>& shell_centres, double width,
                                 std::vector<double>* tangential_change, std::vector<double>* over_normal,
                                 std::vector<double>* over_normal_max) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  tangential_change->assign(shell_centres.size(), nan);
  over_normal->assign(shell_centres.size(), nan);
  over_normal_max->assign(shell_centres.size(), nan);
  if (r.tangential_change.size() != r.radius.size()) return;  // no forces recorded
  std::vector<double> sum_t, sum_q, max_q;
  std::vector<std::size_t> n_t, n_q;
  std::size_t i = 0;
  for (std::size_t k = 0; k < r.radius.size(); ++k) {
    const double dt = r.tangential_change[k];
    if (!std::isfinite(dt) || !shell_of(r.radius[k], width, &i)) continue;
    if (i >= n_t.size()) sum_t.resize(i + 1, 0.0), sum_q.resize(i + 1, 0.0), max_q.resize(i + 1, 0.0), n_t.resize(i + 1, 0), n_q.resize(i + 1, 0);
    const std::size_t w = r.weight.empty() ? 1 : r.weight[k];  // (1.0 * x is x exactly)
    sum_t[i] += double(w) * dt, n_t[i] += w;
    if (r.normal_initial[k] > 0) {
      const double q = dt / r.normal_initial[k];
      sum_q[i] += double(w) * q, n_q[i] += w;
      max_q[i] = std::max(max_q[i], q);
    }
  }
  for (std::size_t s = 0; s < shell_centres.size(); ++s) {
    if (!shell_at_centre(shell_centres[s], width, n_t.size(), &i)) continue;
    if (n_t[i]) (*tangential_change)[s] = sum_t[i] / double(n_t[i]);
    if (n_q[i]) (*over_normal)[s] = sum_q[i] / double(n_q[i]), (*over_normal_max)[s] = max_q[i];
  }
}

}  // namespace greenpack
