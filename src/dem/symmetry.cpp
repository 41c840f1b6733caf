#include "dem/symmetry.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <unordered_map>

namespace greenpack {

const char* symmetry_name(SymmetryKind k) {
  switch (k) {
    case SymmetryKind::full: return "full";
    case SymmetryKind::octant: return "octant";
    case SymmetryKind::cubic: return "cubic";
  }
  return "full";
}

SymmetryKind parse_symmetry(const std::string& name) {
  if (name == "full") return SymmetryKind::full;
  if (name == "octant") return SymmetryKind::octant;
  if (name == "cubic") return SymmetryKind::cubic;
  throw Error("packing.symmetry: \"" + name + "\" is not allowed; allowed: \"auto\" \"full\" \"cubic\" \"octant\"");
}

std::string SymOp::str() const {
  static const char* axis = "xyz";
  std::string s = "(";
  for (int a = 0; a < 3; ++a) {
    if (a) s += ", ";
    if (sign[a] < 0) s += "-";
    s += axis[perm[a]];
  }
  return s + ")";
}

SymmetryGroup SymmetryGroup::make(SymmetryKind kind) {
  SymmetryGroup g;
  g.kind = kind;
  std::vector<std::array<int, 3>> perms;
  if (kind == SymmetryKind::cubic)
    perms = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  else
    perms = {{0, 1, 2}};
  const int nsign = kind == SymmetryKind::full ? 1 : 8;
  for (const auto& pm : perms) {
    // parity of the permutation: count inversions
    int inv = 0;
    for (int a = 0; a < 3; ++a)
      for (int b = a + 1; b < 3; ++b) inv += pm[a] > pm[b];
    for (int s = 0; s < nsign; ++s) {
      SymOp op;
      op.perm = pm;
      op.sign = {(s & 1) ? -1 : 1, (s & 2) ? -1 : 1, (s & 4) ? -1 : 1};
      op.det = ((inv % 2) ? -1 : 1) * op.sign[0] * op.sign[1] * op.sign[2];
      g.ops.push_back(op);
    }
  }
  const std::size_t n = g.ops.size();
  auto same = [](const SymOp& a, const SymOp& b) { return a.perm == b.perm && a.sign == b.sign; };
  g.mul.resize(n * n);
  g.inv.resize(n);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      // (a o b)(u)_k = sign_a[k] (b u)[perm_a[k]] = sign_a[k] sign_b[perm_a[k]] u[perm_b[perm_a[k]]]
      SymOp c;
      for (int k = 0; k < 3; ++k) {
        c.perm[k] = g.ops[b].perm[g.ops[a].perm[k]];
        c.sign[k] = g.ops[a].sign[k] * g.ops[b].sign[g.ops[a].perm[k]];
      }
      std::size_t found = n;
      for (std::size_t e = 0; e < n; ++e)
        if (same(g.ops[e], c)) { found = e; break; }
      if (found == n) throw Error("symmetry: the group is not closed (internal error)");
      g.mul[a * n + b] = std::uint8_t(found);
      if (found == 0) g.inv[a] = std::uint8_t(b);
    }
  return g;
}

WedgeGeometry::WedgeGeometry(SymmetryKind kind, const Box& b, Vec3 centre, double tolerance)
    : group(SymmetryGroup::make(kind)), box(b), c0(centre), tol(tolerance) {}

Vec3 WedgeGeometry::offset(Vec3 x) const {
  Vec3 u = box.min_image(x, c0);
  const double L = box.length;
  if (u.x < -0.25 * L) u.x += L;
  if (u.y < -0.25 * L) u.y += L;
  if (u.z < -0.25 * L) u.z += L;
  return u;
}

Vec3 WedgeGeometry::canonical(Vec3 u) const {
  if (group.kind == SymmetryKind::full) return u;
  const double L = box.length;
  double c[3] = {u.x, u.y, u.z};
  for (double& v : c) {
    v -= L * std::round(v / L);  // (-L/2, L/2]
    v = std::fabs(v);            // a mirror (about 0 or, composed with the period, about L/2)
  }
  if (group.kind == SymmetryKind::cubic) std::sort(c, c + 3, [](double a, double b) { return a > b; });
  return {c[0], c[1], c[2]};
}

bool WedgeGeometry::contains(Vec3 u, double m) const {
  const double h = 0.5 * box.length;
  if (group.kind == SymmetryKind::full) return true;
  if (group.kind == SymmetryKind::octant)
    return u.x >= -m && u.y >= -m && u.z >= -m && u.x <= h + m && u.y <= h + m && u.z <= h + m;
  const double m2 = std::sqrt(2.0) * m;
  return u.z >= -m && u.y - u.z >= -m2 && u.x - u.y >= -m2 && u.x <= h + m;
}

double WedgeGeometry::outside(Vec3 u) const {
  const double h = 0.5 * box.length;
  if (group.kind == SymmetryKind::full) return 0;
  if (group.kind == SymmetryKind::octant)
    return std::max({0.0, -u.x, -u.y, -u.z, u.x - h, u.y - h, u.z - h});
  const double r = 1.0 / std::sqrt(2.0);
  return std::max({0.0, -u.z, (u.z - u.y) * r, (u.y - u.x) * r, u.x - h});
}

bool WedgeGeometry::same_point(Vec3 a, Vec3 b) const {
  const Vec3 d = box.min_image(a, b);
  return std::fabs(d.x) <= tol && std::fabs(d.y) <= tol && std::fabs(d.z) <= tol;
}

std::vector<int> WedgeGeometry::stabiliser(Vec3 u) const {
  std::vector<int> s;
  for (std::size_t g = 0; g < group.order(); ++g)
    if (same_point(group.ops[g].apply(u), u)) s.push_back(int(g));
  return s;
}

std::vector<int> WedgeGeometry::coset_representatives(Vec3 u) const { return coset_representatives(stabiliser(u)); }

std::vector<int> WedgeGeometry::coset_representatives(const std::vector<int>& S) const {
  // g u = h u exactly when h is in the coset g S (S the stabiliser): g is its coset's lowest
  // element when no g s (s in S) has a lower index -- O(G |S|), not a comparison of G images
  std::vector<int> reps;
  for (std::size_t g = 0; g < group.order(); ++g) {
    bool lowest = true;
    for (int s : S)
      if (group.compose(int(g), s) < int(g)) { lowest = false; break; }
    if (lowest) reps.push_back(int(g));
  }
  return reps;
}

namespace {

// Finds particles by position in the periodic box (within tol).
class PointIndex {
 public:
  PointIndex(const Particles& p, const Box& box, double tol) : p_(p), box_(box), tol_(tol) {
    m_ = std::max<std::int64_t>(1, std::int64_t(std::floor(box.length / cell_)));
    for (std::size_t i = 0; i < p.size(); ++i) map_[key(p.position[i])].push_back(i);
  }
  // Index of the particle at x, or -1.
  std::int64_t find(Vec3 x) const {
    const std::int64_t c[3] = {coord(x.x), coord(x.y), coord(x.z)};
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          auto it = map_.find(pack(c[0] + dx, c[1] + dy, c[2] + dz));
          if (it == map_.end()) continue;
          for (std::size_t i : it->second) {
            const Vec3 d = box_.min_image(x, p_.position[i]);
            if (std::fabs(d.x) <= tol_ && std::fabs(d.y) <= tol_ && std::fabs(d.z) <= tol_) return std::int64_t(i);
          }
        }
    return -1;
  }

 private:
  std::int64_t coord(double v) const {
    const double w = v - box_.length * std::floor(v / box_.length);
    return std::min<std::int64_t>(m_ - 1, std::int64_t(std::floor(w / (box_.length / double(m_)))));
  }
  std::int64_t pack(std::int64_t a, std::int64_t b, std::int64_t c) const {
    a = (a % m_ + m_) % m_; b = (b % m_ + m_) % m_; c = (c % m_ + m_) % m_;
    return (c * m_ + b) * m_ + a;
  }
  std::int64_t key(Vec3 x) const { return pack(coord(x.x), coord(x.y), coord(x.z)); }

  const Particles& p_;
  const Box& box_;
  double tol_;
  double cell_ = 0.05;
  std::int64_t m_ = 1;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> map_;
};

std::string fmt_vec(Vec3 v) {
  std::ostringstream s;
  s.precision(10);
  s << "(" << v.x << ", " << v.y << ", " << v.z << ")";
  return s.str();
}

bool close(Vec3 a, Vec3 b, double tol) {
  return std::fabs(a.x - b.x) <= tol && std::fabs(a.y - b.y) <= tol && std::fabs(a.z - b.z) <= tol;
}

}  // namespace

OrbitTable decompose_orbits(const Particles& p, const WedgeGeometry& w) {
  const std::size_t n = p.size(), G = w.group.order();
  PointIndex index(p, w.box, w.tol);
  OrbitTable t;
  t.order = G;
  t.rep_of.assign(n, -1);
  std::vector<std::int64_t> member;
  const std::string group = std::string(symmetry_name(w.group.kind));
  for (std::size_t i = 0; i < n; ++i) {
    if (t.rep_of[i] >= 0) continue;
    const Vec3 u = w.offset(p.position[i]);
    const Vec3 cu = w.canonical(u);
    const std::int64_t r = index.find(w.c0 + cu);
    if (r < 0)
      throw SymmetryError("packing.symmetry = " + group + ": particle " + std::to_string(p.id[i]) + " at " +
                          fmt_vec(p.position[i]) + " has no mirror image at " + fmt_vec(w.c0 + cu) +
                          " (a jittered position or a vacancy breaks the symmetry about c0)");
    const std::size_t ri = std::size_t(r);
    if (t.rep_of[ri] >= 0) throw SymmetryError("symmetry: inconsistent orbits (internal error)");
    const std::int32_t orbit = std::int32_t(t.rep.size());
    t.rep.push_back(ri);
    const Vec3 ur = w.offset(p.position[ri]);
    t.stabiliser_order.push_back(int(w.stabiliser(ur).size()));
    t.orbit_size.push_back(int(G) / t.stabiliser_order.back());
    const double vtol = w.tol;  // velocities: same absolute tolerance
    for (std::size_t g = 0; g < G; ++g) {
      const SymOp& op = w.group.ops[g];
      const Vec3 x = w.c0 + op.apply(ur);
      const std::int64_t m = index.find(x);
      if (m < 0)
        throw SymmetryError("packing.symmetry = " + group + ": particle " + std::to_string(p.id[ri]) + " at " +
                            fmt_vec(p.position[ri]) + " has no image under " + op.str() + " at " + fmt_vec(x) +
                            " (a vacancy or a jittered position breaks the symmetry about c0)");
      const std::size_t mi = std::size_t(m);
      if (t.rep_of[mi] >= 0 && t.rep_of[mi] != orbit)
        throw SymmetryError("symmetry: particle " + std::to_string(p.id[mi]) + " lies in two orbits (internal error)");
      if (p.radius[mi] != p.radius[ri] || p.mass[mi] != p.mass[ri])
        throw SymmetryError("packing.symmetry = " + group + ": particles " + std::to_string(p.id[ri]) + " and " +
                            std::to_string(p.id[mi]) + " are images under " + op.str() +
                            " but differ in radius or mass (polydispersity, or a swollen cluster that cuts a "
                            "distance shell, breaks the symmetry)");
      if (!close(p.velocity[mi], op.apply(p.velocity[ri]), vtol) ||
          !close(p.omega[mi], op.apply_axial(p.omega[ri]), vtol))
        throw SymmetryError("packing.symmetry = " + group + ": particles " + std::to_string(p.id[ri]) + " and " +
                            std::to_string(p.id[mi]) + " are images under " + op.str() +
                            " but their velocities or angular velocities are not (non-zero initial velocities "
                            "break the symmetry)");
      t.rep_of[mi] = orbit;
      member.push_back(p.id[mi]);
    }
  }
  // representatives ascending by index, members reordered with them
  std::vector<std::size_t> order(t.rep.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return t.rep[a] < t.rep[b]; });
  OrbitTable s;
  s.order = G;
  s.particles = n;
  s.rep_of.assign(n, -1);
  auto sorted_member = std::make_shared<std::vector<std::int64_t>>();
  std::vector<std::int32_t> renum(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t o = order[k];
    renum[o] = std::int32_t(k);
    s.rep.push_back(t.rep[o]);
    s.stabiliser_order.push_back(t.stabiliser_order[o]);
    s.orbit_size.push_back(t.orbit_size[o]);
    sorted_member->insert(sorted_member->end(), member.begin() + std::ptrdiff_t(o * G), member.begin() + std::ptrdiff_t((o + 1) * G));
  }
  s.member = std::move(sorted_member);
  for (std::size_t i = 0; i < n; ++i) s.rep_of[i] = renum[std::size_t(t.rep_of[i])];
  return s;
}

namespace {

// Owned particle K of OUT: representative X (its full-box id FULL_ID, radius, mass, velocity
// and angular velocity), with its stabiliser, coset representatives and orbit size; returns
// the orbit size.
int add_owned(WedgeSetup& out, const WedgeGeometry& geo, const Particles& from, std::size_t i, std::int64_t full_id) {
  const std::size_t k = out.owned.size();
  out.owned.push_back(from.position[i], from.radius[i], from.mass[i], std::int64_t(k));
  out.owned.velocity.back() = from.velocity[i];
  out.owned.omega.back() = from.omega[i];
  out.full_id.push_back(full_id);
  const std::vector<int> S = geo.stabiliser(geo.offset(from.position[i]));
  for (int g : S) out.spec.stab_ops.push_back(g);
  out.spec.stab_offset.push_back(std::int32_t(out.spec.stab_ops.size()));
  const auto cos = geo.coset_representatives(S);
  for (std::size_t c = 1; c < cos.size(); ++c) out.spec.coset_ops.push_back(cos[c]);
  out.spec.coset_offset.push_back(std::int32_t(out.spec.coset_ops.size()));
  const int orbit_size = int(geo.group.order() / S.size());
  out.spec.orbit_size.push_back(orbit_size);
  return orbit_size;
}

WedgeSetup empty_setup(const WedgeGeometry& geo) {
  WedgeSetup out;
  out.spec.geometry = geo;
  out.spec.stab_offset.push_back(0);
  out.spec.coset_offset.push_back(0);
  return out;
}

}  // namespace

WedgeSetup make_wedge_setup(const Particles& full, const Box& box, Vec3 c0, SymmetryKind kind, double tol) {
  const WedgeGeometry geo(kind, box, c0, tol);
  WedgeSetup out = empty_setup(geo);
  out.orbits = decompose_orbits(full, geo);
  const OrbitTable& t = out.orbits;
  for (std::size_t k = 0; k < t.rep.size(); ++k) add_owned(out, geo, full, t.rep[k], full.id[t.rep[k]]);
  return out;
}

WedgeSetup wedge_setup_from_representatives(const Particles& reps, std::size_t particles, const WedgeGeometry& geo,
                                            const std::function<std::int64_t(Vec3)>& id_at) {
  WedgeSetup out = empty_setup(geo);
  OrbitTable& t = out.orbits;
  const std::size_t G = geo.group.order();
  t.order = G;
  t.particles = particles;
  auto member = std::make_shared<std::vector<std::int64_t>>();
  member->reserve(reps.size() * G);
  const std::string group = std::string(symmetry_name(geo.group.kind));
  std::size_t total = 0;
  for (std::size_t k = 0; k < reps.size(); ++k) {
    if (k > 0 && !(reps.id[k - 1] < reps.id[k])) throw SymmetryError("symmetry: representatives not in id order (internal error)");
    const Vec3 u = geo.offset(reps.position[k]);
    if (geo.outside(u) > geo.tol)
      throw SymmetryError("symmetry: particle " + std::to_string(reps.id[k]) + " is no representative: it lies outside the wedge (internal error)");
    for (std::size_t g = 0; g < G; ++g) {
      const SymOp& op = geo.group.ops[g];
      const std::int64_t m = id_at(geo.c0 + op.apply(u));
      if (m < 0)
        throw SymmetryError("packing.symmetry = " + group + ": particle " + std::to_string(reps.id[k]) + " at " +
                            fmt_vec(reps.position[k]) + " has no image under " + op.str());
      member->push_back(m);
    }
    const int orbit = add_owned(out, geo, reps, k, reps.id[k]);
    t.rep.push_back(std::size_t(reps.id[k]));
    t.stabiliser_order.push_back(int(G) / orbit);
    t.orbit_size.push_back(orbit);
    total += std::size_t(orbit);
  }
  if (total != particles)
    throw SymmetryError("symmetry: the representatives' orbits hold " + std::to_string(total) + " particles, not the box's " +
                        std::to_string(particles) + " (internal error)");
  t.member = std::move(member);
  return out;
}

}  // namespace greenpack
