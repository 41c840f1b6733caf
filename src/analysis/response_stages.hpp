#pragma once
// The stages of analyze_response (response.cpp), shared by its files: the binning of one
// analysis, the histograms of the one pass over the field, and each stage's function.
// Internal to src/analysis: field stages in response_field.cpp, scan stages in
// response_scan.cpp.
#include <cmath>
#include <vector>

#include "analysis/response.hpp"
#include "core/constants.hpp"

namespace greenpack::response_stages {

constexpr double deg = 180.0 / pi;

inline double wrap_delta(double d, double L) {  // minimum image of a coordinate difference
  return d - L * std::round(d / L);
}

// Fixed blocks of z planes, summed in block order: the sums do not depend on
// the thread count.
constexpr int plane_blocks = 16;

struct Histograms {
  int nrho, nz, nshell, nangle;
  std::vector<double> rz_sum, rz_count;        // [half][rho][z], half 0 = upper (d_z >= 0), 1 = lower
  std::vector<double> scan_sum, scan_sq, scan_count;  // [shell][angle]
  Histograms(int nr, int nzz, int ns, int na)
      : nrho(nr), nz(nzz), nshell(ns), nangle(na), rz_sum(2 * std::size_t(nr) * nzz, 0.0), rz_count(rz_sum.size(), 0.0),
        scan_sum(std::size_t(ns) * na, 0.0), scan_sq(scan_sum.size(), 0.0), scan_count(scan_sum.size(), 0.0) {}
  void add(const Histograms& o) {
    for (std::size_t i = 0; i < rz_sum.size(); ++i) rz_sum[i] += o.rz_sum[i], rz_count[i] += o.rz_count[i];
    for (std::size_t i = 0; i < scan_sum.size(); ++i)
      scan_sum[i] += o.scan_sum[i], scan_sq[i] += o.scan_sq[i], scan_count[i] += o.scan_count[i];
  }
};

// The binning every stage of one analysis shares, from the grid and the settings.
struct Binning {
  int n = 0;                 // grid nodes per side
  double L = 0, h = 0, half = 0;
  double bw = 0;             // profile and (rho, z) bin width
  double limit = 0;          // the scan limit
  int K = 0, nangle = 0, axis_bin = 0;  // angle bins k * angle_bin, k = -K..K
  int nrho = 0, nzb = 0, nshell = 0;
  int use_half = -1;         // -1 fold, 0 upper, 1 lower
  int threads = 1;
  double sub = 0;            // subtracted from every node: the background, or 0
};

struct Zone {
  std::size_t lo = 0, hi = 0;  // the zone is scan[lo..hi] (when the response is anisotropic)
};

// field stages (response_field.cpp)
Binning make_binning(const AnalysisInput& in, const AnalysisParams& p);
double box_mean(const AnalysisInput& in, const Binning& B);
Histograms histogram_pass(const AnalysisInput& in, const AnalysisParams& p, const Binning& B);
void rho_z_map(const Histograms& H, const Binning& B, AnalysisResult& res);
LayerResult layer(const AnalysisInput& in, const AnalysisParams& p, const Binning& B, std::size_t l, double delta_b_over_z);
void bottom_references(const AnalysisInput& in, AnalysisResult& res);

// scan stages (response_scan.cpp)
// a layer centred at R lies in the scan: from r_min, and wholly inside the scan limit
inline bool in_scan_window(double r, double r_min, const AnalysisParams& p, const Binning& B) {
  return r >= r_min && r + 0.5 * p.shell_width <= B.limit;
}
std::vector<ShellResult*> angular_scan(const AnalysisInput& in, const AnalysisParams& p, const Binning& B,
                                       const Histograms& H, AnalysisResult& res);
// throws NoResponseError (no_layer_scanned) when SCAN is empty; sets scan_start otherwise
void refuse_empty_scan(const std::vector<ShellResult*>& scan, const AnalysisParams& p, const Binning& B, AnalysisResult& res);
Zone anisotropic_zone(const std::vector<ShellResult*>& scan, const AnalysisParams& p, const Binning& B, AnalysisResult& res);
void theta_mu_stage(const std::vector<ShellResult*>& scan, Zone z, const AnalysisParams& p, const Binning& B,
                    AnalysisResult& res);
void crossover_estimators(const std::vector<ShellResult*>& scan, Zone z, const AnalysisParams& p, const Binning& B,
                          AnalysisResult& res);

}  // namespace greenpack::response_stages
