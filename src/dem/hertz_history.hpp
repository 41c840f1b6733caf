#pragma once
// Hertz–Mindlin contact with Coulomb friction and tangential history: the model of LAMMPS
// `pair_style gran/hertz/history kn kt gn gt mu 1`. It is the linear law of dem/hooke_history.hpp
// with the normal force and the tangential force before the Coulomb limit scaled by
//   g = sqrt(delta Ri Rj / (Ri + Rj)),  delta = Ri + Rj - r:
//   F_n = g (kn delta - meff gn v_n) n,   F_t = -g (kt s + meff gt vtr),  |F_t| <= mu |F_n|,
// so kn is in units of force / length^(3/2) and the normal stiffness grows as sqrt(delta). At the
// limit s is rescaled with /kt, not /(g kt), as LAMMPS does: the rescaled force has magnitude
// mu |F_n| either way. g is computed in LAMMPS's order, ((Ri + Rj - r) Ri) Rj / (Ri + Rj) under
// the square root, so the forces agree to the last bit for the same inputs.
#include <cmath>

#include "dem/hooke_history.hpp"

namespace greenpack {

struct HertzScaling {
  static constexpr bool unit = false;
  static constexpr const char* name = "hertz";
  static constexpr const char* lammps_style = "gran/hertz/history";

  template <class D>
  static D factor(const PairInputT<D>& in, D r) {
    using std::sqrt;
    return sqrt((in.radsum - r) * in.radi * in.radj / in.radsum);
  }
  // F_n = kn sqrt(reff) delta^(3/2): the normal energy (2/5) kn sqrt(reff) delta^(5/2); the
  // tangential spring's stiffness kt g changes with the overlap, so its energy (1/2) kt g |s|^2
  // is the energy at the present overlap (the history has no path-independent potential).
  static double elastic_energy(const ContactParams& p, double delta, double reff, double ssq) {
    const double g = std::sqrt(delta * reff);
    return 0.4 * p.kn * g * delta * delta + 0.5 * p.kt * g * ssq;
  }
  // dF_n/d delta = (3/2) kn sqrt(reff delta); dF_t/ds = kt sqrt(reff delta)
  static double normal_stiffness(const ContactParams& p, double delta, double reff) { return 1.5 * p.kn * std::sqrt(delta * reff); }
  static double tangential_stiffness(const ContactParams& p, double delta, double reff) { return p.kt * std::sqrt(delta * reff); }
  // the factor every force (spring and damping) carries at an overlap: g = sqrt(reff delta)
  static double scale_at(double delta, double reff) { return std::sqrt(delta * reff); }
};

using HertzHistory = GranularHistory<HertzScaling>;

}  // namespace greenpack
