#pragma once
// Point symmetry of a packing about a lattice site c0, composed with the
// periodic shifts of the box (docs/definitions.md, "Symmetry-reduced runs"): the group, the
// irreducible wedge, orbits, stabilisers and the check that a setup is
// symmetric. A group element g is a signed permutation of the axes acting on
// u = x - c0: (g u)_a = sign[a] u[perm[a]]; polar vectors (positions,
// velocities, forces) transform as g v, axial ones (angular velocities,
// torques) as det(g) g w.
//
//   octant: the 8 mirrors u_a -> -u_a,        wedge 0 <= u_a <= L/2
//   cubic:  O_h, 48 = 6 permutations x 8 signs, wedge 0 <= u_z <= u_y <= u_x <= L/2
//
// With the period L, a mirror u_a -> -u_a is also the mirror about u_a = L/2,
// and each orbit meets the closed wedge in exactly one point: its
// representative.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "core/error.hpp"
#include "core/particles.hpp"
#include "core/vec3.hpp"

namespace greenpack {

// A setup that breaks the symmetry asked for; the message names the cause.
struct SymmetryError : Error {
  using Error::Error;
};

enum class SymmetryKind { full, octant, cubic };

const char* symmetry_name(SymmetryKind k);
SymmetryKind parse_symmetry(const std::string& name);  // "full" "octant" "cubic"

struct SymOp {
  std::array<int, 3> perm{0, 1, 2};
  std::array<int, 3> sign{1, 1, 1};
  int det = 1;
  Vec3 apply(Vec3 v) const {
    const double c[3] = {v.x, v.y, v.z};
    return {sign[0] * c[perm[0]], sign[1] * c[perm[1]], sign[2] * c[perm[2]]};
  }
  Vec3 apply_axial(Vec3 v) const {
    const Vec3 w = apply(v);
    return det > 0 ? w : -w;
  }
  std::string str() const;  // e.g. "(-y, x, z)"
};

struct SymmetryGroup {
  SymmetryKind kind = SymmetryKind::full;
  std::vector<SymOp> ops;          // ops[0] is the identity
  std::vector<std::uint8_t> mul;   // mul[g * order + h]: the element g o h
  std::vector<std::uint8_t> inv;

  static SymmetryGroup make(SymmetryKind kind);
  std::size_t order() const { return ops.size(); }
  int compose(int g, int h) const { return mul[std::size_t(g) * ops.size() + std::size_t(h)]; }
};

// The wedge about c0 in a periodic box, and the geometric tests on it.
struct WedgeGeometry {
  SymmetryGroup group;
  Box box;
  Vec3 c0;
  double tol = 1e-9;  // membership tolerance (d): far below the lattice spacing, above round-off

  WedgeGeometry() = default;
  WedgeGeometry(SymmetryKind kind, const Box& b, Vec3 centre, double tolerance = 1e-9);

  // u = x - c0 by minimum image, components then taken in (-L/4, 3L/4] so that
  // points near the wedge (which spans [0, L/2]) are not split by the fold.
  Vec3 offset(Vec3 x) const;
  // The orbit representative of u: the point of the closed wedge equivalent to it.
  Vec3 canonical(Vec3 u) const;
  // Whether u lies in the wedge grown by margin (its half-spaces moved out by margin).
  bool contains(Vec3 u, double margin) const;
  // The largest distance by which u lies outside one of the wedge's half-spaces (0 inside).
  double outside(Vec3 u) const;
  // Whether the points c0 + a and c0 + b coincide in the periodic box, within tol.
  bool same_point(Vec3 a, Vec3 b) const;
  // Elements g with g u = u (mod L); always contains the identity.
  std::vector<int> stabiliser(Vec3 u) const;
  // One element of each coset g S (S: the stabiliser of u), the lowest index of each;
  // the first is the identity. u's images in the box are g u for these g, each once.
  std::vector<int> coset_representatives(Vec3 u) const;
  // the same from u's stabiliser S
  std::vector<int> coset_representatives(const std::vector<int>& S) const;
};

// The orbit decomposition of a full-box particle set.
struct OrbitTable {
  std::size_t order = 1;                 // group order G
  std::size_t particles = 0;             // N, the full box's particle count
  std::vector<std::size_t> rep;          // indices of the representatives, ascending
  // rep.size() x G: id of the particle at g . rep; shared, since every state of a run holds it
  std::shared_ptr<const std::vector<std::int64_t>> member;
  std::vector<int> stabiliser_order;     // per representative
  std::vector<int> orbit_size;           // per representative: G / stabiliser order
  std::vector<std::int32_t> rep_of;      // per particle index: its orbit (decompose_orbits only; empty
                                         // for a setup generated from the lattice)
  std::int64_t id(std::size_t k, std::size_t g) const { return (*member)[k * order + g]; }
};

// Decomposes p into orbits and checks that the state is symmetric: every
// image of every representative is a particle with the same radius and mass,
// velocity g v and angular velocity det(g) g w. Throws SymmetryError naming
// the particle and the likely cause otherwise.
OrbitTable decompose_orbits(const Particles& p, const WedgeGeometry& w);

// What the engine needs to run a wedge: the geometry and, per owned particle
// (in the order given to the engine), its stabiliser and its coset representatives.
struct WedgeSpec {
  WedgeGeometry geometry;
  std::vector<std::int32_t> stab_offset, stab_ops;    // CSR per owned particle
  std::vector<std::int32_t> coset_offset, coset_ops;  // CSR per owned particle, identity excluded
  std::vector<int> orbit_size;                         // per owned particle
};

// The owned particles (representatives, ids 0..R-1 in representative order)
// and the wedge spec of a symmetric full-box particle set.
struct WedgeSetup {
  Particles owned;
  WedgeSpec spec;
  OrbitTable orbits;
  std::vector<std::int64_t> full_id;  // per owned id: the particle's id in the full box
};
WedgeSetup make_wedge_setup(const Particles& full, const Box& box, Vec3 c0, SymmetryKind kind, double tol = 1e-9);

// The wedge setup of a symmetric state of N particles given only by its orbit representatives
// (REPS: one particle of each orbit, in the closed wedge, ids the full box's, ascending; at rest)
// and ID_AT, the full-box id of the particle at a position (-1: none). What a perfect lattice
// makes without listing the full box; throws SymmetryError when an image is missing or the
// orbits do not add up to N.
WedgeSetup wedge_setup_from_representatives(const Particles& reps, std::size_t particles, const WedgeGeometry& geo,
                                            const std::function<std::int64_t(Vec3)>& id_at);

}  // namespace greenpack
