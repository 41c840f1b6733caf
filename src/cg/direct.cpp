#include "cg/direct.hpp"

#include <algorithm>
#include <cmath>

#include <omp.h>

#include "cg/kernel.hpp"
#include "core/error.hpp"

namespace greenpack {

DirectStress::DirectStress(std::vector<ContactRecord> contacts, const Box& box, const DirectParams& params)
    : contacts_(std::move(contacts)), box_(box), params_(params) {
  if (!(params.width > 0)) throw Error("cg.width must be > 0");
  if (!(params.cutoff > 0)) throw Error("cg.cutoff must be > 0");
  double lmax = 0;
  for (const auto& c : contacts_) lmax = std::max(lmax, norm(c.xi - c.xj));
  reach_ = params.cutoff * params.width + 0.5 * lmax;
  std::vector<Vec3> mid(contacts_.size());
  for (std::size_t i = 0; i < mid.size(); ++i) {
    const Vec3 m = (contacts_[i].xi + contacts_[i].xj) * 0.5;
    mid[i] = {box.wrap(m.x), box.wrap(m.y), box.wrap(m.z)};
  }
  cells_.build(mid, box, reach_);
  // small box: every contact is a candidate, in every image within reach
  if (cells_.cells_per_side < 3) images_ = int(std::ceil(reach_ / box.length));
}

StressTensor DirectStress::at(Vec3 r) const {
  StressTensor s{};
  const double w = params_.width;
  const double cut2 = params_.cutoff * params_.cutoff * w * w;
  auto add_image = [&](const ContactRecord& c, Vec3 R) {
    const Vec3 b = c.xi - c.xj;
    // distance from r to the segment r_i - s b, s in [0, 1]
    const double t = std::clamp(dot(R, b) / dot(b, b), -1.0, 0.0);
    const Vec3 d = R - b * t;
    if (dot(d, d) > cut2) return;
    const double k = line_kernel(R, b, w);
    const double f[3] = {c.force.x, c.force.y, c.force.z}, br[3] = {b.x, b.y, b.z};
    for (int a = 0; a < 3; ++a)
      for (int e = 0; e < 3; ++e) s[3 * a + e] += f[a] * br[e] * k;
  };
  const double L = box_.length;
  auto add = [&](const ContactRecord& c) {
    const Vec3 R = box_.min_image(r, c.xi);
    if (images_ == 0) return add_image(c, R);
    for (int ix = -images_; ix <= images_; ++ix)
      for (int iy = -images_; iy <= images_; ++iy)
        for (int iz = -images_; iz <= images_; ++iz) add_image(c, R + Vec3{ix * L, iy * L, iz * L});
  };
  if (cells_.cells_per_side < 3) {
    for (const auto& c : contacts_) add(c);
    return s;
  }
  cells_.for_each_near(cells_.cell_of_position({box_.wrap(r.x), box_.wrap(r.y), box_.wrap(r.z)}),
                       [&](std::int32_t m) { add(contacts_[m]); });
  return s;
}

std::vector<StressTensor> DirectStress::at(const std::vector<Vec3>& points, int threads) const {
  std::vector<StressTensor> out(points.size());
  const int nt = threads > 0 ? threads : 0;
#pragma omp parallel for schedule(dynamic, 64) num_threads(nt > 0 ? nt : omp_get_max_threads())
  for (std::size_t i = 0; i < points.size(); ++i) out[i] = at(points[i]);
  return out;
}

StressField direct_field(const std::vector<std::pair<const std::vector<ContactRecord>*, double>>& states,
                         const Box& box, const std::vector<StressComponent>& components, const DirectParams& params,
                         double spacing, int threads) {
  StressField f;
  f.grid = make_grid(box, spacing);
  f.width = params.width;
  f.components = components;
  f.data.assign(components.size(), AlignedVector<double>(f.grid.points(), 0.0));
  std::vector<Vec3> nodes(f.grid.points());
  for (int z = 0; z < f.grid.n; ++z)
    for (int y = 0; y < f.grid.n; ++y)
      for (int x = 0; x < f.grid.n; ++x) nodes[f.grid.index(x, y, z)] = f.grid.node(x, y, z);
  for (const auto& [contacts, sign] : states) {
    const std::vector<StressTensor> t = DirectStress(*contacts, box, params).at(nodes, threads);
    for (std::size_t k = 0; k < components.size(); ++k) {
      const int a[6] = {0, 4, 8, 1, 5, 2}, b[6] = {0, 4, 8, 3, 7, 6};  // xx yy zz xy yz xz and their transposes
      const int c = int(components[k]);
      for (std::size_t i = 0; i < nodes.size(); ++i) f.data[k][i] += sign * 0.5 * (t[i][a[c]] + t[i][b[c]]);
    }
  }
  return f;
}

}  // namespace greenpack
