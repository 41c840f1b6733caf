#include "io/lammps.hpp"

#include "dem/contact_law.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <cmath>
#include <cstdint>
#include <vector>
#include <sstream>
#include <map>
#include <unordered_map>

#include "core/error.hpp"
#include "io/input_file.hpp"
#include "io/contacts_file.hpp"
#include "io/atomic_file.hpp"

namespace greenpack {

void write_lammps_data(const std::string& path, const Particles& p, const Box& box, double density) {
  write_file_atomically(path, [&](std::ostream& out) {
    char line[512];
    auto put = [&](int n) { out.write(line, std::min<std::streamsize>(n, sizeof line - 1)); };
    put(std::snprintf(line, sizeof line, "greenpack state\n\n%zu atoms\n1 atom types\n\n", p.size()));
    for (const char* ax : {"x", "y", "z"}) put(std::snprintf(line, sizeof line, "0 %.17g %slo %shi\n", box.length, ax, ax));
    put(std::snprintf(line, sizeof line, "\nAtoms # sphere\n\n"));
    for (std::size_t i = 0; i < p.size(); ++i)
      put(std::snprintf(line, sizeof line, "%lld 1 %.17g %.17g %.17g %.17g %.17g\n", (long long)p.id[i] + 1, 2.0 * p.radius[i],
                        density, p.position[i].x, p.position[i].y, p.position[i].z));
    put(std::snprintf(line, sizeof line, "\nVelocities\n\n"));
    for (std::size_t i = 0; i < p.size(); ++i)
      put(std::snprintf(line, sizeof line, "%lld %.17g %.17g %.17g %.17g %.17g %.17g\n", (long long)p.id[i] + 1, p.velocity[i].x,
                        p.velocity[i].y, p.velocity[i].z, p.omega[i].x, p.omega[i].y, p.omega[i].z));
  });
}

std::string lammps_input(const std::string& data_file, const std::string& dump_file,
                         const ContactParams& c, double skin, long steps) {
  char buf[4096];
  std::snprintf(buf, sizeof buf,
                "units lj\natom_style sphere\nboundary p p p\ncomm_modify vel yes\n"
                "atom_modify map array\nread_data %s\n"
                "pair_style %s %.17g %.17g %.17g %.17g %.17g 1\npair_coeff * *\n"
                "neighbor %.17g bin\nneigh_modify delay 0 every 1 check yes\n"
                "timestep %.17g\nfix 1 all nve/sphere\nthermo %ld\n"
                "dump d all custom %ld %s id x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz\n"
                "dump_modify d sort id format float %%.17g\n"
                "run %ld\n",
                data_file.c_str(), lammps_pair_style(c), c.kn, c.kt, c.gamman, c.gammat, c.friction, skin, c.dt,
                steps > 0 ? steps : 1, steps > 0 ? steps : 1, dump_file.c_str(), steps);
  return buf;
}

namespace {

// The last snapshot of a LAMMPS text dump: timestep, box bounds (atoms
// dumps), column names and rows.
struct DumpSnapshot {
  long long timestep = -1;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  std::uint64_t first_row_line = 0;  // the file's line of rows[0] (row k: first_row_line + k)
};

// A LAMMPS text dump read line by line, counting lines for the messages.
class DumpLines {
 public:
  explicit DumpLines(const std::string& path) : path_((check_input_file(path, "the LAMMPS dump"), path)), in_(path, std::ios::binary) {
    if (!in_) throw Error("cannot read LAMMPS dump " + path);
    in_.seekg(0, std::ios::end);
    bytes_ = std::uint64_t(in_.tellg());
    in_.seekg(0);
  }
  bool next(std::string& line) {
    if (!std::getline(in_, line)) return false;
    ++number_;
    // LAMMPS ends every line: a last line without its end is a cut file (and a cut number would pass)
    if (in_.eof()) fail("the last line has no line end (the file is truncated)");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  }
  // the line after an ITEM line, which must be there
  std::string value_line(const std::string& item) {
    std::string line;
    if (!next(line)) throw Error("LAMMPS dump " + path_ + " is truncated after 'ITEM: " + item + "' (line " + std::to_string(number_) + ")");
    return line;
  }
  // a non-negative integer that is the whole line (spaces around allowed); `limit`: the largest allowed
  std::uint64_t count(const std::string& line, const std::string& what, std::uint64_t limit) const {
    const std::size_t a = line.find_first_not_of(" \t"), b = line.find_last_not_of(" \t");
    const std::string t = a == std::string::npos ? "" : line.substr(a, b - a + 1);
    std::uint64_t v = 0;
    bool ok = !t.empty() && t.size() <= 18;
    for (char c : t) ok = ok && c >= '0' && c <= '9', v = v * 10 + std::uint64_t(c - '0');
    if (!ok) fail("'" + line + "' is not " + what + " (a non-negative integer)");
    if (v > limit) fail(what + " " + t + " is more than the file can hold (" + std::to_string(bytes_) + " bytes)");
    return v;
  }
  // exactly `n` numbers, nothing else on the line
  void numbers(const std::string& line, std::vector<double>& out, std::size_t n) const {
    std::istringstream v(line);
    out.resize(n);
    for (double& x : out) v >> x;
    if (!v) fail("expected " + std::to_string(n) + " numbers in the line: " + line);
    v >> std::ws;
    if (!v.eof()) fail("more than " + std::to_string(n) + " values in the line: " + line);
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw Error("LAMMPS dump " + path_ + ", line " + std::to_string(number_) + ": " + why);
  }
  std::uint64_t bytes() const { return bytes_; }
  std::uint64_t line_number() const { return number_; }

 private:
  std::string path_;
  std::ifstream in_;
  std::uint64_t bytes_ = 0, number_ = 0;
};

// Every line must belong to an item: TIMESTEP, the count, BOX BOUNDS, the rows
// (and UNITS or TIME, which are skipped); anything else is an error naming
// the line, so no part of a damaged file is silently passed over.
DumpSnapshot read_last_snapshot(const std::string& path, const std::string& count_item, const std::string& rows_item) {
  DumpLines in(path);
  DumpSnapshot last, cur;
  std::string line;
  bool any = false, counted = false;
  while (in.next(line)) {
    if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
      line = in.value_line("TIMESTEP");
      cur = DumpSnapshot();
      counted = false;
      cur.timestep = (long long)in.count(line, "a timestep", std::uint64_t(1) << 62);
    } else if (line.rfind("ITEM: UNITS", 0) == 0 || line.rfind("ITEM: TIME", 0) == 0) {
      in.value_line(line.substr(6));
    } else if (line.rfind("ITEM: BOX BOUNDS", 0) == 0) {
      if (line.find(" xy") != std::string::npos) in.fail("a triclinic box (" + line + "); greenpack reads orthogonal boxes");
      {  // the boundary flags: periodic in every direction (LAMMPS's boundary p p p), as the box greenpack coarse-grains is
        std::istringstream f(line.substr(16));
        std::vector<std::string> flags;
        for (std::string w; f >> w;) flags.push_back(w);
        if (flags.size() != 3 || flags[0] != "pp" || flags[1] != "pp" || flags[2] != "pp")
          in.fail("'" + line + "': the box is not periodic in every direction; greenpack reads periodic boxes only, "
                  "'ITEM: BOX BOUNDS pp pp pp' (LAMMPS's boundary p p p)");
      }
      std::vector<double> b;
      for (int d = 0; d < 3; ++d) {
        line = in.value_line("BOX BOUNDS");
        in.numbers(line, b, 2);
        cur.lo[d] = b[0], cur.hi[d] = b[1];
        if (!std::isfinite(cur.lo[d]) || !std::isfinite(cur.hi[d]) || !(cur.hi[d] > cur.lo[d]))
          in.fail("'" + line + "' is not a box bound 'lo hi' with lo < hi");
      }
    } else if (line == "ITEM: " + count_item) {
      line = in.value_line(count_item);
      cur.rows.resize(in.count(line, "the number of " + std::string(count_item == "NUMBER OF ATOMS" ? "atoms" : "entries"), in.bytes() / 2));
      counted = true;
    } else if (line.rfind("ITEM: " + rows_item + " ", 0) == 0 || line == "ITEM: " + rows_item) {
      if (!counted) in.fail("'ITEM: " + rows_item + "' without 'ITEM: " + count_item + "' before it");
      std::istringstream h(line.substr(6 + rows_item.size()));
      for (std::string c; h >> c;) cur.columns.push_back(c);
      if (cur.columns.empty()) in.fail("'ITEM: " + rows_item + "' names no columns");
      cur.first_row_line = in.line_number() + 1;
      for (std::size_t k = 0; k < cur.rows.size(); ++k) {
        if (!in.next(line))
          throw Error("LAMMPS dump " + path + " is truncated (" + std::to_string(k) + " of " + std::to_string(cur.rows.size()) + " rows)");
        in.numbers(line, cur.rows[k], cur.columns.size());
      }
      last = cur;
      any = true;
      counted = false;
    } else {
      in.fail("unexpected line (not part of an ITEM: TIMESTEP, " + count_item + ", BOX BOUNDS or " + rows_item + " block): " + line);
    }
  }
  if (!any) throw Error("LAMMPS dump " + path + " holds no 'ITEM: " + rows_item + "' snapshot");
  return last;
}

std::size_t column_of(const DumpSnapshot& s, const std::string& path, const std::string& name, const std::string& needed) {
  for (std::size_t k = 0; k < s.columns.size(); ++k)
    if (s.columns[k] == name) return k;
  throw Error("LAMMPS dump " + path + " has no column '" + name + "' (needed: " + needed + ")");
}

// an atom id column value: a whole number in [1, limit]
long long atom_id(double v, const std::string& path, std::size_t limit) {
  if (!(v >= 1 && v <= double(limit) && v == std::floor(v)))
    throw Error("LAMMPS dump " + path + ": atom id " + std::to_string(v) + " is not a whole number in 1.." + std::to_string(limit));
  return (long long)v;
}

}  // namespace

Particles read_lammps_dump(const std::string& path) {
  const DumpSnapshot s = read_last_snapshot(path, "NUMBER OF ATOMS", "ATOMS");
  const std::string needed = "id x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz";
  std::vector<std::size_t> col;
  {
    std::istringstream names(needed);
    for (std::string n; names >> n;) col.push_back(column_of(s, path, n, needed));
  }
  Particles p;
  p.resize(s.rows.size());
  std::vector<char> seen(p.size(), 0);
  for (const auto& r : s.rows) {
    const long long id = atom_id(r[col[0]], path, p.size());
    const std::size_t i = std::size_t(id - 1);
    if (seen[i]++) throw Error("LAMMPS dump " + path + ": atom id " + std::to_string(id) + " appears twice in the last snapshot");
    auto v3 = [&](int k) { return Vec3{r[col[k]], r[col[k + 1]], r[col[k + 2]]}; };
    p.id[i] = id - 1;
    p.position[i] = v3(1); p.velocity[i] = v3(4); p.omega[i] = v3(7); p.force[i] = v3(10); p.torque[i] = v3(13);
  }
  if (p.size() == 0) throw Error("LAMMPS dump " + path + " holds no snapshot with atoms");
  return p;
}

std::vector<ContactRecord> read_lammps_contacts(const std::string& atoms_dump, const std::string& contacts_dump, Box* box_out) {
  const DumpSnapshot atoms = read_last_snapshot(atoms_dump, "NUMBER OF ATOMS", "ATOMS");
  const DumpSnapshot local = read_last_snapshot(contacts_dump, "NUMBER OF ENTRIES", "ENTRIES");
  if (atoms.timestep != local.timestep)
    throw Error("LAMMPS dumps of different timesteps: " + atoms_dump + " ends at step " + std::to_string(atoms.timestep) +
                ", " + contacts_dump + " at step " + std::to_string(local.timestep));
  const double L = atoms.hi[0] - atoms.lo[0];
  if (!(L > 0)) throw Error("LAMMPS dump " + atoms_dump + " has no ITEM: BOX BOUNDS in its last snapshot");
  for (int d = 1; d < 3; ++d)
    if (std::fabs(atoms.hi[d] - atoms.lo[d] - L) > 1e-12 * L)
      throw Error("LAMMPS dump " + atoms_dump + ": the box is not cubic; greenpack coarse-grains cubic periodic boxes");
  const Box box{L};
  auto column = [&](const char* name) { return column_of(atoms, atoms_dump, name, "id x y z"); };
  const std::size_t cid = column("id"), cx = column("x"), cy = column("y"), cz = column("z");
  std::unordered_map<long long, Vec3> pos;
  const std::size_t id_limit = std::size_t(1) << 53;
  for (const auto& r : atoms.rows)
    if (!pos.emplace(atom_id(r[cid], atoms_dump, id_limit), Vec3{r[cx] - atoms.lo[0], r[cy] - atoms.lo[1], r[cz] - atoms.lo[2]}).second)
      throw Error("LAMMPS dump " + atoms_dump + ": atom id " + std::to_string((long long)r[cid]) + " appears twice in the last snapshot");
  const std::size_t nc = local.columns.size();
  if (nc != 5 && nc != 8)
    throw Error("LAMMPS dump " + contacts_dump + " has " + std::to_string(nc) +
                " columns; expected 5 (id_i id_j fx fy fz) or 8 (id_i id_j fx fy fz ftx fty ftz)");
  std::vector<ContactRecord> out;
  // each pair once (compute pair/local writes one row per pair): the line where each was first seen
  std::map<std::pair<long long, long long>, std::uint64_t> seen_pairs;
  for (std::size_t k = 0; k < local.rows.size(); ++k) {
    const auto& r = local.rows[k];
    const std::uint64_t line = local.first_row_line + k;
    {
      const long long a = atom_id(r[0], contacts_dump, id_limit), b_id = atom_id(r[1], contacts_dump, id_limit);
      const auto [at, fresh] = seen_pairs.emplace(std::pair{std::min(a, b_id), std::max(a, b_id)}, line);
      if (!fresh)
        throw Error("LAMMPS dump " + contacts_dump + ", line " + std::to_string(line) + ": the pair of atoms " + std::to_string(a) +
                    " and " + std::to_string(b_id) + " is listed again (first at line " + std::to_string(at->second) +
                    "); each pair may appear once in a snapshot, as compute pair/local writes it");
    }
    Vec3 f{r[2], r[3], r[4]};
    const Vec3 ft = nc == 8 ? Vec3{r[5], r[6], r[7]} : Vec3{};
    if (f == Vec3{} && ft == Vec3{}) continue;
    const long long a = atom_id(r[0], contacts_dump, id_limit), b_id = atom_id(r[1], contacts_dump, id_limit);
    if (a == b_id) throw Error("LAMMPS dump " + contacts_dump + ": a contact of atom " + std::to_string(a) + " with itself");
    const auto i = pos.find(a), j = pos.find(b_id);
    if (i == pos.end() || j == pos.end())
      throw Error("LAMMPS dump " + contacts_dump + ": atom id " + std::to_string((long long)(i == pos.end() ? r[0] : r[1])) +
                  " is not in " + atoms_dump);
    const Vec3 xi = i->second, xj = xi - box.min_image(xi, j->second);
    const Vec3 b = xi - xj;
    const Vec3 total = f + ft;
    if (!(dot(b, b) > 0))
      throw Error("LAMMPS dump " + atoms_dump + ": atoms " + std::to_string(a) + " and " + std::to_string(b_id) + " in contact sit at the same place");
    const Vec3 fn = b * (dot(total, b) / dot(b, b));
    out.push_back({a - 1, b_id - 1, xi, xj, total, fn});
  }
  check_contact_records(out, box, "LAMMPS dumps " + atoms_dump + " + " + contacts_dump);
  if (box_out) *box_out = box;
  return out;
}

}  // namespace greenpack
