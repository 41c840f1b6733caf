#pragma once
// The contact network of a state as plain records: what coarse graining and
// the F_app measurement consume. Each closed contact appears once, with the
// branch taken across the periodic boundary as the engine took it.
#include <cstdint>
#include <functional>
#include <vector>

#include "core/vec3.hpp"

namespace greenpack {

class System;

struct ContactRecord {
  std::int64_t id_i, id_j;
  Vec3 xi;       // position of i (as stored, may lie slightly outside [0, L))
  Vec3 xj;       // position of j's image nearest i: xi - xj is the branch vector
  Vec3 force;    // force on i from j (on j: the opposite)
  Vec3 normal_force;  // its normal part, along the branch
  bool slid = false;  // reached the Coulomb limit since the engine's record was last cleared
};

std::vector<ContactRecord> contact_forces(const System& s);

// The order of an unfolded contact list: by (id_i, id_j).
inline bool in_pair_order(const ContactRecord& a, const ContactRecord& b) {
  return a.id_i != b.id_i ? a.id_i < b.id_i : a.id_j < b.id_j;
}

// A stream of contacts: a source calls the visitor once per contact (the full box's contacts of a
// symmetry-reduced state are generated this way instead of stored; dem/unfold.hpp).
using ContactVisitor = std::function<void(const ContactRecord&)>;
using ContactSource = std::function<void(const ContactVisitor&)>;
// the source of a stored list, in its order
inline ContactSource source_of(const std::vector<ContactRecord>& cs) {
  return [&cs](const ContactVisitor& f) {
    for (const auto& c : cs) f(c);
  };
}

// Contacts with a multiplicity: each record stands for WEIGHT contacts of the full box that are
// its images under a symmetry (the same distance from its centre, the same force magnitudes).
using WeightedContactVisitor = std::function<void(const ContactRecord&, std::uint32_t weight)>;
using WeightedContactSource = std::function<void(const WeightedContactVisitor&)>;
// every contact of CS once, weight 1
inline WeightedContactSource weighted(ContactSource cs) {
  return [cs = std::move(cs)](const WeightedContactVisitor& f) { cs([&](const ContactRecord& c) { f(c, 1); }); };
}

}  // namespace greenpack
