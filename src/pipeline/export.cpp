// `greenpack export lammps [CONFIG] [--set ...] -o DIR`: one point at a fixed
// swelling as a LAMMPS input a user runs elsewhere (a cluster): the prepared
// packing (packing.data), the deck (relax.in) and README.txt saying how to
// run it and how to bring its dumps back into greenpack.
#include <cstdio>
#include <filesystem>

#include "pipeline/commands.hpp"
#include "core/error.hpp"
#include "dem/contact_law.hpp"
#include "greenpack_version.hpp"
#include "config/config.hpp"
#include "perturb/lammps_relaxation.hpp"
#include "pipeline/setup.hpp"

namespace greenpack {

int export_command(const std::string& format, const std::string& config_path, const std::vector<std::string>& overrides,
                   const std::string& out_dir) {
  namespace fs = std::filesystem;
  if (format != "lammps") throw Error("greenpack export: unknown format '" + format + "'; allowed: lammps");
  const Config cfg = Config::load(config_path, overrides);
  if (cfg.perturbation.kind != "swelling")
    throw Error("perturbation.kind = " + cfg.perturbation.kind + ": an exported deck runs the swelling; the point force runs in "
                "greenpack's own engine (greenpack run)");
  if (cfg.perturbation.force > 0)
    throw Error("perturbation.force = " + std::to_string(cfg.perturbation.force) +
                ": an exported deck runs one fixed swelling (perturbation.swelling); calibrating F_app needs repeated "
                "LAMMPS runs, which `greenpack run --set engine.name=lammps` does");
  if (cfg.perturbation.swelling == 0) throw Error("perturbation.swelling = 0: nothing perturbs the packing");
  if (fs::exists(out_dir) && !(fs::is_directory(out_dir) && fs::is_empty(out_dir)))
    throw Error(out_dir + " exists and is not empty; give a new or empty directory");
  const ProtocolParams pp = protocol_params(cfg);
  std::string source;
  const Packing packing = make_packing_cached(cfg, "", &source);
  const UnperturbedPoint u = unperturbed_point(packing, pp);
  const double s = cfg.perturbation.swelling;
  char readme[4096];
  std::snprintf(readme, sizeof readme,
                "greenpack %s: one point as a LAMMPS input (%s + nve/sphere, the model of greenpack's engine)\n"
                "N = %zu particles, box L = %.17g, friction mu = %.17g, swelling s = %.17g of %zu particles (LAMMPS ids in relax.in)\n\n"
                "Files\n"
                "  packing.data   the prepared, unperturbed packing (atom_style sphere; LAMMPS id = greenpack id + 1)\n"
                "  relax.in       relaxes it (absolute threshold %.3g), brings it to rest, dumps it, swells the source\n"
                "                 (set diameter, then density: the mass follows), relaxes with damped dynamics until\n"
                "                 max|F| and max|T|/R <= %.3g x F0 (checked every %d steps, at most %lld steps), dumps it\n\n"
                "Run (any number of MPI ranks R; the deck needs no change)\n"
                "  mpirun -np R lmp -in relax.in\n"
                "It writes initial_atoms.dump initial_contacts.dump final_atoms.dump final_contacts.dump and log.lammps;\n"
                "the log line 'GREENPACK relax steps N ... residual X threshold Y' says whether it converged (X <= Y).\n\n"
                "Import (the response field sigma_final - sigma_initial, coarse-grained by greenpack)\n"
                "  greenpack cg --lammps final_atoms.dump final_contacts.dump \\\n"
                "               --lammps-initial initial_atoms.dump initial_contacts.dump -o cg\n"
                "then, for F_app, the background stress and the analysis in one go, let greenpack drive LAMMPS:\n"
                "  greenpack run CONFIG --set engine.name=lammps --set engine.ranks=R -o RUN_DIR\n",
                version, lammps_pair_style(pp.engine.contact), packing.particles.size(), packing.box.length, cfg.contact.friction, s, u.cluster.size(),
                pp.initial_relax.tolerance, pp.relax.tolerance, pp.relax.check_every, (long long)pp.relax.max_steps);
  write_lammps_point(out_dir, packing, u.base.particles(), u.cluster, s, pp, readme);
  std::printf("greenpack export lammps: N = %zu, s = %g on %zu particles, mu = %g\n  %s/relax.in, packing.data, README.txt\n"
              "  run: cd %s && mpirun -np R lmp -in relax.in\n",
              packing.particles.size(), s, u.cluster.size(), cfg.contact.friction, out_dir.c_str(), out_dir.c_str());
  return 0;
}

}  // namespace greenpack
