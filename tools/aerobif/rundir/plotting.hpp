// Runs the matplotlib scripts of tools/plot with /usr/bin/python3 (or $AEROBIF_PYTHON).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace aerobif {

/// Directory of the plot scripts: $AEROBIF_PLOT_DIR, else next to the executable's source tree.
std::filesystem::path plot_script_dir();

/// Runs `script` with `args`; returns "" on success, else a warning (missing python/matplotlib,
/// script failure) — the data are already written, so a failed plot is never fatal.
std::string run_plot_script(const std::string& script, const std::vector<std::string>& args);

}  // namespace aerobif
