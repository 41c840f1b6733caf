#pragma once
// Checkpoints: a versioned binary file with a checksum holding everything an
// unbroken run would carry into its next step -- particle state with forces
// and torques, the contact list's reference positions, the tangential history,
// the step, the box and the engine parameters. Format (little endian):
//   "GPCKPT01" | u32 version | u32 0x01020304 | u64 payload bytes | u64 FNV-1a(payload) | payload
// payload: i64 step, u64 N, f64 L, f64 kn kt gamman gammat mu dt skin, i64 sort_every,
//   N x (3 f64) x, v, omega, force, torque, reference; N f64 radius, mass; N i64 id;
//   u64 H, H x (i64 id_i, i64 id_j, 3 f64 shear, u8 slid),
//   version 3 only (a symmetry-reduced run; a full box is written as version 2): u8 1, i32 kind (1 octant, 2 cubic), 3 f64 c0, f64 tol, then
//   u64 count + i32 values for stab_offset, stab_ops, coset_offset, coset_ops, orbit_size;
//   version 4 (a contact law other than Hooke): u8 wedge flag (0: full box; 1: the wedge section
//   above follows), then u8 the law (ContactLaw: 1 hertz)
// A symmetry-reduced run keeps its owned particles only (N is their count) with the spec of
// its wedge; the images are made again from the positions of the last list build, as the
// unbroken run made them. Version 2 had no wedge byte, version 1 no slid byte either; both
// are still read (full box, every flag cleared for version 1).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dem/symmetry.hpp"
#include "dem/system.hpp"

namespace greenpack {

// 2: full box; 3: with the wedge section; 4: and the contact law after it (written only for a law
// other than Hooke, so that Hooke checkpoints stay what they were)
inline constexpr std::uint32_t checkpoint_version = 4;

struct Checkpoint {
  std::int64_t step = 0;
  Box box;
  EngineParams engine;
  Particles particles;
  std::vector<Vec3> reference;
  ContactHistory history;
  std::optional<WedgeSpec> wedge;  // a symmetry-reduced run: particles are the owned ones

  static Checkpoint capture(const System& s);
  // A system that continues exactly where the captured one stopped.
  System resume(int threads) const;
};

// Written to PATH.tmp and renamed, so a crash never leaves a half-written PATH.
void write_checkpoint(const std::string& path, const Checkpoint& c);
Checkpoint read_checkpoint(const std::string& path);

}  // namespace greenpack
