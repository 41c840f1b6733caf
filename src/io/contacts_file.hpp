#pragma once
// Contact lists on disk, for coarse graining and the sliding record
// (format version 2, little endian):
//   "GPCONT01" | u32 version | u32 0x01020304 | f64 box length | u64 count |
//   count x { i64 id_i, i64 id_j, f64 xi[3], f64 xj[3], f64 force[3], u8 flags }
// xj is j's image nearest i (xi - xj is the branch vector r_ij); force is the
// force on i from j; flags bit 0 is `slid` (the contact reached the Coulomb
// limit during the relaxation that produced this state), the other bits are 0.
// Version 1 files (records without the flags byte) are read with slid = false;
// `has_slid` tells the caller which it was. Written to PATH.tmp and renamed.
#include <string>
#include <vector>

#include "core/box.hpp"
#include "dem/contact_forces.hpp"

namespace greenpack {

void write_contacts(const std::string& path, const std::vector<ContactRecord>& contacts, const Box& box);
std::vector<ContactRecord> read_contacts(const std::string& path, Box* box = nullptr, bool* has_slid = nullptr);

// What every contact reader checks before a record is used: a finite, positive box length, and
// for each record finite positions and force, xi within a box length of the box [0, L) and a
// branch xi - xj no longer than the box's half diagonal (xj is j's image nearest i). Throws an
// Error naming FILE, the first bad record (0-based) and its value.
void check_contact_records(const std::vector<ContactRecord>& contacts, const Box& box, const std::string& file);

}  // namespace greenpack
