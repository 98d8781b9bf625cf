// [plot] of a case file: how a run's figures look (size, resolution, formats, measures, axis
// limits, units), read and checked here, written into the run's manifest.toml and handed to the
// figure scripts of tools/plot (which draw with the Python package python/aerobif).
//
//   [plot]
//   measure = ["v_mid", "phi_tip_deg"]  # one panel each (a single name is one panel)
//   units   = "imperial"                # speeds in ft/s, lengths in ft
//   size    = [6.5, 4.0]                # figure width and height [in]
//   dpi     = 300                       # raster resolution (png) [dots per inch]
//   format  = ["png", "pdf", "svg"]     # files written; default png and svg
//   xlim    = [40.0, 80.0]              # x-axis range, in the plotted units
//   ylim    = [0.0, 0.2]                # y-axis range of every panel, in the plotted units
//   title   = ""                        # "" = no title (a journal's caption says it)
#pragma once
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <toml++/toml.h>

namespace aerobif {

/// [plot]
struct PlotSpec {
  std::string measure;                  ///< the first of `measures`; "" = the model's default
  std::vector<std::string> measures;    ///< states, monitors or "norm", one panel each; empty = default
  std::string units = "si";             ///< "si" or "imperial"
  std::optional<std::pair<double, double>> size;  ///< figure [width, height] [in]
  int dpi = 0;                          ///< png resolution [dots per inch]; 0 = the scripts' 200
  std::vector<std::string> formats;     ///< of png, pdf, svg; empty = png and svg
  std::optional<std::pair<double, double>> xlim, ylim;  ///< axis ranges in the plotted units
  std::optional<std::string> title;     ///< figure title; unset or "" = none (a journal's caption says it)
};

/// Reads `node` (the case's [plot], or null when absent); bad values throw InputError naming
/// `file` and `plot.KEY`.
PlotSpec read_plot_settings(const toml::node* node, const std::string& file);

/// The resolved [plot] table for a manifest: what read_plot_settings reads back to `spec`, with
/// Throws InputError(file, "plot.measure", ...) unless every measure of `spec` is one of `known`
/// (a model's states and monitors, and "norm" for a diagram): checked when the model is known, so
/// that a mistyped measure is bad input before the run, not a missing figure after it.
void check_plot_measures(const PlotSpec& spec, const std::vector<std::string>& known, const std::string& file);

/// `default_measure` where the case gave no measure.
toml::table plot_settings_table(const PlotSpec& spec, const std::string& default_measure);

/// Arguments of a tools/plot script for the run in `run_dir` drawn as `spec` says:
/// `RUN_DIR --measure=A,B --units=U --size=W,H --dpi=N --format=png,pdf --xlim=LO,HI --ylim=LO,HI
/// --title=T`, unset keys left out. `with_measure` false: the run's file says what is drawn (a
/// verification's measure, a sweep's parameters); `units` non-empty overrides spec.units (a
/// command's own --units).
std::vector<std::string> plot_script_args(const std::string& run_dir, const PlotSpec& spec, bool with_measure = true,
                                          const std::string& units = "");

}  // namespace aerobif
