#pragma once
// LAMMPS interchange: write a state as a data file (atom_style sphere) with
// velocities and angular velocities, an input deck running the same model,
// and read back a per-atom custom dump. Used by the cross-check tests and
// the benchmark; ids in LAMMPS files are greenpack id + 1.
#include <string>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"
#include "dem/hooke_history.hpp"

namespace greenpack {

// Masses must be sphere_mass(radius, density): LAMMPS recomputes them from that.
void write_lammps_data(const std::string& path, const Particles& p, const Box& box, double density);

// An input deck: read_data, gran/hooke/history with these parameters,
// nve/sphere, `steps` steps, and a dump of the final state sorted by id.
std::string lammps_input(const std::string& data_file, const std::string& dump_file,
                         const ContactParams& c, double skin, long steps);

// Reads the last snapshot of a dump written by lammps_input (id x y z vx vy vz
// wx wy wz fx fy fz tqx tqy tqz); particles are returned indexed by id.
Particles read_lammps_dump(const std::string& path);

}  // namespace greenpack
