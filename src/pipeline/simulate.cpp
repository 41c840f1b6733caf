// `greenpack simulate`: packing -> optional swelling -> N steps, with checkpoints.
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "pipeline/commands.hpp"
#include "core/error.hpp"
#include "dem/contact_law.hpp"
#include "core/progress.hpp"
#include "dem/relaxation.hpp"
#include "greenpack_version.hpp"
#include "io/checkpoint.hpp"
#include "config/config.hpp"
#include "io/json_file.hpp"
#include "io/vtk.hpp"
#include "perturb/swelling.hpp"
#include "pipeline/setup.hpp"

namespace greenpack {

namespace {

// The configuration that made a checkpoint: the simulate.json beside it, if any.
nlohmann::json checkpoint_config(const std::string& checkpoint) {
  std::ifstream in(std::filesystem::path(checkpoint).parent_path() / "simulate.json");
  nlohmann::json j;
  try {
    if (in) in >> j;
  } catch (const std::exception&) {
    return nullptr;
  }
  return j.is_object() && j.contains("config") && j["config"].is_object() ? j["config"] : nlohmann::json();
}

// A restart continues the checkpoint's packing; of the engine settings the
// configuration gives explicitly, the time step, skin, re-sort interval and
// friction apply one by one, and any of the stiffness and damping keys makes
// the whole contact law the configuration's. Keys that make a packing or a
// perturbation cannot change a saved state: given with another value than
// the one that made the checkpoint (its simulate.json), they are refused.
EngineParams restart_engine(const Config& cfg, EngineParams e, const nlohmann::json& made_with) {
  const nlohmann::json now = cfg.to_json();
  for (const std::string& k : cfg.given) {
    if (k.rfind("packing.", 0) != 0 && k.rfind("perturbation.", 0) != 0 && k != "contact.density") continue;
    const std::string sec = k.substr(0, k.find('.')), leaf = k.substr(k.find('.') + 1);
    const bool known = made_with.is_object() && made_with.contains(sec) && made_with[sec].is_object() &&
                       made_with[sec].contains(leaf);
    if (known && made_with[sec][leaf] == now[sec][leaf]) continue;  // the value that made the checkpoint
    throw Error(k + " cannot change on a restart: the packing, its masses and its swelling come from the checkpoint " +
                cfg.simulate.restart + (known ? " (made with " + k + " = " + made_with[sec][leaf].dump() + ")"
                                              : " (no simulate.json beside it records the value)") +
                "; remove the key (a restart may change contact.law, contact.kn, contact.kt_over_kn, contact.restitution, "
                "contact.gammat_over_gamman, contact.friction, integration.* and simulate.*)");
  }
  const EngineParams c = engine_params(cfg);
  if (cfg.was_given("integration.dt")) e.contact.dt = c.contact.dt;
  if (cfg.was_given("integration.skin")) e.skin = c.skin;
  if (cfg.was_given("integration.sort_every")) e.sort_every = c.sort_every;
  if (cfg.was_given("contact.friction")) e.contact.friction = c.contact.friction;
  for (const char* k : {"contact.law", "contact.kn", "contact.kt_over_kn", "contact.restitution", "contact.gammat_over_gamman"})
    if (cfg.was_given(k)) {
      const double mu = e.contact.friction, dt = e.contact.dt;
      const ContactLaw law = cfg.was_given("contact.law") ? c.contact.law : e.contact.law;  // the checkpoint's unless named
      e.contact = c.contact;
      e.contact.friction = mu;
      e.contact.dt = dt;
      e.contact.law = law;
      break;
    }
  return e;
}

// The configuration echo of a restart: the contact and integration keys
// that ran (read back from the engine), the packing named by its checkpoint.
nlohmann::json ran_config(const Config& cfg, const EngineParams& e, const std::string& checkpoint, const nlohmann::json& made_with) {
  nlohmann::json j = cfg.to_json();
  const double kn = e.contact.kn, g = e.contact.gamman;
  j["contact"]["law"] = contact_law_name(e.contact.law);
  j["contact"]["kn"] = kn;
  j["contact"]["kt_over_kn"] = e.contact.kt / kn;
  j["contact"]["restitution"] = ContactParams::restitution_for_gamman(g, kn, reference_pair_mass(cfg));
  j["contact"]["gammat_over_gamman"] = g > 0 ? e.contact.gammat / g : 0.0;
  j["contact"]["friction"] = e.contact.friction;
  j["integration"]["dt"] = e.contact.dt;
  j["integration"]["skin"] = e.skin;
  j["integration"]["sort_every"] = e.sort_every;
  for (const char* sec : {"packing", "perturbation"}) {
    const bool known = made_with.is_object() && made_with.contains(sec);
    j[sec] = known ? made_with[sec] : nlohmann::json::object();
    j[sec]["from_checkpoint"] = checkpoint;
  }
  if (made_with.is_object() && made_with.contains("contact")) j["contact"]["density"] = made_with["contact"]["density"];
  return j;
}

// The system to simulate: from simulate.restart's checkpoint, or a new packing (swollen when
// perturbation.swelling is set); what it was made from goes into REPORT.
System make_system(const Config& cfg, nlohmann::json& report) {
  const int threads = int(cfg.integration.threads);
  if (cfg.perturbation.kind != "swelling")
    throw Error("perturbation.kind = " + cfg.perturbation.kind + ": greenpack simulate swells the source (perturbation.swelling); "
                "the point force is greenpack run's (its relaxation, field and analysis)");
    if (!cfg.simulate.restart.empty()) {
      report["restart"] = cfg.simulate.restart;
      Checkpoint ck = read_checkpoint(cfg.simulate.restart);
      const nlohmann::json made_with = checkpoint_config(cfg.simulate.restart);
      ck.engine = restart_engine(cfg, ck.engine, made_with);
      report["config"] = ran_config(cfg, ck.engine, cfg.simulate.restart, made_with);
      return ck.resume(threads);
    }
    Packing pk = make_packing(cfg);
    if (cfg.perturbation.swelling != 0) {
      const std::size_t c0 = centre_particle(pk.particles, pk.box);
      const auto cluster = swelling_cluster(pk.particles, pk.box, c0, cfg.perturbation.cluster_radius,
                                            cfg.perturbation.cluster_fraction, true);
      report["cluster_size"] = cluster.size();
      report["cluster_radius"] = cluster_radius(pk.particles, pk.box, c0, cluster);
      report["swelling"] = cfg.perturbation.swelling;
      swell(pk.particles, cluster, cfg.perturbation.swelling, cfg.contact.density);
    }
    return System(std::move(pk.particles), pk.box, engine_params(cfg));
}

// the final state's figures for simulate.json
void record_final_state(nlohmann::json& report, const System& sys, int threads) {
  report["particles"] = sys.particles().size();
  report["box_length"] = sys.box().length;
  report["final_step"] = sys.step_count();
  report["threads"] = threads > 0 ? threads : omp_get_max_threads();
  report["list_builds"] = sys.list_builds();
  report["contacts"] = sys.touching();
  report["contacts_at_limit"] = sys.sliding();  // in the last force evaluation
  report["slid_contacts"] = sys.slid_count();   // at the limit at some step and closed since (carried across restarts)
  report["max_force"] = sys.max_force();
  report["max_torque_over_radius"] = sys.max_torque_over_radius();
  report["kinetic_energy"] = sys.kinetic_energy();
}

}  // namespace

int simulate_command(const std::string& config_path, const std::vector<std::string>& overrides,
                     const std::string& out_dir, bool overwrite) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const Config cfg = Config::load(config_path, overrides);
  namespace fs = std::filesystem;
  if (cfg.simulate.restart.empty()) check_memory(cfg, false);
  const fs::path dir(out_dir);
  if (!overwrite)
    for (const char* f : {"simulate.json", "final.ckpt"})
      if (fs::exists(dir / f))
        throw Error("output directory " + out_dir + " already holds a simulation (" + f + "); pass --overwrite to replace it");
  nlohmann::json report;
  if (cfg.packing.symmetry == "cubic" || cfg.packing.symmetry == "octant")
    throw Error("packing.symmetry = " + cfg.packing.symmetry +
                ": greenpack simulate runs the full box only (use auto or full; greenpack run uses the wedge)");
  report["version"] = version;
  report["commit"] = build_commit();
  report["config"] = cfg.to_json();
  report["symmetry"] = "full";
  report["symmetry_order"] = 1;
  const int threads = int(cfg.integration.threads);

  // where the directory will be: its nearest existing ancestor must be writable before any work
  std::error_code ec;
  fs::path probe = fs::absolute(dir, ec);
  while (!probe.empty() && !fs::exists(probe, ec) && probe != probe.parent_path()) probe = probe.parent_path();
  if (!fs::is_directory(probe, ec))
    throw Error("cannot create the output directory " + out_dir + ": " + probe.string() + " is not a directory");
  if (access(probe.c_str(), W_OK) != 0) throw Error("cannot write in " + probe.string() + " (for the output directory " + out_dir + ")");
  System sys = make_system(cfg, report);  // reads and checks a restart's checkpoint before anything is created
  {  // a trajectory that cannot fit is refused before it fills the disk
    const double need = double(estimated_simulate_disk(cfg, double(sys.particles().size()))), free = double(fs::space(probe, ec).available);
    if (!ec && need > free) {
      char b[300];
      std::snprintf(b, sizeof b, "greenpack simulate needs about %.3g GB of disk (%lld steps, simulate.dump_every = %lld), and %s has %.3g GB free: %s",
                    need / 1e9, (long long)cfg.simulate.steps, (long long)cfg.simulate.dump_every, out_dir.c_str(), free / 1e9,
                    cfg.simulate.dump_every > 0 ? "dump less often" : "free some space");
      throw Error(b);
    }
  }
  fs::create_directories(dir, ec);
  if (ec) throw Error("cannot create the output directory " + out_dir + ": " + ec.message());
  if (access(dir.c_str(), W_OK) != 0) throw Error("cannot write in the output directory " + out_dir);
  if (sys.needs_setup()) sys.setup();
  const double initial_overlap = sys.max_overlap_ratio();
  sys.note_divergence_background();
  const auto t_setup = clock::now();

  const std::int64_t steps = cfg.simulate.steps;
  const std::int64_t every = cfg.simulate.checkpoint_every > 0 ? cfg.simulate.checkpoint_every : steps;
  const std::string ckpt = (std::filesystem::path(out_dir) / "final.ckpt").string();
  Progress progress("simulate", steps);
  const std::int64_t dump = cfg.simulate.dump_every;
  const std::int64_t chunk = dump > 0 ? std::min<std::int64_t>(50, dump) : 50;
  std::int64_t done = 0;
  std::vector<std::pair<double, std::string>> frames;  // the trajectory so far, for trajectory.pvd
  auto write_frame = [&]() {
    char name[64];
    std::snprintf(name, sizeof name, "trajectory/step_%012lld.vtu", (long long)sys.step_count());
    fs::create_directories(dir / "trajectory");
    write_particles_vtu((dir / name).string(), sys.particles(), sys.box(), sys.step_count());
    frames.push_back({double(sys.step_count()), name});
    write_pvd((dir / "trajectory.pvd").string(), frames);
  };
  if (dump > 0) write_frame();
  if (steps == 0 && sys.step_count() == 0) sys.step(), ++done;  // sets up forces
  while (done < steps) {
    const std::int64_t n = std::min(chunk, steps - done);
    sys.run(n);
    done += n;
    check_divergence(sys, initial_overlap);  // never a NaN state in a checkpoint
    char extra[64];
    std::snprintf(extra, sizeof extra, "max|F| = %.3e", sys.max_force());
    progress.update(done, extra);
    if (done % every == 0 || done == steps) write_checkpoint(ckpt, Checkpoint::capture(sys));
    if (dump > 0 && done % dump == 0) write_frame();
  }
  progress.finish();
  const auto t_end = clock::now();
  const double run_s = std::chrono::duration<double>(t_end - t_setup).count();

  const std::size_t n = sys.particles().size();
  record_final_state(report, sys, threads);
  report["steps"] = steps;
  report["checkpoint"] = ckpt;
  if (dump > 0) report["trajectory"] = {{"pvd", "trajectory.pvd"}, {"frames", frames.size()}, {"every", dump}};
  report["timings"] = {{"setup_s", std::chrono::duration<double>(t_setup - t0).count()},
                       {"run_s", run_s},
                       {"atom_steps_per_s", run_s > 0 ? double(n) * double(steps) / run_s : 0.0}};
  const std::string json_path = (std::filesystem::path(out_dir) / "simulate.json").string();
  write_json_file(json_path, report);
  std::printf("greenpack simulate: N = %zu, %lld steps in %.2f s (%.3g atom-steps/s)\n  report: %s\n  checkpoint: %s\n",
              n, (long long)steps, run_s, run_s > 0 ? double(n) * double(steps) / run_s : 0.0,
              json_path.c_str(), ckpt.c_str());
  return 0;
}

}  // namespace greenpack
