#pragma once
// The full-box state of a symmetry-reduced run (docs/definitions.md, "Symmetry-reduced runs"): the
// union of the images of the wedge under the group, boundary duplicates
// removed. What every stage after the engine consumes.
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "dem/contact_forces.hpp"
#include "dem/symmetry.hpp"
#include "dem/system.hpp"

namespace greenpack {

// All N particles of the full box, indexed and identified by their full-box
// ids: position g x (wrapped into the box), velocity g v, angular velocity
// det(g) g w, force g F, torque det(g) g T of the owned representative.
Particles unfold_particles(const System& wedge, const WedgeSetup& setup);

// One particle of the full box, as a visitor sees it.
struct ParticleRecord {
  std::int64_t id = 0;           // full-box id
  Vec3 position, velocity, omega, force, torque;  // position wrapped into the box
  double radius = 0, mass = 0;
};
using ParticleVisitor = std::function<void(const ParticleRecord&)>;

// The full box's particles of a symmetry-reduced state, kept as the wedge engine's owned
// representatives (1/|G| of them) and generated on demand -- the unfolded arrays (144 B a
// particle, 2.4 GB per state at N = 16 384 000) are made only for what needs them whole.
class WedgeParticles {
 public:
  WedgeParticles(const System& wedge, const WedgeSetup& setup);
  std::size_t size() const { return count_; }
  // every particle once, in a fixed order (each owned particle, then its images)
  void for_each(const ParticleVisitor& f) const;
  // A's and B's record of each particle, every particle once: two states of one wedge
  // setup (the same orbits, so the same order)
  static void for_each_pair(const WedgeParticles& a, const WedgeParticles& b,
                            const std::function<void(const ParticleRecord&, const ParticleRecord&)>& f);
  // all of them, indexed by full-box id
  Particles unfolded() const;
  // the particle with full-box id ID, if any (a scan of the ids: no record made but its own)
  std::optional<ParticleRecord> find(std::int64_t id) const;

 private:
  template <class F>
  void images(std::size_t k, F&& f) const;  // f(full id, element) for each distinct image of owned k
  ParticleRecord record(std::size_t k, int element, std::int64_t id) const;
  Particles owned_;
  std::shared_ptr<const std::vector<std::int64_t>> member_;  // the setup's orbit members
  std::vector<std::int32_t> coset_offset_, coset_ops_;
  SymmetryGroup group_;
  Vec3 c0_;
  Box box_;
  std::size_t count_ = 0, order_ = 1;
};

// The full box's closed contacts of a symmetry-reduced state, kept as the wedge engine's own
// contact rows (1/|G| of the full list) and generated on demand: every contact once, with
// full-box ids, oriented from the lower id to the higher (force on the lower-id particle); xi
// lies in the box, xj - xi is the branch vector. Independent of the engine once made.
class WedgeContacts {
 public:
  WedgeContacts(const System& wedge, const WedgeSetup& setup);
  // every contact once, in the order of the wedge's rows (not sorted)
  void for_each(const ContactVisitor& f) const;
  // the same contacts as one record per wedge row that generates any, weighted by how many
  // it generates (images of one another: the record is the one of lowest (id_i, id_j))
  void for_each_weighted(const WeightedContactVisitor& f) const;
  std::size_t size() const { return count_; }
  // the full list, sorted by (id_i, id_j)
  std::vector<ContactRecord> unfolded() const;

 private:
  template <class F>
  void each_row(F&& f) const;  // f(the contacts one wedge row generates)
  std::vector<ContactRecord> rows_;  // contact_forces of the wedge engine (engine ids)
  std::shared_ptr<const std::vector<std::int64_t>> member_;  // orbit members, per owned particle and element
  std::vector<std::int32_t> coset_offset_, coset_ops_;
  SymmetryGroup group_;
  Vec3 c0_;
  Box box_;
  std::int64_t owned_ = 0, order_ = 1;
  std::size_t count_ = 0;
};

// WedgeContacts(wedge, setup).unfolded()
std::vector<ContactRecord> unfold_contacts(const System& wedge, const WedgeSetup& setup);

// The full-box id of a particle held by the wedge engine (owned or image).
std::int64_t full_box_id(const System& wedge, const WedgeSetup& setup, std::int64_t engine_id);

}  // namespace greenpack
