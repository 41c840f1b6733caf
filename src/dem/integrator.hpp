#pragma once
// Velocity Verlet for translating, rotating spheres, exactly as LAMMPS
// `fix nve/sphere`: I = 0.4 m R^2, half kicks with dtf = dt/2.
//   initial: v += (dtf/m) F ; x += dt v ; w += (dtf/0.4)/(R^2 m) T
//   final:   v += (dtf/m) F ;            w += (dtf/0.4)/(R^2 m) T
#include "core/vec3.hpp"

namespace greenpack {

struct NveSphere {
  double dt;
  double dtf() const { return 0.5 * dt; }
  double dtfrotate() const { return dtf() / 0.4; }

  inline void kick(Vec3& v, Vec3& w, const Vec3& f, const Vec3& t, double m, double r) const {
    const double dtfm = dtf() / m;
    v.x += dtfm * f.x; v.y += dtfm * f.y; v.z += dtfm * f.z;
    const double dtirotate = dtfrotate() / (r * r * m);
    w.x += dtirotate * t.x; w.y += dtirotate * t.y; w.z += dtirotate * t.z;
  }
  inline void drift(Vec3& x, const Vec3& v) const {
    x.x += dt * v.x; x.y += dt * v.y; x.z += dt * v.z;
  }
};

}  // namespace greenpack
