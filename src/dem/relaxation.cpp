#include "dem/relaxation.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace greenpack {

double residual_force(const System& s) { return std::max(s.max_force(), s.max_torque_over_radius()); }

RelaxRecord begin_relaxation(System& s, const RelaxParams& params) {
  if (params.check_every < 1) throw Error("relaxation.check_every must be >= 1");
  RelaxRecord rec;
  if (s.needs_setup()) s.setup();
  rec.initial_residual = residual_force(s);
  rec.threshold = params.relative ? params.tolerance * rec.initial_residual : params.tolerance;
  return rec;
}

bool check_relaxation(RelaxRecord& rec, const System& s, const RelaxParams& params,
                      const std::function<void(std::int64_t, double)>& on_check) {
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
