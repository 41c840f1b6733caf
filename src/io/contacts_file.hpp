#pragma once
// Contact lists on disk, for coarse graining (format version 1, little endian):
//   "GPCONT01" | u32 version | u32 0x01020304 | f64 box length | u64 count |
//   count x { i64 id_i, i64 id_j, f64 xi[3], f64 xj[3], f64 force[3] }
// xj is j's image nearest i (xi - xj is the branch vector r_ij); force is the
// force on i from j. Written to PATH.tmp and renamed.
#include <string>
#include <vector>

#include "core/box.hpp"
#include "dem/contact_forces.hpp"

namespace greenpack {

void write_contacts(const std::string& path, const std::vector<ContactRecord>& contacts, const Box& box);
std::vector<ContactRecord> read_contacts(const std::string& path, Box* box = nullptr);

}  // namespace greenpack
