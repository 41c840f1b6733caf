#include "perturb/lammps_relaxation.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "core/error.hpp"
#include "core/process.hpp"
#include "io/atomic_file.hpp"
#include "perturb/swelling.hpp"

namespace greenpack {

namespace fs = std::filesystem;

LammpsEngine lammps_engine(long long ranks, const std::string& launcher, const std::string& executable) {
  if (ranks < 1) throw Error("engine.ranks must be >= 1");
  LammpsEngine e;
  e.ranks = int(ranks);
  e.executable = executable.empty() ? "lmp" : executable;
  const std::string text = !launcher.empty() ? launcher : ranks > 1 ? "mpirun -np {ranks}" : "";
  std::istringstream words(text);
  for (std::string w; words >> w;) {
    for (std::size_t k; (k = w.find("{ranks}")) != std::string::npos;) w.replace(k, 7, std::to_string(ranks));
    e.launcher.push_back(w);
  }
  return e;
}

std::vector<std::string> lammps_argv(const LammpsEngine& e, const std::string& deck) {
  std::vector<std::string> argv = e.launcher;
  // a relative path with a '/' names a file from here; the program starts in the run's directory
  argv.push_back(e.executable.find('/') != std::string::npos ? fs::absolute(e.executable).string() : e.executable);
  for (const char* a : {"-in", deck.c_str(), "-log", "log.lammps"}) argv.emplace_back(a);
  return argv;
}

namespace {

// the executable a bare name or a path names, or "" when there is none
std::string find_program(const std::string& name) {
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  for (std::string d; std::getline(dirs, d, ':');) {
    const fs::path f = fs::path(d.empty() ? "." : d) / name;
    if (access(f.c_str(), X_OK) == 0 && !fs::is_directory(f)) return f.string();
  }
  return "";
}

// the first N lines of a program's output that say something (banner rules left out), indented
std::string first_lines(const std::string& path, int n) {
  std::ifstream in(path);
  std::string out, line;
  for (int k = 0; k < n && std::getline(in, line);) {
    if (line.find_first_not_of("- \t") == std::string::npos) continue;
    out += "    " + line + "\n";
    ++k;
  }
  return out.empty() ? "    (nothing)\n" : out;
}

// Open MPI refuses to start as root: the launcher that works there
std::string launcher_hint(const std::string& screen) {
  std::ifstream in(screen);
  const std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (all.find("run as root") == std::string::npos && all.find("allow-run-as-root") == std::string::npos) return "";
  return "  As root, Open MPI's mpirun needs --allow-run-as-root: --set 'engine.launcher=mpirun --allow-run-as-root -np {ranks}' "
         "(or run greenpack as another user).";
}

StateSnapshot import_state(const std::string& dir, const std::string& atoms, const std::string& contacts,
                           const Particles& expected, const Box& box) {
  const std::string a = (fs::path(dir) / atoms).string(), c = (fs::path(dir) / contacts).string();
  for (const auto& f : {a, c})
    if (!fs::exists(f)) throw Error("the LAMMPS run left no dump " + f + " (see " + dir + "/log.lammps)");
  Particles p = read_lammps_dump(a);
  if (p.size() != expected.size())
    throw Error("LAMMPS dump " + a + " holds " + std::to_string(p.size()) + " atoms; the packing has " +
                std::to_string(expected.size()));
  // radius and mass are greenpack's (the dump's positions, velocities, forces are LAMMPS's)
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const auto k = std::size_t(expected.id[i]);
    p.radius[k] = expected.radius[i];
    p.mass[k] = expected.mass[i];
  }
  Box b;
  StateSnapshot s;
  s.contacts = read_lammps_contacts(a, c, &b);
  if (std::fabs(b.length - box.length) > 1e-12 * box.length)
    throw Error("LAMMPS dump " + a + ": the box length " + std::to_string(b.length) + " is not the packing's " +
                std::to_string(box.length));
  for (const auto& r : s.contacts)
    if (r.id_i < 0 || r.id_j < 0 || std::size_t(r.id_i) >= p.size() || std::size_t(r.id_j) >= p.size())
      throw Error("LAMMPS dump " + c + ": a contact names an atom the packing does not have");
  s.particles = std::move(p);
  s.virial_zz = virial_zz(s.contacts);
  return s;
}

}  // namespace

UnperturbedPoint unperturbed_point(const Packing& packing, const ProtocolParams& params) {
  UnperturbedPoint u{System(packing.particles, packing.box, params.engine), {}, {}};
  u.relax = relax(u.base, params.initial_relax);
  for (auto& v : u.base.particles_mut().velocity) v = {};
  for (auto& w : u.base.particles_mut().omega) w = {};
  const Particles& p0 = u.base.particles();
  const std::size_t c0 = centre_particle(p0, packing.box);
  u.cluster = swelling_cluster(p0, packing.box, c0, params.cluster_radius, params.cluster_fraction);
  return u;
}

LammpsPointDeck point_deck(const Particles& unperturbed, const std::vector<std::size_t>& cluster, double s,
                           const ProtocolParams& params, const std::string& comment) {
  if (params.method != RelaxMethod::damped)
    throw Error("relaxation.method = \"" + std::string(relax_method_name(params.method)) + "\": the LAMMPS deck runs the paper's damped relaxation only (\"damped\")");
  if (params.initial_relax.relative) throw Error("internal: the unperturbed relaxation's threshold must be absolute");
  LammpsPointDeck d;
  d.contact = params.engine.contact;
  d.skin = params.engine.skin;
  d.density = params.density;
  d.initial_threshold = params.initial_relax.tolerance;
  d.initial_max_steps = params.initial_relax.max_steps;
  d.initial_check_every = params.initial_relax.check_every;
  d.tolerance = params.relax.tolerance;
  d.max_steps = params.relax.max_steps;
  d.check_every = params.relax.check_every;
  if (!params.relax.relative) throw Error("internal: the swollen relaxation's threshold must be relative to F0");
  for (std::size_t i : cluster) d.swollen.push_back({(long long)unperturbed.id[i] + 1, 2.0 * (unperturbed.radius[i] * (1.0 + s))});
  d.comment = comment;
  return d;
}

void write_lammps_point(const std::string& dir, const Packing& prepared, const Particles& unperturbed,
                        const std::vector<std::size_t>& cluster, double s, const ProtocolParams& params,
                        const std::string& readme) {
  fs::create_directories(dir);
  const LammpsPointDeck d = point_deck(unperturbed, cluster, s, params,
                                       "greenpack point: swelling s = " + std::to_string(s) + " of " +
                                           std::to_string(cluster.size()) + " particles; friction mu = " +
                                           std::to_string(params.engine.contact.friction) +
                                           "\nrun: mpirun -np R lmp -in relax.in   (see README.txt)");
  write_lammps_data((fs::path(dir) / d.data_file).string(), prepared.particles, prepared.box, params.density);
  const std::string deck = lammps_point_deck(d);
  write_file_atomically((fs::path(dir) / "relax.in").string(), [&](std::ostream& o) { o << deck; });
  if (!readme.empty()) write_file_atomically((fs::path(dir) / "README.txt").string(), [&](std::ostream& o) { o << readme; });
}

ExternalRelaxationFn lammps_relaxation(const LammpsEngine& engine, const Packing& prepared, const ProtocolParams& params,
                                       const std::string& work_dir, LammpsRunInfo* info) {
  if (params.method != RelaxMethod::damped)  // said before any work, not after the unperturbed relaxation
    throw Error("relaxation.method = \"" + std::string(relax_method_name(params.method)) + "\" with engine.name = lammps: the LAMMPS deck runs the paper's damped relaxation only (\"damped\")");
  for (const std::string& prog : {engine.launcher.empty() ? engine.executable : engine.launcher[0], engine.executable})
    if (find_program(prog).empty())
      throw Error("engine.name = lammps: cannot find the program '" + prog + "'" +
                  (prog == engine.executable ? " (LAMMPS: install it, put it in PATH or give engine.executable)"
                                             : " (engine.launcher)"));
  return [=](const System& unperturbed, const std::vector<std::size_t>& cluster, double s) {
    const int k = info ? info->runs : 0;
    const std::string dir = fs::absolute(fs::path(work_dir) / ("run_" + std::to_string(k))).string();
    write_lammps_point(dir, prepared, unperturbed.particles(), cluster, s, params, "");
    const std::vector<std::string> argv = lammps_argv(engine, "relax.in");
    const std::string screen = dir + "/screen.txt";
    const int rc = run_program(argv, screen, dir);
    std::string cmd;
    for (const auto& a : argv) cmd += (cmd.empty() ? "" : " ") + a;
    cmd += ", in lammps/run_" + std::to_string(k);
    const std::string logf = dir + "/log.lammps";
    LammpsPointLog log;
    if (fs::exists(logf)) log = read_lammps_point_log(logf);
    if (log.error.empty() && fs::exists(screen)) log.error = read_lammps_point_log(screen).error;
    if (!log.error.empty()) throw Error("LAMMPS failed (" + cmd + "): " + log.error);
    if (rc == 127) throw Error("could not start LAMMPS (" + cmd + ")");
    if (rc != 0)
      throw Error("LAMMPS exited with status " + std::to_string(rc) + " (" + cmd + "); the first lines of its output (lammps/run_" +
                  std::to_string(k) + "/screen.txt):\n" + first_lines(screen, 8) + launcher_hint(screen));
    if (!log.initial.found || !log.relax.found)
      throw Error("the LAMMPS log " + logf + " does not record the " + std::string(log.initial.found ? "swollen" : "unperturbed") +
                  " relaxation (a deck other than greenpack's, or a cut run)");
    ExternalRelaxation x;
    // the states as LAMMPS has them; radii and masses of the swollen ones from greenpack's swelling
    Particles swollen = unperturbed.particles();
    swell(swollen, cluster, s, params.density);
    x.initial = import_state(dir, "initial_atoms.dump", "initial_contacts.dump", unperturbed.particles(), unperturbed.box());
    x.final_state = import_state(dir, "final_atoms.dump", "final_contacts.dump", swollen, unperturbed.box());
    RelaxRecord& r = x.relax;
    r.steps = log.relax.steps;
    r.initial_residual = log.relax.initial_residual;
    r.threshold = log.relax.threshold;
    r.residual = log.relax.residual;
    r.converged = r.residual <= r.threshold;
    for (const auto& [step, res] : log.relax.history) r.history.emplace_back(step, res);
    if (info) {
      info->version = log.version;
      info->ranks = engine.ranks;
      info->argv = argv;
      info->work_dir = work_dir;
      info->initial_steps = log.initial.steps;
      info->runs = k + 1;
    }
    return x;
  };
}

}  // namespace greenpack
