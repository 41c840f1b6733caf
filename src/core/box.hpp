#pragma once
// Periodic cubic box [0, L)^3.
#include <cmath>

#include "core/vec3.hpp"

namespace greenpack {

struct Box {
  double length = 1.0;

  double volume() const { return length * length * length; }
  Vec3 centre() const { return {0.5 * length, 0.5 * length, 0.5 * length}; }

  // The image shift (-L, 0 or +L) that brings xj to the image nearest xi, so
  // that the separation is evaluated as xi - (xj + shift), the way LAMMPS
  // evaluates it against a ghost atom.
  double image_shift(double xi, double xj) const {
    const double d = xi - xj;
    const double half = 0.5 * length;
    return d > half ? length : (d < -half ? -length : 0.0);
  }
  double min_image(double xi, double xj) const { return xi - (xj + image_shift(xi, xj)); }
  Vec3 min_image(Vec3 a, Vec3 b) const {
    return {min_image(a.x, b.x), min_image(a.y, b.y), min_image(a.z, b.z)};
  }
  // Wrap one coordinate into [0, L) as LAMMPS does at re-neighbouring.
  double wrap(double x) const {
    if (x < 0.0) x += length;
    if (x >= length) x -= length;
    if (x < 0.0 || x >= length) x -= length * std::floor(x / length);
    return x;
  }
};

}  // namespace greenpack
