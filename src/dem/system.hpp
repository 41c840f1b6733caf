#pragma once
// The DEM engine: particles in a periodic box, the contact list with history,
// the Hooke-history contact law and the nve/sphere integrator. No files, no
// analysis: callers own I/O.
#include <chrono>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"
#include "dem/contact_list.hpp"
#include "dem/hooke_history.hpp"
#include "dem/integrator.hpp"
#include "dem/symmetry.hpp"

namespace greenpack {

struct EngineParams {
  ContactParams contact;
  double skin = 0.2;
  int threads = 0;       // 0: OpenMP default
  int sort_every = 0;    // re-sort particles spatially every this many list builds (0: never)
  bool profile = false;  // time the phases of the step (phase_times()); costs a clock read per chunk
  // the AVX-512 pair kernel where the build has one (dem/simd_avx512.hpp); false: the plain C++
  // loops. The same bits either way (tested): a switch for that test and for comparing speeds.
  bool simd = true;
};

// Seconds spent in each phase of the steps since construction (EngineParams::profile), summed
// over threads: the pair loop's law (gather, law, history), its ordered sums into F and T, the
// halo sums with the final kick (inside run() also the next step's first kick and drift), the
// first kick and drift with the skin check where a step does them itself, list rebuilds (with the
// wedge's image choice) and the image refresh.
struct PhaseTimes {
  double law = 0, accumulate = 0, halos_kick = 0, integrate = 0, rebuild = 0, images = 0;
  double total() const { return law + accumulate + halos_kick + integrate + rebuild + images; }
};
// A monotonic clock in seconds for the phase times; 0 without a clock read when not profiling.
inline double phase_clock(bool profile) {
  return profile ? std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count() : 0.0;
}

// A constant external force, added to the contact forces of every force evaluation: ON_EVERY on
// each particle, and ON_ONE besides on the particle whose id is ONE_ID. The engine knows no
// perturbation; a point load balanced by a uniform body force (so that a periodic box can come
// to rest) is one use (perturb/point_force).
struct ExternalForce {
  Vec3 on_every;
  std::int64_t one_id = -1;
  Vec3 on_one;
};

class System {
 public:
  System(Particles particles, Box box, EngineParams params);
  // A symmetry-reduced run (docs/definitions.md, "Symmetry-reduced runs"): `owned` are the orbit
  // representatives (ids 0..R-1, in the order of the spec's per-particle
  // lists); image particles are generated from them after the owned ones and
  // refreshed every step. Pairs with an image act on the owned particle only.
  System(Particles owned, Box box, EngineParams params, WedgeSpec wedge);

  // Prepare a fresh run like LAMMPS `run` setup: wrap, build the list,
  // evaluate forces without advancing the tangential history.
  void setup();
  // Resume from a saved state: forces, torques, the list's reference positions
  // and the history are those saved, so the continuation equals an unbroken run.
  void restore(std::vector<Vec3> reference, const ContactHistory& history, std::int64_t step);

  void step();
  void run(std::int64_t steps);

  // All particles held: in a wedge run the owned ones [0, owned_count()) then the images.
  const Particles& particles() const { return p_; }
  std::size_t owned_count() const { return owned_; }
  bool is_wedge() const { return wedge_ != nullptr; }
  const WedgeSpec* wedge() const { return wedge_.get(); }
  // per image (index owned_count() + k): its owner and group element
  const std::vector<std::int32_t>& image_owner() const { return image_owner_; }
  const std::vector<std::uint8_t>& image_op() const { return image_op_; }
  Particles& particles_mut() { return p_; }
  const Box& box() const { return box_; }
  const EngineParams& params() const { return params_; }
  void set_friction(double mu) { params_.contact.friction = mu; }
  // Time step for the next steps (FIRE adapts it); the history increment uses it too.
  void set_dt(double dt) { params_.contact.dt = dt; }
  double dt() const { return params_.contact.dt; }
  void set_damping(double gamman, double gammat) {
    params_.contact.gamman = gamman;
    params_.contact.gammat = gammat;
  }
  const ContactList& contacts() const { return list_; }
  // From the next force evaluation on (a full-box run only: a wedge's owned particles stand for
  // several, and the force breaks the group); nullopt: none. Not in checkpoints.
  void set_external_force(std::optional<ExternalForce> f);
  // Forget which contacts have slid (the record of a new relaxation starts here).
  void clear_slid() { list_.clear_slid(); }
  // contacts whose slid flag is set
  std::size_t slid_count() const;
  // The full box's closed contacts and, of those, the ones that have slid (the record above),
  // counted from the current positions. On a wedge each pair counts for the full-box contacts
  // it stands for: (w_i + w_j) / 2 with w the orbit sizes, w_j = 0 for an image partner (the
  // image's own owner lists the same contact from its side). listed: the closed pairs as the
  // engine lists them, unweighted (what touching() counts after a force evaluation).
  struct ContactCounts { std::size_t contacts = 0, slid = 0, listed = 0; };
  ContactCounts contact_counts() const;
  ContactHistory history() const { ContactHistory h; list_.history(p_, h); return h; }
  std::int64_t step_count() const { return step_; }
  std::int64_t list_builds() const { return list_.builds_; }
  // contacts closed / at the Coulomb limit in the last force evaluation
  std::size_t touching() const { return touching_; }
  std::size_t sliding() const { return sliding_; }
  const PhaseTimes& phase_times() const { return times_; }
  // Particles have changed size or position by the caller: rebuild before the next step.
  void invalidate() { needs_build_ = true; }
  bool needs_setup() const { return needs_build_; }
  // Maximum list cutoff: largest contact distance + skin.
  double list_cutoff() const;

  double max_force() const;
  double max_torque_over_radius() const;  // max R|T| (a force scale)
  double kinetic_energy() const;          // translational + rotational
  double elastic_energy() const;          // sum kn delta^2 / 2 + kt |s|^2 / 2
  Vec3 momentum() const;
  // Throws DivergenceError naming the step and the first particle whose position, velocity,
  // angular velocity, force or torque is not finite, and the likely causes (divergence_causes;
  // INITIAL_OVERLAP: the largest overlap when the run began, NaN: unknown).
  void check_finite(double initial_overlap = std::numeric_limits<double>::quiet_NaN()) const;
  // The likely causes of a divergence, most likely first, each with its own number: the time step
  // against the stiffness and against the damping (for the lightest particle), and the overlaps the
  // run started from (when INITIAL_OVERLAP is known).
  std::string divergence_causes(double initial_overlap) const;
  // Takes the present (sound) state's contacts as the background the divergence hints evaluate the
  // contact law at: their mean overlap, effective radius, sum of the radii and elastic normal force.
  // A relaxation takes it when it begins (no effect on the dynamics).
  void note_divergence_background();
  // Largest overlap of a listed pair, (R_i + R_j - r) / (R_i + R_j); 0 when none touch.
  double max_overlap_ratio() const;

 private:
  void rebuild(bool wrap);
  void compute_forces(bool shear_update);
  // the halo sums and symmetrisation, then the final half kick; with drift_next also the next
  // step's first half kick and drift, returning the largest squared displacement from the list's
  // reference positions (else 0)
  double add_halos_and_kick(bool final_kick, bool drift_next = false);
  // One step. drifted: its first half kick and drift were done by the step before (with this
  // largest squared displacement); returns the same for the next step when drift_next.
  std::optional<double> advance(std::optional<double> drifted, bool drift_next);
  // particle i's first half kick and drift; its squared displacement from the list's reference
  double kick_and_drift(const NveSphere& nve, std::size_t i, double dtfm, double dtirotate) {
    nve.kick_with(p_.velocity[i], p_.omega[i], p_.force[i], p_.torque[i], dtfm, dtirotate);
    nve.drift(p_.position[i], p_.velocity[i]);
    const Vec3& ref = list_.reference_[i];
    const double dx = p_.position[i].x - ref.x, dy = p_.position[i].y - ref.y, dz = p_.position[i].z - ref.z;
    return dx * dx + dy * dy + dz * dz;
  }
  void sort_particles();
  void make_images();        // choose the images near the wedge (at a list build)
  void refresh_images();     // their state from their owners (every step)
  void symmetrise(std::size_t q);
  int nthreads() const;
  double clock_s() const { return phase_clock(params_.profile); }

  Particles p_;
  Box box_;
  EngineParams params_;
  // the contact law (with_contact_law) and the integrator are made from params_ where they are
  // used: one copy of the contact parameters, whatever set_friction, set_dt or set_damping change
  NveSphere nve() const { return NveSphere{params_.contact.dt}; }
  ContactList list_;
  ContactHistory scratch_history_;
  std::int64_t step_ = 0;
  std::size_t touching_ = 0, sliding_ = 0;
  PhaseTimes times_;
  bool needs_build_ = true;
  std::vector<Vec3> scratch_ref_;
  std::size_t owned_ = 0;    // particles integrated and given forces (all of them in a full-box run)
  std::shared_ptr<const WedgeSpec> wedge_;
  std::vector<std::int32_t> image_owner_;
  std::vector<std::uint8_t> image_op_;
  std::vector<Vec3> image_shift_;  // multiple of L added to c0 + g (x_owner - c0)
  std::optional<ExternalForce> external_;
  // note_divergence_background's means over the closed contacts (NaN: not taken, or none touched)
  struct DivergenceBackground {
    double overlap = std::numeric_limits<double>::quiet_NaN(), reff = overlap, radsum = overlap, normal_force = overlap;
  } background_;
};

}  // namespace greenpack
