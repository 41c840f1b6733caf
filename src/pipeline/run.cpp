// `greenpack run`: one (mu, F_app) point -- packing, unperturbed state,
// swelling, relaxation, F_app (calibrated if asked) -- written as a run directory.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>

#include <nlohmann/json.hpp>

#include "pipeline/commands.hpp"
#include "pipeline/analysis_step.hpp"
#include "pipeline/cg_step.hpp"
#include "core/decimal.hpp"
#include "core/error.hpp"
#include "core/memory.hpp"
#include "core/progress.hpp"
#include "greenpack_version.hpp"
#include "config/config.hpp"
#include "io/contacts_file.hpp"
#include "io/csv.hpp"
#include "io/json_file.hpp"
#include "records/run_record.hpp"
#include "io/staged_directory.hpp"
#include "io/vtk.hpp"
#include "perturb/lammps_relaxation.hpp"
#include "perturb/protocol.hpp"
#include "pipeline/run_progress.hpp"
#include "pipeline/setup.hpp"
#include "pipeline/state_files.hpp"

namespace greenpack {
namespace {

nlohmann::json relax_json(const RelaxRecord& r) {
  nlohmann::json h = nlohmann::json::array();
  for (auto [step, res] : r.history) h.push_back({step, res});
  return {{"converged", r.converged}, {"steps", r.steps}, {"initial_residual", r.initial_residual},
          {"threshold", r.threshold}, {"residual", r.residual}, {"history", h}};
}

// DIR must be new, empty, or (with --overwrite) a run directory holding nothing but what a run
// writes: --overwrite replaces a run, never a sweep or files of other commands put beside it
void check_run_directory(const std::string& out_dir, bool overwrite) {
  namespace fs = std::filesystem;
  const fs::path d(out_dir);
  if (const std::string run = enclosing_run_directory(out_dir); !run.empty())
    throw Error("run directory " + out_dir + " lies inside the run directory " + run + ": a run goes into a directory of its own");
  if (!fs::exists(d / "run.json")) {
    if (fs::exists(d) && !(fs::is_directory(d) && fs::is_empty(d)))
      throw Error(out_dir + " exists and is not a greenpack run directory (no run.json)" +
                  (fs::exists(d / "sweep.json") || fs::is_directory(d / "points") ? std::string(": it is a sweep directory") : "") +
                  "; refusing to replace it: give a new or empty directory");
    return;
  }
  if (!overwrite) throw Error("run directory " + out_dir + " already holds a finished run (run.json); pass --overwrite to replace it");
  // what greenpack run writes: its recorded files, and the names every run (or its report) may add
  // (a failed run's record lists no files, but may have left the states and the field: a rerun replaces them)
  std::vector<std::string> own = {"run.json", "log.txt", "run.log", "csv-metadata.json", "analysis", "lammps", "report", "response.json",
                                  "initial.contacts", "final.contacts", "initial.vtu", "final.vtu", "states.pvd", "displacement_slab.csv",
                                  "response.vti", "response.npy", "response.npy.json"};
  std::vector<std::string> own_files;  // run.json's "files", by path
  std::string unreadable;              // why run.json cannot be read, when it cannot
  try {
    const nlohmann::json j = read_json_file((d / "run.json").string(), "");
    if (j.is_object() && j.contains("files") && j["files"].is_array())
      for (const auto& f : j["files"])
        if (f.is_string()) own_files.push_back(f.get<std::string>()), own.push_back(fs::path(f.get<std::string>()).begin()->string());
  } catch (const Error& e) {
    // an unreadable record: only the fixed names count as the run's
    unreadable = e.what();
  }
  std::string foreign;
  auto add = [&](const fs::path& rel, bool dir) { foreign += (foreign.empty() ? "" : ", ") + rel.string() + (dir ? "/" : ""); };
  auto has = [](const std::vector<std::string>& v, const std::string& x) { return std::find(v.begin(), v.end(), x) != v.end(); };
  for (const auto& e : fs::directory_iterator(d)) {
    const std::string name = e.path().filename().string();
    // (stress_final.* and stress_initial.*: the other states' fields greenpack cg RUN_DIR --state derived in place)
    if (!has(own, name) && name.rfind("stress_final.", 0) != 0 && name.rfind("stress_initial.", 0) != 0) add(name, e.is_directory());
  }
  // inside the run's own folders too, only what the run, its analysis and its report write
  std::error_code ec;
  auto walk = [&](const char* folder, const std::function<bool(const fs::path&, bool)>& ours) {
    for (auto it = fs::recursive_directory_iterator(d / folder, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      const fs::path rel = fs::relative(it->path(), d / folder);
      if (!ours(rel, it->is_directory())) add(fs::path(folder) / rel, it->is_directory());
    }
    ec.clear();
  };
  walk("analysis", [&](const fs::path& rel, bool dir) {
    return !dir && (has(own_files, "analysis/" + rel.string()) || rel == "csv-metadata.json");
  });
  static const std::vector<std::string> lammps_files = {"relax.in", "packing.data", "log.lammps", "screen.txt", "README.txt",
                                                        "initial_atoms.dump", "initial_contacts.dump", "final_atoms.dump",
                                                        "final_contacts.dump"};
  walk("lammps", [&](const fs::path& rel, bool dir) {
    const auto depth = std::distance(rel.begin(), rel.end());
    const bool run_k = rel.begin()->string().rfind("run_", 0) == 0;
    return run_k && (depth == 1 ? dir : depth == 2 && !dir && has(lammps_files, rel.filename().string()));
  });
  // the report: its page and, per figure, a gnuplot script, its data and its images
  walk("report", [&](const fs::path& rel, bool dir) {
    const std::string x = rel.extension().string();
    return !dir && std::distance(rel.begin(), rel.end()) == 1 &&
           (rel == "index.html" || rel == "phase_boundary.dat" || ((x == ".gp" || x == ".dat" || x == ".png" || x == ".svg") && rel.string().rfind("fig", 0) == 0));
  });
  if (!foreign.empty() && !unreadable.empty())
    throw Error("run directory " + out_dir + " holds a run.json that cannot be read (" + unreadable + "), so which of " + foreign +
                " the run wrote is not known; --overwrite replaces only a run's own files: move the directory aside, or give another directory");
  if (!foreign.empty())
    throw Error("run directory " + out_dir + " also holds " + foreign + ", which greenpack run did not write" +
                (fs::exists(d / "sweep.json") || fs::is_directory(d / "points") ? " (a sweep's files)" : "") +
                "; --overwrite replaces only a run: move them out, or give another directory");
}

// the first line of log.txt after the command: what is run
std::string run_headline(const Config& cfg, const ProtocolParams& pp, std::size_t n) {
  return "N = " + std::to_string(n) + ", mu = " + shortest_decimal(cfg.contact.friction) +
         (pp.force_target > 0 ? ", F_app target = " + shortest_decimal(pp.force_target) + " k d (within " +
                                    shortest_decimal(100 * pp.force_tolerance) + " %)"
                              : ", fixed swelling s = " + shortest_decimal(pp.swelling)) +
         ", engine " + cfg.engine.name;
}

double longest_branch(const StateSnapshot& st) {
  double longest = 0;
  st.contact_source()([&](const ContactRecord& c) { longest = std::max(longest, norm(c.xi - c.xj)); });
  return longest;
}

// The response's branches from a symmetry-reduced run's states, made from their rows (never held
// as lists), each state's rows released once read: the final state's with +f, the initial's with
// -f, those that reach the wedge where fft_stress deposits only those (with FP's group and
// COMPONENTS); LONGEST gets the longest branch of all. Counted first, so the list is allocated
// once (a growing one briefly holds up to three times its size). Their ranks put the deposit's
// ties in the order of the sorted lists, state by state: the field of the lists, bit for bit.
std::vector<DepositBranch> take_response_branches(ProtocolResult& r, const FftParams& fp,
                                                  const std::vector<StressComponent>& components, double* longest) {
  const WedgeReach reach = wedge_reach(fp, r.box);
  StateSnapshot* const states[2] = {&r.final_state, &r.initial};
  std::size_t reaching = 0, all = 0;
  for (StateSnapshot* st : states)
    st->contact_source()([&](const ContactRecord& c) {
      *longest = std::max(*longest, norm(c.xi - c.xj));
      reaching += reach(c);
      ++all;
    });
  const bool wedge_only = deposits_wedge_only(fp, r.box, components, *longest);
  std::vector<DepositBranch> out;
  out.reserve(wedge_only ? reaching : all);
  for (std::uint64_t state = 0; state < 2; ++state) {
    states[state]->contact_source()([&](const ContactRecord& c) {
      if (wedge_only && !reach(c)) return;
      if (!rankable(c.id_i, c.id_j))
        throw Error("the contact " + std::to_string(c.id_i) + "-" + std::to_string(c.id_j) + " has an id outside [0, 2^31) (internal error)");
      out.push_back({c.xi, c.xj, state == 0 ? c.force : -c.force, pair_rank(state, c.id_i, c.id_j)});
    });
    states[state]->release_contacts();
  }
  return_freed_memory();  // (before the field's arrays)
  return out;
}

// What the field and analysis stages give the record.
struct ResponseStages {
  nlohmann::json cg_record;                // null for cg.method = none
  std::optional<AnalysisRecord> analysis;  // none without a sigma_zz field
  SlidingRecord sliding;
  double cg_s = 0;                         // the field stage's wall time
};

// The response field sigma_f - sigma_i (both states in one pass, opposite signs), the sliding
// record and the analysis of the field, their files written to DIR. The states' contacts are
// released once read (the record needs only their counts): a wedge's before its field is made.
ResponseStages response_stages(const Config& cfg, const RunSettings& settings, ProtocolResult& r, const std::filesystem::path& dir) {
  ResponseStages out;
  StressField field;
  const Vec3 c0 = centre_position(r);
  // the contacts of a symmetry-reduced run have its group about c0 (which the
  // symmetry keeps in place): the field deposits the wedge only
  std::optional<WedgeGeometry> group;
  if (r.symmetry != "full") group.emplace(parse_symmetry(r.symmetry), r.box, c0);
  // the per-contact force changes too when the run keeps its contact lists (their memory is then spent anyway)
  // (a wedge's from its rows, each weighted by the full-box contacts it stands for: the full box's
  // pairs of both states would be 32 B a contact; the group places their images in (rho, z))
  out.sliding = sliding_record(r.initial.weighted_contact_source(), r.final_state.weighted_contact_source(), c0, r.box,
                               cfg.output.contacts, group ? &group->group : nullptr);
  if (cfg.engine.name == "lammps") mark_slid_not_recorded(out.sliding, std::string(lammps_slid_note));
  auto release = [&] {
    r.initial.release_contacts();
    r.final_state.release_contacts();
  };
  const auto t_field = std::chrono::steady_clock::now();
  if (settings.cg.method != "none") {  // (no field: the contact lists are not unfolded for it)
    CgSettings cg = settings.cg;
    FftParams fp = cg.fft;
    fp.symmetry = group ? &*group : nullptr;
    if (group && cg.method == "fft") {
      // a wedge state passes only the branches fft_stress will take (1/48 of its list or so:
      // the same field as from all of them), made from its rows, which go as they are read
      double longest = 0;
      std::vector<DepositBranch> branches = take_response_branches(r, fp, deposited_components(cg, fp.symmetry), &longest);
      cg.fft.longest_branch = longest;
      out.cg_record = coarse_grain_step(std::move(branches), r.box, cg, dir.string(), "response", &field, fp.symmetry);
    } else {
      cg.fft.longest_branch = std::max(longest_branch(r.final_state), longest_branch(r.initial));
      std::vector<ContactRecord> fin_kept, ini_kept;
      const auto& fin = r.final_state.contact_list(fin_kept);
      const auto& ini = r.initial.contact_list(ini_kept);
      out.cg_record = coarse_grain_step({{&fin, +1.0}, {&ini, -1.0}}, r.box, cg, dir.string(), "response", &field, fp.symmetry);
    }
  }
  release();
  out.cg_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_field).count();
  if (std::find(field.components.begin(), field.components.end(), StressComponent::zz) != field.components.end()) {
    AnalysisInput ain{field.grid, field.view(StressComponent::zz), c0, r.cluster_radius, r.apparent.apparent_force};
    ain.unperturbed_stress = r.unperturbed_stress_zz();
    ain.sliding_radius = out.sliding.R_s;
    set_reference_inputs(ain, cfg.to_json(), r.box.length, r.swelling, r.cluster_ids.size(), field.width, r.apparent.radius,
                         r.apparent.hemisphere_force, r.apparent.full_shell_radial_force);
    out.analysis = analysis_step(ain, settings.analysis, dir.string(), &out.sliding);
  }
  return out;
}

// run.json of a finished point (the timings and files are the caller's)
RunRecord finished_record(const Config& cfg, const RunSettings& settings, const ProtocolResult& r, ResponseStages&& st,
                          const std::string& packing_source, const LammpsRunInfo& lammps_info) {
  const ProtocolParams& pp = settings.protocol;
  RunRecord rec;
  rec.version = version;
  rec.commit = build_commit();
  rec.config = cfg.to_json();
  rec.point_hash = cfg.result_hash();
  rec.converged = r.converged();
  rec.steps = r.relax.steps;
  rec.swelling = r.swelling;
  rec.perturbation = perturbation_name(pp.perturbation);
  rec.point_force = r.point_force;
  rec.cluster_size = r.cluster_ids.size();
  rec.cluster_radius = r.cluster_radius;
  rec.centre_id = r.c0_id;
  rec.apparent_force = r.apparent.apparent_force;
  if (pp.force_target > 0 && pp.perturbation == Perturbation::swelling) rec.apparent_force_target = pp.force_target;
  rec.calibrated = r.calibrated;
  rec.calibration_note = r.calibration_note;
  rec.symmetry_note = r.symmetry_note;
  rec.radial_force_per_contact = r.apparent.radial_force_per_contact;
  rec.full_shell_radial_force = r.apparent.radial_force;  // mean F_rad(R) over the F_app window
  rec.hemisphere_force = {r.apparent.radius, r.apparent.hemisphere_force, r.apparent.full_shell_radial_force};
  rec.friction = cfg.contact.friction;
  rec.background_stress = r.background_stress_zz();
  rec.unperturbed_stress = r.unperturbed_stress_zz();
  rec.particles = r.initial.particle_count();
  rec.symmetry = r.symmetry;
  rec.symmetry_order = r.symmetry_order;
  rec.simulated_particles = r.owned_particles;
  rec.packing_source = packing_source;
  rec.box_length = r.box.length;
  rec.contacts_initial = r.initial.contact_count();
  rec.contacts_final = r.final_state.contact_count();
  rec.centre_position = centre_position(r);
  rec.cg = std::move(st.cg_record);
  rec.analysis = std::move(st.analysis);
  record_sliding(rec, st.sliding);
  rec.relaxation = {{"method", relax_method_name(pp.method)}, {"initial", relax_json(r.initial_relax)}, {"final", relax_json(r.relax)}};
  for (const auto& c : r.calibration) rec.calibration.push_back({c.swelling, c.apparent_force, c.steps, c.converged});
  if (cfg.engine.name == "lammps") {
    std::string cmd;
    for (const auto& a : lammps_info.argv) cmd += (cmd.empty() ? "" : " ") + a;
    rec.engine = {{"name", "lammps"}, {"lammps_version", lammps_info.version}, {"ranks", lammps_info.ranks}, {"command", cmd},
                  {"lammps_runs", lammps_info.runs}, {"lammps_initial_steps", lammps_info.initial_steps},
                  {"files", "lammps/run_<k>: relax.in, packing.data, log.lammps, screen.txt, the four dumps"}};
  } else {
    rec.engine = {{"name", "native"}};
  }
  rec.relaxations = int(r.calibration.size());  // full relaxations of the swollen state (docs/definitions.md, "Calibration")
  // the first iterate: perturbation.swelling_guess (a sweep's estimate) or perturbation.swelling
  rec.swelling_guess = r.calibration.empty() ? r.swelling : r.calibration.front().swelling;
  rec.swelling_guess_source = settings.swelling_guessed ? "perturbation.swelling_guess" : "perturbation.swelling";
  rec.threads = pp.engine.threads > 0 ? pp.engine.threads : omp_get_max_threads();
  return rec;
}

void print_result(const RunRecord& rec, const LammpsRunInfo& lammps_info, const std::string& dir) {
  char amplitude[64];
  if (rec.perturbation == "point_force") std::snprintf(amplitude, sizeof amplitude, "point force %.6g", rec.point_force);
  else std::snprintf(amplitude, sizeof amplitude, "s = %.6g", rec.swelling);
  std::printf("greenpack run: N = %zu, mu = %g, %s, F_app = %.6g, %lld relaxation steps, %s%s\n", rec.particles, rec.friction,
              amplitude, rec.apparent_force, rec.steps, rec.converged ? "converged" : "NOT CONVERGED (step limit reached)",
              rec.calibrated ? "" : ", F_app NOT CALIBRATED to target");
  if (!rec.calibration_note.empty()) std::printf("  calibration: %s\n", rec.calibration_note.c_str());
  if (!rec.symmetry_note.empty()) std::printf("  symmetry: %s\n", rec.symmetry_note.c_str());
  if (const auto& a = rec.analysis)
    std::printf("  response: %s, theta_mu = %.1f deg, xi_mu = %.2f d%s, Delta/Delta_B = %s\n", a->response.c_str(), a->theta_mu,
                a->xi_mu, a->spans_domain ? " (spans the domain)" : "",
                a->fwhm_ratio ? std::to_string(*a->fwhm_ratio).c_str() : "n/a (twin peak)");
  if (rec.engine.value("name", "") == "lammps")
    std::printf("  engine: LAMMPS %s on %d rank(s), %d run(s)\n", lammps_info.version.c_str(), lammps_info.ranks, lammps_info.runs);
  std::printf("  run directory: %s\n", dir.c_str());
}

}  // namespace

int run_command(const std::string& config_path, const std::vector<std::string>& overrides, const std::string& out_dir,
                bool overwrite, const std::string& packing_cache) {
  using clock = std::chrono::steady_clock;
  auto secs = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  const auto t0 = clock::now();
  const Config cfg = Config::load(config_path, overrides);
  namespace fs = std::filesystem;
  check_memory(cfg, true);  // before any work
  check_run_directory(out_dir, overwrite);  // said before any directory is made
  // every file goes to a staging directory that replaces DIR in one rename at the end; it holds
  // DIR's lock from now on, so the check is made again under it (another process may have written DIR)
  StagedDirectory staged(out_dir);
  check_run_directory(out_dir, overwrite);
  const fs::path dir(staged.path());
  RunSettings settings = run_settings(cfg);  // the field and analysis settings are checked now, used after the relaxation
  ProtocolParams& pp = settings.protocol;

  // a symmetry-reduced run never lists the full box's packing: the lattice is described
  std::string packing_source = "lattice";
  const std::optional<FccLattice> lattice = wedge_lattice(cfg);
  const Packing packing = lattice ? Packing{} : make_packing_cached(cfg, packing_cache, &packing_source);
  const std::size_t particle_count = lattice ? lattice->size() : packing.particles.size();
  const auto t_pack = clock::now();
  // progress lines and log.txt (in the staging directory while the run goes, in DIR after)
  RunProgress progress((dir / "log.txt").string(), {"greenpack " + std::string(version) + ": greenpack run -o " + out_dir,
                                                    run_headline(cfg, pp, particle_count)});
  // engine.name = lammps: the swollen relaxation runs in LAMMPS (files in DIR/lammps/run_<k>, one per relaxation)
  LammpsRunInfo lammps_info;
  if (cfg.engine.name == "lammps")
    pp.external = lammps_relaxation(lammps_engine(cfg.engine.ranks, cfg.engine.launcher, cfg.engine.executable), packing, pp,
                                    (dir / "lammps").string(), &lammps_info);
  // a failure recorded as the run's outcome (a run.json with no results), so a sweep and a
  // reader see why, and what the run left is kept
  auto record_failure = [&](const char* kind, const char* message) {
    progress.finish();
    RunRecord failed;
    failed.version = version;
    failed.commit = build_commit();
    failed.config = cfg.to_json();
    failed.point_hash = cfg.result_hash();
    failed.error = RunFailure{kind, message};
    write_run_record(dir.string(), failed);
    staged.commit();
  };
  ProtocolResult r;
  try {
    r = lattice ? run_protocol(*lattice, pp, progress.observer()) : run_protocol(packing, pp, progress.observer());
  } catch (const DivergenceError& e) {
    record_failure("diverged", e.what());
    throw;
  } catch (const Error& e) {
    // a failed LAMMPS run keeps its deck, logs and screen output (DIR/lammps/run_<k>), which the
    // message points to, instead of dropping them with the staging directory
    if (cfg.engine.name != "lammps") throw;
    record_failure("engine_failed", e.what());
    throw;
  }
  if (!std::isfinite(r.apparent.apparent_force) || !std::isfinite(r.background_stress_zz()))
    throw DivergenceError("the relaxed state gives a non-finite F_app or background stress");
  progress.finish();
  const auto t_relax = clock::now();
  std::vector<std::string> files = write_state_files(cfg, r, dir);
  const auto t_out = clock::now();
  return_freed_memory();  // the engines' (the field and the analysis need none of it)
  ResponseStages st;
  try {
    st = response_stages(cfg, settings, r, dir);
  } catch (const NoResponseError& e) {
    record_failure(e.kind.c_str(), e.what());  // the states and the field are kept for a look
    throw;
  }
  const double cg_s = st.cg_s;
  const auto t_an = clock::now();

  RunRecord rec = finished_record(cfg, settings, r, std::move(st), packing_source, lammps_info);
  rec.timings = {{"packing_s", secs(t0, t_pack)}, {"protocol_s", secs(t_pack, t_relax)}, {"output_s", secs(t_relax, t_out)},
                 {"cg_s", cg_s}, {"analysis_s", secs(t_out, t_an) - cg_s}, {"total_s", secs(t0, clock::now())}};
  // "files" lists exactly what the directory holds: the state files, the field's, the analysis's
  rec.files = files;
  if (!rec.cg.is_null())
    for (const auto& f : rec.cg["files"]) rec.files.push_back(f);
  if (rec.analysis)
    for (const auto& f : rec.analysis->detail["files"]) rec.files.push_back(f);
  write_run_record(dir.string(), rec);  // last: its presence marks a finished run
  staged.commit();
  print_result(rec, lammps_info, staged.target());
  return rec.converged && rec.calibrated ? 0 : 4;
}

}  // namespace greenpack
