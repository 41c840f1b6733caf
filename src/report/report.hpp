#pragma once
// The sweep report: SWEEP_DIR/report/index.html with one figure for each of
// the paper's Figs. 2-14, each rendered by gnuplot (PNG and SVG) from .dat
// files and a .gp script kept beside it so users can restyle it. Figures
// whose points are not in the sweep say so instead of failing.
#include <string>

namespace greenpack {

struct ReportResult {
  std::string index;     // path of index.html
  int figures = 0;       // rendered
  int missing = 0;       // figures the sweep has no points for
};

// Needs SWEEP_DIR/summary.json (greenpack sweep writes it) and gnuplot.
ReportResult write_report(const std::string& sweep_dir);

}  // namespace greenpack
