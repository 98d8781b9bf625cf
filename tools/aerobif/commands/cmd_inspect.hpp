// `aerobif list RUN_DIR` and `aerobif plot RUN_DIR`: look at a finished (or partial) run.
#pragma once
#include <string>

namespace aerobif {

/// Prints the labelled points of a run directory; exit code.
int run_list(const std::string& run_dir);

struct PlotOptions {
  std::string run_dir;
  std::string measure;  ///< "" = the run's default
  std::string units;    ///< "" = the run's default; "si" or "imperial"
  std::string orbit;    ///< a label: draw that orbit (time series, phase portrait) instead
};
/// Redraws diagram.png/svg; exit code.
int run_plot(const PlotOptions& options);

}  // namespace aerobif
