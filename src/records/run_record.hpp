#pragma once
// run.json, the record of one point, as a type: written by `greenpack run`, updated by `analyze`
// and `cg`, read by the sweep (resume and summary) and the report. Every reader goes through
// RunRecord::from_json, which checks each key it types and names the file and key it rejects.
//
// The fields the other stages read are typed; the stage records that only users read (the
// relaxation histories, the field's record, the engine's) stay JSON objects, written by their
// own stage. Schema 1 is the first versioned record; an older run.json (no "schema") is
// refused with RunRecordSchemaError, which says to rerun the point.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/vec3.hpp"

namespace greenpack {

inline constexpr int run_record_schema = 1;

// a run.json of another schema than this greenpack reads
struct RunRecordSchemaError : Error {
  using Error::Error;
};

// The response analysis of the point (analysis_step): the estimators typed, the rest (layers'
// tables, references, settings, files, timings) in `detail`, which to_json writes with the
// typed fields over it.
struct AnalysisRecord {
  struct Layer {
    std::string name;
    double depth = 0;
  };
  std::string response;  // "twin-peak" or "single-peak"
  double xi_mu = 0, theta_mu = 0, theta_mu_left = 0, theta_mu_right = 0, theta_first = 0, ell_mu = 0;
  double xi_half = 0, xi_cross = 0, r_min = 0, scan_limit = 0;
  bool isotropic = false, spans_domain = false, box_limited = false;
  bool xi_half_box_limited = false, xi_cross_box_limited = false, xi_estimators_disagree = false;
  std::optional<bool> theta_box_limited;  // absent in run.json from before the angles had their own flag
  std::optional<bool> R_s_box_limited;    // null when nothing slid; absent from before R_s had a flag
  std::optional<double> fwhm_ratio;     // null for a twin peak
  std::optional<double> dilatation_l2;  // dilatation_reference.l2_error; null without a reference
  std::vector<Layer> layers;
  nlohmann::json detail = nlohmann::json::object();

  // WHERE names the file; the keys are named as run.json's ("analysis.xi_mu")
  static AnalysisRecord from_json(const nlohmann::json& j, const std::string& where);
  nlohmann::json to_json() const;
};

struct RunFailure {
  std::string kind, message;  // kind: "diverged" or "engine_failed"
};

// The run directory (a directory with a run.json) that PATH lies inside, strictly below it; ""
// when none does. Output paths of the commands are refused there: a run directory holds only
// its run's files (run --overwrite and analyze replace what is inside).
std::string enclosing_run_directory(const std::string& path);

struct RunRecord {
  int schema = run_record_schema;
  std::string version, point_hash;
  std::string commit;  // the build's commit (git describe); empty in records from before it was recorded
  nlohmann::json config = nlohmann::json::object();  // the resolved configuration (Config::to_json)
  bool converged = false;
  std::optional<RunFailure> error;  // a failed run records only the fields above and this

  // the results of a finished run
  long long steps = 0;
  double swelling = 0, cluster_radius = 0, apparent_force = 0;
  // the perturbation (perturbation.kind) and its amplitude where it is not the swelling: written
  // only then, so that a swelling's record is what it was
  std::string perturbation = "swelling";
  double point_force = 0;  // perturbation = point_force: the applied force, k d
  std::optional<double> apparent_force_target;  // null for a fixed swelling
  bool calibrated = false;
  std::string calibration_note;  // why the calibration stopped short of its target ("": it did not)
  std::string symmetry_note;     // why packing.symmetry = auto ran the full box after trying the wedge
  std::size_t cluster_size = 0, particles = 0, simulated_particles = 0, contacts_initial = 0, contacts_final = 0;
  std::int64_t centre_id = 0;
  double radial_force_per_contact = 0, full_shell_radial_force = 0, friction = 0, background_stress = 0, box_length = 0;
  std::optional<double> unperturbed_stress;  // virial_zz / V before the perturbation; absent from older records
  struct HemisphereForce {
    std::vector<double> radius, force, full_shell_radial_force;  // NaN where the file has null
  } hemisphere_force;
  std::string symmetry = "full", packing_source;
  int symmetry_order = 1, threads = 0, relaxations = 0;
  Vec3 centre_position;
  std::optional<AnalysisRecord> analysis;         // null without a sigma_zz field
  nlohmann::json analysis_config = nullptr;       // the analysis.* keys of the last `greenpack analyze`
  // the sliding record (perturb/sliding_record); R_s and R_s50 null when nothing slid; slid_contacts,
  // R_s and R_s50 null too where the engine kept no slid record (engine.name = lammps: sliding.slid_note says so)
  std::optional<std::size_t> slid_contacts = 0;
  std::size_t opened_contacts = 0, closed_contacts = 0;
  std::optional<double> R_s, R_s50;
  nlohmann::json sliding = nlohmann::json::object();
  struct CalibrationStep {
    double swelling = 0, apparent_force = 0;
    long long steps = 0;
    bool converged = false;
  };
  std::vector<CalibrationStep> calibration;
  double swelling_guess = 0;
  std::string swelling_guess_source;
  nlohmann::json relaxation = nlohmann::json::object(), engine = nlohmann::json::object();
  nlohmann::json cg = nullptr;  // the field's record (coarse_grain_step); null for cg.method = none
  std::map<std::string, double> timings;  // seconds per stage: packing_s ... total_s
  std::vector<std::string> files;

  // A run.json's content; throws RunRecordSchemaError for another schema, Error naming `where`
  // and the key for anything else this type does not accept.
  static RunRecord from_json(const nlohmann::json& j, const std::string& where);
  nlohmann::json to_json() const;

  // the F_app the point was asked for: config.perturbation.force
  double force_setting() const;
};

// run.json of a run directory, read and checked (Error naming the file when absent or invalid)
RunRecord read_run_record(const std::string& run_dir);
// written atomically, as DIR/run.json
void write_run_record(const std::string& run_dir, const RunRecord& r);

}  // namespace greenpack
