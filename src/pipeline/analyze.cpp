// `greenpack analyze RUN_DIR`: the response analysis of a finished run
// directory's response field, with other analysis.* settings; rewrites the
// analysis part of run.json and the CSV tables in RUN_DIR/analysis/.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>

#include <nlohmann/json.hpp>

#include "pipeline/commands.hpp"
#include "pipeline/analysis_step.hpp"
#include "core/decimal.hpp"
#include "core/error.hpp"
#include "io/contacts_file.hpp"
#include "io/field_file.hpp"
#include "io/json_file.hpp"
#include "io/staged_directory.hpp"

namespace greenpack {

namespace {

// a run directory's record, of a run that finished (a failed run has nothing to analyse)
RunRecord finished_record(const std::string& run_dir) {
  RunRecord r = read_run_record(run_dir);
  if (r.error) throw Error("run directory " + run_dir + " holds a failed run (" + r.error->kind + "): nothing to analyse");
  return r;
}

// The analysis settings the run was last analysed with, then CONFIG and the overrides on top.
Config analysis_config(const RunRecord& run, const std::string& run_dir, const std::string& config,
                       const std::vector<std::string>& overrides) {
  Config base;
  const nlohmann::json* recorded = nullptr;
  if (!run.analysis_config.is_null()) recorded = &run.analysis_config;
  else if (run.config.contains("analysis")) recorded = &run.config["analysis"];
  if (recorded) base.set_from_json({{"analysis", *recorded}}, run_dir + "/run.json");
  Config c = Config::load(config, overrides, base);
  // a point-force run recorded as folded (before its halves were resolved) is read in its +z
  // half unless this command gives analysis.halves itself
  if (run.perturbation == "point_force") c.resolve_point_force_halves(Config::load(config, overrides).was_given("analysis.halves"));
  return c;
}

bool same_number(double a, double b) { return std::fabs(a - b) <= 1e-12 * std::max(std::fabs(a), std::fabs(b)); }

// A run directory states some facts twice (run.json, the field's record response.json, the
// field's own header response.npy.json): each pair must agree, or the field would be read on
// the wrong grid or with its components swapped. RECORD names where CG came from.
void check_field_records(const std::filesystem::path& d, const RunRecord& j, const nlohmann::json& cg, const std::string& record,
                         const std::vector<std::string>& comps, int n) {
  namespace fs = std::filesystem;
  const std::string run_json = (d / "run.json").string();
  auto refuse = [&](const std::string& what, const std::string& a_where, const std::string& a, const std::string& b_where,
                    const std::string& b) {
    throw Error(d.string() + ": " + a_where + " and " + b_where + " disagree on " + what + " (" + a + " against " + b +
                "): one of them was edited or comes from another run, and the field cannot be read safely (greenpack cg RUN_DIR writes them anew)");
  };
  auto list = [](const std::vector<std::string>& v) {
    std::string t;
    for (const auto& x : v) t += (t.empty() ? "" : " ") + x;
    return "\"" + t + "\"";
  };
  const double L = cg["grid"]["box_length"].get<double>();
  if (j.box_length > 0 && !same_number(j.box_length, L))
    refuse("the box length", run_json + " (box_length)", shortest_decimal(j.box_length), record + " (grid.box_length)", shortest_decimal(L));
  const Vec3 c = j.centre_position;
  if (!(c.x >= 0 && c.x <= L && c.y >= 0 && c.y <= L && c.z >= 0 && c.z <= L))
    throw Error(run_json + ": centre_position lies outside the box [0, " + shortest_decimal(L) + "]^3");
  // response.json's record against run.json's, when greenpack cg rewrote the field
  if (record != run_json + " (its \"cg\" record)" && j.cg.is_object() && j.cg.contains("components") && j.cg["components"].is_array()) {
    std::vector<std::string> rc;
    for (const auto& x : j.cg["components"]) rc.push_back(x.is_string() ? x.get<std::string>() : x.dump());
    if (rc != comps) refuse("the field's components", run_json + " (cg.components)", list(rc), record, list(comps));
    if (j.cg.contains("grid") && j.cg["grid"].is_object() && j.cg["grid"].value("points_per_side", n) != n)
      refuse("the field's grid", run_json + " (cg.grid.points_per_side)", std::to_string(j.cg["grid"].value("points_per_side", n)), record,
             std::to_string(n));
  }
  // the field file's own header
  const fs::path meta = d / "response.npy.json";
  if (!fs::exists(meta)) return;
  const nlohmann::json h = read_json_file(meta.string(), "cannot read " + meta.string());
  const std::string where = meta.string();
  if (!h.is_object() || !h.contains("components") || !h["components"].is_array() || !h.contains("shape") || !h["shape"].is_array() ||
      !h.contains("box_length") || !h["box_length"].is_number())
    throw Error(where + ": not the header greenpack writes (components, shape, box_length)");
  std::vector<std::string> hc;
  for (const auto& x : h["components"]) hc.push_back(x.is_string() ? x.get<std::string>() : x.dump());
  if (hc != comps) refuse("the field's components", record, list(comps), where, list(hc));
  const nlohmann::json shape = {n, n, n, comps.size()};
  if (h["shape"] != shape) refuse("the field's shape", record, shape.dump(), where, h["shape"].dump());
  if (!same_number(h["box_length"].get<double>(), L))
    refuse("the box length", record + " (grid.box_length)", shortest_decimal(L), where, shortest_decimal(h["box_length"].get<double>()));
}

}  // namespace

int analyze_command(const std::string& run_dir, const std::string& config, const std::vector<std::string>& overrides) {
  Config::load(config, overrides)
      .only({"analysis", "integration.threads"}, "analyze",
            "cg.* keys change the field: greenpack cg RUN_DIR --set ... rewrites it (and re-analyses); other keys need greenpack run");
  // the analysis goes into a copy of the run directory that replaces it whole: a kill or a full
  // disk leaves the run as it was, and no table of an earlier analysis stays behind
  StagedDirectory staged(run_dir, StagedDirectory::Start::copy_of_target);
  RunRecord j = finished_record(run_dir);
  const AnalysisRecord a = analyze_run_directory(run_dir, staged.path(), j, analysis_config(j, run_dir, config, overrides));
  staged.commit();
  std::printf("greenpack analyze: %s, theta_mu = %.1f deg (theta_first %.1f), xi_mu = %.2f d%s%s, xi_half = %.2f d, xi_cross = %.2f d%s; "
              "tables in %s\n",
              a.response.c_str(), a.theta_mu, a.theta_first, a.xi_mu, a.spans_domain ? " (spans the domain)" : "",
              a.box_limited ? " (box-limited)" : "", a.xi_half, a.xi_cross, a.xi_estimators_disagree ? " (the estimators disagree)" : "",
              std::filesystem::absolute(std::filesystem::path(run_dir) / "analysis").string().c_str());
  if (!std::filesystem::exists(std::filesystem::path(run_dir) / "final.contacts"))
    std::printf("  the run kept no contact lists (output.contacts = false): shells.csv's slid_fraction is NaN, and so are "
                "rho_z_map.csv's final_contacts and slid_contacts; "
                "run.json keeps the run's own sliding record (R_s, slid contacts)\n");
  return 0;
}

int reanalyze_after_cg(const std::string& run_dir) {
  RunRecord j = finished_record(run_dir);
  analyze_run_directory(run_dir, run_dir, j, analysis_config(j, run_dir, "", {}));
  return 0;
}

AnalysisRecord analyze_run_directory(const std::string& run_dir, const std::string& write_dir, RunRecord& j, const Config& cfg) {
  namespace fs = std::filesystem;
  const AnalysisParams p = analysis_settings(cfg);
  const fs::path d(run_dir);
  // the field's record: response.json when greenpack cg rewrote the field, else the run's own
  nlohmann::json cg = j.cg;
  std::string record = (d / "run.json").string() + " (its \"cg\" record)";
  if (std::ifstream rj(d / "response.json"); rj) {
    record = (d / "response.json").string();
    try {
      rj >> cg;
    } catch (const std::exception& e) {
      throw Error(record + " is not valid JSON: " + e.what());
    }
  }
  if (cg.is_null())
    throw Error(run_dir + ": the run has no coarse-grained field (cg.method = none); run greenpack cg on it first");
  // the field's record, checked before it is used: the grid and components the .npy must have
  const bool names_ok = cg.is_object() && cg.contains("components") && cg["components"].is_array() &&
                        std::all_of(cg["components"].begin(), cg["components"].end(), [](const auto& c) { return c.is_string(); });
  const bool grid_ok = cg.is_object() && cg.contains("grid") && cg["grid"].is_object() &&
                       cg["grid"].contains("points_per_side") && cg["grid"]["points_per_side"].is_number_unsigned() &&
                       cg["grid"]["points_per_side"].get<std::uint64_t>() > 0 && cg["grid"]["points_per_side"].get<std::uint64_t>() < 65536 &&
                       cg["grid"].contains("box_length") && cg["grid"]["box_length"].is_number() &&
                       cg["grid"]["box_length"].get<double>() > 0;
  if (!names_ok || !grid_ok)
    throw Error(record + ": the field record lacks a valid " + (names_ok ? "grid.points_per_side (a positive integer) or grid.box_length" : "components list"));
  const auto comps = cg["components"].get<std::vector<std::string>>();
  const auto zz = std::find(comps.begin(), comps.end(), "zz");
  if (zz == comps.end()) throw Error(run_dir + ": the response field has no zz component (cg.components)");
  if (!fs::exists(d / "response.npy"))
    throw Error(run_dir + " has no response.npy (cg.save_field did not include npy); run greenpack cg on it first");
  const int n = cg["grid"]["points_per_side"].get<int>();
  const std::size_t un = std::size_t(n);
  check_field_records(d, j, cg, record, comps, n);
  const std::vector<double> all = read_field_npy((d / "response.npy").string(), {un, un, un, comps.size()},
                                                 "the grid of " + std::to_string(n) + " points per side and the " +
                                                     std::to_string(comps.size()) + " components recorded in " + record);
  const CgGrid grid{n, cg["grid"]["box_length"].get<double>()};
  check_room_to_scan(j.cluster_radius, grid.length, p, (d / "run.json").string() + ": cluster_radius = " + shortest_decimal(j.cluster_radius));
  const std::vector<double> c0 = {j.centre_position.x, j.centre_position.y, j.centre_position.z};
  const double* sigma_zz = all.data() + std::size_t(zz - comps.begin()) * grid.points();
  // the sliding record again from the contact files, for shells.csv (files written before it: none)
  std::optional<SlidingRecord> sliding;
  if (fs::exists(d / "initial.contacts") && fs::exists(d / "final.contacts")) {
    bool flags_i = false, flags_f = false;
    Box box;
    Box box_f;
    const auto ini = read_contacts((d / "initial.contacts").string(), &box, &flags_i);
    const auto fin = read_contacts((d / "final.contacts").string(), &box_f, &flags_f);
    for (const auto& [name, b] : {std::pair{"initial.contacts", box.length}, {"final.contacts", box_f.length}})
      if (!same_number(b, j.box_length))
        throw Error(run_dir + ": " + name + " has the box length " + shortest_decimal(b) + ", run.json's box_length is " +
                    shortest_decimal(j.box_length) + ": the files are of different runs, or one was edited");
    if (flags_i && flags_f) sliding = sliding_record(ini, fin, {c0[0], c0[1], c0[2]}, box, true);
    // a run whose engine kept no slid record (engine.name = lammps): its files' flags are all 0, which is not "nothing slid"
    if (sliding && !j.slid_contacts)
      mark_slid_not_recorded(*sliding, j.sliding.is_object() && j.sliding.contains("slid_note") && j.sliding["slid_note"].is_string()
                                           ? j.sliding["slid_note"].get<std::string>()
                                           : std::string(lammps_slid_note));
  }
  AnalysisInput in{grid, FieldView(grid, sigma_zz), {c0[0], c0[1], c0[2]}, j.cluster_radius, j.apparent_force};
  in.unperturbed_stress = j.unperturbed_stress.value_or(0.0);  // 0: a record from before it (no round-off test)
  in.sliding_radius = j.R_s.value_or(std::nan(""));  // the run's, as run.json and the summary keep it
  set_reference_inputs(in, j.config, grid.length, j.swelling, j.cluster_size, cg.contains("width") && cg["width"].is_number() ? cg["width"].get<double>() : 0.0,
                       j.hemisphere_force.radius, j.hemisphere_force.force, j.hemisphere_force.full_shell_radial_force);
  j.analysis = analysis_step(in, p, write_dir, sliding ? &*sliding : nullptr);
  j.analysis_config = cfg.to_json()["analysis"];
  write_run_record(write_dir, j);
  return *j.analysis;
}

}  // namespace greenpack
