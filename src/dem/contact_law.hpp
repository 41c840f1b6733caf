#pragma once
// The contact laws a run can choose, registered once: with_contact_law hands a caller the
// evaluator of the law that ContactParams::law names, so that each loop over pairs (the force
// pass, the contact records, the energy) is compiled once per law and chosen once per call, not
// per pair. A new law: its header (an evaluator type with a Scaling like HertzScaling), a value
// of ContactLaw, one line in with_contact_law's switch and one in contact_law_from_name's list.
#include <string>
#include <utility>

#include "dem/hertz_history.hpp"
#include "dem/hooke_history.hpp"

namespace greenpack {

template <class F>
decltype(auto) with_contact_law(const ContactParams& p, F&& f) {
  switch (p.law) {
    case ContactLaw::hertz: return std::forward<F>(f)(HertzHistory{p});
    case ContactLaw::hooke: break;
  }
  return std::forward<F>(f)(HookeHistory{p});
}

// the name of a law in contact.law, in records and checkpoints' messages
inline const char* contact_law_name(ContactLaw law) {
  return with_contact_law(ContactParams{law}, [](auto l) { return decltype(l)::scaling::name; });
}
// the law of a name, false when no law has it
inline bool contact_law_from_name(const std::string& name, ContactLaw* law) {
  for (ContactLaw l : {ContactLaw::hooke, ContactLaw::hertz})
    if (name == contact_law_name(l)) return *law = l, true;
  return false;
}
// LAMMPS's pair style of the law ("gran/hooke/history"), for the decks greenpack writes
inline const char* lammps_pair_style(const ContactParams& p) {
  return with_contact_law(p, [](auto l) { return decltype(l)::scaling::lammps_style; });
}

}  // namespace greenpack
