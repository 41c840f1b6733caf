#pragma once
// The sweep report: SWEEP_DIR/report/index.html with one figure for each of
// the paper's Figs. 2-14, each rendered by gnuplot (PNG and SVG) from .dat
// files and a .gp script kept beside it so users can restyle it. Figures
// whose points are not in the sweep say so instead of failing.
#include <string>

#include "records/summary_record.hpp"

namespace greenpack {

struct ReportResult {
  std::string index;     // path of index.html
  int figures = 0;       // rendered
  int missing = 0;       // figures the sweep has no points for
};

// Needs SWEEP_DIR/summary.json (greenpack sweep writes it) and gnuplot.
ReportResult write_report(const std::string& sweep_dir);
// One run's report in RUN_DIR/report: the figures a single point allows (Figs. 2, 3, 6, 8 when it is
// single-peak, 9, 10, 11, 15, 16); ONE is the run's summary row (dir ".").
ReportResult write_run_report(const std::string& run_dir, const SweepSummary& one);

}  // namespace greenpack
