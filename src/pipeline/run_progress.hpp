#pragma once
// What one run says while it relaxes: a progress line per relaxation on stderr (steps,
// residual, ETA), the calibration's line after each swollen relaxation, and log.txt, the
// thermo table of every check (io/thermo_log.hpp).
#include <chrono>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/progress.hpp"
#include "io/thermo_log.hpp"
#include "perturb/protocol.hpp"

namespace greenpack {

// Seconds until the residual reaches TARGET, at its decay rate over the later half of DECAY, the
// (seconds, ln residual) of each check so far; -1 when it does not decay.
double relaxation_eta(const std::vector<std::pair<double, double>>& decay, double target);

class RunProgress {
 public:
  // header: what the run is, written as the log's first '#' lines (the columns are explained after)
  RunProgress(const std::string& log_path, std::vector<std::string> header);
  // The callbacks run_protocol calls; they refer to this object, which must outlive the run.
  ProtocolObserver observer();
  void finish();  // ends the current progress line (before a result or an error is printed)

 private:
  void check(const RelaxStatus& st);
  void relaxed(const CalibrationStatus& c);
  ThermoLog thermo_;
  std::optional<Progress> bar_;
  std::string stage_;
  std::chrono::steady_clock::time_point t_stage_;
  std::vector<std::pair<double, double>> decay_;  // (seconds into the stage, ln residual) of each check
  Progress calibration_{"calibration", 0};
};

}  // namespace greenpack
