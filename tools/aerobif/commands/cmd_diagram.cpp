#include "aerobif/commands/cmd_diagram.hpp"

#include <cmath>
#include <fmt/format.h>

#include <cont/equilibrium_run.hpp>

#include "aerobif/input/case_file.hpp"
#include "aerobif/input/input_error.hpp"
#include "aerobif/campaigns/lco_from_simulation.hpp"
#include "aerobif/campaigns/lco_runs.hpp"
#include "aerobif/model_adapters/model_registry.hpp"
#include "aerobif/input/plot_settings.hpp"
#include "aerobif/rundir/plotting.hpp"
#include "aerobif/rundir/progress.hpp"
#include "aerobif/rundir/restart.hpp"
#include "aerobif/rundir/run_directory.hpp"
#include "aerobif/rundir/stop_signals.hpp"

namespace aerobif {
namespace {

/// The equilibrium continuer's stop reason at its point budget (it marks that end complete).
constexpr const char* kMaxPointsReached = "max_points reached";

/// How the terminal shows the continuation parameter, periods, ω and l1: in the units the case
/// asks for ([plot] units = "imperial": speeds in ft/s, lengths in ft, like the plots), with the
/// model's units table for the rest. Built-in models are in seconds; user models have no time
/// unit, shown as [t].
struct SummaryUnits {
  double p_factor = 1.0;  ///< shown p = p_factor · p (SI)
  std::string p_unit;     ///< "" when dimensionless
  std::string time;       ///< "s", or "[t]" for a user model
  SummaryUnits(const ModelInstance& model, const std::string& pname, const std::string& plot_units) {
    constexpr double kFt = 0.3048;  // m per ft
    const std::string si = model.unit_of(pname);
    p_unit = si == "-" ? "" : si;
    if (plot_units == "imperial" && (si == "m/s" || si == "m")) {
      p_factor = 1.0 / kFt;
      p_unit = si == "m/s" ? "ft/s" : "ft";
    }
    time = model.kind == "user" ? "[t]" : "s";
  }
  std::string p(double v) const { return fmt::format("{:.10g}{}", p_factor * v, p_unit.empty() ? "" : " " + p_unit); }
};

/// The bracket width of a point whose location did not converge, in the shown units.
std::string not_converged_tag(const cont::Interval& bracket, const SummaryUnits& units) {
  const double w = std::abs(bracket.hi - bracket.lo);
  return std::isfinite(w) && w > 0 ? fmt::format(" [location not converged: within {:.2g}{}]", units.p_factor * w,
                                                 units.p_unit.empty() ? "" : " " + units.p_unit)
                                   : " [location not converged]";
}

std::string describe(const cont::SpecialPoint& sp, const std::string& pname, int branch, const SummaryUnits& units,
                     const ModelInstance* model = nullptr) {
  std::string s = fmt::format("{:<5} branch {:<2} {} = {:<18}", sp.label, branch, pname, units.p(sp.point.p));
  if (sp.type == cont::PointType::HB)
    s += fmt::format(" omega = {:.7g} rad/{} l1 = {:.4g} 1/{} {}", sp.omega, units.time, sp.first_lyapunov, units.time,
                     sp.criticality);
  // Which mode goes unstable: the model's description of the critical eigenvector (for the wing,
  // the shares of out-of-plane, in-plane and torsion motion).
  if (model && model->describe_mode && sp.type == cont::PointType::HB && sp.critical_vectors.cols() > 0) {
    std::string mode;
    for (const auto& [k, v] : model->describe_mode(sp.critical_vectors.col(0)))
      if (k.rfind("share_", 0) == 0) mode += fmt::format(" {} {:.1f}%", k.substr(6), 100 * v);
    if (!mode.empty()) s += " mode:" + mode;
  }
  if (sp.located == cont::Located::guess) s += not_converged_tag(sp.bracket, units);
  if (!sp.note.empty()) s += " (" + sp.note + ")";
  return s;
}

std::string describe_periodic(const cont::po::PeriodicSpecialPoint& sp, const std::string& pname, int branch,
                              const SummaryUnits& units) {
  std::string s = fmt::format("{:<5} branch {:<2} {} = {:<18} period = {:.7g} {}", sp.label, branch, pname,
                              units.p(sp.point.orbit.p), sp.point.orbit.T, units.time);
  // The multiplier diagram.json and special_points.csv give: LPC, PD, NS, BP the critical one;
  // UZ and EP have none: the dominant one instead.
  const cont::Complex mu = reported_multiplier(sp);
  if (sp.type == cont::PointType::UZ || sp.type == cont::PointType::EP) {
    if (std::isfinite(mu.real()))
      s += fmt::format(" dominant multiplier = ({:.6g}, {:.6g}), |mu| = {:.6g}", mu.real(), mu.imag(), std::abs(mu));
  } else {
    s += fmt::format(" multiplier = ({:.6g}, {:.6g})", mu.real(), mu.imag());
  }
  if (sp.located == cont::Located::guess) s += not_converged_tag(sp.bracket, units);
  if (!sp.note.empty()) s += " (" + sp.note + ")";
  return s;
}

}  // namespace

int run_diagram(const DiagramOptions& opt) {
  CaseSpec spec = read_case_file(opt.case_file, opt.set);  // the periodic steps are resolved later
  ModelInstance model = make_model(spec);
  const int free = model.param_index(spec.continuation.parameter);
  {  // what [plot] measure may name in a diagram: the states, the monitors, "norm"
    std::vector<std::string> known = model.state_names;
    known.insert(known.end(), model.monitor_names.begin(), model.monitor_names.end());
    known.push_back("norm");
    check_plot_measures(spec.plot, known, spec.path);
  }
  if (free < 0) {
    std::string known;
    for (const auto& n : model.param_names) known += (known.empty() ? "" : ", ") + n;
    throw InputError(spec.path, "continuation.parameter",
                     fmt::format("unknown parameter '{}' (known: {})", spec.continuation.parameter, known));
  }
  // A run downwards ([continuation] direction = "down" or ds < 0) starts at the top of the range.
  const bool down = spec.continuation.direction < 0;
  model.params[free] = down ? spec.continuation.hi : spec.continuation.lo;
  if (const std::string bad = model.check_params(model.params); !bad.empty())
    throw InputError(spec.path, "model.parameters." + bad.substr(0, bad.find(':')),
                     bad.substr(bad.find(':') == std::string::npos ? 0 : bad.find(':') + 2));
  cont::Settings settings = spec.continuation.settings;
  if (down) settings.ds = -std::abs(settings.ds);  // start_from_guess orients the tangent by its sign
  const std::string& pname = model.param_names[free];
  const SummaryUnits units(model, pname, spec.plot.units);
  cont::EquilibriumProblem prob(model.system, model.params, free);

  // Where the run starts: the case's start guess, or a labelled point of an earlier run.
  std::optional<RestartPoint> restart;
  std::optional<SimulatedCycle> simulated;  // --from SIM_RUN: the settled cycle of `aerobif simulate`
  std::vector<cont::BranchStart> eq_starts;
  if (!opt.from.empty() && is_simulation_run(opt.from)) {
    simulated = cycle_from_simulation(opt.from, model, free, spec);
  } else if (!opt.from.empty()) {
    restart = read_restart_point(opt.from, model, pname);
    if (restart->p < spec.continuation.lo || restart->p > spec.continuation.hi)
      throw InputError(spec.path, "continuation.range",
                       fmt::format("{} lies at {} = {:.10g}, outside the range", restart->label, pname, restart->p));
    if (restart->kind == RestartPoint::Kind::equilibrium) {
      // Both directions from the saved point, which is corrected at its parameter value first.
      cont::Vec y(prob.n() + 1);
      y << restart->u, restart->p;
      const cont::NewtonResult nr = cont::newton_at_fixed_parameter(prob, y, settings);
      if (!nr.converged)
        throw InputError("--from", opt.from, fmt::format("Newton does not converge at the saved point ({})", nr.reason));
      cont::Vec e = cont::Vec::Zero(prob.n() + 1), t;
      e[prob.n()] = 1.0;
      if (!cont::branch_tangent(prob, y, e, t))
        throw InputError("--from", opt.from, "no tangent at the saved point (singular: restart from a nearby point)");
      // Both ways, or only the one the case names ([continuation] direction or the sign of ds).
      if (t[prob.n()] < 0) t = -t;
      for (double dir : {1.0, -1.0})
        if (spec.continuation.direction == 0 || dir == spec.continuation.direction)
          eq_starts.push_back({y, dir * t, restart->label, restart->label, restart->type});
    }
  } else {
    const cont::Vec guess = start_vector(spec, model);
    try {
      eq_starts.push_back(cont::start_from_guess(prob, guess, settings));
    } catch (const cont::StartError& e) {
      throw InputError(spec.path, "continuation.start", e.what());
    }
  }

  // The input is sound: from here on results are written as they come.
  const std::string out = opt.out_dir.empty() ? "runs/" + spec.name : opt.out_dir;
  RunDirectory dir(out, spec, model, free, opt.force, opt.argv);
  dir.write_manifest(opt.argv);
  Progress progress(opt.quiet);
  const StopSignals stop_signals;  // Ctrl-C, SIGTERM, SIGHUP: stop at the next point, "partial"
  std::vector<std::string> warnings;
  bool complete = true;
  // Each branch is published as it ends: diagram.json says "running" and holds the ended ones.
  std::vector<cont::Branch> ended;
  auto end_branch = [&](const cont::Branch& br) {
    dir.finish_branch(br);
    if (!br.complete) {
      warnings.push_back(fmt::format("branch {} stopped early: {}", br.id, br.stop_reason));
      complete = false;
    } else if (br.stop_reason == kMaxPointsReached) {
      // The continuer counts it a regular end; it is not one: the branch goes on past its last point.
      warnings.push_back(fmt::format("branch {} stopped early: {} (raise continuation.max_points or ds_max)",
                                     br.id, br.stop_reason));
      complete = false;
    }
    ended.push_back(br);
    dir.write_results(ended, {}, RunStatus::running, warnings);
  };
  cont::Labeler labels;
  if (restart)
    for (const auto& [type, ordinal] : restart->used_labels) labels.reserve(type, ordinal);
  cont::RunObserver observer;
  observer.on_point = [&](const cont::Branch& br) {
    dir.stream_points(br);
    progress.update(fmt::format("branch {}: {} points, {} = {}", br.id, br.points.size(), pname,
                                units.p(br.points.back().p)));
  };
  observer.on_special = [&](const cont::Branch& br, const cont::SpecialPoint& sp) {
    const std::string line = describe(sp, pname, br.id, units, &model);
    dir.log(line);
    progress.message(line);
  };
  observer.interrupted = [] { return stop_requested(); };
  observer.on_branch_done = end_branch;
  cont::EquilibriumRun run;
  for (const cont::BranchStart& start : eq_starts) {
    cont::EquilibriumRun part =
        cont::run_equilibria(prob, settings, labels, start, static_cast<int>(run.branches.size()) + 1, observer);
    run.complete = run.complete && part.complete;
    for (auto& br : part.branches) run.branches.push_back(std::move(br));
    if (stop_requested()) break;
  }
  progress.finish();
  complete = complete && run.complete;

  // LCO branches from every Hopf point (or from the restart's HB or orbit).
  std::vector<cont::po::PeriodicBranch> lcos;
  const bool restart_lco = (restart && restart->kind != RestartPoint::Kind::equilibrium) || simulated;
  if (simulated)
    for (const auto& w : simulated->warnings) warnings.push_back(fmt::format("start from {}: {}", opt.from, w));
  if ((spec.periodic.enabled || restart_lco) && !stop_requested()) {
    LcoObserver lobs;
    lobs.on_point = [&](const cont::po::PeriodicBranch& br) {
      dir.stream_periodic(br);
      const auto& pt = br.points.back();
      progress.update(fmt::format("LCO branch {} from {}: {} points, {} = {}, period {:.6g} {}", br.id, br.from,
                                  br.points.size(), pname, units.p(pt.orbit.p), pt.orbit.T, units.time));
    };
    lobs.on_special = [&](const cont::po::PeriodicBranch& br, const cont::po::PeriodicSpecialPoint& sp) {
      const std::string line = describe_periodic(sp, pname, br.id, units);
      dir.log(line);
      progress.message(line);
    };
    std::vector<cont::po::PeriodicBranch> lcos_ended;
    lobs.on_branch_done = [&](const cont::po::PeriodicBranch& br) {
      dir.finish_periodic(br);
      lcos_ended.push_back(br);
      dir.write_results(run.branches, lcos_ended, RunStatus::running, warnings);
    };
    lobs.interrupted = [] { return stop_requested(); };
    const int first_id = static_cast<int>(run.branches.size()) + 1;
    try {
      std::vector<HopfSeed> seeds = hopf_seeds(run.branches);
      if (restart && restart->kind == RestartPoint::Kind::hopf)
        seeds = {{restart->u, restart->p, restart->omega, restart->q, restart->label}};
      const bool from_orbit = restart && restart->kind == RestartPoint::Kind::periodic;
      // The periodic steps' defaults depend on the starting periods, known only now: the manifest
      // is written again with them, so that it re-runs exactly this case.
      resolve_periodic_steps(spec, simulated    ? simulated->orbit.T
                                   : from_orbit ? restart->orbit.T
                                                : longest_period(seeds));
      dir.write_manifest(opt.argv);
      if (simulated) {
        lcos = run_lco_from_simulation(model, free, spec, *simulated, labels, first_id, lobs);
      } else if (from_orbit) {
        lcos = run_lco_from_orbit(model, free, spec, restart->orbit, restart->label, restart->type, labels,
                                  first_id, lobs);
      } else {
        lcos = run_lco_branches(model, free, spec, seeds, labels, first_id, lobs);
      }
    } catch (const OutputError&) {
      throw;  // a write that failed (a full disk) is exit 1, never "no LCO branch"
    } catch (const std::runtime_error& e) {
      warnings.push_back(fmt::format("no LCO branch: {}", e.what()));
      complete = false;
    }
    progress.finish();
    for (const auto& br : lcos) {
      if (!br.complete) {
        warnings.push_back(fmt::format("LCO branch {} (from {}) stopped early: {}", br.id, br.from, br.stop_reason));
        complete = false;
      }
      for (const auto& w : br.warnings) warnings.push_back(fmt::format("LCO branch {} (from {}): {}", br.id, br.from, w));
    }
  }
  // Points located only to a bracket: said once, with what to do (each summary line shows its
  // bracket width).
  std::string rough_eq, rough_po;
  for (const cont::Branch& br : run.branches)
    for (const cont::SpecialPoint& sp : br.special)
      if (sp.located == cont::Located::guess) rough_eq += (rough_eq.empty() ? "" : ", ") + sp.label;
  for (const auto& br : lcos)
    for (const auto& sp : br.special)
      if (sp.located == cont::Located::guess) rough_po += (rough_po.empty() ? "" : ", ") + sp.label;
  if (!rough_eq.empty() || !rough_po.empty()) {
    const std::string labels = rough_eq + (!rough_eq.empty() && !rough_po.empty() ? ", " : "") + rough_po;
    std::string what;
    if (!rough_po.empty())
      what = fmt::format("for {} rerun with continuation.periodic.ntst doubled: the change of the value is the mesh's "
                         "own error, which a converged location would not remove either", rough_po);
    if (!rough_eq.empty())
      what += fmt::format("{}for {} rerun with a smaller continuation.ds_max or continuation.tolerance (a step that "
                          "brackets the point more tightly, a corrector that makes the test function less noisy)",
                          what.empty() ? "" : "; ", rough_eq);
    warnings.push_back(fmt::format(
        "location not converged at {}: the bisection of the test function stopped at its iteration limit with the "
        "bracket wider than the location tolerance (the test function is noisy at that scale). Each such point "
        "lies within the bracket width printed with it, not to the 1e-6 relative of converged points: digits "
        "beyond that width are not significant. That is enough to read the diagram and to restart from the label; "
        "before quoting the point to more digits, {}",
        labels, what));
  }
  if (stop_requested()) {
    warnings.push_back(fmt::format("interrupted by {}: the run directory holds the branches computed so far "
                                   "(restart from a label with --from)",
                                   stop_signal_name()));
    complete = false;
  }
  dir.write_results(run.branches, lcos, complete ? RunStatus::complete : RunStatus::partial, warnings);

  if (!opt.quiet) {
    fmt::print("{} equilibrium branch{} of {} in {}\n", run.branches.size(),
               run.branches.size() == 1 ? "" : "es", spec.name, dir.path().string());
    for (const cont::Branch& br : run.branches)
      for (const cont::SpecialPoint& sp : br.special) fmt::print("  {}\n", describe(sp, pname, br.id, units, &model));
    for (const auto& br : lcos) {
      fmt::print("  LCO branch {} from {}: {} points\n", br.id, br.from, br.points.size());
      for (const auto& sp : br.special) fmt::print("  {}\n", describe_periodic(sp, pname, br.id, units));
    }
  }
  if (opt.plot) {
    const std::string warn = run_plot_script("plot_diagram.py", plot_script_args(dir.path().string(), spec.plot));
    if (!warn.empty()) {
      warnings.push_back(warn);
      fmt::print(stderr, "aerobif: warning: {}\n", warn);
    } else if (!opt.quiet) {
      fmt::print("  plot: {}\n", (dir.path() / "diagram.png").string());
    }
  }
  for (const auto& w : warnings) dir.log("warning: " + w);
  for (const auto& w : warnings)
    if (w.rfind("no plot", 0) != 0) fmt::print(stderr, "aerobif: warning: {}\n", w);
  return complete ? exit_ok : exit_partial;
}

}  // namespace aerobif
