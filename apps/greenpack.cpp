// greenpack: the command line. Parses it and calls the commands of src/pipeline (commands.hpp).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <string>
#include <tuple>
#include <vector>

#include "core/error.hpp"
#include "core/progress.hpp"
#include "greenpack_version.hpp"
#include "config/config.hpp"
#include "pipeline/analysis_step.hpp"
#include "pipeline/cg_step.hpp"
#include "pipeline/commands.hpp"
#include "pipeline/setup.hpp"

// "PATH: cannot create directories: Not a directory" from the library's
// "filesystem error: cannot create directories: Not a directory [PATH]"
std::string filesystem_message(const std::filesystem::filesystem_error& e) {
  std::string op = e.what();
  if (op.rfind("filesystem error: ", 0) == 0) op.erase(0, 18);
  if (const auto k = op.find(" ["); k != std::string::npos) op.erase(k);
  if (op.rfind("status: ", 0) == 0) op = "cannot be looked at: " + op.substr(8);
  const std::string p = e.path1().string();
  return (p.empty() ? std::string() : p + ": ") + op;
}

// Long because it is the command line's table: each command's options declared one after the
// other, then one dispatch; it holds no logic of its own.
int main(int argc, char** argv) {
  CLI::App app{"greenpack: stress response of frictional granular packings (DEM, Goldhirsch coarse graining, analysis)"};
  app.set_version_flag("--version", std::string("greenpack ") + greenpack::version + " (commit " + greenpack::build_commit() +
                                          ", " + greenpack::build_type + " build)");
  app.require_subcommand(1);
  app.fallthrough();  // global flags may follow the subcommand
  // an output path may not be empty (-o ""): a usage error, not a filesystem one
  const CLI::Validator non_empty([](std::string& v) { return v.empty() ? std::string("an empty path") : std::string(); }, "PATH");
  bool progress = false, quiet = false;
  app.add_flag("--progress", progress, "show progress on stderr even when it is not a terminal");
  app.add_flag("--quiet", quiet, "no progress output");

  std::string config, out = "out/simulate";
  std::vector<std::string> sets;
  auto* sim = app.add_subcommand("simulate", "build a packing (optionally swell its centre) and run N steps of the engine");
  sim->add_option("config", config, "TOML configuration (default: the built-in defaults listed below)")->check(CLI::ExistingFile);
  sim->add_option("--set", sets, "override one key, KEY=VALUE (repeatable: one --set per key)")->take_all()->allow_extra_args(false);
  sim->add_option("-o,--output", out, "output directory")->capture_default_str()->check(non_empty);
  bool sim_overwrite = false;
  sim->add_flag("--overwrite", sim_overwrite, "replace the simulation already in the output directory");
  bool print_config = false, dry_run = false;
  const char* print_help = "print the resolved configuration (file, then --set) as TOML and exit";
  sim->add_flag("--print-config", print_config, print_help);
  sim->add_flag("--dry-run", dry_run, "say what would run (N, box, memory) and exit");
  const std::string globals = "Global flags (before or after the command): --progress (progress on stderr even when it is not a terminal), "
                              "--quiet (no progress).\nExit status: 0 done, 2 usage or input error, 3 internal error, 6 the simulation diverged, "
                              "7 the field holds no response (zero or below round-off: nothing to analyse).\n";
  sim->footer(globals + "Configuration keys (defaults):\n" + greenpack::Config::describe_keys());

  std::string run_config, run_out = "out/run";
  std::vector<std::string> run_sets;
  bool overwrite = false;
  std::string packing_cache;
  auto* run = app.add_subcommand("run", "one (mu, F_app) point: packing, swelling, relaxation to equilibrium, F_app; writes a run directory");
  run->add_option("config", run_config, "TOML configuration (default: the built-in defaults listed below)")->check(CLI::ExistingFile);
  run->add_option("--set", run_sets, "override one key, KEY=VALUE (repeatable: one --set per key)")->take_all()->allow_extra_args(false);
  run->add_option("-o,--output", run_out, "run directory")->capture_default_str()->check(non_empty);
  run->add_flag("--overwrite", overwrite, "replace a finished run directory");
  run->add_option("--packing-cache", packing_cache, "keep/reuse the compressed unperturbed packing in this directory (packing.protocol = compress)");
  run->add_flag("--print-config", print_config, print_help);
  run->add_flag("--dry-run", dry_run, "say what would run (N, box, field grid, memory, disk) and exit");
  run->footer(globals + "Exit status 4: finished but not converged (or F_app not calibrated); recorded in run.json.\n"
              "Configuration keys (defaults):\n" + greenpack::Config::describe_keys());

  std::string cg_run, cg_state = "response", cg_config, cg_out;
  std::vector<std::string> cg_sets, cg_lammps, cg_lammps_initial;
  auto* cg = app.add_subcommand("cg", "coarse-grain contact lists into a stress field (.vti for ParaView, .npy for numpy)");
  cg->add_option("run_dir", cg_run, "a finished run directory (its initial.contacts and final.contacts)")->check(CLI::ExistingDirectory);
  cg->add_option("--lammps", cg_lammps, "a LAMMPS state instead: ATOMS_DUMP CONTACTS_DUMP (see docs/user-guide.md)")->expected(2);
  cg->add_option("--lammps-initial", cg_lammps_initial, "the unperturbed LAMMPS state: the field is then the response")->expected(2);
  cg->add_option("--state", cg_state, "for a run directory: response (sigma_f - sigma_i), final or initial")->capture_default_str();
  cg->add_option("--config", cg_config, "TOML file with cg.* keys")->check(CLI::ExistingFile);
  cg->add_option("--set", cg_sets, "override one key, KEY=VALUE (repeatable: one --set per key)")->take_all()->allow_extra_args(false);
  cg->add_option("-o,--output", cg_out, "output directory (default: the run directory; out/cg for LAMMPS input)")->check(non_empty);
  cg->footer(globals + "Keys (defaults):\n" + greenpack::Config::describe_keys({"cg", "integration.threads"}));

  std::string an_run, an_config;
  std::vector<std::string> an_sets;
  auto* an = app.add_subcommand("analyze", "analyse a run directory's response field: profiles, maps, angular scan, theta_mu, xi_mu, Boussinesq");
  an->add_option("run_dir", an_run, "a finished run directory with response.npy")->required()->check(CLI::ExistingDirectory);
  an->add_option("--config", an_config, "TOML file with analysis.* keys")->check(CLI::ExistingFile);
  an->add_option("--set", an_sets, "override one key, KEY=VALUE (repeatable: one --set per key)")->take_all()->allow_extra_args(false);
  an->footer(globals + "Keys (defaults; the run's recorded settings are kept for keys not given):\n" +
             greenpack::Config::describe_keys({"analysis", "integration.threads"}));

  std::string sw_config, sw_out = "out/sweep";
  std::vector<std::string> sw_sets;
  int sw_jobs = 1;
  auto* sw = app.add_subcommand("sweep", "run the mu x F_app grid (sweep.friction, sweep.force): one run directory per point, resumable, then the summary and power laws");
  sw->add_option("config", sw_config, "TOML configuration (default: built-in)")->check(CLI::ExistingFile);
  sw->add_option("--set", sw_sets, "override one key, KEY=VALUE (repeatable: one --set per key)")->take_all()->allow_extra_args(false);
  sw->add_option("-o,--output", sw_out, "sweep directory")->capture_default_str()->check(non_empty);
  sw->add_option("--jobs", sw_jobs, "points run side by side (the cores are shared out)")->capture_default_str();
  bool sw_fresh = false;
  sw->add_flag("--fresh", sw_fresh, "set finished points made with another configuration aside (SWEEP_DIR/stale/) and run them again");
  sw->add_flag("--print-config", print_config, print_help);
  sw->add_flag("--dry-run", dry_run, "say which points would run, their memory and the disk the sweep needs, and exit");
  sw->footer(globals + "Exit status 5: some points failed (rerun the same command to retry only those).\n"
             "Configuration keys (defaults; every key of greenpack run, and sweep.*):\n" + greenpack::Config::describe_keys());

  std::string rp_dir;
  auto* rp = app.add_subcommand("report", "write DIR/report/index.html: every figure of the paper from a sweep, or those one run allows "
                                          "(Figs. 2, 3, 6, 8 when single-peak, 9, 10, 11, 15, 16) from a run directory (gnuplot PNG + SVG)");
  rp->add_option("dir", rp_dir, "a sweep directory (greenpack sweep) or a run directory (greenpack run)")->required()->check(CLI::ExistingDirectory);
  rp->footer(globals);

  std::vector<std::string> cb_inputs;
  std::string cb_out;
  auto* cb = app.add_subcommand("combine", "one summary (summary.csv/json, fits.txt, local_exponents.csv) from several sweeps: for each (mu, F_app) "
                                           "the point of the largest box, then the fits over all of them");
  cb->add_option("inputs", cb_inputs, "sweep directories, or directories holding a summary.json (results/)")->required()->check(CLI::ExistingDirectory);
  cb->add_option("-o,--output", cb_out, "the combined summary's directory (new, empty, or an earlier combine's)")->required()->check(non_empty);
  cb->footer(globals);

  std::string cv_in, cv_out;
  auto* cv = app.add_subcommand("convert", "write a checkpoint's state as a .vtu (ParaView) or a LAMMPS data file (.data)");
  cv->add_option("checkpoint", cv_in, "a checkpoint (final.ckpt of greenpack simulate)")->required()->check(CLI::ExistingFile);
  cv->add_option("-o,--output", cv_out, "FILE.vtu or FILE.data: the extension picks the format")->required()->check(non_empty);
  bool cv_overwrite = false;
  cv->add_flag("--overwrite", cv_overwrite, "replace FILE when it exists");
  cv->footer(globals);

  std::string ex_format, ex_config, ex_out;
  std::vector<std::string> ex_sets;
  auto* ex = app.add_subcommand("export", "write one point (fixed swelling) as a LAMMPS input to run elsewhere: data file, deck, README.txt");
  ex->add_option("format", ex_format, "the format: lammps")->required();
  ex->add_option("config", ex_config, "TOML configuration (default: the built-in defaults listed below)")->check(CLI::ExistingFile);
  ex->add_option("--set", ex_sets, "override one key, KEY=VALUE (repeatable: one --set per key)")->take_all()->allow_extra_args(false);
  ex->add_option("-o,--output", ex_out, "output directory (new or empty)")->required()->check(non_empty);
  ex->footer(globals + "Run the deck with `mpirun -np R lmp -in relax.in` in DIR; import it with greenpack cg --lammps (DIR/README.txt).\n"
             "Configuration keys (defaults; packing.*, contact.*, integration.dt and skin, perturbation.* and relaxation.* go into the deck):\n" +
             greenpack::Config::describe_keys());

  // the first word is the command (the global flags take no value): an unknown one is named
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.empty() || a[0] == '-') continue;
    std::string names;
    bool known = false;
    for (const auto* c : app.get_subcommands([](CLI::App*) { return true; })) {
      known = known || c->get_name() == a;
      names += (names.empty() ? "" : ", ") + c->get_name();
    }
    if (!known) {
      std::fprintf(stderr, "greenpack: error: unknown command '%s'; the commands are %s (greenpack --help)\n", a.c_str(), names.c_str());
      return 2;
    }
    break;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every usage error exits 2, as documented
    return app.exit(e) == 0 ? 0 : 2;
  }
  greenpack::Progress::set_default(quiet ? 0 : (progress ? 1 : -1));
  try {
    if (print_config) {
      const auto& [file, keys] = *sim ? std::tie(config, sets) : *run ? std::tie(run_config, run_sets) : std::tie(sw_config, sw_sets);
      std::fputs(greenpack::Config::load(file, keys).to_toml().c_str(), stdout);
      return 0;
    }
    if (dry_run && (*sim || *run)) {
      const greenpack::Config c = *sim ? greenpack::Config::load(config, sets) : greenpack::Config::load(run_config, run_sets);
      if (*run) greenpack::run_settings(c);  // the checks a run makes first
      std::printf("greenpack %s (dry run): nothing is computed or written\n%s  output: %s\n", *sim ? "simulate" : "run",
                  greenpack::point_plan(c, bool(*run)).c_str(), (*sim ? out : run_out).c_str());
      return 0;
    }
    if (*sim) return greenpack::simulate_command(config, sets, out, sim_overwrite);
    if (*run) return greenpack::run_command(run_config, run_sets, run_out, overwrite, packing_cache);
    if (*rp) return greenpack::report_command(rp_dir);
    if (*cb) return greenpack::combine_command(cb_inputs, cb_out);
    if (*cv) return greenpack::convert_command(cv_in, cv_out, cv_overwrite);
    if (*ex) return greenpack::export_command(ex_format, ex_config, ex_sets, ex_out);
    if (*sw) return greenpack::sweep_command(sw_config, sw_sets, sw_out, sw_jobs, sw_fresh, dry_run);
    if (*an) return greenpack::analyze_command(an_run, an_config, an_sets);
    if (*cg) return greenpack::cg_command(cg_run, cg_lammps, cg_lammps_initial, cg_state, cg_config, cg_sets, cg_out);
  } catch (const greenpack::DivergenceError& e) {
    std::fprintf(stderr, "greenpack: error: %s\n", e.what());
    return 6;
  } catch (const greenpack::NoResponseError& e) {
    std::fprintf(stderr, "greenpack: error: %s\n", e.what());
    return 7;
  } catch (const greenpack::Error& e) {
    std::fprintf(stderr, "greenpack: error: %s\n", e.what());
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // a path given (or one made from it) that the file system refuses: the user's to mend, said plainly
    std::fprintf(stderr, "greenpack: error: %s\n", filesystem_message(e).c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "greenpack: error: %s\n", e.what());
    return 3;
  }
  return 0;
}
