#include "pipeline/setup.hpp"
#include "core/constants.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "pipeline/analysis_step.hpp"
#include "pipeline/cg_step.hpp"
#include "core/decimal.hpp"
#include "core/error.hpp"
#include "core/hash.hpp"
#include "core/memory.hpp"
#include "dem/contact_law.hpp"
#include "io/checkpoint.hpp"
#include "io/json_file.hpp"
#include "packing/compression.hpp"
#include "packing/disorder.hpp"

#include "cg/symmetric_fill.hpp"

namespace greenpack {

double reference_pair_mass(const Config& c) { return 0.5 * (c.contact.density * pi / 6.0); }

EngineParams engine_params(const Config& c) {
  EngineParams e;
  auto& k = e.contact;
  if (!contact_law_from_name(c.contact.law, &k.law)) throw Error("contact.law = \"" + c.contact.law + "\" is not a contact law (hooke or hertz)");
  k.kn = c.contact.kn;
  k.kt = c.contact.kt_over_kn * c.contact.kn;
  k.gamman = ContactParams::gamman_for_restitution(c.contact.restitution, k.kn, reference_pair_mass(c));
  k.gammat = c.contact.gammat_over_gamman * k.gamman;
  k.friction = c.contact.friction;
  k.dt = c.integration.dt;
  e.skin = c.integration.skin;
  e.threads = int(c.integration.threads);
  e.sort_every = int(c.integration.sort_every);
  return e;
}

namespace {

double particle_count(const Config& c) { return 4.0 * double(c.packing.cells) * double(c.packing.cells) * double(c.packing.cells); }
// the box of the lattice at phi: a = (2 pi / (3 phi))^(1/3) d
double box_length(const Config& c) { return double(c.packing.cells) * std::cbrt(2.0 * pi / (3.0 * c.packing.phi)); }
// points per side of the coarse-graining grid of this box (FFT-friendly, as the run makes it)
int grid_side(const Config& c) { return make_grid(Box{box_length(c)}, c.cg.spacing).n; }

}  // namespace

// Whether a run of C will be symmetry-reduced (packing.symmetry auto or a group, the perfect
// lattice, greenpack's engine): the estimate's premise; the run itself checks the state.
bool runs_on_wedge(const Config& c) {
  return c.packing.symmetry != "full" && c.perturbation.kind == "swelling" && c.engine.name == "native" && c.packing.protocol == "lattice" && c.packing.jitter == 0 &&
         c.packing.polydispersity == 0 && c.packing.vacancies == 0;
}

namespace {

// On the wedge, the memory of the full-box outputs: the contact files unfold one state's list at
// a time (~6 contacts of 120 B per particle), the .vtu files their per-particle arrays.
double full_box_outputs(const Config& c, bool field) {
  if (!field || !runs_on_wedge(c)) return 0;
  return ((c.output.contacts ? 800.0 : 0.0) + (c.output.vtu ? 300.0 : 0.0)) * particle_count(c);
}

// The particles a wedge run simulates: N/|G| plus the sites on the wedge's faces (measured for
// cubic: 6 181, 45 961 and 354 321 at N = 256 000, 2 048 000 and 16 384 000; 0.205 N^(2/3)).
double simulated_particles(const Config& c) {
  const double n = particle_count(c);
  return c.packing.symmetry == "octant" ? n / 8 + 1.5 * std::pow(n, 2.0 / 3.0) : n / 48 + 0.205 * std::pow(n, 2.0 / 3.0);
}

}  // namespace

// Measured (peak RSS of `greenpack run`): the full box costs ~4 kB per particle (the engine, its
// contact list and both states' contact lists). A wedge run holds nothing of the full box but the
// orbit table (8 B a particle) beside the program's own ~30 MB. Per simulated particle: while relaxing, the engine (~0.9 kB) and
// two states (~1.48 kB each: the representatives and the contact rows); then the branches that
// reach the wedge (88 B each with their deposit order, b of them a simulated particle: 24.8 and
// 17.8 measured at N = 256 000 and 2 048 000, b = 10.8 + 888 N^(-1/3)) made from the rows, which go
// as they are read; then the field (its deposited components on the octant); then the analysis
// (the field's asked components and about 1.3 components' worth of its own).
std::uint64_t estimated_peak_memory(const Config& c, bool field) {
  const bool wedge = field && runs_on_wedge(c);
  const double n = particle_count(c);
  if (!wedge) {
    double bytes = 64e6 + 4096.0 * n;
    if (field && c.cg.method != "none") {
      const double side = grid_side(c);
      bytes += 8.0 * double(cg_settings(c).components.size() + 1) * 1.05 * side * side * side;
    }
    return std::uint64_t(bytes);
  }
  const double held = 30e6 + 8.3 * n + full_box_outputs(c, field), owned = simulated_particles(c);
  const double engine = 900, state = 1480;
  double peak = held + owned * (engine + 2 * state);
  if (c.cg.method != "none") {
    const double branches = 88 * (10.8 + 888 / std::cbrt(n));  // a simulated particle's
    std::vector<StressComponent> comps = cg_settings(c).components;
    const double asked = double(comps.size());
    double side = grid_side(c), pad = 1.05;
    if (c.cg.method == "fft") {  // the octant (c0 is a node of the lattice's even grid), the group's closure deposited
      comps = component_closure(comps, c.packing.symmetry == "octant" ? SymmetryKind::octant : SymmetryKind::cubic);
      side = std::floor(side / 2) + 1, pad = 1.0;
    }
    const double array = 8.0 * pad * side * side * side;
    peak = std::max({peak, held + owned * (2 * state + 0.5 * branches), held + owned * branches + double(comps.size()) * array,
                     held + (asked + 1.3) * array});
  }
  return std::uint64_t(peak);
}

std::uint64_t estimated_disk(const Config& c) {
  const double n = particle_count(c);
  double bytes = 1e6;
  if (c.output.contacts) bytes += 2 * 6 * n * 89;  // initial.contacts + final.contacts
  if (c.output.vtu) bytes += 2 * 130 * n;          // initial.vtu + final.vtu (states.pvd: a few hundred bytes)
  if (c.cg.method != "none") {
    const CgSettings s = cg_settings(c);
    const double side = grid_side(c);
    const double field = side * side * side * double(s.saved.size()) * (s.precision == FieldPrecision::float32 ? 4 : 8);
    bytes += (s.vti ? field : 0) + (s.npy ? field : 0);
  }
  return std::uint64_t(bytes);
}

namespace {

// the trajectory frames greenpack simulate writes: the first state and one every dump_every steps
std::int64_t trajectory_frames(const Config& c) {
  return c.simulate.dump_every > 0 ? c.simulate.steps / c.simulate.dump_every + 1 : 0;
}

}  // namespace

std::uint64_t estimated_simulate_disk(const Config& c, double particles) {
  const double n = particles >= 0 ? particles : particle_count(c);
  return std::uint64_t(1e5 + 420 * n + double(trajectory_frames(c)) * 165 * n);
}

std::string point_plan(const Config& c, bool field) {
  char b[600];
  const double need = double(estimated_peak_memory(c, field)), have = double(memory_available());
  std::string grid = "none";
  if (field && c.cg.method != "none") {
    grid = std::to_string(grid_side(c)) + "^3 (" + c.cg.method + ", w = " + shortest_decimal(c.cg.width) + " d)";
  }
  std::snprintf(b, sizeof b,
                "  N = %.0f particles (packing.cells = %lld, phi = %g), box L = %.4g d\n"
                "  field grid: %s\n"
                "  peak memory: about %.3g GB (this process may use %.3g GB)%s\n",
                particle_count(c), (long long)c.packing.cells, c.packing.phi, box_length(c), grid.c_str(), need / 1e9, have / 1e9,
                need > have ? " -- TOO MUCH: it would be refused" : "");
  std::string out = b;
  if (field) {
    std::snprintf(b, sizeof b, "  disk: about %.3g GB per run directory\n", double(estimated_disk(c)) / 1e9);
  } else {
    const std::int64_t frames = trajectory_frames(c);
    std::snprintf(b, sizeof b, "  disk: about %.3g GB (the checkpoint%s)\n", double(estimated_simulate_disk(c)) / 1e9,
                  frames > 0 ? (" and " + std::to_string(frames) + " trajectory frames").c_str() : "");
  }
  out += b;
  return out;
}

void check_memory(const Config& c, bool field, int copies) {
  const double need = double(estimated_peak_memory(c, field)) * copies, have = double(memory_available());
  if (need > have) {
    char b[400];
    std::snprintf(b, sizeof b,
                  "packing.cells = %lld (N = %.4g%s) needs about %.3g GB of memory%s; this process may use %.3g GB "
                  "(physical memory, cgroup and ulimit): use fewer cells%s",
                  (long long)c.packing.cells, particle_count(c),
                  field && c.cg.method != "none" ? ", with its coarse-graining grid" : "", need / 1e9,
                  copies > 1 ? (" for " + std::to_string(copies) + " points side by side").c_str() : "", have / 1e9,
                  field ? ", a larger cg.spacing or fewer --jobs" : "");
    std::string message = b;
    const double outputs = full_box_outputs(c, field) * copies;
    if (outputs > 0.1 * need)  // the wedge's run itself is small: say what the full-box files take
      message += "; of that, about " + shortest_decimal(std::round(outputs / 1e8) / 10) + " GB unfolds the full box for " +
                 (c.output.contacts && c.output.vtu ? "initial/final.contacts and the .vtu files (output.contacts = false "
                                                      "and output.vtu = false turn them off)"
                  : c.output.contacts ? "initial/final.contacts (output.contacts = false turns them off)"
                                      : "the .vtu files (output.vtu = false turns them off)");
    throw Error(message);
  }
}

RunSettings run_settings(const Config& c) {
  RunSettings s{protocol_params(c), cg_settings(c), analysis_settings(c)};
  // the calibration's first iterate; with no target F_app the swelling is the one given
  s.swelling_guessed = c.perturbation.kind == "swelling" && c.perturbation.force > 0 && c.perturbation.swelling_guess > 0;
  if (s.swelling_guessed) s.protocol.swelling = c.perturbation.swelling_guess;
  if (s.protocol.force_target == 0 && s.protocol.swelling == 0)
    throw Error("perturbation.swelling = 0 and perturbation.force = 0: nothing perturbs the packing");
  const double L = box_length(c);
  check_cg_width(s.cg, L);
  // the perfect lattice's spheres touch only from phi = pi / (3 sqrt 2) on: below, nothing carries a force
  const double touching = pi / (3 * std::sqrt(2.0));
  if (c.packing.protocol == "lattice" && c.packing.jitter == 0 && c.packing.polydispersity == 0 && c.packing.phi < touching)
    throw Error("packing.phi = " + shortest_decimal(c.packing.phi) + ": the FCC lattice's spheres touch only from phi = " +
                shortest_decimal(touching) + " (pi / (3 sqrt 2)) on; below it the packing has no contacts and no response "
                "(the paper's phi is 0.742)");
  // a source that is most of the box leaves no layer to scan
  const double cluster = c.perturbation.cluster_radius > 0
                             ? c.perturbation.cluster_radius
                             : std::cbrt(3.0 * c.perturbation.cluster_fraction * L * L * L / (4 * pi));
  check_room_to_scan(cluster, L, s.analysis,
                     c.perturbation.cluster_radius > 0
                         ? "perturbation.cluster_radius = " + shortest_decimal(cluster)
                         : "perturbation.cluster_fraction = " + shortest_decimal(c.perturbation.cluster_fraction) +
                               " (a cluster of radius ~" + shortest_decimal(std::round(cluster * 100) / 100) + " d)");
  return s;
}

Packing make_packing(const Config& c) {
  const double phi0 = c.packing.protocol == "compress" ? c.packing.phi_start : c.packing.phi;
  Packing p = make_fcc(int(c.packing.cells), phi0, 1.0, c.contact.density);
  Disorder d;
  d.jitter = c.packing.jitter;
  d.polydispersity = c.packing.polydispersity;
  d.vacancies = c.packing.vacancies;
  d.seed = std::uint64_t(c.packing.seed);
  d.density = c.contact.density;
  if (d.jitter > 0 || d.polydispersity > 0 || d.vacancies > 0) apply_disorder(p, d);
  if (c.packing.protocol == "compress") {
    CompressionParams cp;
    cp.stages = int(c.packing.compression_stages);
    p = compress(std::move(p), c.packing.phi, engine_params(c), cp);
  }
  return p;
}

std::optional<FccLattice> wedge_lattice(const Config& c) {
  if (!runs_on_wedge(c)) return std::nullopt;
  return fcc_lattice(int(c.packing.cells), c.packing.phi, 1.0, c.contact.density);
}

ProtocolParams protocol_params(const Config& cfg) {
  ProtocolParams pp;
  pp.engine = engine_params(cfg);
  pp.density = cfg.contact.density;
  pp.perturbation = cfg.perturbation.kind == "point_force" ? Perturbation::point_force : Perturbation::swelling;
  pp.swelling = cfg.perturbation.swelling;
  pp.force_target = cfg.perturbation.force;
  if (pp.perturbation == Perturbation::point_force) {  // the keys that do not apply, named
    if (!(cfg.perturbation.force > 0))
      throw Error("perturbation.kind = point_force: perturbation.force = " + shortest_decimal(cfg.perturbation.force) +
                  "; the point force needs a magnitude above 0 (in k d)");
    // at kn d the load alone would close a contact by a whole diameter (and its square, the
    // relaxation's residual scale, overflows long before 1e300)
    if (!(cfg.perturbation.force < cfg.contact.kn))
      throw Error("perturbation.kind = point_force: perturbation.force = " + shortest_decimal(cfg.perturbation.force) +
                  " k d is at least contact.kn = " + shortest_decimal(cfg.contact.kn) +
                  ", a force that would push the centre particle through a whole diameter of overlap; allowed: "
                  "0 < perturbation.force < contact.kn (the paper's forces are 0.0005 to 0.25 k d)");
    if (cfg.was_given("perturbation.swelling"))
      throw Error("perturbation.swelling does not apply to perturbation.kind = point_force (the force perturbation.force is "
                  "applied as given); remove the key");
    if (cfg.packing.symmetry == "cubic" || cfg.packing.symmetry == "octant")
      throw Error("packing.symmetry = " + cfg.packing.symmetry + ": perturbation.kind = point_force breaks the mirror z -> -z "
                  "(use packing.symmetry = full or auto, which runs it on the full box)");
    if (cfg.engine.name != "native")
      throw Error("perturbation.kind = point_force runs in greenpack's own engine only (engine.name = native); LAMMPS runs the "
                  "swelling");
  }
  if (pp.perturbation == Perturbation::swelling && cfg.perturbation.swelling > 0 && 1.0 + cfg.perturbation.swelling == 1.0)
    throw Error("perturbation.swelling = " + shortest_decimal(cfg.perturbation.swelling) +
                ": 1 + s rounds to 1 in double precision, so no diameter would change; allowed: s above about 1e-15 "
                "(the paper's are about 1e-4 to 1e-2)");
  pp.force_tolerance = cfg.perturbation.force_tolerance;
  pp.cluster_fraction = cfg.perturbation.cluster_fraction;
  pp.cluster_radius = cfg.perturbation.cluster_radius;
  pp.method = parse_relax_method(cfg.relaxation.method);
  pp.relax = {cfg.relaxation.tolerance, true, cfg.relaxation.max_steps, int(cfg.relaxation.check_every)};
  pp.fire.dt_max_factor = cfg.relaxation.fire_dt_max;
  pp.symmetry = cfg.packing.symmetry;
  if (pp.symmetry == "cubic" || pp.symmetry == "octant") {  // name the key; the state itself is checked too
    for (const auto& [key, v] : {std::pair{"packing.jitter", cfg.packing.jitter}, {"packing.polydispersity", cfg.packing.polydispersity},
                                 {"packing.vacancies", cfg.packing.vacancies}})
      if (v > 0)
        throw Error("packing.symmetry = " + pp.symmetry + ": " + key + " = " + shortest_decimal(v) +
                    " breaks the symmetry about c0 (use packing.symmetry = auto or full)");
    if (cfg.engine.name != "native")
      throw Error("packing.symmetry = " + pp.symmetry + " reduces greenpack's own engine; engine.name = " + cfg.engine.name +
                  " simulates the full box (use packing.symmetry = auto or full)");
  }
  if (cfg.engine.name != "native") pp.symmetry = "full";  // another engine simulates the full box
  // one rule for auto and an explicit group: any jitter, polydispersity or vacancy breaks the
  // symmetry, however small (auto runs the full box; a group named is refused above)
  if (pp.symmetry == "auto" && !runs_on_wedge(cfg)) pp.symmetry = "full";
  return pp;
}

Packing make_packing_cached(const Config& c, const std::string& cache_dir, std::string* source) {
  if (c.packing.protocol != "compress" || cache_dir.empty()) {
    if (source) *source = c.packing.protocol == "compress" ? "computed" : "lattice";
    return make_packing(c);
  }
  namespace fs = std::filesystem;
  // everything the compressed state depends on; the thread count does not matter
  nlohmann::json key = c.to_json();
  key = {{"packing", key["packing"]}, {"contact", key["contact"]}, {"integration", key["integration"]}};
  key["integration"].erase("threads");
  const std::string text = key.dump();
  const fs::path base = fs::path(cache_dir) / hash_hex(text);
  // the key is stored beside the state and compared, so a hash collision cannot mix packings
  // a cache entry that cannot be read (corrupt, truncated) is reported and made again
  std::ifstream kin(base.string() + ".json");
  if (kin && fs::exists(base.string() + ".ckpt")) {
    std::string file = base.string() + ".json";
    try {
      nlohmann::json stored;
      kin >> stored;
      if (stored == key) {
        file = base.string() + ".ckpt";
        const Checkpoint ck = read_checkpoint(file);
        if (source) *source = "cache";
        return {ck.particles, ck.box};
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "greenpack: warning: packing cache file %s is unreadable (%s); computing the packing again\n",
                   file.c_str(), e.what());
    }
  }
  Packing p = make_packing(c);
  fs::create_directories(cache_dir);
  Checkpoint ck;
  ck.box = p.box;
  ck.engine = engine_params(c);
  ck.particles = p.particles;
  ck.reference = p.particles.position;
  write_checkpoint(base.string() + ".ckpt", ck);  // state first, key last: a key always has its state
  write_json_file(base.string() + ".json", key);
  if (source) *source = "computed";
  return p;
}

}  // namespace greenpack
