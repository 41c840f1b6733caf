#pragma once
// FIRE (Bitzek et al., PRL 97, 170201 (2006)) over translational and
// rotational degrees of freedom, on top of the engine's own steps: after each
// step the generalised velocity (v, R w) is turned toward the generalised
// force (F, T/R) while the power P = F.v + T.w is positive, with a growing
// time step; when P turns negative all motion is stopped and the step shrinks.
// The contact law (and its history) is unchanged, so the end state is an
// equilibrium of the same model; where that equilibrium is unique (no sliding,
// no opening) it is the one the damped protocol reaches.
#include "dem/relaxation.hpp"

namespace greenpack {

struct FireParams {
  // dt_max = this x the configured dt. With the contact damping on, critical
  // gamma_n on 12 contacts makes an explicit step above ~0.1 tau unstable; FIRE
  // dissipates by itself, so by default it runs the undamped law (the damping
  // forces vanish in equilibrium) and may take steps up to the elastic limit.
  double dt_max_factor = 4.0;
  bool undamped = true;
  int n_min = 5;
  double f_inc = 1.1, f_dec = 0.5, alpha_start = 0.1, f_alpha = 0.99;
};

RelaxRecord relax_fire(System& s, const RelaxParams& params, const FireParams& fire = {},
                       const std::function<void(std::int64_t, double)>& on_check = {});

}  // namespace greenpack
