#include "io/checkpoint.hpp"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "core/error.hpp"
#include "io/input_file.hpp"
#include "core/hash.hpp"
#include "io/atomic_file.hpp"

namespace greenpack {
namespace {

constexpr char magic[8] = {'G', 'P', 'C', 'K', 'P', 'T', '0', '1'};
constexpr std::size_t header_bytes = 8 + 4 + 4 + 8 + 8;

struct Writer {
  std::vector<unsigned char> buf;
  template <class T> void put(const T& v) {
    const auto* p = reinterpret_cast<const unsigned char*>(&v);
    buf.insert(buf.end(), p, p + sizeof(T));
  }
  template <class T> void put_array(const std::vector<T>& v) {
    const auto* p = reinterpret_cast<const unsigned char*>(v.data());
    buf.insert(buf.end(), p, p + v.size() * sizeof(T));
  }
};

struct Reader {
  const unsigned char* p;
  std::size_t n, at = 0;
  const std::string& path;
  template <class T> T get() {
    T v;
    need(sizeof(T));
    std::memcpy(&v, p + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  template <class T> void get_array(std::vector<T>& v, std::size_t count) {
    need(count * sizeof(T));
    v.resize(count);
    std::memcpy(v.data(), p + at, count * sizeof(T));
    at += count * sizeof(T);
  }
  void need(std::size_t k) {
    if (at + k > n) throw Error("checkpoint " + path + ": payload is inconsistent (record runs past its end)");
  }
};

}  // namespace

Checkpoint Checkpoint::capture(const System& s) {
  Checkpoint c;
  c.step = s.step_count();
  c.box = s.box();
  c.engine = s.params();
  c.particles = s.particles();
  c.reference = s.contacts().reference();
  c.history = s.history();
  if (s.is_wedge()) {
    // the owned particles only: the images follow from them and the spec
    const std::size_t n = s.owned_count();
    c.particles.resize(n);
    c.reference.resize(n);
    c.wedge = *s.wedge();
  }
  return c;
}

System Checkpoint::resume(int threads) const {
  EngineParams e = engine;
  e.threads = threads;
  System s = wedge ? System(particles, box, e, *wedge) : System(particles, box, e);
  s.restore(reference, history, step);
  return s;
}

void write_checkpoint(const std::string& path, const Checkpoint& c) {
  Writer w;
  const auto& p = c.particles;
  const std::uint64_t n = p.size();
  w.put(c.step); w.put(n); w.put(c.box.length);
  const auto& k = c.engine.contact;
  for (double v : {k.kn, k.kt, k.gamman, k.gammat, k.friction, k.dt, c.engine.skin}) w.put(v);
  w.put(std::int64_t(c.engine.sort_every));
  w.put_array(p.position); w.put_array(p.velocity); w.put_array(p.omega);
  w.put_array(p.force); w.put_array(p.torque); w.put_array(c.reference);
  w.put_array(p.radius); w.put_array(p.mass); w.put_array(p.id);
  const std::uint64_t nh = c.history.size();
  w.put(nh);
  for (std::size_t i = 0; i + 1 < c.history.offset.size(); ++i)
    for (std::int64_t e = c.history.offset[i]; e < c.history.offset[i + 1]; ++e) {
      w.put(std::int64_t(i)); w.put(c.history.partner_id[e]);
      for (int d = 0; d < 3; ++d) w.put(c.history.shear[3 * e + d]);
      w.put(std::uint8_t(std::size_t(e) < c.history.slid.size() ? c.history.slid[e] : 0));
    }
  // a full-box Hooke checkpoint is written as version 2 (no wedge section), byte for byte as
  // before; a wedge Hooke one as version 3; another law adds its section (version 4)
  const bool law_section = c.engine.contact.law != ContactLaw::hooke;
  const std::uint32_t version = law_section ? 4u : c.wedge ? 3u : 2u;
  if (version >= 3) w.put(std::uint8_t(c.wedge ? 1 : 0));
  if (c.wedge) {
    const WedgeSpec& ws = *c.wedge;
    const WedgeGeometry& g = ws.geometry;
    w.put(std::int32_t(g.group.kind == SymmetryKind::cubic ? 2 : 1));
    w.put(g.c0.x); w.put(g.c0.y); w.put(g.c0.z); w.put(g.tol);
    auto ints = [&](const auto& v) {
      w.put(std::uint64_t(v.size()));
      for (auto x : v) w.put(std::int32_t(x));
    };
    ints(ws.stab_offset); ints(ws.stab_ops); ints(ws.coset_offset); ints(ws.coset_ops); ints(ws.orbit_size);
  }
  if (law_section) w.put(std::uint8_t(c.engine.contact.law));
  Writer h;
  for (char ch : magic) h.put(ch);
  h.put(version); h.put(std::uint32_t(0x01020304));
  h.put(std::uint64_t(w.buf.size())); h.put(fnv1a(w.buf.data(), w.buf.size()));

  write_file_atomically(path, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(h.buf.data()), std::streamsize(h.buf.size()));
    out.write(reinterpret_cast<const char*>(w.buf.data()), std::streamsize(w.buf.size()));
  });
}

namespace {

// The header checked (magic, byte order, version, size, checksum); returns the payload's size.
std::uint64_t checked_payload_size(const std::vector<unsigned char>& all, const std::string& path, std::uint32_t* version_out) {
  std::uint32_t version, endian;
  std::uint64_t size, sum;
  std::memcpy(&version, &all[8], 4);
  std::memcpy(&endian, &all[12], 4);
  std::memcpy(&size, &all[16], 8);
  std::memcpy(&sum, &all[24], 8);
  if (endian != 0x01020304) throw Error("checkpoint " + path + ": written on a machine of other byte order");
  if (version < 1 || version > checkpoint_version)
    throw Error("checkpoint " + path + ": format version " + std::to_string(version) +
                " is not supported (this build reads versions 1 to " + std::to_string(checkpoint_version) + ")");
  if (all.size() - header_bytes < size)
    throw Error("checkpoint " + path + ": truncated: " + std::to_string(all.size()) + " bytes, expected " +
                std::to_string(header_bytes + size));
  if (all.size() - header_bytes > size)
    throw Error("checkpoint " + path + ": " + std::to_string(all.size() - header_bytes - size) +
                " unexpected trailing bytes");
  if (fnv1a(all.data() + header_bytes, size) != sum)
    throw Error("checkpoint " + path + ": checksum mismatch (the file is corrupt)");

  *version_out = version;
  return size;
}

// the shear history, per particle in CSR order (version 1 has no slid flags)
void read_history(Reader& r, std::uint64_t n, std::uint32_t version, ContactHistory& history) {
  const std::string& path = r.path;
  const std::uint64_t nh = r.get<std::uint64_t>();
  history.offset.assign(n + 1, 0);
  history.partner_id.resize(nh);
  history.shear.resize(3 * nh);
  history.slid.assign(nh, 0);  // version 1 has no slid record: nothing slid yet
  std::int64_t prev = -1;
  for (std::uint64_t e = 0; e < nh; ++e) {
    const auto idi = r.get<std::int64_t>();
    if (idi < prev || idi < 0 || std::uint64_t(idi) >= n) throw Error("checkpoint " + path + ": bad history record");
    prev = idi;
    ++history.offset[idi + 1];
    history.partner_id[e] = r.get<std::int64_t>();
    for (int d = 0; d < 3; ++d) history.shear[3 * e + d] = r.get<double>();
    if (version >= 2) {
      const auto f = r.get<std::uint8_t>();
      if (f > 1) throw Error("checkpoint " + path + ": bad slid flag in a history record");
      history.slid[e] = f;
    }
  }
  for (std::uint64_t i = 0; i < n; ++i) history.offset[i + 1] += history.offset[i];
}

// the wedge of a symmetry-reduced run (version 3): its group about c0 and the orbit tables
WedgeSpec read_wedge(Reader& r, std::uint64_t n, const Box& box) {
  const std::string& path = r.path;
  const auto kind = r.get<std::int32_t>();
  if (kind != 1 && kind != 2) throw Error("checkpoint " + path + ": bad symmetry kind " + std::to_string(kind));
  Vec3 c0;
  c0.x = r.get<double>(); c0.y = r.get<double>(); c0.z = r.get<double>();
  const double tol = r.get<double>();
  WedgeSpec ws;
  ws.geometry = WedgeGeometry(kind == 2 ? SymmetryKind::cubic : SymmetryKind::octant, box, c0, tol);
  const std::int32_t order = std::int32_t(ws.geometry.group.order());
  auto ints = [&](auto& v, std::uint64_t expect, std::int32_t lo, std::int32_t hi, const char* what) {
    const auto m = r.get<std::uint64_t>();
    if (expect != ~std::uint64_t(0) && m != expect)
      throw Error("checkpoint " + path + ": the wedge's " + what + " has " + std::to_string(m) + " entries, expected " +
                  std::to_string(expect));
    r.need(m * 4);
    v.resize(m);
    for (auto& x : v) {
      x = r.get<std::int32_t>();
      if (x < lo || x > hi) throw Error("checkpoint " + path + ": bad value in the wedge's " + what);
    }
  };
  const std::int32_t big = std::numeric_limits<std::int32_t>::max();
  ints(ws.stab_offset, n + 1, 0, big, "stabiliser offsets");
  ints(ws.stab_ops, ~std::uint64_t(0), 0, order - 1, "stabilisers");
  ints(ws.coset_offset, n + 1, 0, big, "coset offsets");
  ints(ws.coset_ops, ~std::uint64_t(0), 0, order - 1, "coset representatives");
  ints(ws.orbit_size, n, 1, order, "orbit sizes");
  auto csr_ok = [&](const std::vector<std::int32_t>& off, std::size_t total) {
    for (std::size_t i = 0; i + 1 < off.size(); ++i)
      if (off[i] > off[i + 1]) return false;
    return off.front() == 0 && std::size_t(off.back()) == total;
  };
  if (!csr_ok(ws.stab_offset, ws.stab_ops.size()) || !csr_ok(ws.coset_offset, ws.coset_ops.size()))
    throw Error("checkpoint " + path + ": the wedge's stabiliser or coset table is inconsistent");
  return ws;
}

}  // namespace

Checkpoint read_checkpoint(const std::string& path) {
  check_input_file(path, "the checkpoint");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("checkpoint " + path + ": cannot open for reading");
  std::vector<unsigned char> all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (all.size() < header_bytes || std::memcmp(all.data(), magic, 8) != 0)
    throw Error("checkpoint " + path + ": not a greenpack checkpoint (bad magic)");
  std::uint32_t version = 0;
  const std::uint64_t size = checked_payload_size(all, path, &version);
  Reader r{all.data() + header_bytes, size, 0, path};
  Checkpoint c;
  c.step = r.get<std::int64_t>();
  const std::uint64_t n = r.get<std::uint64_t>();
  if (n == 0 || n > (std::uint64_t(1) << 30)) throw Error("checkpoint " + path + ": bad particle count");
  c.box.length = r.get<double>();
  auto& k = c.engine.contact;
  k.kn = r.get<double>(); k.kt = r.get<double>(); k.gamman = r.get<double>(); k.gammat = r.get<double>();
  k.friction = r.get<double>(); k.dt = r.get<double>(); c.engine.skin = r.get<double>();
  c.engine.sort_every = int(r.get<std::int64_t>());
  auto& p = c.particles;
  r.get_array(p.position, n); r.get_array(p.velocity, n); r.get_array(p.omega, n);
  r.get_array(p.force, n); r.get_array(p.torque, n); r.get_array(c.reference, n);
  r.get_array(p.radius, n); r.get_array(p.mass, n); r.get_array(p.id, n);
  read_history(r, n, version, c.history);
  if (version >= 3 && r.get<std::uint8_t>() != 0) c.wedge = read_wedge(r, n, c.box);
  if (version >= 4) {
    const std::uint8_t law = r.get<std::uint8_t>();
    if (law != std::uint8_t(ContactLaw::hooke) && law != std::uint8_t(ContactLaw::hertz))
      throw Error("checkpoint " + path + ": contact law " + std::to_string(law) + " is not one this build knows (0 hooke, 1 hertz)");
    k.law = ContactLaw(law);
  }
  if (r.at != size) throw Error("checkpoint " + path + ": payload has unread bytes");
  return c;
}

}  // namespace greenpack
