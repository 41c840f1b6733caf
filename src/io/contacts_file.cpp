#include "io/contacts_file.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "io/input_file.hpp"
#include "io/atomic_file.hpp"

namespace greenpack {
namespace {
constexpr char magic[8] = {'G', 'P', 'C', 'O', 'N', 'T', '0', '1'};
constexpr std::uint32_t version = 2;
constexpr std::size_t record_bytes_v1 = 2 * 8 + 9 * 8;
constexpr std::size_t record_bytes = record_bytes_v1 + 1;  // + flags
}  // namespace

void write_contacts(const std::string& path, const std::vector<ContactRecord>& contacts, const Box& box) {
  write_file_atomically(path, [&](std::ostream& out) {
    const std::uint32_t endian = 0x01020304;
    const std::uint64_t count = contacts.size();
    out.write(magic, 8);
    out.write(reinterpret_cast<const char*>(&version), 4);
    out.write(reinterpret_cast<const char*>(&endian), 4);
    out.write(reinterpret_cast<const char*>(&box.length), 8);
    out.write(reinterpret_cast<const char*>(&count), 8);
    for (const auto& c : contacts) {
      out.write(reinterpret_cast<const char*>(&c.id_i), 8);
      out.write(reinterpret_cast<const char*>(&c.id_j), 8);
      out.write(reinterpret_cast<const char*>(&c.xi), 24);
      out.write(reinterpret_cast<const char*>(&c.xj), 24);
      out.write(reinterpret_cast<const char*>(&c.force), 24);
      const char flags = c.slid ? 1 : 0;
      out.write(&flags, 1);
    }
  });
}

std::vector<ContactRecord> read_contacts(const std::string& path, Box* box, bool* has_slid) {
  check_input_file(path, "the contact list");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("contacts " + path + ": cannot open for reading");
  char m[8];
  std::uint32_t v = 0, endian = 0;
  double L = 0;
  std::uint64_t count = 0;
  in.read(m, 8);
  if (!in || std::memcmp(m, magic, 8) != 0) throw Error("contacts " + path + ": not a greenpack contact list (bad magic)");
  in.read(reinterpret_cast<char*>(&v), 4);
  in.read(reinterpret_cast<char*>(&endian), 4);
  in.read(reinterpret_cast<char*>(&L), 8);
  in.read(reinterpret_cast<char*>(&count), 8);
  if (!in || endian != 0x01020304) throw Error("contacts " + path + ": bad header");
  if (v != version && v != 1)
    throw Error("contacts " + path + ": format version " + std::to_string(v) + " is not supported (this build reads 1 and " +
                std::to_string(version) + ")");
  const std::size_t bytes = v == 1 ? record_bytes_v1 : record_bytes;
  const auto here = in.tellg();
  in.seekg(0, std::ios::end);
  const auto size = std::uint64_t(in.tellg() - here);
  if (size != count * bytes)
    throw Error("contacts " + path + ": truncated or corrupt: " + std::to_string(size) + " bytes of records, expected " +
                std::to_string(count * bytes));
  in.seekg(here);
  std::vector<ContactRecord> out(count);
  for (auto& c : out) {
    in.read(reinterpret_cast<char*>(&c.id_i), 8);
    in.read(reinterpret_cast<char*>(&c.id_j), 8);
    in.read(reinterpret_cast<char*>(&c.xi), 24);
    in.read(reinterpret_cast<char*>(&c.xj), 24);
    in.read(reinterpret_cast<char*>(&c.force), 24);
    if (v >= 2) {
      char flags = 0;
      in.read(&flags, 1);
      if (flags & ~1) throw Error("contacts " + path + ": unknown record flags (written by a newer greenpack?)");
      c.slid = (flags & 1) != 0;
    }
    const Vec3 d = c.xi - c.xj;
    c.normal_force = d * (dot(c.force, d) / dot(d, d));
  }
  if (!in) throw Error("contacts " + path + ": read failed");
  check_contact_records(out, Box{L}, "contacts " + path);
  if (box) box->length = L;
  if (has_slid) *has_slid = v >= 2;
  return out;
}

namespace {
std::string vec_text(Vec3 v) {
  char b[96];
  std::snprintf(b, sizeof b, "(%.17g, %.17g, %.17g)", v.x, v.y, v.z);
  return b;
}
bool finite(Vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
}  // namespace

void check_contact_records(const std::vector<ContactRecord>& contacts, const Box& box, const std::string& file) {
  const double L = box.length;
  if (!(std::isfinite(L) && L > 0)) throw Error(file + ": the box length " + std::to_string(L) + " is not a finite positive number");
  // positions are stored wrapped into [0, L) (LAMMPS: within a skin of it), so one box length either
  // side is generous; anything beyond is corrupt and would overflow the grid and shell indices
  auto inside = [&](Vec3 x) { return x.x >= -L && x.x <= 2 * L && x.y >= -L && x.y <= 2 * L && x.z >= -L && x.z <= 2 * L; };
  const double longest = 0.5 * std::sqrt(3.0) * L * (1 + 1e-9);
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    const ContactRecord& c = contacts[k];
    const std::string which = file + ": record " + std::to_string(k) + " (particles " + std::to_string(c.id_i) + " and " +
                              std::to_string(c.id_j) + ")";
    if (!finite(c.xi) || !finite(c.xj)) throw Error(which + " has a non-finite position " + vec_text(finite(c.xi) ? c.xj : c.xi));
    if (!finite(c.force)) throw Error(which + " has a non-finite force " + vec_text(c.force));
    if (!inside(c.xi) || !inside(c.xj))
      throw Error(which + " has the position " + vec_text(inside(c.xi) ? c.xj : c.xi) + ", more than a box length (L = " +
                  std::to_string(L) + ") outside the box: the file is corrupt");
    if (norm(c.xi - c.xj) > longest)
      throw Error(which + " has a branch of length " + std::to_string(norm(c.xi - c.xj)) +
                  ", longer than half the box's diagonal: the file is corrupt");
  }
}

}  // namespace greenpack
