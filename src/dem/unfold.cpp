#include "dem/unfold.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace greenpack {

namespace {

void check(const System& s, const WedgeSetup& w) {
  if (!s.is_wedge()) throw Error("unfold: not a symmetry-reduced run");
  if (s.owned_count() != w.owned.size()) throw Error("unfold: the wedge setup does not match the run");
}

// (owner, element) of an engine id: owned ids are 0..R-1, images R + owner * G + g
std::pair<std::int64_t, int> decode(std::int64_t id, std::int64_t R, std::int64_t G) {
  if (id < R) return {id, 0};
  return {(id - R) / G, int((id - R) % G)};
}

}  // namespace

std::int64_t full_box_id(const System& s, const WedgeSetup& w, std::int64_t engine_id) {
  const std::int64_t R = std::int64_t(s.owned_count()), G = std::int64_t(w.orbits.order);
  const auto [o, g] = decode(engine_id, R, G);
  return w.orbits.id(std::size_t(o), std::size_t(g));
}

Particles unfold_particles(const System& s, const WedgeSetup& w) {
  check(s, w);
  const WedgeGeometry& geo = s.wedge()->geometry;
  const std::size_t G = w.orbits.order;
  const std::size_t n = w.orbits.particles;
  const Particles& p = s.particles();
  const Box& box = s.box();
  Particles out;
  out.resize(n);
  std::vector<char> done(n, 0);
  for (std::size_t k = 0; k < s.owned_count(); ++k) {
    for (std::size_t g = 0; g < G; ++g) {
      const std::int64_t fid = w.orbits.id(k, g);
      if (done[std::size_t(fid)]) continue;
      done[std::size_t(fid)] = 1;
      const SymOp& op = geo.group.ops[g];
      const std::size_t q = std::size_t(fid);
      const Vec3 x = geo.c0 + op.apply(p.position[k] - geo.c0);
      out.position[q] = {box.wrap(x.x), box.wrap(x.y), box.wrap(x.z)};
      out.velocity[q] = op.apply(p.velocity[k]);
      out.omega[q] = op.apply_axial(p.omega[k]);
      out.force[q] = op.apply(p.force[k]);
      out.torque[q] = op.apply_axial(p.torque[k]);
      out.radius[q] = p.radius[k];
      out.mass[q] = p.mass[k];
      out.id[q] = fid;
    }
  }
  for (std::size_t q = 0; q < n; ++q)
    if (!done[q]) throw Error("unfold: particle " + std::to_string(q) + " is in no orbit (internal error)");
  return out;
}

WedgeParticles::WedgeParticles(const System& s, const WedgeSetup& w)
    : member_(w.orbits.member),
      coset_offset_(s.wedge() ? s.wedge()->coset_offset : std::vector<std::int32_t>()),
      coset_ops_(s.wedge() ? s.wedge()->coset_ops : std::vector<std::int32_t>()),
      group_(s.wedge() ? s.wedge()->geometry.group : SymmetryGroup::make(SymmetryKind::full)),
      c0_(s.wedge() ? s.wedge()->geometry.c0 : Vec3{}),
      box_(s.box()),
      count_(w.orbits.particles),
      order_(w.orbits.order) {
  check(s, w);
  const Particles& p = s.particles();
  owned_.resize(s.owned_count());
  for (std::size_t k = 0; k < s.owned_count(); ++k) {
    owned_.position[k] = p.position[k], owned_.velocity[k] = p.velocity[k], owned_.omega[k] = p.omega[k];
    owned_.force[k] = p.force[k], owned_.torque[k] = p.torque[k];
    owned_.radius[k] = p.radius[k], owned_.mass[k] = p.mass[k], owned_.id[k] = p.id[k];
  }
}

// The distinct images of k are g . k for the identity and k's coset representatives (the
// other elements of a coset map k onto the same particle).
template <class F>
void WedgeParticles::images(std::size_t k, F&& f) const {
  f((*member_)[k * order_], 0);
  for (std::int32_t c = coset_offset_[k]; c < coset_offset_[k + 1]; ++c) {
    const int g = coset_ops_[std::size_t(c)];
    f((*member_)[k * order_ + std::size_t(g)], g);
  }
}

ParticleRecord WedgeParticles::record(std::size_t k, int g, std::int64_t id) const {
  const SymOp& op = group_.ops[std::size_t(g)];
  ParticleRecord r;
  r.id = id;
  const Vec3 x = c0_ + op.apply(owned_.position[k] - c0_);
  r.position = {box_.wrap(x.x), box_.wrap(x.y), box_.wrap(x.z)};
  r.velocity = op.apply(owned_.velocity[k]);
  r.omega = op.apply_axial(owned_.omega[k]);
  r.force = op.apply(owned_.force[k]);
  r.torque = op.apply_axial(owned_.torque[k]);
  r.radius = owned_.radius[k];
  r.mass = owned_.mass[k];
  return r;
}

std::optional<ParticleRecord> WedgeParticles::find(std::int64_t id) const {
  std::optional<ParticleRecord> out;
  for (std::size_t k = 0; k < owned_.size() && !out; ++k)
    images(k, [&](std::int64_t i, int g) {
      if (i == id && !out) out = record(k, g, i);
    });
  return out;
}

void WedgeParticles::for_each(const ParticleVisitor& f) const {
  for (std::size_t k = 0; k < owned_.size(); ++k) images(k, [&](std::int64_t id, int g) { f(record(k, g, id)); });
}

void WedgeParticles::for_each_pair(const WedgeParticles& a, const WedgeParticles& b,
                                   const std::function<void(const ParticleRecord&, const ParticleRecord&)>& f) {
  if (a.owned_.size() != b.owned_.size() || (a.member_ != b.member_ && *a.member_ != *b.member_))
    throw Error("unfold: two states of different wedge setups (internal error)");
  for (std::size_t k = 0; k < a.owned_.size(); ++k)
    a.images(k, [&](std::int64_t id, int g) { f(a.record(k, g, id), b.record(k, g, id)); });
}

Particles WedgeParticles::unfolded() const {
  Particles out;
  out.resize(count_);
  std::vector<char> done(count_, 0);
  for_each([&](const ParticleRecord& r) {
    const std::size_t q = std::size_t(r.id);
    if (done[q]) throw Error("unfold: particle " + std::to_string(q) + " generated twice (internal error)");
    done[q] = 1;
    out.position[q] = r.position, out.velocity[q] = r.velocity, out.omega[q] = r.omega;
    out.force[q] = r.force, out.torque[q] = r.torque;
    out.radius[q] = r.radius, out.mass[q] = r.mass, out.id[q] = r.id;
  });
  for (std::size_t q = 0; q < count_; ++q)
    if (!done[q]) throw Error("unfold: particle " + std::to_string(q) + " is in no orbit (internal error)");
  return out;
}

WedgeContacts::WedgeContacts(const System& s, const WedgeSetup& w)
    : rows_(contact_forces(s)),
      member_(w.orbits.member),
      coset_offset_(s.wedge() ? s.wedge()->coset_offset : std::vector<std::int32_t>()),
      coset_ops_(s.wedge() ? s.wedge()->coset_ops : std::vector<std::int32_t>()),
      group_(s.wedge() ? s.wedge()->geometry.group : SymmetryGroup::make(SymmetryKind::full)),
      c0_(s.wedge() ? s.wedge()->geometry.c0 : Vec3{}),
      box_(s.box()),
      owned_(std::int64_t(s.owned_count())),
      order_(std::int64_t(w.orbits.order)) {
  check(s, w);
  for_each([this](const ContactRecord&) { ++count_; });
}

// Every full-box contact {a, b}, a < b, is generated once: a is g . k for one owned k and one
// coset representative g of k's stabiliser (the other elements of the coset map k's contacts
// onto the same ones), and the contact is g applied to one contact of k seen from k -- each
// wedge contact seen from its owner and, when its partner is owned too, from the partner.
template <class F>
void WedgeContacts::each_row(F&& f) const {
  const std::int64_t R = owned_, G = order_;
  const std::vector<std::int64_t>& member = *member_;
  std::vector<ContactRecord> made;
  made.reserve(std::size_t(2 * G));
  auto emit = [&](std::int64_t k, std::int64_t partner, Vec3 xk, Vec3 xp, Vec3 force, Vec3 fn, bool slid) {
    const auto [o, h] = decode(partner, R, G);
    auto one = [&](int g) {
      const std::int64_t a = member[std::size_t(k * G + g)];
      const std::int64_t b = member[std::size_t(o * G + group_.compose(g, h))];
      if (!(a < b)) return;  // generated from b's side (or not a pair)
      const SymOp& op = group_.ops[std::size_t(g)];
      ContactRecord r;
      r.id_i = a;
      r.id_j = b;
      const Vec3 x = c0_ + op.apply(xk - c0_);
      r.xi = {box_.wrap(x.x), box_.wrap(x.y), box_.wrap(x.z)};
      r.xj = r.xi + op.apply(xp - xk);
      r.force = op.apply(force);
      r.normal_force = op.apply(fn);
      r.slid = slid;
      made.push_back(r);
    };
    one(0);
    for (std::int32_t c = coset_offset_[std::size_t(k)]; c < coset_offset_[std::size_t(k) + 1]; ++c) one(coset_ops_[std::size_t(c)]);
  };
  for (const ContactRecord& c : rows_) {
    const auto [oi, hi] = decode(c.id_i, R, G);
    if (hi != 0) throw Error("unfold: a contact row of an image particle (internal error)");
    made.clear();
    emit(oi, c.id_j, c.xi, c.xj, c.force, c.normal_force, c.slid);
    if (c.id_j < R) emit(c.id_j, c.id_i, c.xj, c.xi, -c.force, -c.normal_force, c.slid);
    f(made);
  }
}

void WedgeContacts::for_each(const ContactVisitor& f) const {
  each_row([&](const std::vector<ContactRecord>& made) {
    for (const ContactRecord& r : made) f(r);
  });
}

void WedgeContacts::for_each_weighted(const WeightedContactVisitor& f) const {
  each_row([&](const std::vector<ContactRecord>& made) {
    if (made.empty()) return;
    std::size_t lowest = 0;
    for (std::size_t k = 1; k < made.size(); ++k)
      if (in_pair_order(made[k], made[lowest])) lowest = k;
    f(made[lowest], std::uint32_t(made.size()));
  });
}

std::vector<ContactRecord> WedgeContacts::unfolded() const {
  std::vector<ContactRecord> all;
  all.reserve(count_);
  for_each([&](const ContactRecord& r) { all.push_back(r); });
  std::sort(all.begin(), all.end(), in_pair_order);
  for (std::size_t k = 1; k < all.size(); ++k)
    if (all[k].id_i == all[k - 1].id_i && all[k].id_j == all[k - 1].id_j)
      throw Error("unfold: contact " + std::to_string(all[k].id_i) + "-" + std::to_string(all[k].id_j) +
                  " generated twice (internal error)");
  return all;
}

std::vector<ContactRecord> unfold_contacts(const System& s, const WedgeSetup& w) { return WedgeContacts(s, w).unfolded(); }

}  // namespace greenpack
