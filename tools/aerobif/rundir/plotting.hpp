// Runs the matplotlib scripts of tools/plot with /usr/bin/python3 (or $AEROBIF_PYTHON), with the
// aerobif Python package (python/aerobif) importable.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace aerobif {

/// Directory of the plot scripts, the first of: $AEROBIF_PLOT_DIR (when set and not empty); the
/// installed PREFIX/share/aerobif/plot next to the running executable (PREFIX/bin/aerobif, found
/// through /proc/self/exe); the source tree's tools/plot (a binary run from its build directory).
std::filesystem::path plot_script_dir();

/// The directory that holds the Python package `aerobif` (put on PYTHONPATH for the scripts), the
/// first that has an aerobif/ subdirectory of: the plot directory's ../python (installed layout,
/// share/aerobif/{plot,python}) or ../../python (source layout, tools/plot and python/); the
/// installed PREFIX/share/aerobif/python; the source tree's python/. Empty if none has it.
std::filesystem::path python_package_dir();

/// Runs `script` with `args`; returns "" on success, else a warning (missing python/matplotlib,
/// script failure) — the data are already written, so a failed plot is never fatal. The script
/// sees PYTHONPATH = python_package_dir() followed by the caller's PYTHONPATH, if any.
std::string run_plot_script(const std::string& script, const std::vector<std::string>& args);

}  // namespace aerobif
