#include "dem/relaxation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>
#include <string>

#include "core/error.hpp"

namespace greenpack {

double residual_force(const System& s) { return std::max(s.max_force(), s.max_torque_over_radius()); }

void check_divergence(const System& s, double initial_overlap) {
  s.check_finite(initial_overlap);
  const double limit = std::max(0.5, 0.5 * (1.0 + initial_overlap));
  const double m = s.max_overlap_ratio();
  if (m > limit)
    throw DivergenceError("the simulation diverged at step " + std::to_string(s.step_count()) + ": a contact overlaps by " +
                          std::to_string(m) + " of the sum of its radii (limit " + std::to_string(limit) + "); " +
                          s.divergence_causes(initial_overlap));
}

RelaxRecord begin_relaxation(System& s, const RelaxParams& params) {
  if (params.check_every < 1) throw Error("relaxation.check_every must be >= 1");
  RelaxRecord rec;
  if (s.needs_setup()) s.setup();
  s.check_finite();
  rec.initial_overlap = s.max_overlap_ratio();
  s.note_divergence_background();  // what the divergence hints evaluate the contact law at
  rec.initial_residual = residual_force(s);
  rec.threshold = params.relative ? params.tolerance * rec.initial_residual : params.tolerance;
  return rec;
}

bool check_relaxation(RelaxRecord& rec, const System& s, const RelaxParams& params,
                      const std::function<void(std::int64_t, double)>& on_check) {
  check_divergence(s, rec.initial_overlap);
  rec.residual = residual_force(s);
  rec.history.emplace_back(rec.steps, rec.residual);
  if (on_check) on_check(rec.steps, rec.residual);
  if (rec.residual <= rec.threshold) rec.converged = true;
  return rec.converged || rec.steps >= params.max_steps;
}

RelaxRecord relax(System& s, const RelaxParams& params,
                  const std::function<void(std::int64_t, double)>& on_check) {
  RelaxRecord rec = begin_relaxation(s, params);
  while (!check_relaxation(rec, s, params, on_check)) {
    const std::int64_t n = std::min<std::int64_t>(params.check_every, params.max_steps - rec.steps);
    s.run(n);
    rec.steps += n;
  }
  return rec;
}

}  // namespace greenpack
