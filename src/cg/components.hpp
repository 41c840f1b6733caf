#pragma once
// The six independent components of the symmetrised stress tensor, in VTK's
// symmetric-tensor order xx yy zz xy yz xz. A contact contributes
// F_a r_b; the off-diagonal components take the symmetric part
// (F_a r_b + F_b r_a) / 2, the stress of a body in torque balance.
#include <array>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/vec3.hpp"

namespace greenpack {

enum class StressComponent { xx, yy, zz, xy, yz, xz };

inline const std::array<const char*, 6>& component_names() {
  static const std::array<const char*, 6> names{"xx", "yy", "zz", "xy", "yz", "xz"};
  return names;
}

inline std::string component_name(StressComponent c) { return component_names()[int(c)]; }

inline StressComponent parse_component(const std::string& s, const std::string& key = "cg.components") {
  for (int c = 0; c < 6; ++c)
    if (s == component_names()[c]) return StressComponent(c);
  throw Error(key + ": unknown component '" + s + "' (allowed: xx yy zz xy yz xz)");
}

inline std::vector<StressComponent> all_components() {
  return {StressComponent::xx, StressComponent::yy, StressComponent::zz,
          StressComponent::xy, StressComponent::yz, StressComponent::xz};
}

// Symmetrised F (x) r for one component.
inline double contact_moment(Vec3 f, Vec3 r, StressComponent c) {
  switch (c) {
    case StressComponent::xx: return f.x * r.x;
    case StressComponent::yy: return f.y * r.y;
    case StressComponent::zz: return f.z * r.z;
    case StressComponent::xy: return 0.5 * (f.x * r.y + f.y * r.x);
    case StressComponent::yz: return 0.5 * (f.y * r.z + f.z * r.y);
    case StressComponent::xz: return 0.5 * (f.x * r.z + f.z * r.x);
  }
  return 0.0;
}

}  // namespace greenpack
