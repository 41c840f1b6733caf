#include "pipeline/run_progress.hpp"

#include <cmath>
#include <cstdio>

namespace greenpack {

namespace {

std::vector<std::string> with_columns(std::vector<std::string> header) {
  header.push_back("residual: the largest |F| and |T|/R of any particle (k d); F0: the residual when the relaxation starts "
                   "(relaxation 0: the unperturbed packing; 1, 2, ...: each swelling of the calibration)");
  header.push_back("kinetic_energy: translational + rotational (k d^2); contacts: the full box's closed contacts; "
                   "slid: those at the Coulomb limit since the relaxation started; eta_s: from the residual's decay over the later half of the relaxation so far");
  return header;
}

}  // namespace

// The residual's exponential decay over the later half of the time so far: the decay slows as a
// relaxation goes on (a fast drop, then the slow modes), so the rate since the start would promise
// minutes for what takes an hour at N = 10^8.
double relaxation_eta(const std::vector<std::pair<double, double>>& decay, double target) {
  if (decay.empty() || !(target > 0)) return -1;
  const auto [secs, now] = decay.back();
  std::pair<double, double> half = decay.front();
  for (const auto& d : decay)
    if (d.first <= 0.5 * secs) half = d;
  if (!(secs > half.first) || now <= std::log(target)) return -1;
  const double rate = (half.second - now) / (secs - half.first);
  return rate > 0 ? (now - std::log(target)) / rate : -1;
}

RunProgress::RunProgress(const std::string& log_path, std::vector<std::string> header)
    : thermo_(log_path, with_columns(std::move(header))) {}

ProtocolObserver RunProgress::observer() {
  ProtocolObserver o;
  o.on_check = [this](const RelaxStatus& st) { check(st); };
  o.on_relaxed = [this](const CalibrationStatus& c) { relaxed(c); };
  return o;
}

void RunProgress::finish() {
  if (bar_) bar_->finish();
  bar_.reset();
  stage_.clear();
}

void RunProgress::check(const RelaxStatus& st) {
  using clock = std::chrono::steady_clock;
  if (st.stage != stage_) {
    if (bar_) bar_->finish();
    stage_ = st.stage;
    bar_.emplace(st.stage, 0);
    t_stage_ = clock::now();
    decay_.clear();
  }
  const double first = st.initial_residual, residual = st.residual;
  const double target = st.relaxation == 0 ? 1e-10 : st.threshold;
  const double secs = std::chrono::duration<double>(clock::now() - t_stage_).count();
  if (residual > 0) decay_.push_back({secs, std::log(residual)});
  const double eta = st.steps > 0 && residual > 0 && residual < first ? relaxation_eta(decay_, target) : -1;
  char extra[160];
  if (eta >= 0) {
    std::snprintf(extra, sizeof extra, "residual %.3e -> %.3e  ETA ~%.0f s", residual, target, eta);
  } else {
    std::snprintf(extra, sizeof extra, "residual %.3e -> %.3e", residual, target);
  }
  bar_->update(st.steps, extra);
  thermo_.row({st.relaxation, st.steps, residual, first, st.kinetic_energy, st.contacts, st.slid, secs, eta});
}

void RunProgress::relaxed(const CalibrationStatus& c) {
  char line[320];
  if (c.target > 0)
    std::snprintf(line, sizeof line, "relaxation %d of at most %d: s = %.6g gave F_app = %.6g k d (target %.6g, %s), %lld steps%s",
                  c.relaxation, c.max_relaxations, c.swelling, c.apparent_force, c.target,
                  std::fabs(c.apparent_force - c.target) <= c.tolerance * c.target ? "reached" : "not yet",
                  (long long)c.steps, c.converged ? "" : ", NOT converged");
  else
    std::snprintf(line, sizeof line, "relaxation %d: s = %.6g gave F_app = %.6g k d, %lld steps%s", c.relaxation, c.swelling,
                  c.apparent_force, (long long)c.steps, c.converged ? "" : ", NOT converged");
  finish();
  calibration_.message(line);
  thermo_.comment(line);
}

}  // namespace greenpack
