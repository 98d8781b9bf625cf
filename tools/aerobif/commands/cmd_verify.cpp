// `aerobif verify`: see cmd_verify.hpp. The command checks its options, then runs the campaign
// of campaigns/verify_*: the run directory (verify_context), the point (verify_point), the plan
// (verify_plan), the runs (verify_integration), where each went (verify_outcome), the verdict
// (verify_verdict) and verify.json (verify_report).
#include "aerobif/commands/cmd_verify.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <optional>

#include "aerobif/campaigns/verify_branch_values.hpp"
#include "aerobif/campaigns/verify_context.hpp"
#include "aerobif/campaigns/verify_evidence.hpp"
#include "aerobif/campaigns/verify_integration.hpp"
#include "aerobif/campaigns/verify_outcome.hpp"
#include "aerobif/campaigns/verify_plan.hpp"
#include "aerobif/campaigns/verify_point.hpp"
#include "aerobif/campaigns/verify_report.hpp"
#include "aerobif/campaigns/verify_verdict.hpp"
#include "aerobif/input/input_error.hpp"
#include "aerobif/input/plot_settings.hpp"
#include "aerobif/rundir/output_files.hpp"
#include "aerobif/rundir/plotting.hpp"
#include "aerobif/rundir/progress.hpp"
#include "aerobif/rundir/run_directory_lock.hpp"
#include "aerobif/rundir/stop_signals.hpp"
#include "aerobif/version.hpp"

namespace aerobif {
namespace {
namespace fs = std::filesystem;
using namespace verify;
using nlohmann::json;
constexpr int kMaxPeriods = 10000;       ///< largest --periods (and 10 x it, --max-periods)

/// The command line's numbers, checked: InputError naming the option, before anything is written.
VerifySettings check_options(const VerifyOptions& opt) {
  if (opt.solver == "cfd")
    throw InputError("--solver", "cfd", "the CFD solver is not available yet (use --solver rom)");
  if (opt.solver != "rom") throw InputError("--solver", opt.solver, "unknown solver (rom | cfd)");
  // Runs are sampled kSamplesPerPeriod times a period into history.csv: the bounds keep a run a
  // time integration (at most 2e7 samples), and 10 x --periods inside int.
  if (opt.periods < 1) throw InputError("--periods", std::to_string(opt.periods), "must be at least 1");
  if (opt.periods > kMaxPeriods)
    throw InputError("--periods", std::to_string(opt.periods),
                     fmt::format("must be at most {} (each period is sampled {} times)", kMaxPeriods, kSamplesPerPeriod));
  if (opt.max_periods < 0) throw InputError("--max-periods", std::to_string(opt.max_periods), "must be at least 1");
  if (opt.max_periods > 10 * kMaxPeriods)
    throw InputError("--max-periods", std::to_string(opt.max_periods),
                     fmt::format("must be at most {} (each period is sampled {} times)", 10 * kMaxPeriods,
                                 kSamplesPerPeriod));
  const int max_periods = opt.max_periods > 0 ? opt.max_periods : 10 * opt.periods;
  if (max_periods < opt.periods)
    throw InputError("--max-periods", std::to_string(opt.max_periods), "must be at least --periods");
  if (!(opt.epsilon > 0 && opt.epsilon < 1)) throw InputError("--epsilon", fmt::format("{}", opt.epsilon), "must lie in (0, 1)");
  if (!(opt.perturb > 0 && opt.perturb < 1)) throw InputError("--perturb", fmt::format("{}", opt.perturb), "must lie in (0, 1)");
  if (!(opt.tolerance > 0 && opt.tolerance < 1))
    throw InputError("--tolerance", fmt::format("{}", opt.tolerance), "must lie in (0, 1)");
  if (!(opt.rtol >= 1e-14 && opt.rtol <= 0.1)) throw InputError("--rtol", fmt::format("{}", opt.rtol), "must lie in [1e-14, 0.1]");
  if (!(opt.atol > 0 && std::isfinite(opt.atol))) throw InputError("--atol", fmt::format("{}", opt.atol), "must be a finite number > 0");
  const bool by_branch = opt.branch != 0 || !opt.p.empty();
  if (by_branch && (opt.branch == 0 || opt.p.empty()))
    throw InputError(opt.branch == 0 ? "--branch" : "--p", "-",
                     opt.branch == 0 ? "missing: give --branch ID with --p" : "missing: give --p VALUE with --branch");
  return {.periods = opt.periods, .max_periods = max_periods, .max_periods_given = opt.max_periods != 0,
          .epsilon = opt.epsilon, .perturb = opt.perturb, .tolerance = opt.tolerance, .rtol = opt.rtol, .atol = opt.atol};
}

}  // namespace

int run_verify(const VerifyOptions& opt) {
  // ---- inputs (nothing is written before all of them are known to be sound) ----
  const VerifySettings settings = check_options(opt);
  const bool by_branch = opt.branch != 0 || !opt.p.empty();
  std::string run_dir, label;
  if (by_branch) {
    run_dir = opt.point;
    while (run_dir.size() > 1 && run_dir.back() == '/') run_dir.pop_back();
  } else {
    const auto slash = opt.point.find_last_of('/');
    if (fs::is_directory(opt.point) && fs::exists(fs::path(opt.point) / "diagram.json"))
      throw InputError(opt.point, "LABEL", "missing: give RUN_DIR/LABEL (see aerobif list RUN_DIR) or RUN_DIR --branch ID --p VALUE");
    if (slash == std::string::npos || slash + 1 == opt.point.size())
      throw InputError(opt.point, "LABEL", "expected RUN_DIR/LABEL, e.g. runs/bru/UZ2");
    run_dir = opt.point.substr(0, slash);
    label = opt.point.substr(slash + 1);
  }
  Context c = open_run(run_dir);

  // ---- the point, its equilibrium and the plan ----
  VerifyPoint pt = by_branch ? find_branch_point(c, opt.branch, opt.p) : find_label(c, label);
  c.params = c.model.params;
  c.params[c.free] = pt.p;
  if (const std::string bad = c.model.check_params(c.params); !bad.empty())
    throw InputError(c.manifest_path.string(), "model.parameters", bad);
  if (pt.mode == Mode::branch_periodic) pt.interpolated = interpolate_periodic(*pt.branch, c, pt.p);
  std::optional<SampledOrbit> sampled;
  if (pt.orbit) sampled = sample_orbit(*pt.orbit, c);
  std::string eq_note;
  const cont::Vec u_eq = equilibrium_at(c, pt, sampled ? &*sampled : nullptr, eq_note);
  const double eq_scale = std::max(1.0, u_eq.lpNorm<Eigen::Infinity>());
  const VerifyPlan vp = make_plan(c, pt, sampled ? &*sampled : nullptr, u_eq, eq_scale, settings);

  // ---- run ----
  const fs::path dir = !opt.out_dir.empty() ? fs::path(opt.out_dir)
                       : by_branch          ? fs::path(c.run_dir) / fmt::format("verify-b{}-p{}", opt.branch, opt.p)
                                            : fs::path(c.run_dir) / ("verify-" + label);
  // verify.json is written once, at the end: while it is absent the run is going or was killed.
  const RunDirectoryLock lock(dir, {{"history.csv", "history-inside.csv", "history-outside.csv", "orbit.csv",
                                     "verify.json", "verify.png", "verify.svg"}, {}},
                              opt.force, "--out", joined_command(opt.argv));
  if (sampled) write_orbit_csv(dir / "orbit.csv", *sampled, c);

  Progress progress(opt.quiet);
  const StopSignals stop_signals;  // Ctrl-C, SIGTERM, SIGHUP: stop at the next sample, "partial"
  std::vector<RunOutput> runs;
  for (const RunSetup& s : vp.setups) {
    runs.push_back(integrate_run(s, c, vp.integration, dir, progress, pt.what));
    if (stop_requested()) break;
  }
  progress.finish();

  // ---- analysis ----
  std::vector<std::string> warnings;
  if (!eq_note.empty()) warnings.push_back(eq_note);
  bool complete = runs.size() == vp.setups.size();
  for (const RunOutput& r : runs)
    if (r.failed()) {
      complete = false;
      warnings.push_back(fmt::format("{} run: integration stopped early at t = {:.10g} ({}): {}", r.setup.name, r.t_reached,
                                     cont::to_string(r.status), r.message));
    }
  // What the summaries and the phase portrait look at: the branch's amplitudes, else the run's.
  cont::Vec ref_p2p = cont::Vec::Zero(c.names.size());
  if (pt.orbit || pt.mode == Mode::branch_periodic) ref_p2p = vp.reference.p2p();
  else if (!runs.empty())
    for (int i = 0; i < c.names.size(); ++i)
      ref_p2p[i] = runs[0].settled[static_cast<std::size_t>(i)].max - runs[0].settled[static_cast<std::size_t>(i)].min;
  const int mi = measure_index(c, ref_p2p);
  std::vector<Outcome> outcomes;
  for (const RunOutput& r : runs) outcomes.push_back(classify(r, c, u_eq, eq_scale, vp.integration.bound, mi));

  const Evidence e{.c = c, .pt = pt, .plan = vp, .settings = settings, .runs = runs, .outcomes = outcomes, .u_eq = u_eq,
                   .eq_scale = eq_scale, .mi = mi, .label = label, .branch_id = opt.branch, .p_text = opt.p,
                   .has_orbit_file = sampled.has_value()};
  json doc = report_head(e, opt.solver, opt.argv);
  std::vector<std::string> lines{summary_head(e, dir)};  // the summary printed
  Verdict v = judge(e, doc, lines, warnings);
  std::string& verdict = v.result;
  std::string& verdict_text = v.text;
  const BranchValues& reference = vp.reference;
  const Mode mode = pt.mode;
  // An unstable orbit is confirmed by both starts leaving it, which a run stopped early after it
  // had left shows as well; any other verdict needs every run to its end.
  const bool answered_early = v.left_orbit && runs.size() == vp.setups.size();
  if (!complete && verdict != "incomplete" && !answered_early) {
    verdict = "incomplete";
    verdict_text = stop_requested() ? fmt::format("interrupted by {}", stop_signal_name()) : "a run did not finish";
  }
  doc["verdict"] = {{"result", verdict}, {"text", verdict_text}};
  doc["phase"] = phase_states(c, ref_p2p);
  doc["status"] = complete ? "complete" : "partial";
  doc["aerobif_version"] = version();
  doc["aerobif_commit"] = git_commit();
  doc["warnings"] = warnings;
  write_atomically(dir / "verify.json", doc.dump(1));

  if (!opt.quiet) {
    for (const auto& l : lines) fmt::print("{}\n", l);
    if ((mode == Mode::orbit || mode == Mode::branch_periodic) && !runs.empty())
      print_comparison_table(runs[0], reference, compare(runs[0], reference, c, opt.tolerance), c,
                             reference.source == "orbit" ? "orbit" : "branch (interp.)");
    fmt::print("  verdict: {}: {}\n", verdict, verdict_text);
  }
  if (opt.plot) {
    const std::string warn = run_plot_script("plot_verify.py", plot_script_args(dir.string(), c.spec.plot, false));
    if (!warn.empty()) {
      warnings.push_back(warn);
      fmt::print(stderr, "aerobif: warning: {}\n", warn);
      doc["warnings"] = warnings;
      write_atomically(dir / "verify.json", doc.dump(1));
    } else if (!opt.quiet) {
      fmt::print("  plot: {}\n", (dir / "verify.png").string());
    }
  }
  for (const auto& w : warnings)
    if (w.rfind("no plot", 0) != 0) fmt::print(stderr, "aerobif: warning: {}\n", w);
  return complete ? exit_ok : exit_partial;
}

}  // namespace aerobif
