// `greenpack convert CHECKPOINT -o FILE.vtu|FILE.data`: a saved engine state
// for ParaView (.vtu) or as a LAMMPS data file (atom_style sphere).
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "pipeline/commands.hpp"
#include "core/error.hpp"
#include "io/checkpoint.hpp"
#include "io/lammps.hpp"
#include "io/vtk.hpp"

namespace greenpack {

int convert_command(const std::string& checkpoint, const std::string& out, bool overwrite) {
  namespace fs = std::filesystem;
  const std::string ext = fs::path(out).extension().string();
  if (ext != ".vtu" && ext != ".data")
    throw Error("-o " + out + ": the output's extension says its format; allowed: .vtu (ParaView) or .data (LAMMPS data file)");
  if (fs::exists(out) && !overwrite)
    throw Error("-o " + out + " already exists" + (fs::is_directory(out) ? " and is a directory" : "") +
                "; pass --overwrite to replace it, or give another name");
  if (fs::is_directory(out)) throw Error("-o " + out + " is a directory: give a file name ending in .vtu or .data");
  const Checkpoint ck = read_checkpoint(checkpoint);
  if (!fs::path(out).parent_path().empty()) fs::create_directories(fs::path(out).parent_path());
  if (ext == ".vtu") {
    write_particles_vtu(out, ck.particles, ck.box, ck.step);
  } else {
    // LAMMPS recomputes masses from diameter and density: one density for all particles
    const Particles& p = ck.particles;
    const double rho = p.mass[0] / sphere_mass(p.radius[0], 1.0);
    for (std::size_t i = 0; i < p.size(); ++i)
      if (std::fabs(p.mass[i] / sphere_mass(p.radius[i], 1.0) - rho) > 1e-12 * rho)
        throw Error(checkpoint + ": particles of different densities cannot be written as one LAMMPS data file");
    write_lammps_data(out, p, ck.box, rho);
  }
  std::printf("greenpack convert: %s (N = %zu, step %lld) -> %s\n", checkpoint.c_str(), ck.particles.size(), (long long)ck.step,
              fs::absolute(out).string().c_str());
  return 0;
}

}  // namespace greenpack
