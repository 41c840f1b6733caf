#pragma once
// The summary of a sweep directory: every finished point's scalars as
// summary.csv and summary.json, with the power laws xi_mu ~ mu^-alpha and
// theta_mu ~ mu^-beta per F_app series and jointly (docs/definitions.md).
#include <string>
#include <vector>

#include "records/run_record.hpp"
#include "records/summary_record.hpp"

namespace greenpack {

SweepSummary summarize_sweep(const std::string& sweep_dir);

// The same files (summary.csv, summary.json, fits.txt, local_exponents.csv) made in OUT_DIR from
// the given points: the fits over them, whatever sweeps they came from.
SweepSummary summarize_points(std::vector<SummaryPoint> points, const std::string& out_dir);

// One input of combine_summaries: a sweep's summary (read_sweep_summary), the directory it came
// from, and the name its points' dir gets (summary_input_name of that directory).
struct NamedSummary {
  std::string name, dir;
  SweepSummary summary;
};

// One summary from several sweeps' summaries (of sweep directories, or directories holding a
// summary.json such as results/): for each (mu, F_app target) the point of the largest box (N),
// the first input winning a tie; each point's dir becomes NAME/its dir. Written by
// summarize_points into OUT_DIR.
SweepSummary combine_summaries(const std::vector<NamedSummary>& inputs, const std::string& out_dir);
// combine's second table, OUT_DIR/all_points.csv: every point of every input, the smaller boxes'
// too (summary.csv keeps one per (mu, F_app)), with summary.csv's columns and two more: input
// (the input's index, 0 first, as combined.json lists them) and kept (1 for the point summary.csv
// holds). The report's box-size figure reads it (the same (mu, F_app) at two or more N).
void write_all_points(const std::vector<NamedSummary>& inputs, const SweepSummary& combined, const std::string& out_dir);
inline constexpr const char* all_points_file = "all_points.csv";
// the name an input of combine_summaries gives its points (its directory's own name)
std::string summary_input_name(const std::string& dir);

// a point's summary row from its run record (NaN where it has none); DIR names its directory
SummaryPoint summary_point(const RunRecord& run, const std::string& dir);
// R_s_box_limited of a point recorded before R_s had a flag: R_s against the analysis' default
// fraction of SCAN_LIMIT (left unset when nothing slid)
void set_R_s_box_limited(SummaryPoint& p, double scan_limit);

}  // namespace greenpack
