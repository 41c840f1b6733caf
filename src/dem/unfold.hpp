#pragma once
// The full-box state of a symmetry-reduced run (DESIGN.md section 13): the
// union of the images of the wedge under the group, boundary duplicates
// removed. What every stage after the engine consumes.
#include <vector>

#include "dem/contact_forces.hpp"
#include "dem/symmetry.hpp"
#include "dem/system.hpp"

namespace greenpack {

// All N particles of the full box, indexed and identified by their full-box
// ids: position g x (wrapped into the box), velocity g v, angular velocity
// det(g) g w, force g F, torque det(g) g T of the owned representative.
Particles unfold_particles(const System& wedge, const WedgeSetup& setup);

// The full box's closed contacts of a symmetry-reduced state, kept as the wedge engine's own
// contact rows (1/|G| of the full list) and generated on demand: every contact once, with
// full-box ids, oriented from the lower id to the higher (force on the lower-id particle); xi
// lies in the box, xj - xi is the branch vector. Independent of the engine once made.
class WedgeContacts {
 public:
  WedgeContacts(const System& wedge, const WedgeSetup& setup);
  // every contact once, in the order of the wedge's rows (not sorted)
  void for_each(const ContactVisitor& f) const;
  std::size_t size() const { return count_; }
  // the full list, sorted by (id_i, id_j)
  std::vector<ContactRecord> unfolded() const;

 private:
  std::vector<ContactRecord> rows_;  // contact_forces of the wedge engine (engine ids)
  std::vector<std::int64_t> member_;  // orbit members, per owned particle and element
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
