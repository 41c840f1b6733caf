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

// An input deck: read_data, the law's pair style (gran/hooke/history or gran/hertz/history) with these parameters,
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

// One point of the protocol as a LAMMPS deck (greenpack export lammps and
// engine.name = lammps): read `data_file` (the prepared, unperturbed
// packing), relax it with damped dynamics to the absolute `initial_threshold`,
// bring it to rest, dump it, swell the source (`set` diameter, then density:
// LAMMPS keeps the mass on a diameter change, the density resets it), relax
// to max|F| and max|T|/R <= tolerance x F0 checked every `check_every` steps
// (fix halt), dump it. Each dump pair (atoms: id x y z vx vy vz omegax omegay
// omegaz fx fy fz tqx tqy tqz radius; contacts: the columns
// read_lammps_contacts takes) is written by a `run 0`. The deck prints lines
// "GREENPACK <stage> steps N F0 X residual X threshold X" (stage: initial,
// relax) that read_lammps_point_log reads.
struct LammpsPointDeck {
  std::string data_file = "packing.data";
  std::string initial_atoms = "initial_atoms.dump", initial_contacts = "initial_contacts.dump";
  std::string final_atoms = "final_atoms.dump", final_contacts = "final_contacts.dump";
  ContactParams contact;
  double skin = 0.2;
  double density = 1;
  double initial_threshold = 1e-10;
  long long initial_max_steps = 200000;
  int initial_check_every = 100;
  double tolerance = 1e-5;
  long long max_steps = 200000;
  int check_every = 100;
  std::vector<std::pair<long long, double>> swollen;  // LAMMPS atom id, new diameter
  std::string comment;                                // put at the top, one '#' per line
};
std::string lammps_point_deck(const LammpsPointDeck& deck);

struct LammpsStageRecord {
  bool found = false;
  long long steps = 0;
  double initial_residual = 0, residual = 0, threshold = 0;
  std::vector<std::pair<long long, double>> history;  // (step, residual) from the thermo output
};
struct LammpsPointLog {
  std::string version;  // "29 Sep 2021 - Update 2", from the log's first line
  std::string error;    // the first ERROR line, if any
  LammpsStageRecord initial, relax;
};
// Reads a log.lammps (or captured screen output) of a lammps_point_deck run.
LammpsPointLog read_lammps_point_log(const std::string& path);

std::vector<ContactRecord> read_lammps_contacts(const std::string& atoms_dump, const std::string& contacts_dump, Box* box);

}  // namespace greenpack
