#pragma once
// perturbation.kind = point_force: a force F along +z on the centre particle c0 -- towards the
// lower hemisphere z > z0 across which F_app is measured (the paper's "down"), so that F_app is
// positive as it is for the swelling -- balanced by a uniform force -F/N along z on every
// particle (c0 included), so that the net external force is zero and a periodic box can come to
// rest; the response is then the periodic Green's function
// of a point force (Kelvin's solution in an infinite medium). F is the input: nothing is
// calibrated; the hemisphere force of the relaxed state is measured as for the swelling.
// The force breaks the mirror z -> -z, so it runs on the full box (the wedge machinery reduces
// by O_h or by the three mirrors; the 8 elements of C4v that the load keeps are not one of them).
#include <cstddef>
#include <cstdint>

#include "dem/system.hpp"

namespace greenpack {

inline ExternalForce point_force_load(double force, std::int64_t centre_id, std::size_t particles) {
  ExternalForce e;
  e.on_every = {0, 0, -force / double(particles)};
  e.one_id = centre_id;
  e.on_one = {0, 0, force};
  return e;
}

}  // namespace greenpack
