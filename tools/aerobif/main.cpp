// aerobif — nonlinear aeroelastic stability of very flexible wings.
//   aerobif diagram CASE.toml [--out DIR] [--set NAME=VALUE ...] [--quiet]
//   aerobif simulate CASE.toml [--out DIR] [--set NAME=VALUE ...] [--quiet] [--no-plot]
//   aerobif flutter CASE.toml [--out DIR] [--set ...] [--quiet] [--no-plot] [--method state_space|k] [--units si|imperial]
//   aerobif verify RUN_DIR/LABEL | RUN_DIR --branch ID --p VALUE [--solver rom] [--periods N] [--out DIR]
//   aerobif sweep CASE.toml [--out DIR] [--set NAME=VALUE ...] [--jobs N] [--quiet] [--no-plot]
//   aerobif optimize CASE.toml [--out DIR] [--set NAME=VALUE ...] [--quiet] [--no-plot]
//   aerobif cfd CASE.toml [--out DIR] [--set cfd.KEY=VALUE ...] [--restart] [--quiet]
//   aerobif list RUN_DIR
//   aerobif plot RUN_DIR... [--measure NAME[,NAME]] [--units si|imperial] [--format png,pdf,svg] [--out PATH]
//   aerobif --version
// Exit codes (README "Exit codes"): 0 complete, 1 failed (an internal error, or a result file that
// could not be written: the message names it), 2 bad input, 3 partial result (stopped early,
// interrupted by SIGINT/SIGTERM/SIGHUP, or warnings that leave the answer incomplete).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fmt/format.h>

#include "aerobif/commands/cmd_cfd.hpp"  // cfd
#include "aerobif/commands/cmd_describe.hpp"  // describe
#include "aerobif/commands/cmd_diagram.hpp"
#include "aerobif/commands/cmd_inspect.hpp"
#include "aerobif/commands/cmd_optimize.hpp"  // optimize
#include "aerobif/commands/cmd_simulate.hpp"
#include "aerobif/commands/cmd_sweep.hpp"  // sweep
#include "aerobif/commands/cmd_flutter.hpp"  // flutter
#include "aerobif/commands/cmd_verify.hpp"
#include "aerobif/input/input_error.hpp"
#include "aerobif/rundir/output_stream.hpp"
#include "aerobif/version.hpp"

int main(int argc, char** argv) {
  using namespace aerobif;
  CLI::App app{"aerobif: bifurcation analysis of nonlinear aeroelastic models (equilibria, "
               "flutter/Hopf points, limit cycles)"};
  // aerobif --version: version, git commit, the optional parts built in, where plots come from.
  app.set_version_flag("--version", [] { return version_report(); },
                       "print the version, git commit, optional parts built in (MPI, CGNS) and the "
                       "plot scripts' directory, and exit");
  app.require_subcommand(1);
  // Bad input is one line (README "Exit codes"): CLI11's message without its second line, "Run with
  // --help for more information.", and with a newline of an argument it quotes shown as \n. Set
  // before the subcommands, which copy it.
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    std::string what = e.what();
    for (auto at = what.find('\n'); at != std::string::npos; at = what.find('\n', at + 2)) what.replace(at, 1, "\\n");
    return fmt::format("command line: {}\n", what);
  });

  DiagramOptions diagram;
  for (int i = 0; i < argc; ++i) diagram.argv.emplace_back(argv[i]);
  auto* dg = app.add_subcommand("diagram", "Continue equilibria in one parameter: stability, "
                                           "folds (LP), Hopf points (HB, with l1), branch points "
                                           "(BP, with switching), then the LCO branch of every HB (collocation, Floquet "
                                           "multipliers: LPC, PD, NS); write the run directory and plot");
  dg->add_option("case", diagram.case_file, "case file (TOML)")->required();
  dg->add_option("--out", diagram.out_dir, "run directory (default: runs/<case name>)");
  dg->add_option("--set", diagram.set,
                 "override NAME=VALUE: a model parameter (e.g. V=20) or a dotted case-file key "
                 "(e.g. continuation.ds=0.01); repeatable");
  dg->add_option("--from", diagram.from,
                 "restart from a labelled point of an earlier run, RUN_DIR/LABEL (e.g. runs/hgw-fig7a/HB1: "
                 "its LCO branch; LPC1: that LCO branch both ways; UZ1 on equilibria: both ways), or from "
                 "the settled cycle of a run directory of `aerobif simulate` (SIM_RUN: its LCO branch both ways)");
  const char* force_help = "replace same-named files in a directory that shows no sign of an earlier aerobif run";
  dg->add_flag("--force", diagram.force, force_help);
  dg->add_flag("--quiet,-q", diagram.quiet, "no progress and no summary on the terminal");
  bool no_plot = false;
  dg->add_flag("--no-plot", no_plot, "write the data only, no diagram.png/svg");

  // ---- simulate (cmd_simulate.hpp) ----
  SimulateOptions simulate;
  simulate.argv = diagram.argv;
  auto* sm = app.add_subcommand("simulate", "Integrate the model in time (SUNDIALS CVODE) from [simulate]: "
                                            "time histories, what the motion settles to (equilibrium, "
                                            "periodic with period and extremes), plot");
  sm->add_option("case", simulate.case_file, "case file (TOML) with a [simulate] table")->required();
  sm->add_option("--out", simulate.out_dir, "run directory (default: runs/<case name>-simulate)");
  sm->add_option("--set", simulate.set,
                 "override NAME=VALUE: a model parameter (e.g. V=20) or a dotted case-file key "
                 "(e.g. simulate.t_end=100); repeatable");
  sm->add_flag("--force", simulate.force, force_help);
  sm->add_flag("--quiet,-q", simulate.quiet, "no progress and no summary on the terminal");
  bool sim_no_plot = false;
  sm->add_flag("--no-plot", sim_no_plot, "write the data only, no simulation.png/svg");
  std::string sim_time;
  sm->add_option("--time", sim_time, "final time T (same as --set simulate.t_end=T)");
  // ---- end simulate ----

  // ---- flutter (cmd_flutter.hpp) ----
  FlutterOptions flutter;
  flutter.argv = diagram.argv;
  auto* fl = app.add_subcommand("flutter", "Linear flutter analysis of an HGW case: V-g / V-f sweep with mode "
                                           "tracking (state-space eigenvalues, or the Theodorsen k-method), "
                                           "flutter speed refined, plots");
  fl->add_option("case", flutter.case_file, "case file (TOML), optional [flutter] table")->required();
  fl->add_option("--out", flutter.out_dir, "output directory (default: runs/<case name>-flutter)");
  fl->add_option("--set", flutter.set, "override NAME=VALUE: a model parameter or a dotted key (e.g. flutter.points=400)");
  fl->add_option("--method", flutter.method, "state_space (linearised model of the case) | k (Theodorsen k-method)")
      ->default_val("state_space");
  fl->add_option("--units", flutter.units, "plot speeds in si (m/s) or imperial (ft/s); default the case's [plot] units");
  fl->add_flag("--force", flutter.force, force_help);
  fl->add_flag("--quiet,-q", flutter.quiet, "no summary on the terminal");
  bool fl_no_plot = false;
  fl->add_flag("--no-plot", fl_no_plot, "write the data only, no vg/vf png/svg");
  // ---- end flutter ----

  // ---- verify (cmd_verify.hpp) ----
  VerifyOptions verify;
  verify.argv = diagram.argv;
  auto* vf = app.add_subcommand("verify", "Check a point of a diagram by time integration (SUNDIALS CVODE): an LCO "
                                          "label from its orbit (period, amplitudes; both sides of an unstable one), "
                                          "an equilibrium label perturbed (decay or growth rate), or any point of a "
                                          "branch with --branch ID --p VALUE");
  vf->add_option("point", verify.point, "RUN_DIR/LABEL (e.g. runs/bru/UZ2), or RUN_DIR with --branch and --p")->required();
  vf->add_option("--branch", verify.branch, "branch ID of RUN_DIR/diagram.json (with --p)");
  vf->add_option("--p", verify.p, "value of the continuation parameter on that branch (with --branch)");
  vf->add_option("--solver", verify.solver, "rom (CVODE on the reduced-order model) | cfd (not available yet)")
      ->default_val("rom");
  vf->add_option("--periods", verify.periods, "length of a run in periods, extended while not settled (default 50)");
  vf->add_option("--max-periods", verify.max_periods, "longest run in periods (default 10 x --periods)");
  vf->add_option("--epsilon", verify.epsilon, "unstable LCO: relative offset of the starts inside and outside (default 0.01)");
  vf->add_option("--perturb", verify.perturb, "equilibrium: perturbation relative to max(1, |u_eq|) (default 1e-5)");
  vf->add_option("--tolerance", verify.tolerance, "relative agreement for the verdict 'confirmed' (default 1e-3)");
  vf->add_option("--rtol", verify.rtol, "CVODE relative tolerance (default 1e-10)");
  vf->add_option("--atol", verify.atol, "CVODE absolute tolerance (default 1e-12)");
  vf->add_option("--out", verify.out_dir, "output directory (default RUN_DIR/verify-LABEL or RUN_DIR/verify-bID-pVALUE)");
  vf->add_flag("--force", verify.force, force_help);
  vf->add_flag("--quiet,-q", verify.quiet, "no progress and no summary on the terminal");
  bool vf_no_plot = false;
  vf->add_flag("--no-plot", vf_no_plot, "write the data only, no verify.png/svg");
  // ---- end verify ----

  // ---- sweep (cmd_sweep.hpp) ----
  SweepOptions sweep;
  sweep.argv = diagram.argv;
  auto* sw = app.add_subcommand("sweep", "Two-parameter curves ([sweep] table): the one-parameter diagram (and one per "
                                         "seed), then every Hopf (HB) and fold (LP) point continued in both parameters, "
                                         "with BT, CP, GH, ZH, HH points; families of cases in parallel; sweep.json, plot");
  sw->add_option("case", sweep.case_file, "case file (TOML) with a [sweep] table")->required();
  sw->add_option("--out", sweep.out_dir, "output directory (default: runs/<case name>)");
  sw->add_option("--set", sweep.set, "override NAME=VALUE: a model parameter or a dotted key (e.g. sweep.ds_max=0.5)");
  sw->add_option("--jobs,-j", sweep.jobs, "family members computed at once (default: the number of cores)")
      ->check(CLI::PositiveNumber);
  sw->add_flag("--force", sweep.force, force_help);
  sw->add_flag("--quiet,-q", sweep.quiet, "no progress and no summary on the terminal");
  bool sw_no_plot = false;
  sw->add_flag("--no-plot", sw_no_plot, "write the data only, no sweep.png/svg");
  // ---- end sweep ----

  // ---- optimize (cmd_optimize.hpp) ----
  OptimizeOptions optimize;
  optimize.argv = diagram.argv;
  auto* op = app.add_subcommand("optimize", "Flutter-margin design optimisation ([optimize] table): maximise the flutter "
                                            "(Hopf) speed, or minimise a cost keeping it above a required value (and the "
                                            "flutter supercritical), by NLopt BOBYQA/COBYLA or Ipopt with Hopf-point "
                                            "sensitivities; history, result, plot");
  op->add_option("case", optimize.case_file, "case file (TOML) with an [optimize] table")->required();
  op->add_option("--out", optimize.out_dir, "output directory (default: runs/<case name>-optimize)");
  op->add_option("--set", optimize.set,
                 "override NAME=VALUE: a model parameter or a dotted key (e.g. optimize.method=ipopt)");
  op->add_flag("--force", optimize.force, force_help);
  op->add_flag("--quiet,-q", optimize.quiet, "no progress and no summary on the terminal");
  bool op_no_plot = false;
  op->add_flag("--no-plot", op_no_plot, "write the data only, no optimize.png/svg");
  // ---- end optimize ----

  // ---- cfd (cmd_cfd.hpp) ----
  CfdOptions cfd;
  cfd.argv = diagram.argv;
  auto* cf = app.add_subcommand("cfd", "Steady Euler flow on a layered wing or quasi-2D aerofoil mesh ([cfd] table): "
                                       "residual history, CL/CD/CM and span loading, surface Cp, ParaView solution, "
                                       "checkpoints");
  cf->add_option("case", cfd.case_file, "case file (TOML) with a [cfd] table")->required();
  cf->add_option("--out", cfd.out_dir, "run directory (default: runs/<case name>)");
  cf->add_option("--set", cfd.set, "override a dotted key of the [cfd] table (e.g. cfd.flow.mach=0.7); repeatable");
  cf->add_flag("--restart", cfd.restart, "continue from the run directory's checkpoint.bin");
  cf->add_flag("--force", cfd.force, force_help);
  cf->add_flag("--quiet,-q", cfd.quiet, "no residual history and no summary on the terminal");
  // ---- end cfd ----

  DescribeOptions describe;  // describe (cmd_describe.hpp)
  auto* de = add_describe_command(app, describe);

  std::string list_dir;
  auto* ls = app.add_subcommand("list", "List the labelled points of a run directory");
  ls->add_option("run_dir", list_dir, "run directory")->required();

  PlotOptions plot;
  auto* pl = app.add_subcommand("plot", "Redraw a run's figures (diagram, sweep, flutter V-g/V-f, simulation, verify, "
                                       "optimize, cfd); several runs of one kind: drawn over each other");
  pl->add_option("run_dir", plot.run_dirs, "run directory (several: an overlay, written to RUN1/overlay.*)")->required();
  pl->add_option("--format", plot.format, "png, pdf, svg or a list (png,pdf); default the run's [plot] format");
  pl->add_option("--out", plot.out, "where to write, e.g. fig7a (one file per format) or fig7a.pdf (the extension is the format unless --format says) (default: in the run directory)");
  pl->add_option("--measure", plot.measure,
                 "plotted quantity: a state, a monitor, or 'norm' (default: the run's)");
  pl->add_option("--units", plot.units, "si | imperial (speeds in ft/s, lengths in ft)")
      ->check(CLI::IsMember({"si", "imperial"}));
  pl->add_option("--orbit", plot.orbit,
                 "draw the orbit of this label (e.g. LPC1): time series over a period and phase portrait");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? exit_ok : exit_bad_input;
  }
  try {
    if (*dg) {
      diagram.plot = !no_plot;
      return run_diagram(diagram);
    }
    if (*sm) {
      if (!sim_time.empty()) simulate.set.push_back("simulate.t_end=" + sim_time);
      simulate.plot = !sim_no_plot;
      return run_simulate(simulate);
    }
    if (*fl) {  // flutter
      flutter.plot = !fl_no_plot;
      return run_flutter(flutter);
    }
    if (*vf) {  // verify
      verify.plot = !vf_no_plot;
      return run_verify(verify);
    }
    if (*sw) {  // sweep
      sweep.plot = !sw_no_plot;
      return run_sweep(sweep);
    }
    if (*op) {  // optimize
      optimize.plot = !op_no_plot;
      return run_optimize(optimize);
    }
    if (*cf) return run_cfd(cfd);  // cfd
    if (*de) return run_describe(describe);  // describe
    if (*ls) return run_list(list_dir);
    if (*pl) return run_plot(plot);
  } catch (const InputError& e) {
    fmt::print(stderr, "{}\n", e.what());
    return exit_bad_input;
  } catch (const OutputError& e) {
    // A full disk, a quota, an I/O error: not a bug, and never a success. What had been written
    // stays; the run's JSON says "running" (or is absent) unless its final write went through.
    fmt::print(stderr, "aerobif: {}\n", e.what());
    return exit_internal;
  } catch (const std::filesystem::filesystem_error& e) {
    // A path given by the user that cannot even be examined (a symbolic-link loop, a name too
    // long): bad input naming the path, not an internal error.
    fmt::print(stderr, "{}: -: {}\n", e.path1().string(), e.code().message());
    return exit_bad_input;
  } catch (const std::exception& e) {
    fmt::print(stderr, "aerobif: internal error: {}\n", e.what());
    return exit_internal;
  }
  return exit_internal;
}
