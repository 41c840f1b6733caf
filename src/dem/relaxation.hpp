#pragma once
// Relaxation to mechanical equilibrium by the damped dynamics of the contact
// law itself (the paper's protocol): step until the largest unbalanced force
// and the largest |torque|/R fall to a threshold, checked every few steps,
// with a step limit that is reported, never hidden.
#include <cstdint>
#include <functional>
#include <vector>

#include "dem/system.hpp"

namespace greenpack {

struct RelaxParams {
  double threshold = 1e-12;        // absolute, in k d
  std::int64_t max_steps = 100000;
  int check_every = 100;
};

struct RelaxRecord {
  bool converged = false;
  std::int64_t steps = 0;
  double residual = 0;             // max(max|F|, max|T|/R) at the end
  std::vector<std::pair<std::int64_t, double>> history;  // (step, residual) at each check
};

double residual_force(const System& s);

RelaxRecord relax(System& s, const RelaxParams& params,
                  const std::function<void(std::int64_t, double)>& on_check = {});

}  // namespace greenpack
