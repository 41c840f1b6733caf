#pragma once
// The one place a pair's input to the contact law is read from the particle arrays: the force
// loop (dem/system.cpp) and the contact records (dem/contact_forces.cpp) both gather here, so
// they see a pair exactly alike. Inline and branch-free: it sits in the vectorised pair loop.
#include <cstdint>

#include "core/box.hpp"
#include "core/vec3.hpp"
#include "dem/hooke_history.hpp"

namespace greenpack {

// Pair (i, j) with effective mass meff and history (s1, s2, s3); xj_image, when given,
// receives j's position in i's periodic image (the contact record's second point).
inline PairInput gather_pair(const Box& box, const Vec3* x, const Vec3* v, const Vec3* w, const double* rad, std::int32_t i,
                             std::int32_t j, double meff, double s1, double s2, double s3, Vec3* xj_image = nullptr) {
  const double xjx = x[j].x + box.image_shift(x[i].x, x[j].x);
  const double xjy = x[j].y + box.image_shift(x[i].y, x[j].y);
  const double xjz = x[j].z + box.image_shift(x[i].z, x[j].z);
  if (xj_image) *xj_image = {xjx, xjy, xjz};
  PairInput in;
  in.delx = x[i].x - xjx;
  in.dely = x[i].y - xjy;
  in.delz = x[i].z - xjz;
  in.rsq = in.delx * in.delx + in.dely * in.dely + in.delz * in.delz;
  const double radi = rad[i], radj = rad[j];
  in.radsum = radi + radj;
  in.vr1 = v[i].x - v[j].x;
  in.vr2 = v[i].y - v[j].y;
  in.vr3 = v[i].z - v[j].z;
  in.rw1 = radi * w[i].x + radj * w[j].x;
  in.rw2 = radi * w[i].y + radj * w[j].y;
  in.rw3 = radi * w[i].z + radj * w[j].z;
  in.meff = meff;
  in.s1 = s1; in.s2 = s2; in.s3 = s3;
  in.radi = radi; in.radj = radj;
  return in;
}

}  // namespace greenpack
