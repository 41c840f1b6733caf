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
  cells_ = std::max(1, int(std::floor(box.length / reach_)));
  if (cells_ < 3) {  // small box: every contact is a candidate, in every image within reach
    cells_ = 1;
    images_ = int(std::ceil(reach_ / box.length));
  }
  const int nc = cells_;
  auto cell_of = [&](const ContactRecord& c) {
    const Vec3 m = (c.xi + c.xj) * 0.5;
    auto k = [&](double v) { return std::clamp(int(box_.wrap(v) / box_.length * nc), 0, nc - 1); };
    return (k(m.z) * nc + k(m.y)) * nc + k(m.x);
  };
  cell_start_.assign(std::size_t(nc) * nc * nc + 1, 0);
  for (const auto& c : contacts_) ++cell_start_[cell_of(c) + 1];
  for (std::size_t k = 1; k < cell_start_.size(); ++k) cell_start_[k] += cell_start_[k - 1];
  order_.resize(contacts_.size());
  std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < contacts_.size(); ++i) order_[fill[cell_of(contacts_[i])]++] = int(i);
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
  const int nc = cells_;
  if (nc == 1) {
    for (const auto& c : contacts_) add(c);
    return s;
  }
  auto k = [&](double v) { return std::clamp(int(box_.wrap(v) / box_.length * nc), 0, nc - 1); };
  const int cx = k(r.x), cy = k(r.y), cz = k(r.z);
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int cell = (((cz + dz + nc) % nc) * nc + (cy + dy + nc) % nc) * nc + (cx + dx + nc) % nc;
        for (int m = cell_start_[cell]; m < cell_start_[cell + 1]; ++m) add(contacts_[order_[m]]);
      }
  return s;
}

std::vector<StressTensor> DirectStress::at(const std::vector<Vec3>& points, int threads) const {
  std::vector<StressTensor> out(points.size());
  const int nt = threads > 0 ? threads : 0;
#pragma omp parallel for schedule(dynamic, 64) num_threads(nt > 0 ? nt : omp_get_max_threads())
  for (std::size_t i = 0; i < points.size(); ++i) out[i] = at(points[i]);
  return out;
}

}  // namespace greenpack
