#pragma once
// From a configuration to the objects the engine takes.
#include <optional>

#include "dem/system.hpp"
#include "config/config.hpp"
#include "packing/fcc.hpp"
#include "perturb/protocol.hpp"
#include "pipeline/analysis_step.hpp"
#include "pipeline/cg_step.hpp"

namespace greenpack {

EngineParams engine_params(const Config& c);
// The effective mass of the reference pair the damping keys refer to: two
// unit-diameter particles of contact.density, meff = m/2 (docs/definitions.md, "Units").
double reference_pair_mass(const Config& c);
// The protocol's parameters of `greenpack run` (engine.* aside).
ProtocolParams protocol_params(const Config& c);
// Everything one point needs, translated once from the configuration and checked then (before
// any work): the protocol with its engine, the coarse graining, the analysis. The first
// swelling is perturbation.swelling_guess when a sweep gave one for a calibrated point.
struct RunSettings {
  ProtocolParams protocol;
  CgSettings cg;
  AnalysisParams analysis;
  bool swelling_guessed = false;  // the first swelling is perturbation.swelling_guess
};
RunSettings run_settings(const Config& c);

// Lattice (placed or compressed) with the configured disorder.
Packing make_packing(const Config& c);

// The perfect lattice of a run that will be symmetry-reduced (runs_on_wedge), described rather
// than listed: run_protocol makes only its wedge's representatives. None for any other run.
std::optional<FccLattice> wedge_lattice(const Config& c);

// The same, kept in CACHE_DIR when its making is worth keeping (the
// "compress" protocol): points of a sweep that share packing.*, contact.*
// and integration.* reuse it. `source` says "lattice", "computed" or "cache".
Packing make_packing_cached(const Config& c, const std::string& cache_dir, std::string* source);

// Peak memory of one `greenpack run` (field = true) or `simulate` (false) of
// this configuration, from measured peaks: ~3.4 kB per particle (engine,
// both states' contact lists, output buffers), ~40 B per grid point of the
// coarse-graining (the padded component grids) plus the dilatation
// reference's grid and transform, and the program itself; rounded up to
// 4 kB, 56 B and 64 MB.
std::uint64_t estimated_peak_memory(const Config& c, bool field);
// Refuses, with both figures, a configuration whose estimated peak exceeds
// the memory this process may use (`copies` runs side by side).
void check_memory(const Config& c, bool field, int copies = 1);

// Disk use of one run directory of this configuration: both contact lists
// (6N contacts, 89 B each; output.contacts), both .vtu files (~130 B per
// particle; output.vtu), the field
// files chosen by cg.save_field / cg.components / cg.precision, and ~1 MB of
// tables and records.
std::uint64_t estimated_disk(const Config& c);
// Bytes greenpack simulate writes: its checkpoint (rewritten in place) and, with simulate.dump_every,
// every trajectory frame (measured: about 165 bytes a particle a frame, 420 for the checkpoint).
// N: the particles simulated (a restart's checkpoint's), or < 0 for packing.cells' count.
std::uint64_t estimated_simulate_disk(const Config& c, double particles = -1);
// What `--dry-run` prints for one point: N, box, the field grid, memory and disk.
std::string point_plan(const Config& c, bool field);

}  // namespace greenpack
