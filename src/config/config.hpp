#pragma once
// Configuration: dotted TOML keys (the same in files and in --set), each with
// a type, a default (docs/definitions.md, "Units") and an allowed range. Unknown keys,
// wrong types and out-of-range values are errors naming the key and what is allowed.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace greenpack {

// The items of a list-valued string key ("0 0.05, 10"): separated by spaces or commas.
std::vector<std::string> split_list(const std::string& s);
// The numbers of such a list: every item a whole, finite number that accept() allows (all, when
// accept is empty), else Error "KEY: 'ITEM' is not REQUIREMENT" (e.g. "a positive finite number").
std::vector<double> parse_numbers(const std::string& s, const std::string& key, const std::string& requirement,
                                  const std::function<bool(double)>& accept = {});
// A sweep's list ("0 0.05, 10" -> {0, 0.05, 10}): non-negative, or positive, finite numbers, none
// listed twice, at least one; errors name the key (NOTE, if any, follows the requirement).
std::vector<double> parse_number_list(const std::string& s, const std::string& key, bool positive, const std::string& note = "");

struct Config;
// The sweep's grid: sweep.friction's entries, each one point's contact.friction, and sweep.force's,
// each one point's perturbation.force (above 0); every entry also in the range of the key it
// becomes. Errors name the list and the entry (and the point's key and its range).
std::vector<double> sweep_frictions(const Config& c);
std::vector<double> sweep_forces(const Config& c);

// The key of a --set's "KEY=VALUE", spaces trimmed as Config::set reads it ("" when there is no '=').
std::string override_key(const std::string& kv);

struct Config {
  struct {
    std::int64_t cells = 20;
    double phi = 0.742;
    double jitter = 0, polydispersity = 0, vacancies = 0;
    std::int64_t seed = 1;
    std::string protocol = "lattice";  // "lattice" (placed at phi) or "compress"
    double phi_start = 0.70;           // compression start
    std::int64_t compression_stages = 10;
    std::string symmetry = "auto";     // auto, full, cubic, octant (docs/definitions.md, "Symmetry-reduced runs")
  } packing;
  struct {
    std::string law = "hooke";  // the contact law: hooke or hertz (dem/contact_law.hpp)
    double kn = 1, kt_over_kn = 1, restitution = 0, gammat_over_gamman = 0.5, friction = 0.05;
    double density = 1.909859317102744;  // 6/pi: unit mass for unit diameter
  } contact;
  struct {
    double dt = 0.05, skin = 0.2;
    std::int64_t threads = 0, sort_every = 0;
  } integration;
  struct {
    std::string kind = "swelling";  // the perturbation: swelling or point_force (perturb/point_force.hpp)
    double cluster_fraction = 0.003, cluster_radius = 0, swelling = 0.01;
    double force = 0, force_tolerance = 0.02;  // target F_app (0: use swelling as given)
    // the calibration's first iterate (0: use swelling); a sweep sets it from the finished
    // points of the same friction. Not a result key: see result_keys().
    double swelling_guess = 0;
  } perturbation;
  struct {
    std::string method = "damped";
    double tolerance = 1e-5;
    std::int64_t max_steps = 200000, check_every = 100;
    double fire_dt_max = 4.0;  // FIRE's largest step, in units of integration.dt
  } relaxation;
  struct {
    std::string method = "fft";  // "fft", "direct" (reference; slow on large grids) or "none"
    double width = 1.0, spacing = 0.2, cutoff = 5.0;
    std::int64_t spline_order = 6, line_points = 0;
    std::string components = "all";     // "all" or names from xx yy zz xy yz xz
    std::string save_field = "vti npy";  // any of vti, npy; or "none"
    std::string precision = "float32";
  } cg;
  struct {
    std::string layers = "0.2 0.5 0.85";             // plane depths, fractions of L/2
    std::string layer_names = "top middle bottom";
    std::string halves = "fold";                     // fold, upper, lower
    std::string background = "subtract";             // subtract or keep <sigma>
    double profile_bin = 0, angle_bin = 4, shell_width = 0.5, r_min_offset = 2, scan_limit = 0;
    double tolerance_errors = 2, tolerance_fraction = 0.05;
  } analysis;
  struct {
    std::string friction = "0 0.05 10";  // mu values of the grid
    std::string force = "0.25";          // target F_app values of the grid
  } sweep;
  struct {
    std::string name = "native";  // "native" (greenpack's engine) or "lammps" (the relaxation runs in LAMMPS)
    std::int64_t ranks = 1;       // MPI ranks of the LAMMPS run
    std::string launcher;         // words before the LAMMPS executable, {ranks} replaced ("": none on 1 rank, else "mpirun -np {ranks}")
    std::string executable = "lmp";
  } engine;
  struct {
    std::int64_t steps = 1000, checkpoint_every = 0, dump_every = 0;
    std::string restart;
  } simulate;
  struct {
    bool contacts = true;  // initial.contacts + final.contacts (needed by `greenpack cg` and `analyze RUN_DIR`)
    bool vtu = true;       // initial.vtu + final.vtu + states.pvd
    std::string field_components = "all";  // the components the field files keep: all computed, or some of them
  } output;

  // The keys given explicitly (in the file or with --set), in order of first mention.
  std::vector<std::string> given;

  // Loads a TOML file (empty path: built-in defaults), then applies KEY=VALUE overrides (each key
  // at most once among them, as in a TOML file: a key given twice is an error naming both values).
  static Config load(const std::string& path, const std::vector<std::string>& overrides);
  // The same with BASE's values (and its given keys) as the starting point.
  static Config load(const std::string& path, const std::vector<std::string>& overrides, Config base);
  void set(const std::string& key_eq_value);  // one "key=value" override
  // The keys of a configuration echo (to_json's form, e.g. run.json's
  // "config"), checked as a file's would be; `where` names its source.
  void set_from_json(const nlohmann::json& echo, const std::string& where);
  // Refuses every given key outside SECTIONS, naming the command; each entry is a section ("cg")
  // or one key ("integration.threads").
  void only(const std::vector<std::string>& sections, const std::string& command, const std::string& hint) const;
  nlohmann::json to_json() const;
  // Every key that can change a run's results: all but integration.threads
  // (results do not depend on it), packing.symmetry, perturbation.swelling_guess,
  // output.* (which files are kept, not what they hold), sweep.* and simulate.*. result_hash() is
  // the stable hash (16 hex digits) of its canonical text: a run directory's
  // identity, recorded in run.json as "point_hash".
  nlohmann::json result_keys() const;
  // The same of a configuration echo (to_json's form, e.g. an older run.json's "config").
  static nlohmann::json result_keys_of(nlohmann::json echo);
  std::string result_hash() const;
  bool was_given(const std::string& key) const;
  // For a point force: analysis.halves = fold becomes upper, or is refused when HALVES_GIVEN
  // (Config::load applies it when perturbation.kind = point_force).
  void resolve_point_force_halves(bool halves_given);
  // Every known key with its allowed range, for --help and error messages.
  static std::string describe_keys();
  // Only these sections' keys and these single keys (e.g. {"cg", "integration.threads"}).
  static std::string describe_keys(const std::vector<std::string>& sections);
  // The whole configuration as a TOML file that loads back to the same values.
  std::string to_toml() const;
};

}  // namespace greenpack
