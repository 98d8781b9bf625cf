// `aerobif list RUN_DIR` and `aerobif plot RUN_DIR`: look at a finished (or partial) run.
#pragma once
#include <string>
#include <vector>

namespace aerobif {

/// Prints the labelled points of a run directory; exit code.
int run_list(const std::string& run_dir);

struct PlotOptions {
  std::vector<std::string> run_dirs;  ///< one run, or several of one kind drawn over each other
  std::string measure;  ///< "" = the run's [plot] measure; "a,b" = one panel each
  std::string units;    ///< "" = the run's [plot] units; "si" or "imperial"
  std::string orbit;    ///< a label: draw that orbit (time series, phase portrait) instead
  std::string format;   ///< "" = the run's [plot] format; e.g. "pdf" or "png,svg"
  std::string out;      ///< path; a .png/.pdf/.svg extension is the format (unless `format`); "" = the run's own figure (RUN/overlay for overlays)
};
/// Redraws a run's figures from its files (diagram, sweep, flutter V-g/V-f, simulation,
/// verification, optimisation, CFD), or several runs of one kind over each other; exit code.
/// The run's manifest [plot] table gives size, dpi, formats, limits; the options override it.
int run_plot(const PlotOptions& options);

}  // namespace aerobif
