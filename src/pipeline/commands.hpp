#pragma once
// The commands of the greenpack program, one per subcommand: each takes what the command line
// gave (already parsed by apps/greenpack.cpp), does the work and returns the exit status
// (0 done; 4 finished but not converged or not calibrated; 5 some sweep points failed); bad
// input throws greenpack::Error.
#include <string>
#include <vector>

namespace greenpack {

int simulate_command(const std::string& config, const std::vector<std::string>& overrides, const std::string& out, bool overwrite);
int run_command(const std::string& config, const std::vector<std::string>& overrides, const std::string& out, bool overwrite,
                const std::string& packing_cache);
int cg_command(const std::string& run_dir, const std::vector<std::string>& lammps,
               const std::vector<std::string>& lammps_initial, const std::string& state, const std::string& config,
               const std::vector<std::string>& overrides, std::string out_dir);
int analyze_command(const std::string& run_dir, const std::string& config, const std::vector<std::string>& overrides);
int sweep_command(const std::string& config, const std::vector<std::string>& overrides, const std::string& out_dir, int jobs,
                  bool fresh, bool dry_run);
int report_command(const std::string& sweep_dir);
int combine_command(const std::vector<std::string>& inputs, const std::string& out_dir);
int convert_command(const std::string& checkpoint, const std::string& out, bool overwrite);
int export_command(const std::string& format, const std::string& config, const std::vector<std::string>& overrides,
                   const std::string& out);

}  // namespace greenpack
