#include "packing/disorder.hpp"

#include "core/error.hpp"

namespace greenpack {

void apply_disorder(Packing& packing, const Disorder& d) {
  if (d.jitter < 0 || d.jitter >= 0.5) throw Error("packing.jitter must lie in [0, 0.5)");
  if (d.polydispersity < 0 || d.polydispersity >= 1) throw Error("packing.polydispersity must lie in [0, 1)");
  if (d.vacancies < 0 || d.vacancies >= 1) throw Error("packing.vacancies must lie in [0, 1)");
  Rng rng(d.seed);
  Particles& p = packing.particles;
  const Box& box = packing.box;
  Particles out;
  std::int64_t id = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    // draw all numbers for every site so each option leaves the others' streams unchanged
    const double u_vac = rng.uniform();
    const double jx = rng.uniform(-1, 1), jy = rng.uniform(-1, 1), jz = rng.uniform(-1, 1);
    const double u_d = rng.uniform(-1, 1);
    if (u_vac < d.vacancies) continue;
    const double diameter = 2.0 * p.radius[i] * (1.0 + d.polydispersity * u_d);
    const double r = 0.5 * diameter;
    Vec3 x = p.position[i] + Vec3{jx, jy, jz} * (d.jitter * 2.0 * p.radius[i]);
    x = {box.wrap(x.x), box.wrap(x.y), box.wrap(x.z)};
    const double m = (d.polydispersity > 0) ? sphere_mass(r, d.density) : p.mass[i];
    out.push_back(x, r, m, id++);
    out.velocity.back() = p.velocity[i];
    out.omega.back() = p.omega[i];
  }
  if (out.size() == 0) throw Error("packing: vacancies removed every particle");
  p = std::move(out);
}

}  // namespace greenpack
