// `greenpack cg`: coarse-grain the contact lists of a run directory, or of a
// LAMMPS simulation, into a stress field (.vti / .npy) with a JSON record.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <cstdio>
#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "pipeline/commands.hpp"
#include "pipeline/analysis_step.hpp"
#include "pipeline/cg_step.hpp"
#include "core/error.hpp"
#include "greenpack_version.hpp"
#include "io/contacts_file.hpp"
#include "io/json_file.hpp"
#include "records/run_record.hpp"
#include "io/staged_directory.hpp"
#include "io/lammps.hpp"
#include "dem/symmetry.hpp"

namespace greenpack {

namespace {

// After greenpack cg rewrote a run's own response field: run.json's field record follows, and
// the analysis is made again (or removed, when the new field has no sigma_zz in response.npy).
// RUN_DIR: where the record is written (the staging copy); SHOWN: the run directory, for the message
void update_run_record(const std::string& run_dir, const std::string& shown, RunRecord run, const nlohmann::json& j, const CgSettings& s) {
  namespace fs = std::filesystem;
  std::error_code ec;
  run.cg = j;
  run.cg.erase("inputs");
  const bool zz = std::find(s.components.begin(), s.components.end(), StressComponent::zz) != s.components.end();
  if (zz && s.npy) {
    write_run_record(run_dir, run);
    reanalyze_after_cg(run_dir);
    std::printf("  re-analysed with the run's analysis settings: %s\n", fs::absolute(fs::path(shown) / "run.json").string().c_str());
  } else {
    run.analysis.reset();
    fs::remove_all(fs::path(run_dir) / "analysis", ec);
    write_run_record(run_dir, run);
    std::printf("  the new field has no %s: the run's analysis was removed (run.json records no analysis)\n",
                zz ? "response.npy (cg.save_field)" : "zz component");
  }
}

// A symmetry-reduced run's contacts have its group about c0 (run.json): with it the field
// deposits the wedge as the run did, the same field bit for bit. None for a full-box run.
std::optional<WedgeGeometry> recorded_group(const std::optional<RunRecord>& rec, const Box& box) {
  if (!rec || rec->error || rec->symmetry == "full") return std::nullopt;
  return WedgeGeometry(parse_symmetry(rec->symmetry), box, rec->centre_position);
}

}  // namespace

int cg_command(const std::string& run_dir, const std::vector<std::string>& lammps,
               const std::vector<std::string>& lammps_initial, const std::string& state, const std::string& config,
               const std::vector<std::string>& overrides, std::string out_dir) {
  namespace fs = std::filesystem;
  const Config cfg = Config::load(config, overrides);
  cfg.only({"cg", "integration.threads"}, "cg", "analysis.* keys change the analysis: greenpack analyze RUN_DIR --set ...");
  CgSettings s = cg_settings(cfg);
  if (s.method == "none") throw Error("cg.method = none: nothing to do");
  if (run_dir.empty() == lammps.empty())
    throw Error("give either a run directory or --lammps ATOMS_DUMP CONTACTS_DUMP");
  if (!lammps_initial.empty() && lammps.empty()) throw Error("--lammps-initial needs --lammps for the final state");

  std::vector<ContactRecord> initial, final_;
  Box box, box_initial;
  nlohmann::json inputs;
  std::string stem;
  if (!run_dir.empty()) {
    const fs::path d(run_dir);
    for (const char* f : {"initial.contacts", "final.contacts"})
      if (!fs::exists(d / f)) {
        // say so when the run's record shows it kept no contact lists (output.contacts = false)
        bool kept = true;
        try {
          kept = read_run_record(run_dir).config.at("output").value("contacts", true);
        } catch (const std::exception&) {
        }
        if (!kept)
          throw Error("run directory " + run_dir + " has no " + f + ": the run was made with output.contacts = false, and "
                      "greenpack cg RUN_DIR needs the contact lists; rerun the point with output.contacts = true");
        throw Error("run directory " + run_dir + " has no " + f + " (is it a finished greenpack run?)");
      }
    if (state != "response" && state != "final" && state != "initial")
      throw Error("--state: '" + state + "' is not one of response, final, initial");
    if (state != "final") initial = read_contacts((d / "initial.contacts").string(), &box_initial);
    if (state != "initial") final_ = read_contacts((d / "final.contacts").string(), &box);
    if (state == "initial") box = box_initial;
    if (state == "response" && box.length != box_initial.length)
      throw Error("run directory " + run_dir + ": initial and final contacts disagree on the box length");
    stem = state == "response" ? "response" : "stress_" + state;
    inputs = {{"run_directory", fs::absolute(d).string()}, {"state", state}};
    if (out_dir.empty()) out_dir = run_dir;
  } else {
    final_ = read_lammps_contacts(lammps[0], lammps[1], &box);
    inputs = {{"lammps", {{"atoms", lammps[0]}, {"contacts", lammps[1]}}}};
    stem = "stress";
    if (!lammps_initial.empty()) {
      initial = read_lammps_contacts(lammps_initial[0], lammps_initial[1], &box_initial);
      if (std::fabs(box.length - box_initial.length) > 1e-12 * box.length)
        throw Error("--lammps-initial: its box differs from that of --lammps");
      inputs["lammps_initial"] = {{"atoms", lammps_initial[0]}, {"contacts", lammps_initial[1]}};
      stem = "response";
    }
    if (out_dir.empty()) out_dir = "out/cg";
  }
  check_cg_width(s, box.length);
  if (fs::exists(out_dir) && !fs::is_directory(out_dir)) throw Error("-o " + out_dir + " exists and is not a directory");
  // into the run directory itself: written into a copy of it that replaces it whole at the end
  // (a kill or a full disk leaves the run as it was); into another place: never another run
  std::error_code ec;
  const bool in_place = !run_dir.empty() && (out_dir == run_dir || fs::equivalent(out_dir, run_dir, ec));
  if (!in_place && fs::exists(fs::path(out_dir) / "run.json"))
    throw Error("-o " + out_dir + " is a run directory of its own (run.json): greenpack cg writes a field beside its inputs or "
                "into a new directory, never into another run");
  // a field beside a run (RUN_DIR/cg) is the user's; inside the run's own folders it would be
  // deleted by the next analyze, run --overwrite or report
  if (const std::string run = enclosing_run_directory(out_dir); !in_place && !run.empty()) {
    const fs::path rel = fs::weakly_canonical(fs::absolute(out_dir), ec).lexically_relative(run);
    const std::string top = rel.empty() ? "" : rel.begin()->string();
    if (top == "analysis" || top == "lammps" || top == "report")
      throw Error("-o " + out_dir + " lies inside the run directory " + run + "'s own " + top + "/ folder, which the next "
                  "analyze, report or run --overwrite replaces; give a directory of its own");
  }
  std::optional<StagedDirectory> staged;
  if (in_place) staged.emplace(run_dir, StagedDirectory::Start::copy_of_target);
  const std::string write_dir = in_place ? staged->path() : out_dir;
  fs::create_directories(write_dir);
  std::vector<SignedContacts> states;
  if (state == "initial" && !run_dir.empty()) {
    states = {{&initial, +1.0}};
  } else {
    states = {{&final_, +1.0}};
    if (stem == "response") states.push_back({&initial, -1.0});
  }
  // the run's record, read once: its group for the deposit, and updated below when its own field is replaced
  std::optional<RunRecord> run;
  if (!run_dir.empty() && fs::exists(fs::path(run_dir) / "run.json")) run = read_run_record(run_dir);
  const std::optional<WedgeGeometry> group = recorded_group(run, box);
  nlohmann::json j = coarse_grain_step(states, box, s, write_dir, stem, nullptr, group ? &*group : nullptr);
  j["version"] = version;
  j["commit"] = build_commit();
  j["inputs"] = inputs;
  j["field"] = stem == "response" ? "sigma_f - sigma_i" : "sigma";
  j["contacts"] = {{"final", final_.size()}, {"initial", initial.size()}};
  j["config"] = cfg.to_json()["cg"];
  write_json_file((fs::path(write_dir) / (stem + ".json")).string(), j);
  if (run && stem == "response" && in_place)
    update_run_record(write_dir, run_dir, std::move(*run), j, s);  // the run's own field was replaced: its record and its analysis follow, never stale
  if (staged) staged->commit();
  std::printf("greenpack cg: %s on a %d^3 grid (spacing %.4g, w = %g), %zu components, %.2f s\n  record: %s\n",
              j["field"].get<std::string>().c_str(), j["grid"]["points_per_side"].get<int>(),
              j["grid"]["spacing"].get<double>(), s.fft.width, s.components.size(),
              j["timings"]["field_s"].get<double>(), fs::absolute(fs::path(out_dir) / (stem + ".json")).string().c_str());
  return 0;
}

}  // namespace greenpack
