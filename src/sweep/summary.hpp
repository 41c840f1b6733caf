#pragma once
// The summary of a sweep directory: every finished point's scalars as
// summary.csv and summary.json, with the power laws xi_mu ~ mu^-alpha and
// theta_mu ~ mu^-beta per F_app series and jointly (DESIGN.md section 7).
#include <string>

#include "io/summary_record.hpp"

namespace greenpack {

SweepSummary summarize_sweep(const std::string& sweep_dir);

}  // namespace greenpack
