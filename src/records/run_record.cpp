#include "records/run_record.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "io/json_file.hpp"
#include "io/json_read.hpp"

namespace greenpack {

namespace {

nlohmann::json optional_number(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

// a list of numbers in which null stands for NaN
std::vector<double> numbers_or_nan(const JsonReader& r, const char* key) {
  std::vector<double> out;
  for (const auto& x : r.array(key)) out.push_back(x.is_number() ? x.get<double>() : NAN);
  return out;
}

nlohmann::json nan_as_null(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr));
  return a;
}

}  // namespace

AnalysisRecord AnalysisRecord::from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw Error(where + ": \"analysis\" is not an object");
  const JsonReader r(j, where, "analysis");
  AnalysisRecord a;
  a.response = r.text("response");
  a.xi_mu = r.number("xi_mu");
  a.theta_mu = r.number("theta_mu");
  a.theta_mu_left = r.number("theta_mu_left");
  a.theta_mu_right = r.number("theta_mu_right");
  a.theta_first = r.number("theta_first");
  a.ell_mu = r.number("ell_mu");
  a.xi_half = r.number("xi_half");
  a.xi_cross = r.number("xi_cross");
  a.r_min = r.number("r_min");
  a.scan_limit = r.number("scan_limit");
  a.isotropic = r.flag("isotropic");
  a.spans_domain = r.flag("spans_domain");
  a.box_limited = r.flag("box_limited");
  a.xi_half_box_limited = r.flag("xi_half_box_limited");
  a.xi_cross_box_limited = r.flag("xi_cross_box_limited");
  if (j.contains("theta_box_limited")) a.theta_box_limited = r.flag("theta_box_limited");
  if (j.contains("R_s_box_limited") && !j["R_s_box_limited"].is_null()) a.R_s_box_limited = r.flag("R_s_box_limited");
  a.xi_estimators_disagree = r.flag("xi_estimators_disagree");
  a.fwhm_ratio = r.number_or_null("fwhm_ratio");
  a.dilatation_l2 = r.object("dilatation_reference").number_or_null("l2_error");
  for (const auto& l : r.array("layers")) {
    const JsonReader lr(l, where + ": a layer of \"analysis.layers\"");
    a.layers.push_back({lr.text("name"), lr.number("depth")});
  }
  a.detail = j;
  return a;
}

nlohmann::json AnalysisRecord::to_json() const {
  nlohmann::json j = detail;
  j["response"] = response;
  j["xi_mu"] = xi_mu;
  j["theta_mu"] = theta_mu;
  j["theta_mu_left"] = theta_mu_left;
  j["theta_mu_right"] = theta_mu_right;
  j["theta_first"] = theta_first;
  j["ell_mu"] = ell_mu;
  j["xi_half"] = xi_half;
  j["xi_cross"] = xi_cross;
  j["r_min"] = r_min;
  j["scan_limit"] = scan_limit;
  j["isotropic"] = isotropic;
  j["spans_domain"] = spans_domain;
  j["box_limited"] = box_limited;
  j["xi_half_box_limited"] = xi_half_box_limited;
  j["xi_cross_box_limited"] = xi_cross_box_limited;
  if (theta_box_limited) j["theta_box_limited"] = *theta_box_limited;
  if (R_s_box_limited) j["R_s_box_limited"] = *R_s_box_limited;
  j["xi_estimators_disagree"] = xi_estimators_disagree;
  j["fwhm_ratio"] = optional_number(fwhm_ratio);
  j["dilatation_reference"]["l2_error"] = optional_number(dilatation_l2);
  // the layers' other keys (their tables) are kept from detail
  if (!j.contains("layers") || !j["layers"].is_array() || j["layers"].size() != layers.size()) j["layers"] = nlohmann::json::array();
  for (std::size_t k = 0; k < layers.size(); ++k) {
    if (k == j["layers"].size()) j["layers"].push_back(nlohmann::json::object());
    j["layers"][k]["name"] = layers[k].name;
    j["layers"][k]["depth"] = layers[k].depth;
  }
  return j;
}

// Long because it is the record's field list, one checked read per key.
RunRecord RunRecord::from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw Error(where + " is not a JSON object");
  if (!j.contains("schema"))
    throw RunRecordSchemaError(where + " has no \"schema\": it was written by a greenpack before 0.2.0, whose records this version "
                               "does not read; run the point again (greenpack run --overwrite; greenpack sweep reruns it)");
  if (!j["schema"].is_number_integer() || j["schema"].get<int>() != run_record_schema)
    throw RunRecordSchemaError(where + ": \"schema\" is " + j["schema"].dump() + "; this greenpack reads run records of schema " +
                               std::to_string(run_record_schema) + " (run the point again with this version)");
  const JsonReader r(j, where);
  RunRecord x;
  x.version = r.text("version");
  if (j.contains("commit") && j["commit"].is_string()) x.commit = j["commit"].get<std::string>();  // optional: added within schema 1
  x.point_hash = r.text("point_hash");
  x.config = r.object("config").json();
  x.converged = r.flag("converged");
  if (j.contains("error") && !j["error"].is_null()) {
    const JsonReader e = r.object("error");
    x.error = RunFailure{e.text("kind"), e.text("message")};
    return x;
  }
  x.steps = r.integer("steps");
  x.swelling = r.number("swelling");
  if (j.contains("perturbation")) {
    x.perturbation = r.text("perturbation");
    x.point_force = r.number("point_force");
  }
  x.cluster_size = r.count("cluster_size");
  x.cluster_radius = r.number("cluster_radius");
  x.centre_id = r.integer("centre_id");
  x.apparent_force = r.number("apparent_force");
  x.apparent_force_target = r.number_or_null("apparent_force_target");
  x.calibrated = r.flag("calibrated");
  // optional within schema 1 (added later): why the calibration stopped short, why auto ran the full box
  for (auto [key, field] : {std::pair{"calibration_note", &x.calibration_note}, {"symmetry_note", &x.symmetry_note}})
    if (j.contains(key) && !j[key].is_null()) *field = r.text(key);
  x.radial_force_per_contact = r.number("radial_force_per_contact");
  x.full_shell_radial_force = r.number("full_shell_radial_force");
  {
    const JsonReader h = r.object("hemisphere_force");
    x.hemisphere_force = {numbers_or_nan(h, "radius"), numbers_or_nan(h, "force"), numbers_or_nan(h, "full_shell_radial_force")};
  }
  x.friction = r.number("friction");
  x.background_stress = r.number("background_stress");
  if (j.contains("unperturbed_stress")) x.unperturbed_stress = r.number("unperturbed_stress");
  x.particles = r.count("particles");
  x.symmetry = r.text("symmetry");
  x.symmetry_order = int(r.integer("symmetry_order"));
  x.simulated_particles = r.count("simulated_particles");
  x.packing_source = r.text("packing_source");
  x.box_length = r.number("box_length");
  {
    const JsonReader c = r.object("contacts");
    x.contacts_initial = c.count("initial");
    x.contacts_final = c.count("final");
  }
  {
    const auto c = r.numbers("centre_position");
    if (c.size() != 3) throw Error(where + ": \"centre_position\" is not three numbers");
    x.centre_position = {c[0], c[1], c[2]};
  }
  if (j.contains("analysis") && !j["analysis"].is_null()) x.analysis = AnalysisRecord::from_json(j["analysis"], where);
  if (j.contains("analysis_config")) x.analysis_config = j["analysis_config"];
  x.slid_contacts = j.contains("slid_contacts") && j["slid_contacts"].is_null() ? std::nullopt
                                                                                 : std::optional<std::size_t>(r.count("slid_contacts"));
  x.opened_contacts = r.count("opened_contacts");
  x.closed_contacts = r.count("closed_contacts");
  x.R_s = r.number_or_null("R_s");
  x.R_s50 = r.number_or_null("R_s50");
  // a LAMMPS-engine record from before its sliding was marked not recorded holds a false 0
  const nlohmann::json* engine = j.contains("config") && j["config"].is_object() && j["config"].contains("engine") ? &j["config"]["engine"] : nullptr;
  if (engine && engine->is_object() && engine->contains("name") && (*engine)["name"] == "lammps") {
    x.slid_contacts = std::nullopt;
    x.R_s = x.R_s50 = std::nullopt;
  }
  x.sliding = r.object("sliding").json();
  for (const auto& c : r.array("calibration")) {
    const JsonReader cr(c, where + ": an entry of \"calibration\"");
    x.calibration.push_back({cr.number("swelling"), cr.number("apparent_force"), cr.integer("steps"), cr.flag("converged")});
  }
  {
    const JsonReader g = r.object("swelling_guess");
    x.swelling_guess = g.number("swelling");
    x.swelling_guess_source = g.text("source");
  }
  x.relaxation = r.object("relaxation").json();
  x.engine = r.object("engine").json();
  x.relaxations = int(r.integer("relaxations"));
  x.threads = int(r.integer("threads"));
  x.cg = j.contains("cg") ? j["cg"] : nlohmann::json(nullptr);
  for (const auto& [k, v] : r.object("timings").json().items())
    if (v.is_number()) x.timings[k] = v.get<double>();
  if (!x.timings.count("total_s")) throw Error(where + ": no number \"timings.total_s\"");
  for (const auto& f : r.array("files")) {
    if (!f.is_string()) throw Error(where + ": \"files\" holds something other than file names");
    x.files.push_back(f.get<std::string>());
  }
  return x;
}

nlohmann::json RunRecord::to_json() const {
  nlohmann::json j = {{"schema", schema}, {"version", version}, {"commit", commit}, {"config", config}, {"point_hash", point_hash}, {"converged", converged}};
  if (error) {
    j["error"] = {{"kind", error->kind}, {"message", error->message}};
    return j;
  }
  j["steps"] = steps;
  j["swelling"] = swelling;
  if (perturbation != "swelling") {
    j["perturbation"] = perturbation;
    j["point_force"] = point_force;
  }
  j["cluster_size"] = cluster_size;
  j["cluster_radius"] = cluster_radius;
  j["centre_id"] = centre_id;
  j["apparent_force"] = apparent_force;
  j["apparent_force_target"] = optional_number(apparent_force_target);
  j["calibrated"] = calibrated;
  if (!calibration_note.empty()) j["calibration_note"] = calibration_note;
  if (!symmetry_note.empty()) j["symmetry_note"] = symmetry_note;
  j["radial_force_per_contact"] = radial_force_per_contact;
  j["full_shell_radial_force"] = full_shell_radial_force;  // mean F_rad(R) over the F_app window
  j["hemisphere_force"] = {{"radius", nan_as_null(hemisphere_force.radius)},
                           {"force", nan_as_null(hemisphere_force.force)},
                           {"full_shell_radial_force", nan_as_null(hemisphere_force.full_shell_radial_force)}};
  j["friction"] = friction;
  j["background_stress"] = background_stress;
  if (unperturbed_stress) j["unperturbed_stress"] = *unperturbed_stress;
  j["particles"] = particles;
  j["symmetry"] = symmetry;
  j["symmetry_order"] = symmetry_order;
  j["simulated_particles"] = simulated_particles;
  j["packing_source"] = packing_source;
  j["box_length"] = box_length;
  j["contacts"] = {{"initial", contacts_initial}, {"final", contacts_final}};
  j["centre_position"] = {centre_position.x, centre_position.y, centre_position.z};
  // the analysis, and its headline values at the top level too (null without one)
  j["analysis"] = analysis ? analysis->to_json() : nlohmann::json(nullptr);
  for (const char* k : {"xi_mu", "theta_mu", "response", "fwhm_ratio", "xi_half", "xi_cross", "theta_first", "box_limited"})
    j[k] = analysis ? j["analysis"][k] : nlohmann::json(nullptr);
  if (!analysis_config.is_null()) j["analysis_config"] = analysis_config;
  j["slid_contacts"] = slid_contacts ? nlohmann::json(*slid_contacts) : nlohmann::json(nullptr);
  j["opened_contacts"] = opened_contacts;
  j["closed_contacts"] = closed_contacts;
  j["R_s"] = optional_number(R_s);
  j["R_s50"] = optional_number(R_s50);
  j["sliding"] = sliding;
  j["relaxation"] = relaxation;
  nlohmann::json cal = nlohmann::json::array();
  for (const auto& c : calibration)
    cal.push_back({{"swelling", c.swelling}, {"apparent_force", c.apparent_force}, {"steps", c.steps}, {"converged", c.converged}});
  j["calibration"] = cal;
  j["engine"] = engine;
  j["relaxations"] = relaxations;  // full relaxations of the swollen state
  j["swelling_guess"] = {{"swelling", swelling_guess}, {"source", swelling_guess_source}};
  j["threads"] = threads;
  j["cg"] = cg;
  j["timings"] = timings;
  j["files"] = files;
  return j;
}

double RunRecord::force_setting() const {
  const nlohmann::json* f = nullptr;
  if (config.contains("perturbation") && config["perturbation"].is_object() && config["perturbation"].contains("force"))
    f = &config["perturbation"]["force"];
  if (!f || !f->is_number()) throw Error("a run record without a number config.perturbation.force");
  return f->get<double>();
}

std::string enclosing_run_directory(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(fs::path(path)), ec);
  if (ec) p = fs::absolute(fs::path(path)).lexically_normal();
  if (!p.has_filename()) p = p.parent_path();
  for (fs::path a = p.parent_path(); !a.empty() && a != a.root_path(); a = a.parent_path())
    if (fs::exists(a / "run.json", ec)) return a.string();
  return "";
}

RunRecord read_run_record(const std::string& run_dir) {
  const std::string file = (std::filesystem::path(run_dir) / "run.json").string();
  return RunRecord::from_json(
      read_json_file(file, "run directory " + run_dir + " has no run.json (is it a finished greenpack run?)"), file);
}

void write_run_record(const std::string& run_dir, const RunRecord& r) {
  write_json_file((std::filesystem::path(run_dir) / "run.json").string(), r.to_json());
}

}  // namespace greenpack
