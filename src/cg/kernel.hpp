#pragma once
// Goldhirsch coarse graining with a Gaussian of width w (docs/definitions.md, "Coarse-grained stress"):
//   sigma_ab(r) = sum over contacts of F_a r_b  Int_0^1 phi(r - r_i + s r_ij) ds,
//   phi(R) = exp(-|R|^2/w^2) / (pi^{3/2} w^3),
// with F the force on i from j and r_ij = r_i - r_j (each contact once: the
// paper's 1/2 sum over ordered pairs counts it twice). Closed form of the line
// integral, with R = r - r_i, L = |r_ij|, u = r_ij/L, a = R.u, Rp^2 = |R|^2 - a^2:
//   Int_0^1 exp(-|R + s r_ij|^2/w^2) ds
//     = (sqrt(pi) w / (2 L)) exp(-Rp^2/w^2) [erf((a + L)/w) - erf(a/w)].
#include <cmath>

#include "core/constants.hpp"
#include "core/vec3.hpp"

namespace greenpack {

// Int_0^1 phi(R + s b) ds, phi normalised (1/(pi^{3/2} w^3)).
inline double line_kernel(Vec3 R, Vec3 b, double w) {
  const double L = norm(b);
  const double a = dot(R, b) / L;
  const double perp2 = std::max(0.0, dot(R, R) - a * a);
  // erf(x2) - erf(x1) without cancellation in the tails
  const double x1 = a / w, x2 = (a + L) / w;
  const double span = x1 > 0 ? std::erfc(x1) - std::erfc(x2)
                             : (x2 < 0 ? std::erfc(-x2) - std::erfc(-x1) : std::erf(x2) - std::erf(x1));
  const double integral = std::sqrt(pi) * w / (2.0 * L) * std::exp(-perp2 / (w * w)) * span;
  return integral / (pi * std::sqrt(pi) * w * w * w);
}

}  // namespace greenpack
