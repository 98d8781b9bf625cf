// `aerobif sweep CASE.toml`: two-parameter curves of Hopf (HB) and fold (LP) points with their
// codimension-2 points (BT, CP, GH, ZH, HH), for one case or a family of cases
// (mission.md "sweep.json").
#pragma once
#include <string>
#include <vector>

namespace aerobif {

struct SweepOptions {
  std::string case_file;
  std::string out_dir;            ///< "" = runs/<case name>
  std::vector<std::string> set;   ///< --set NAME=VALUE
  int jobs = 0;                   ///< family members computed at once; 0 = the number of cores
  bool quiet = false;
  bool force = false;  ///< --force: replace same-named files in a directory not aerobif's
  bool plot = true;
  std::vector<std::string> argv;  ///< the command line, for manifest.toml
};

/// Runs the command; returns the exit code (InputError propagates to main, exit 2).
int run_sweep(const SweepOptions& options);

}  // namespace aerobif
