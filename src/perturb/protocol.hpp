#pragma once
// The Green-function protocol for one (mu, F_app) point (paper section III.B):
// unperturbed state -> swell the central cluster -> relax to equilibrium ->
// contact forces of both states -> F_app. With a target F_app the swelling is
// calibrated by secant iteration on full relaxations.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dem/contact_forces.hpp"
#include "dem/fire.hpp"
#include "dem/relaxation.hpp"
#include "dem/system.hpp"
#include "dem/unfold.hpp"
#include "packing/fcc.hpp"
#include "perturb/apparent_force.hpp"

namespace greenpack {

struct StateSnapshot;

// A relaxation run by another engine (LAMMPS): from the unperturbed state at
// rest, the cluster (indices into it) and the swelling s, the record of the
// swollen relaxation and both states as that engine has them.
struct ExternalRelaxation;
using ExternalRelaxationFn =
    std::function<ExternalRelaxation(const System& unperturbed, const std::vector<std::size_t>& cluster, double s)>;

// The relaxation of the swollen state: the paper's damped dynamics, or FIRE.
enum class RelaxMethod { damped, fire };
const char* relax_method_name(RelaxMethod m);  // "damped", "fire"
// From relaxation.method's text; anything else is an Error naming the key and what is allowed.
RelaxMethod parse_relax_method(const std::string& name);

// What perturbs the packing: the paper's swelling of the source cluster (calibrated to a target
// F_app), or a point force F on the centre particle (perturb/point_force.hpp; F is the input).
enum class Perturbation { swelling, point_force };
const char* perturbation_name(Perturbation p);  // "swelling", "point_force"

struct ProtocolParams {
  Perturbation perturbation = Perturbation::swelling;
  EngineParams engine;
  double density = unit_density;
  double swelling = 0.01;          // s, or the first guess when calibrating
  double force_target = 0;         // > 0: calibrate s to this F_app
  double force_tolerance = 0.02;   // relative
  int max_calibration = 10;
  double cluster_fraction = 0.003;
  double cluster_radius = 0;       // > 0: cluster within this radius instead
  RelaxMethod method = RelaxMethod::damped;
  RelaxParams relax;               // relative to F0 by default
  FireParams fire;
  RelaxParams initial_relax{1e-10, false, 200000, 100};  // unperturbed packing, absolute
  ApparentForceParams apparent;
  // "full", "cubic" (O_h about c0, the 1/48 wedge), "octant" (the 8 mirrors) or
  // "auto" (cubic when the setup is symmetric, else full). The relaxation runs
  // on the wedge; everything returned is the unfolded full-box state.
  std::string symmetry = "full";
  ExternalRelaxationFn external;   // set: the swollen relaxation runs there, not in greenpack's engine (full box)
};

struct CalibrationIterate {
  double swelling, apparent_force;
  std::int64_t steps;
  bool converged;
};

// A state of the full box. Its particles and contacts are stored (`particles`, `contacts`), or,
// for a symmetry-reduced run, kept as the wedge's and generated on demand (`wedge_particles`,
// `wedge`; `particles` and `contacts` then empty): the full box of a 16-million-particle run
// would not fit beside everything else. Read them through the accessors, which serve both.
struct StateSnapshot {
  Particles particles;
  std::vector<ContactRecord> contacts;
  std::shared_ptr<const WedgeParticles> wedge_particles;
  std::shared_ptr<const WedgeContacts> wedge;
  double virial_zz = 0;            // sum over contacts of f_z r_z (k d^2)

  std::size_t particle_count() const { return wedge_particles ? wedge_particles->size() : particles.size(); }
  // every particle once
  void for_each_particle(const ParticleVisitor& f) const;
  // `particles` itself, or the wedge's unfolded into STORAGE (indexed by full-box id)
  const Particles& particle_list(Particles& storage) const;
  // the particle with full-box id ID (an Error when there is none)
  ParticleRecord particle(std::int64_t id) const;

  // closed contacts (kept after release_contacts)
  std::size_t contact_count() const { return released ? *released : wedge ? wedge->size() : contacts.size(); }
  // drops the contacts (their memory: 1.2 kB a simulated particle on a wedge) once nothing reads
  // them again; the count stays, and reading them after is an internal error
  void release_contacts();
  std::optional<std::size_t> released;  // the count, once released
  // every contact once (a wedge's in the order it generates them)
  ContactSource contact_source() const;
  // the same, a wedge's as one record per row weighted by the images it stands for
  WeightedContactSource weighted_contact_source() const;
  // the list: `contacts` itself, or the wedge's unfolded and sorted by (id_i, id_j) into STORAGE
  const std::vector<ContactRecord>& contact_list(std::vector<ContactRecord>& storage) const;
  // the contacts PRED keeps, in the order of contact_list()
  std::vector<ContactRecord> contacts_where(const std::function<bool(const ContactRecord&)>& pred) const;
};

// A's and B's record of each particle (two states of one run: the same particles), every particle once.
void for_each_particle_pair(const StateSnapshot& a, const StateSnapshot& b,
                            const std::function<void(const ParticleRecord&, const ParticleRecord&)>& f);

struct ExternalRelaxation {
  RelaxRecord relax;
  StateSnapshot initial, final_state;
};

struct ProtocolResult {
  Box box;
  StateSnapshot initial, final_state;
  RelaxRecord initial_relax, relax;
  std::size_t c0 = 0;              // index of the centre particle
  std::int64_t c0_id = 0;
  std::vector<std::int64_t> cluster_ids;
  double cluster_radius = 0;
  double swelling = 0;
  double point_force = 0;          // perturbation = point_force: the applied force (swelling 0)
  ApparentForce apparent;
  std::vector<CalibrationIterate> calibration;
  bool calibrated = true;          // target reached within tolerance (true when not calibrating)
  std::string calibration_note;    // why the calibration stopped short of the target ("" when it did not)
  std::string symmetry = "full";   // the group the relaxations ran under
  std::string symmetry_note;       // why `auto` ran the full box after trying the wedge ("" otherwise)
  int symmetry_order = 1;          // its order (48: cubic, 8: octant, 1: full)
  std::size_t owned_particles = 0; // particles simulated (the wedge's representatives; N when full)
  double background_stress_zz() const { return (final_state.virial_zz - initial.virial_zz) / box.volume(); }
  // sigma_zz of the unperturbed packing: the scale of the round-off in sigma_f - sigma_i
  double unperturbed_stress_zz() const { return initial.virial_zz / box.volume(); }
  bool converged() const { return initial_relax.converged && relax.converged; }
};

// What a relaxation reports at each check: for progress lines and the run's thermo log.
// Energies and counts are the full box's (on a wedge, each particle weighted by its orbit).
struct RelaxStatus {
  std::string stage;               // "initial", or "relax s=<swelling>"
  int relaxation = 0;              // 0: the unperturbed state; 1, 2, ...: the swollen ones
  std::int64_t steps = 0;
  double residual = 0;             // max |F| and max |T|/R (k d)
  double initial_residual = 0;     // F0, the residual at the relaxation's start
  double threshold = 0;            // where it stops
  double kinetic_energy = 0;       // translational + rotational (k d^2)
  std::size_t contacts = 0;        // closed contacts
  std::size_t slid = 0;            // of those, the ones at the Coulomb limit since the relaxation started
};
// What each swollen relaxation gave (the calibration's progress).
struct CalibrationStatus {
  int relaxation = 0;
  int max_relaxations = 1;
  double swelling = 0;
  double apparent_force = 0;
  double target = 0;               // 0: fixed swelling, no calibration
  double tolerance = 0;            // relative
  std::int64_t steps = 0;
  bool converged = false;
};
struct ProtocolObserver {
  std::function<void(const RelaxStatus&)> on_check;
  std::function<void(const CalibrationStatus&)> on_relaxed;
};

ProtocolResult run_protocol(const Packing& packing, const ProtocolParams& params, const ProtocolObserver& observer = {});
// The same on the perfect lattice L (make_fcc(L)'s packing, to the bit), which a symmetry-reduced
// run never lists: only the wedge's representatives are made (the full box only where the wedge
// does not hold).
ProtocolResult run_protocol(const FccLattice& l, const ProtocolParams& params, const ProtocolObserver& observer = {});

double virial_zz(const std::vector<ContactRecord>& contacts);
double virial_zz(const ContactSource& contacts);

}  // namespace greenpack
