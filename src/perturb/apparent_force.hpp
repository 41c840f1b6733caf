#pragma once
// F_app, measured (docs/definitions.md, "F_app"): with the contact forces of the final
// state minus those of the initial state,
//   F_hemi(R) = sum of f_z over contacts crossing the sphere of radius R about
//               c0 whose outer particle lies in the lower half (z > z0), force
//               taken on the outer particle; each state over its own contacts;
//   F_app     = mean of F_hemi(R) over R in [R_c + 1, R_c + 3] in steps of 0.1.
// Beside it: the mean change of the radial normal force per crossing contact,
// and the full-shell radial force
//   F_rad(R)  = sum of f . r_hat over all contacts crossing the sphere (whole
//               sphere), f the contact force (normal + tangential) on the outer
//               particle, r_hat the outer particle's direction from c0; final
//               minus initial state like F_hemi. For a centre of dilatation in
//               an isotropic medium F_rad = 4 F_hemi.
#include <vector>

#include "core/box.hpp"
#include "dem/contact_forces.hpp"

namespace greenpack {

struct ApparentForceParams {
  double inner = 1.0, outer = 3.0, step = 0.1;  // R - R_c range and spacing, in d
};

struct ApparentForce {
  double apparent_force = 0;             // F_app
  double radial_force_per_contact = 0;   // mean over R of the change of <f_n . r_hat> per crossing contact
  double radial_force = 0;               // mean of F_rad(R) over the same R
  std::vector<double> radius, hemisphere_force;  // F_hemi(R) samples
  std::vector<double> full_shell_radial_force;   // F_rad(R) at the same R
};

// Contact C's particle centres relative to c0, as every sum over spheres about c0 reads them (F_hemi,
// F_rad, the sliding record's F_rad(R)): both from the image of the branch midpoint nearest c0. A
// particle on a face u_a = L/2 of the box about c0 has two nearest images, and taking i's by
// round-off could put j a box length away.
struct ContactAboutCentre {
  Vec3 ri, rj;
  double di = 0, dj = 0;  // |ri|, |rj|
};
ContactAboutCentre about_centre(const ContactRecord& c, Vec3 c0, const Box& box);

// Whether contact C can cross a sphere of the F_app window about c0: an end within its largest
// radius. measure_apparent_force uses only these, so a caller may pass only these.
bool reaches_apparent_force_window(const ContactRecord& c, Vec3 c0, const Box& box, double cluster_radius,
                                   const ApparentForceParams& params);

ApparentForce measure_apparent_force(const std::vector<ContactRecord>& initial,
                                     const std::vector<ContactRecord>& final_state, Vec3 c0,
                                     const Box& box, double cluster_radius,
                                     const ApparentForceParams& params = {});

}  // namespace greenpack
