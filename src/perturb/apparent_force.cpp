#include "perturb/apparent_force.hpp"

#include <cmath>

namespace greenpack {
ContactAboutCentre about_centre(const ContactRecord& c, Vec3 c0, const Box& box) {
  const Vec3 half = 0.5 * (c.xi - c.xj);
  const Vec3 mid = box.min_image(c.xj + half, c0);
  const Vec3 ri = mid + half, rj = mid - half;
  return {ri, rj, norm(ri), norm(rj)};
}

namespace {

struct Crossing {
  double hemi_fz = 0;     // sum over lower-half crossings of f_z on the outer particle
  double radial_sum = 0;  // sum over all crossings of the radial normal force on the outer particle
  double full_radial = 0; // sum over all crossings of the radial (normal + tangential) force on the outer particle
  std::size_t count = 0;
};

Crossing crossing(const std::vector<ContactRecord>& cs, Vec3 c0, const Box& box, double R) {
  Crossing out;
  for (const auto& c : cs) {
    const auto [ri, rj, di, dj] = about_centre(c, c0, box);
    const bool i_in = di < R, j_in = dj < R;
    if (i_in == j_in) continue;
    // force on the outer particle: +force if i is outer, -force if j is outer
    const Vec3 r_out = i_in ? rj : ri;
    const Vec3 f_out = i_in ? -c.force : c.force;
    const Vec3 fn_out = i_in ? -c.normal_force : c.normal_force;
    // the lower half is z > z0 beyond a tolerance: an outer particle on the plane z = z0 sits
    // there to round-off, and its contacts' f_z cancel in mirror pairs; a bare sign test would
    // take one contact of a pair and not the other as round-off falls
    if (r_out.z > 1e-9) out.hemi_fz += f_out.z;
    out.radial_sum += dot(fn_out, r_out) / norm(r_out);
    out.full_radial += dot(f_out, r_out) / norm(r_out);
    ++out.count;
  }
  return out;
}

// the spheres of the F_app window
int window_spheres(const ApparentForceParams& params) { return int(std::lround((params.outer - params.inner) / params.step)) + 1; }

}  // namespace

bool reaches_apparent_force_window(const ContactRecord& c, Vec3 c0, const Box& box, double cluster_radius,
                                   const ApparentForceParams& params) {
  const double r_max = cluster_radius + params.inner + (window_spheres(params) - 1) * params.step;
  const Vec3 half = 0.5 * (c.xi - c.xj);
  return norm(box.min_image(c.xj + half, c0)) - norm(half) < r_max + 1e-9;
}

ApparentForce measure_apparent_force(const std::vector<ContactRecord>& initial,
                                     const std::vector<ContactRecord>& final_state, Vec3 c0,
                                     const Box& box, double cluster_radius, const ApparentForceParams& params) {
  ApparentForce out;
  const int n = window_spheres(params);
  // only contacts with an end inside the largest sphere can cross any: the
  // rest (nearly all of a large box) are left out once, in order, so the sums
  // are the same to the last bit
  auto near = [&](const std::vector<ContactRecord>& cs) {
    std::vector<ContactRecord> kept;
    for (const auto& c : cs)
      if (reaches_apparent_force_window(c, c0, box, cluster_radius, params)) kept.push_back(c);
    return kept;
  };
  const std::vector<ContactRecord> near_initial = near(initial), near_final = near(final_state);
  double sum_f = 0, sum_r = 0, sum_full = 0;
  for (int k = 0; k < n; ++k) {
    const double R = cluster_radius + params.inner + k * params.step;
    const Crossing a = crossing(near_initial, c0, box, R), b = crossing(near_final, c0, box, R);
    const double fh = b.hemi_fz - a.hemi_fz;
    out.radius.push_back(R);
    out.hemisphere_force.push_back(fh);
    sum_f += fh;
    out.full_shell_radial_force.push_back(b.full_radial - a.full_radial);
    sum_full += b.full_radial - a.full_radial;
    const double ra = a.count ? a.radial_sum / double(a.count) : 0.0;
    const double rb = b.count ? b.radial_sum / double(b.count) : 0.0;
    sum_r += rb - ra;
  }
  out.apparent_force = sum_f / n;
  out.radial_force_per_contact = sum_r / n;
  out.radial_force = sum_full / n;
  return out;
}

}  // namespace greenpack
