#pragma once
// The analysis step shared by `greenpack run` and `greenpack analyze`: the
// analysis.* settings (checked before any work), and one response field
// analysed, its CSV tables written to DIR/analysis/ and its results returned
// as run.json's "analysis" record.
#include <string>

#include <nlohmann/json.hpp>

#include "analysis/response.hpp"
#include "config/config.hpp"
#include "records/run_record.hpp"
#include "perturb/sliding_record.hpp"

namespace greenpack {

AnalysisParams analysis_settings(const Config& cfg);

// The scan runs from r_min = R_c + analysis.r_min_offset to the scan limit (analysis.scan_limit,
// or L/2): refuses a source of radius R_C in a box of length L, or settings, that leave no layer
// of analysis.shell_width to scan. SOURCE names where R_c comes from, for the message.
void check_room_to_scan(double r_c, double box_length, const AnalysisParams& p, const std::string& source);

// The dilatation reference's inputs (docs/definitions.md, "Dilatation reference", "G of the lattice", "Strength A") from a run's record:
// the Gaussian width, G of its FCC lattice (G = 2 kn / a, a = box_length /
// packing.cells; only for kt = kn, the isotropic case), A from the swelling
// alone, and the F_hemi(R), F_rad(R) samples of the F_app window.
// CONFIG is the run's configuration as run.json records it ("config").
void set_reference_inputs(AnalysisInput& in, const nlohmann::json& config, double box_length, double swelling,
                          std::size_t cluster_size, double width, const std::vector<double>& radius,
                          const std::vector<double>& hemisphere_force, const std::vector<double>& radial_force);

// sliding: the run's sliding record, for the slid_fraction column of shells.csv (NaN without one).
AnalysisRecord analysis_step(const AnalysisInput& in, const AnalysisParams& p, const std::string& run_dir,
                             const SlidingRecord* sliding = nullptr);

// `greenpack analyze`'s work: the run directory's response field analysed with
// CFG's analysis.* settings; the tables and RUN (its run.json, updated) written
// into WRITE_DIR (the run directory's staging copy, or RUN_DIR itself); the
// analysis returned.
AnalysisRecord analyze_run_directory(const std::string& run_dir, const std::string& write_dir, RunRecord& run, const Config& cfg);
// After greenpack cg rewrote a run's response field: the analysis again, with
// the settings the run was last analysed with.
int reanalyze_after_cg(const std::string& run_dir);

// The run record's sliding fields: slid_contacts, opened_contacts, closed_contacts,
// R_s, R_s50 (null when nothing slid), and "sliding" with the counts behind them.
void record_sliding(RunRecord& run, const SlidingRecord& r);

}  // namespace greenpack
