#include "io/thermo_log.hpp"

#include <cmath>

#include "core/error.hpp"

namespace greenpack {

ThermoLog::ThermoLog(const std::string& path, const std::vector<std::string>& header) : path_(path) {
  f_ = std::fopen(path.c_str(), "w");
  if (!f_) throw Error("cannot write the run's log " + path);
  for (const std::string& h : header) comment(h);
  comment("relaxation step residual/F0 residual kinetic_energy contacts slid elapsed_s eta_s");
}

ThermoLog::~ThermoLog() {
  if (f_) std::fclose(f_);
}

void ThermoLog::check(int rc) {
  if (rc < 0 || std::fflush(f_) != 0) throw Error("writing the run's log " + path_ + " failed (disk full?)");
}

void ThermoLog::comment(const std::string& line) {
  std::string one = line;
  for (char& c : one)
    if (c == '\n' || c == '\r') c = ' ';
  check(std::fprintf(f_, "# %s\n", one.c_str()));
}

void ThermoLog::row(const ThermoRow& r) {
  const double ratio = r.initial_residual > 0 ? r.residual / r.initial_residual : std::nan("");
  const double eta = r.eta_s >= 0 ? r.eta_s : std::nan("");
  check(std::fprintf(f_, "%d %lld %.6e %.6e %.6e %zu %zu %.2f %.2f\n", r.relaxation, (long long)r.step, ratio, r.residual,
                     r.kinetic_energy, r.contacts, r.slid, r.elapsed_s, eta));
}

}  // namespace greenpack
