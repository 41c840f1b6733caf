#include "perturb/swelling.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.hpp"

namespace greenpack {

std::size_t centre_particle(const Particles& p, const Box& box) {
  const Vec3 c = box.centre();
  std::size_t best = 0;
  double bd = -1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 d = box.min_image(p.position[i], c);
    const double r2 = dot(d, d);
    if (bd < 0 || r2 < bd || (r2 == bd && p.id[i] < p.id[best])) { bd = r2; best = i; }
  }
  return best;
}

std::vector<std::size_t> cluster_within(const Particles& p, const Box& box, std::size_t c0, double radius) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 d = box.min_image(p.position[i], p.position[c0]);
    if (dot(d, d) <= radius * radius) out.push_back(i);
  }
  return out;
}

std::vector<std::size_t> swelling_cluster(const Particles& p, const Box& box, std::size_t c0, double radius, double fraction,
                                          bool allow_empty) {
  auto cluster = radius > 0 ? cluster_within(p, box, c0, radius) : cluster_by_fraction(p, box, c0, fraction);
  if (cluster.empty() && !allow_empty) throw Error("perturbation.cluster_fraction: the cluster is empty (raise it or give perturbation.cluster_radius)");
  return cluster;
}

namespace {

// Distances from c0, sorted (ties by index).
std::vector<std::pair<double, std::size_t>> by_distance_from(const Particles& p, const Box& box, std::size_t c0) {
  std::vector<std::pair<double, std::size_t>> by_distance(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 d = box.min_image(p.position[i], p.position[c0]);
    by_distance[i] = {std::sqrt(dot(d, d)), i};
  }
  std::sort(by_distance.begin(), by_distance.end());
  return by_distance;
}

// How many of BY_DISTANCE the largest set of complete shells of at most LIMIT particles takes.
// BY_DISTANCE is a prefix of the full box's list; *OPEN (when given) says the walk ran into the
// prefix's last shell, which the prefix may hold only in part.
std::size_t complete_shells(const std::vector<std::pair<double, std::size_t>>& by_distance, double limit, bool* open = nullptr) {
  std::size_t take = 0;
  if (open) *open = false;
  for (std::size_t k = 0; k < by_distance.size();) {
    std::size_t e = k + 1;  // end of this shell
    while (e < by_distance.size() && by_distance[e].first - by_distance[k].first < 1e-9) ++e;
    if (double(e) > limit) break;
    if (open && e == by_distance.size()) *open = true;
    take = e;
    k = e;
  }
  return take;
}

std::vector<std::size_t> first_by_index(const std::vector<std::pair<double, std::size_t>>& by_distance, std::size_t take) {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < take; ++k) out.push_back(by_distance[k].second);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

std::vector<std::size_t> cluster_by_fraction(const Particles& p, const Box& box, std::size_t c0, double fraction) {
  const auto by_distance = by_distance_from(p, box, c0);
  return first_by_index(by_distance, complete_shells(by_distance, fraction * double(p.size())));
}

namespace {

// The lattice's sites in the cells within REACH cells of cell C (per axis), ascending by id;
// none when that block would wrap onto itself.
std::optional<Particles> sites_near(const FccLattice& l, const std::array<int, 3>& c, int reach) {
  if (2 * reach + 1 > l.cells) return std::nullopt;
  std::vector<std::int64_t> ids;
  auto cell = [&](int i) { return ((i % l.cells) + l.cells) % l.cells; };
  for (int dz = -reach; dz <= reach; ++dz)
    for (int dy = -reach; dy <= reach; ++dy)
      for (int dx = -reach; dx <= reach; ++dx)
        for (int b = 0; b < 4; ++b) ids.push_back(l.site_id(cell(c[0] + dx), cell(c[1] + dy), cell(c[2] + dz), b));
  std::sort(ids.begin(), ids.end());
  Particles p;
  for (std::int64_t id : ids) p.push_back(l.position(id), l.radius, l.mass, id);
  return p;
}

// ... about the cell that holds X (a position: floor(x / a), which a rounding may put one cell off;
// with REACH >= 1 the block still holds the sites within a/2 of X)
std::optional<Particles> sites_near(const FccLattice& l, Vec3 x, int reach) {
  const Box box = l.box();
  const double xs[3] = {x.x, x.y, x.z};
  std::array<int, 3> c;
  for (int k = 0; k < 3; ++k) c[k] = int(std::floor(box.wrap(xs[k]) / l.a));
  return sites_near(l, c, reach);
}

// the cell of site ID (id = 4 ((iz n + iy) n + ix) + b)
std::array<int, 3> cell_of(const FccLattice& l, std::int64_t id) {
  const std::int64_t c = id / 4, n = l.cells;
  return {int(c % n), int(c / n % n), int(c / (n * n))};
}

std::size_t index_of(const Particles& p, std::int64_t id) {
  return std::size_t(std::lower_bound(p.id.begin(), p.id.end(), id) - p.id.begin());
}

}  // namespace

std::optional<LatticeSource> lattice_source(const FccLattice& l, double radius, double fraction) {
  const Box box = l.box();
  // c0: the nearest site to the centre lies within a/2 of it
  const auto middle = sites_near(l, box.centre(), 1);
  if (!middle) return std::nullopt;
  LatticeSource out;
  const std::size_t m = centre_particle(*middle, box);
  out.c0 = middle->id[m];
  out.centre = middle->position[m];
  // the cluster: every site within the reach of a ball about c0 that holds all of it
  for (double reach_d = radius > 0 ? radius : l.a;; reach_d *= 1.5) {
    // c0 sits at its cell's lower corner or half a cell in: REACH cells each way about its own
    // cell (from its id, never from a rounded position) hold the ball
    const auto near = sites_near(l, cell_of(l, out.c0), int(std::ceil(reach_d / l.a)));
    if (!near) return std::nullopt;
    const std::size_t c0 = index_of(*near, out.c0);
    std::vector<std::size_t> cluster;
    if (radius > 0) {
      cluster = cluster_within(*near, box, c0, radius);
    } else {
      // a prefix of the full box's distance list: complete up to reach_d (the block holds the ball)
      auto by_distance = by_distance_from(*near, box, c0);
      while (!by_distance.empty() && by_distance.back().first > reach_d) by_distance.pop_back();
      bool open = false;
      const std::size_t take = complete_shells(by_distance, fraction * double(l.size()), &open);
      if (open) continue;  // the walk reached the ball's edge: look further
      cluster = first_by_index(by_distance, take);
    }
    if (cluster.empty()) throw Error("perturbation.cluster_fraction: the cluster is empty (raise it or give perturbation.cluster_radius)");
    for (std::size_t i : cluster) out.cluster.push_back(near->id[i]);
    out.radius = cluster_radius(*near, box, c0, cluster);
    return out;
  }
}

double cluster_radius(const Particles& p, const Box& box, std::size_t c0, const std::vector<std::size_t>& cluster) {
  double r = 0;
  for (std::size_t i : cluster) r = std::max(r, norm(box.min_image(p.position[i], p.position[c0])));
  return r;
}

void swell(Particles& p, const std::vector<std::size_t>& cluster, double s, double density) {
  if (!(s > -1)) throw Error("perturbation.swelling must be > -1");
  for (std::size_t i : cluster) {
    p.radius[i] = p.radius[i] * (1.0 + s);
    p.mass[i] = sphere_mass(p.radius[i], density);
  }
}

}  // namespace greenpack
