#pragma once
// LAMMPS interchange: write a state as a data file (atom_style sphere) with
// velocities and angular velocities, an input deck running the same model,
// and read back a per-atom custom dump. Used by the cross-check tests and
// the benchmark; ids in LAMMPS files are greenpack id + 1.
#include <string>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"
#include "dem/contact_forces.hpp"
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

// A LAMMPS state's contact network for coarse graining, from two dumps of the
// same timestep (the last snapshot of each is used):
//  - atoms: `dump custom` with at least the columns id x y z (a cubic
//    periodic box; its lower corner becomes the origin);
//  - contacts: `dump local` whose columns are, in this order,
//      id_i id_j fx fy fz [ftx fty ftz]
//    with (fx, fy, fz) the force on i from j, or its normal part when the
//    tangential part (ftx, fty, ftz) follows -- compute property/local
//    patom1 patom2 and compute pair/local fx fy fz p1 p2 p3 give exactly this
//    (docs/user-guide.md has a worked input). Rows with zero force (pairs in
//    the neighbour list but not touching) are dropped.
// The LAMMPS commands that write those two dumps every `every` steps (the
// worked example of docs/user-guide.md); put them before `run`.
std::string lammps_contact_dumps(const std::string& atoms_dump, const std::string& contacts_dump, long every);

std::vector<ContactRecord> read_lammps_contacts(const std::string& atoms_dump, const std::string& contacts_dump, Box* box);

}  // namespace greenpack
