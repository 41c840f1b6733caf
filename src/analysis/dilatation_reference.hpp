#pragma once
// The parameter-free reference field (docs/definitions.md, "Dilatation reference
// (parameter-free)"): the periodic isotropic-elastic (lambda = 0,
// nu = 0) response to a centre of dilatation at c0, on the analysis grid,
// smoothed with the coarse-graining Gaussian. Fields in, values out: no I/O.
//
// Compression positive; the source's strength A is that of u = A r_hat / r^2 in an infinite
// medium, so F_hemi(R) R = 4 pi G A. On the periodic box of volume V the field is
//   sigma_ab(x) = (1/V) sum_{k != 0} 8 pi G A exp(-k^2 w^2/4) (delta_ab - k_a k_b / k^2) exp(i k.(x - c0)),
// one inverse FFT, Nyquist modes and the k = 0 term (the uniform stress) left out; its
// derivation, the near-source form with the periodic offset -16 pi G A / (3 V), the lattice's
// G = 2 k / a and the swelling's strength A_swelling = s d N_c V_p / (4 pi l) are written out in
// docs/definitions.md ("Dilatation reference", "G of the lattice", "Strength A").
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "analysis/response.hpp"
#include "cg/components.hpp"
#include "cg/field_view.hpp"
#include "cg/grid.hpp"
#include "core/vec3.hpp"

namespace greenpack {

// G of the FCC lattice with kt = kn = k and lattice constant a: G = k l^2 / V_p = 2 k / a.
double fcc_shear_modulus(double kn, double lattice_constant);

// A_swelling = s d N_c V_p / (4 pi l), FCC (l = a / sqrt 2, V_p = a^3 / 4).
double dilatation_strength_from_swelling(double swelling, std::size_t cluster_size, double diameter,
                                         double lattice_constant);

// The factor F_hemi(R) R / (4 pi G A) of the periodic source: 1 + 2 pi R^3 / (3 V).
double hemisphere_periodic_factor(double radius, double box_length);

// A from the measured hemisphere forces: mean of F_hemi(R) R over the samples,
// divided by 4 pi G times the mean periodic factor (box_length <= 0: no correction).
double strength_from_hemisphere(const std::vector<double>& radius, const std::vector<double>& force,
                                double shear_modulus, double box_length);

// The uniform part of the zero-mean periodic reference near the source: -16 pi G A / (3 V).
double periodic_offset(double shear_modulus, double strength, double box_length);

// The reference field: component C of sigma^cp (compression positive, zero mean)
// on GRID's nodes (x fastest), source at C0, Gaussian width W. With an octant LAYOUT
// (c0 at its centre node) only the octant's values, from the cosine and sine series
// that the field's mirror symmetry leaves (cg/field_view.hpp).
std::vector<double> dilatation_reference(const CgGrid& grid, Vec3 c0, double width, double shear_modulus,
                                         double strength, StressComponent c = StressComponent::zz, int threads = 0,
                                         const FieldLayout& layout = {});

// The periodic point-force (Kelvin) reference: component C of sigma^cp (zero mean) of a force F
// along +z at C0, balanced by a uniform body force, in the isotropic continuum with lambda = 0
// (nu = 0), smoothed by the Gaussian of width W, on the whole grid. With lambda = 0 the stress of
// a given force does not depend on G:
//   sigma^cp_ij(k) = -i (F/V) (k_i delta_jz + k_j delta_iz - k_i k_j k_z / k^2) / k^2
// (docs/definitions.md, "Point-force reference").
std::vector<double> point_force_reference(const CgGrid& grid, Vec3 c0, double width, double force,
                                          StressComponent c = StressComponent::zz, int threads = 0);

// The relative L2 error of a measured field against the reference, per radial
// shell about c0 (minimum image): for shell k (centre r_k, nodes with
// int(r / shell_width) = round(r_k / shell_width - 1/2)),
//   l2_k = sqrt(sum (m - <m> - ref)^2 / sum ref^2),
// <m> the measured field's mean over the box; and the same over all the given shells together.
struct ShellComparison {
  std::vector<double> r, l2;
  double overall_l2 = 0;     // over the union of the shells
  double mean_l2 = 0, max_l2 = 0;
  double measured_mean = 0;  // <m>
  // diagnostics, not used by the reference: the least-squares scale s of the
  // reference over the shells (sum (m - <m>) ref / sum ref^2) and the L2 error
  // of s * ref -- what is left when the amplitude is fitted (the shape error)
  double fitted_scale = 0, fitted_l2 = 0;
};
ShellComparison compare_by_shell(const FieldView& measured, const FieldView& reference, Vec3 c0,
                                 const std::vector<double>& shell_centres, double shell_width, int threads = 0);

// The comparison the analysis reports (run.json analysis.dilatation_reference,
// the dilatation_l2 column of shells.csv, analysis/hemisphere_force.csv):
// G from the input, A from F_hemi(R) R over the F_app window, the reference
// on the input's grid, and its L2 error per valid shell of the angular scan.
struct DilatationResult {
  bool available = false;
  std::string note;                   // why not available, or a caveat
  double shear_modulus = 0, strength = 0, strength_from_swelling = 0;
  double periodic_factor = 1;         // mean of 1 + 2 pi R^3 / (3 V) over the window
  std::vector<double> radius, hemisphere_force, force_times_radius, radial_force;
  double mean_force_times_radius = 0, force_times_radius_spread = 0;  // mean, and (max - min) / mean
  double force_times_radius_rel_std = 0;                                // std / mean
  double mean_radial_force = std::numeric_limits<double>::quiet_NaN(); // mean F_rad over the window
  ShellComparison shells;             // shell centres = the valid shells of the angular scan, in order
  // the reference's circular average at the deepest layer, on the measured profile's bins (the
  // layers' own averaging, no background subtracted: the reference has zero mean); empty if not available
  std::vector<double> bottom_profile;
  // the reference's azimuthal (rho, z) map on the measured map's bins (AnalysisResult::rz_rho,
  // rz_z; no background subtracted: the reference has zero mean), beside which the measured map's
  // residual shows where the response is not a centre of dilatation; empty if not available
  std::vector<double> rho_z_map;
};
DilatationResult analyze_dilatation(const AnalysisInput& in, const AnalysisResult& res, const AnalysisParams& p);

}  // namespace greenpack
