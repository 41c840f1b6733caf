#pragma once
// Velocity Verlet for translating, rotating spheres, exactly as LAMMPS
// `fix nve/sphere`: I = 0.4 m R^2, half kicks with dtf = dt/2.
//   initial: v += (dtf/m) F ; x += dt v ; w += (dtf/0.4)/(R^2 m) T
//   final:   v += (dtf/m) F ;            w += (dtf/0.4)/(R^2 m) T
#include <algorithm>
#include <cstddef>

#include "core/vec3.hpp"

namespace greenpack {

struct NveSphere {
  double dt;
  double dtf() const { return 0.5 * dt; }
  double dtfrotate() const { return dtf() / 0.4; }

  inline void kick(Vec3& v, Vec3& w, const Vec3& f, const Vec3& t, double m, double r) const {
    kick_with(v, w, f, t, dtf() / m, dtfrotate() / (r * r * m));
  }
  // the same with the particle's factors dtf/m and dtfrotate/(R^2 m) given (kick_factors)
  inline void kick_with(Vec3& v, Vec3& w, const Vec3& f, const Vec3& t, double dtfm, double dtirotate) const {
    v.x += dtfm * f.x; v.y += dtfm * f.y; v.z += dtfm * f.z;
    w.x += dtirotate * t.x; w.y += dtirotate * t.y; w.z += dtirotate * t.z;
  }
  // Those factors of particles [0, n) at once: a vector loop over the unit-stride masses and radii
  // (the two divisions per particle are most of a kick's cost when done one at a time).
  inline void kick_factors(const double* m, const double* r, std::size_t n, double* dtfm, double* dtirotate) const {
    const double a = dtf(), b = dtfrotate();
#pragma omp simd
    for (std::size_t i = 0; i < n; ++i) {
      dtfm[i] = a / m[i];
      dtirotate[i] = b / (r[i] * r[i] * m[i]);
    }
  }
  static constexpr std::size_t factor_chunk = 512;  // particles whose factors a loop keeps at a time
  // f(i, dtfm, dtirotate) for each particle i in [first, end), in order, the factors computed
  // factor_chunk particles at a time by kick_factors
  template <class F>
  void for_each_kick(const double* m, const double* r, std::size_t first, std::size_t end, F&& f) const {
    for (std::size_t i0 = first; i0 < end; i0 += factor_chunk) {
      const std::size_t len = std::min(factor_chunk, end - i0);
      double dtfm[factor_chunk], dtirotate[factor_chunk];
      kick_factors(m + i0, r + i0, len, dtfm, dtirotate);
      for (std::size_t c = 0; c < len; ++c) f(i0 + c, dtfm[c], dtirotate[c]);
    }
  }
  inline void drift(Vec3& x, const Vec3& v) const {
    x.x += dt * v.x; x.y += dt * v.y; x.z += dt * v.z;
  }
};

}  // namespace greenpack
