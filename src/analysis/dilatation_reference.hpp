#pragma once
// The parameter-free reference field (DESIGN.md section 6, "Reference fields
// without free parameters"): the periodic isotropic-elastic (lambda = 0,
// nu = 0) response to a centre of dilatation at c0, on the analysis grid,
// smoothed with the coarse-graining Gaussian. Fields in, values out: no I/O.
//
// Sign conventions. greenpack stresses are compression positive (sigma^cp =
// -sigma^t, sigma^t the tension-positive stress of elasticity texts). The
// source's strength A is that of the infinite-medium displacement
//   u = A r_hat / r^2            (A > 0: the source pushes outward),
// for which, with lambda = 0, sigma^t_ij = 2 G d_(i u_j) gives
//   sigma^cp_ij = 2 G A (3 x_i x_j / r^2 - delta_ij) / r^3,
//   sigma^cp_zz = 2 G A (3 cos^2 theta - 1) / r^3,   sigma^cp_rr = 4 G A / r^3,
// and the force on the outer material across the lower hemisphere (z > z0)
// of radius R, taken on the outer side (F_hemi, perturb/apparent_force.hpp),
//   F_hemi(R) = int_{z>0} sigma^cp_rr cos theta dS = 4 pi G A / R,
// so F_hemi(R) R = 4 pi G A for every R.
//
// Fourier derivation. An isotropic eigenstrain e(r) delta_ij in an isotropic
// medium (Lame lambda, G; 3K = 3 lambda + 2 G): force balance in Fourier space
// makes the displacement longitudinal, u(k) = -i k_hat 3K e(k) / ((lambda + 2G) k),
// and for k != 0
//   sigma^t_ij(k) = 3K e(k) (2G / (lambda + 2G)) (k_hat_i k_hat_j - delta_ij),
// i.e. for lambda = 0 (3K = 2G)
//   sigma^cp_ij(k) = 2 G e(k) (delta_ij - k_hat_i k_hat_j).
// For lambda = 0, u(k) = -i k e(k) / k^2: a point eigenstrain e(r) = e_tot delta(r)
// gives u = -grad(e_tot / (4 pi r)) = (e_tot / (4 pi)) r_hat / r^2, so the source of
// strength A is e(r) = 4 pi A delta(r - c0). The coarse-graining Gaussian
// phi(R) = exp(-R^2/w^2) / (pi^(3/2) w^3) has phi(k) = exp(-k^2 w^2 / 4). So on the
// periodic box of volume V, with k = 2 pi m / L (m integer, m != 0),
//   sigma^cp_ab(x) = (1/V) sum_{k != 0} 8 pi G A exp(-k^2 w^2/4) (delta_ab - k_a k_b / k^2)
//                    exp(i k . (x - c0)),
// evaluated with one inverse FFT. Nyquist modes (an index n/2) are left out:
// their weight exp(-(pi/h)^2 w^2 / 4) is below 1e-7 for h <= w / 1.3.
// The k = 0 term (the uniform stress ⟨sigma⟩, which depends on the box and the
// lattice) is left out: the reference has zero mean and is compared with the
// measured sigma - ⟨sigma⟩.
//
// Near the source (w << r << L) the periodic field is the infinite-medium field
// plus a uniform part: with G_p = (1/V) sum_{k != 0} exp(i k.r) / k^2
// = 1/(4 pi r) + r^2 / (6 V) + (cubic harmonics of degree 0, 4, ...), the zero-mean
// reference is sigma^cp_ab = 2 G A (3 x_a x_b / r^2 - delta_ab) / r^3
// - (16 pi G A / (3 V)) delta_ab + O(G A r^2 / L^5) (periodic_offset below), and
// the physical field, which keeps the uniform part 8 pi G A / V, has
// + (8 pi G A / (3 V)) delta_ab there: its hemisphere force is
//   F_hemi(R) = (4 pi G A / R) (1 + 2 pi R^3 / (3 V)),
// which strength_from_hemisphere corrects for. The trace is exact everywhere:
//   sum_a sigma^cp_aa = 16 pi G A (phi_periodic(x - c0) - 1/V).
//
// The lattice's modulus (section 6): with kt = kn each contact's static force is
// k times the relative displacement of the contact points; under an affine strain
// eps the 12 FCC bonds (length l, second moment sum l l = 4 l^2 delta) give
// sigma = (1/V_p) (1/2) sum k (eps . l) (x) l = (2 k l^2 / V_p) eps: lambda = 0 and
// 2G = 2 k l^2 / V_p. For FCC, l = a / sqrt 2 and V_p = a^3 / 4, so G = 2 k / a.
//
// The swelling's strength: swelling the cluster's diameters by d -> d (1 + s)
// lengthens the rest length of every bond inside the cluster by s d and of every
// bond across its surface by s d / 2. That is the eigenstrain e = s d / l in the
// cluster's Voronoi cells (N_c V_p): int e dV = s d N_c V_p / l, and
//   A_swelling = s d N_c V_p / (4 pi l).
// (An estimate: the lattice near the source is not the continuum.)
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
