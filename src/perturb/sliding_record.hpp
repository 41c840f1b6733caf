#pragma once
// The sliding record of one perturbation (docs/definitions.md, "Slid", "Opened and
// closed contacts"): from the contact lists of the initial (unperturbed) and final
// states, which contacts slid, opened or newly closed, and where the slid
// ones lie about the source centre c0.
//
// - slid: a contact of the final state whose engine flag is set (it reached
//   the Coulomb limit in some force evaluation of the relaxation and stayed
//   closed since). A contact that slid and then opened is not slid: it is
//   counted as opened.
// - opened: a pair (by particle ids) in contact initially and not finally;
//   closed: in contact finally and not initially.
// - A contact's position is the midpoint of its branch (final state); its
//   radius is the minimum-image distance of that midpoint from c0.
// - R_s (R_s50): the smallest radius about c0 within which at least 90 %
//   (50 %) of the slid contacts lie, i.e. the ceil(0.9 n)-th (ceil(n/2)-th)
//   smallest slid-contact radius; NaN (null in JSON) when nothing slid.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "dem/contact_forces.hpp"
#include "dem/symmetry.hpp"

namespace greenpack {

struct SlidingRecord {
  std::size_t contacts_initial = 0, contacts_final = 0;
  std::size_t slid = 0, opened = 0, closed = 0;
  double R_s = 0, R_s50 = 0;            // NaN when nothing slid
  // empty: the slid flags are the engine's record; else why there is none (engine.name = lammps:
  // LAMMPS keeps no such flag), and every slid-derived value (slid, R_s, slid fractions) is unknown:
  // NaN or null, never 0 (mark_slid_not_recorded). Opened and closed come from the end states alone.
  std::string slid_not_recorded;
  // Per entry of the final state: one a contact, or, from a symmetry-reduced state, one a wedge
  // row, standing for `weight` contacts of the full box that are its images (empty: 1 each).
  std::vector<double> radius;           // per entry (list order): midpoint distance from c0
  std::vector<std::uint8_t> slid_flag;  // per entry
  std::vector<std::uint32_t> weight;    // per entry; empty: every entry 1
  // per entry: the branch midpoint's minimum-image offset from c0 (its radius is the norm), for
  // the (rho, z) bins, which, unlike the radius, differ between a wedge row's images
  std::vector<Vec3> midpoint;
  // the group whose images a symmetry-reduced record's entries stand for (the wedge's; empty: each
  // entry lies at its own midpoint)
  std::vector<SymOp> images;
  std::vector<double> slid_radius;      // radii of the slid entries, ascending
  std::vector<std::uint32_t> slid_weight;  // their weights, in that order (empty: 1 each)
  // with_forces only, per entry (list order): |F_t,final - F_t,initial|, the change of its
  // tangential force, and |F_n,initial|, its background normal force (both NaN for a contact the
  // perturbation closed). Empty otherwise.
  std::vector<float> tangential_change, normal_initial;
  // F_rad(R) = sum of f . r_hat over the contacts crossing the sphere of radius R about c0 (one
  // particle centre inside, the other not), f the contact force on the outer particle, r_hat its
  // direction from c0; final minus initial state, each over its own contacts (the definition of
  // ApparentForce::full_shell_radial_force), at R = k * radial_force_step, k = 0, 1, ... to the
  // farthest contact: how the load the perturbation puts on the packing falls with the distance
  // (F_rad R constant for a centre of dilatation, F_rad constant for a load carried undiminished).
  static constexpr double radial_force_step = 0.1;
  std::vector<double> radial_force;
};

// WITH_FORCES: also the tangential-force change of every contact against its background normal
// force (the sliding mechanism: a contact slides where the change reaches mu times it), at the
// cost of holding the initial state's forces by pair (44 bytes a contact).
SlidingRecord sliding_record(const ContactSource& initial, const ContactSource& final_state, Vec3 c0, const Box& box,
                             bool with_forces = false);
// The same from weighted contacts (a symmetry-reduced state's rows, WedgeContacts::for_each_weighted:
// the memory of the wedge, not of the full box). Each full-box contact must be in exactly one
// record's weight, and a record of the two states the same full-box contacts' (the same pair key).
// GROUP: the symmetry group the rows are a wedge of (kept as `images`), null for a full box's.
SlidingRecord sliding_record(const WeightedContactSource& initial, const WeightedContactSource& final_state, Vec3 c0,
                             const Box& box, bool with_forces = false, const SymmetryGroup* group = nullptr);
inline SlidingRecord sliding_record(const std::vector<ContactRecord>& initial, const std::vector<ContactRecord>& final_state,
                                    Vec3 c0, const Box& box, bool with_forces = false) {
  return sliding_record(source_of(initial), source_of(final_state), c0, box, with_forces);
}

// Marks R's slid flags as not recorded (WHY: the reason, for run.json): slid = 0 internally, R_s and
// R_s50 NaN, every flag cleared; slid_fraction and contacts_per_rho_z_bin's slid counts are then NaN.
void mark_slid_not_recorded(SlidingRecord& r, const std::string& why);
// run.json's sliding.slid_note for a run relaxed by LAMMPS
inline constexpr const char* lammps_slid_note =
    "not recorded (engine.name = lammps): LAMMPS keeps no per-contact record of reaching the Coulomb limit, and its dumps hold "
    "the end states' forces only (at rest the final contacts are below the limit even where they slid during the relaxation), "
    "so slid_contacts, R_s, R_s50 and the slid fractions are unknown (null, NaN), not 0";

// The smallest radius within which at least num/den of the slid contacts lie (NaN if none slid).
double slid_radius_quantile(const SlidingRecord& r, std::size_t num, std::size_t den);

// The slid fraction per radial shell: shell k covers [r_k - w/2, r_k + w/2)
// (the angular scan's layers: centres (i + 1/2) w), slid contacts over the
// final contacts whose midpoint lies in it; NaN for a shell without contacts.
std::vector<double> slid_fraction(const SlidingRecord& r, const std::vector<double>& shell_centres, double width);

// The (rho, z) bins of rho_z_map.csv, as the analysis bins the field's nodes (response_field.cpp):
// for an offset u from c0, rho = |(u_x, u_y)| in [i w, (i + 1) w), i < nrho, and |u_z| in the bin
// centred on j w, j < nz; row i * nz + j. HALF: -1 both halves (folded), 0 u_z >= 0 only, 1 u_z < 0 only;
// the plane |u_z| = L/2 (within 1e-9 d), which both halves' ends reach, is the lower half's, as the
// field's nodes there are (L: LENGTH, the box's; 0: no such plane).
struct RhoZBins {
  double width = 0;
  int nrho = 0, nz = 0, half = -1;
  double length = 0;
};
// Per (rho, z) bin, the final contacts (CONTACTS) and the slid ones (SLID) whose branch midpoint lies
// in it; those beyond the bins (rho >= nrho w: the box's corners) are in none. A wedge record's
// entry counts at each of its images g u, g in r.images, for weight / |G| contacts each: the rows
// that stand for one orbit of contacts together give each member exactly one contact, and one slid
// contact where the rows agree on the flag (as the symmetric dynamics makes them).
void contacts_per_rho_z_bin(const SlidingRecord& r, const RhoZBins& bins, std::vector<double>* contacts, std::vector<double>* slid);

// Per radial shell as above, over the final contacts that existed initially: the mean of
// |dF_t| (TANGENTIAL_CHANGE), and the mean and the largest of |dF_t| / |F_n,initial| (OVER_NORMAL,
// OVER_NORMAL_MAX; a contact sliding from rest reaches mu). NaN for a shell without such
// contacts, or without forces recorded.
void tangential_change_per_shell(const SlidingRecord& r, const std::vector<double>& shell_centres, double width,
                                 std::vector<double>* tangential_change, std::vector<double>* over_normal,
                                 std::vector<double>* over_normal_max);

}  // namespace greenpack
