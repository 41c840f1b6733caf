#include "io/lammps.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace greenpack {

void write_lammps_data(const std::string& path, const Particles& p, const Box& box, double density) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw Error("cannot write LAMMPS data file " + path);
  std::fprintf(f, "greenpack state\n\n%zu atoms\n1 atom types\n\n", p.size());
  for (const char* ax : {"x", "y", "z"}) std::fprintf(f, "0 %.17g %slo %shi\n", box.length, ax, ax);
  std::fprintf(f, "\nAtoms # sphere\n\n");
  for (std::size_t i = 0; i < p.size(); ++i)
    std::fprintf(f, "%lld 1 %.17g %.17g %.17g %.17g %.17g\n", (long long)p.id[i] + 1, 2.0 * p.radius[i], density,
                 p.position[i].x, p.position[i].y, p.position[i].z);
  std::fprintf(f, "\nVelocities\n\n");
  for (std::size_t i = 0; i < p.size(); ++i)
    std::fprintf(f, "%lld %.17g %.17g %.17g %.17g %.17g %.17g\n", (long long)p.id[i] + 1, p.velocity[i].x,
                 p.velocity[i].y, p.velocity[i].z, p.omega[i].x, p.omega[i].y, p.omega[i].z);
  if (std::fclose(f) != 0) throw Error("write failed for LAMMPS data file " + path);
}

std::string lammps_input(const std::string& data_file, const std::string& dump_file,
                         const ContactParams& c, double skin, long steps) {
  char buf[4096];
  std::snprintf(buf, sizeof buf,
                "units lj\natom_style sphere\nboundary p p p\ncomm_modify vel yes\n"
                "atom_modify map array\nread_data %s\n"
                "pair_style gran/hooke/history %.17g %.17g %.17g %.17g %.17g 1\npair_coeff * *\n"
                "neighbor %.17g bin\nneigh_modify delay 0 every 1 check yes\n"
                "timestep %.17g\nfix 1 all nve/sphere\nthermo %ld\n"
                "dump d all custom %ld %s id x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz\n"
                "dump_modify d sort id format float %%.17g\n"
                "run %ld\n",
                data_file.c_str(), c.kn, c.kt, c.gamman, c.gammat, c.friction, skin, c.dt,
                steps > 0 ? steps : 1, steps > 0 ? steps : 1, dump_file.c_str(), steps);
  return buf;
}

Particles read_lammps_dump(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot read LAMMPS dump " + path);
  std::string line;
  Particles last;
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: NUMBER OF ATOMS", 0) == 0) {
      std::getline(in, line);
      last = Particles();
      last.resize(std::stoul(line));
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      for (std::size_t k = 0; k < last.size(); ++k) {
        if (!std::getline(in, line)) throw Error("LAMMPS dump " + path + " is truncated");
        std::istringstream s(line);
        long long id;
        Vec3 x, v, w, f, t;
        s >> id >> x.x >> x.y >> x.z >> v.x >> v.y >> v.z >> w.x >> w.y >> w.z >> f.x >> f.y >> f.z >> t.x >> t.y >> t.z;
        if (!s || id < 1 || std::size_t(id) > last.size()) throw Error("LAMMPS dump " + path + ": bad atom line: " + line);
        const std::size_t i = std::size_t(id - 1);
        last.id[i] = id - 1;
        last.position[i] = x; last.velocity[i] = v; last.omega[i] = w; last.force[i] = f; last.torque[i] = t;
      }
    }
  }
  if (last.size() == 0) throw Error("LAMMPS dump " + path + " holds no snapshot");
  return last;
}

}  // namespace greenpack
