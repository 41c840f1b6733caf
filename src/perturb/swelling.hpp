#pragma once
// The swelling source: particles near the centre grow by (1 + s) with density
// kept (mass ~ d^3). Cluster selection by complete shells and F_app
// calibration build on this.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"
#include "packing/fcc.hpp"

namespace greenpack {

// Index of the particle nearest the box centre (lowest id on ties).
std::size_t centre_particle(const Particles& p, const Box& box);

// Indices of particles whose centre lies within `radius` of particle c0 (minimum image).
std::vector<std::size_t> cluster_within(const Particles& p, const Box& box, std::size_t c0, double radius);

// The largest set of complete distance shells around c0 whose count does not
// exceed fraction * N (shells: distances equal within 1e-9 d). Complete shells
// keep the cubic symmetry of the source.
std::vector<std::size_t> cluster_by_fraction(const Particles& p, const Box& box, std::size_t c0, double fraction);

// The swollen cluster of perturbation.*: within `radius` when radius > 0, else by `fraction`.
// An empty cluster is an Error naming the keys, unless allow_empty (greenpack simulate, which
// records the cluster's size and runs the packing as it is).
std::vector<std::size_t> swelling_cluster(const Particles& p, const Box& box, std::size_t c0, double radius, double fraction,
                                          bool allow_empty = false);

// Distance from c0 of the farthest cluster member.
double cluster_radius(const Particles& p, const Box& box, std::size_t c0, const std::vector<std::size_t>& cluster);

// The source on the perfect lattice L, found from the sites near the box's centre only: the same
// c0, cluster (ascending ids) and radius as the functions above give on make_fcc(L)'s particles.
// None when the sites it would look at reach across the box (a cluster of half the box).
struct LatticeSource {
  std::int64_t c0 = 0;
  Vec3 centre;
  std::vector<std::int64_t> cluster;
  double radius = 0;
};
std::optional<LatticeSource> lattice_source(const FccLattice& l, double radius, double fraction);

// Multiplies each listed particle's diameter by (1 + s); mass = rho (pi/6) d^3.
void swell(Particles& p, const std::vector<std::size_t>& cluster, double s, double density);

}  // namespace greenpack
