#pragma once
// The summary of a sweep directory: every finished point's scalars as
// summary.csv and summary.json, with the power laws xi_mu ~ mu^-alpha and
// theta_mu ~ mu^-beta per F_app series and jointly (docs/definitions.md).
#include <string>

#include "io/run_record.hpp"
#include "io/summary_record.hpp"

namespace greenpack {

SweepSummary summarize_sweep(const std::string& sweep_dir);

// a point's summary row from its run record (NaN where it has none); DIR names its directory
SummaryPoint summary_point(const RunRecord& run, const std::string& dir);

}  // namespace greenpack
