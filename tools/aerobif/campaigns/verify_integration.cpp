// The runs of `aerobif verify` (see verify_integration.hpp).
//
// Integration settings. BDF with the model's Jacobian (exact for the built-in and the expression
// models), rtol = 1e-10 and atol = 1e-12 by default: the check is meant to measure the continuation's
// discretisation error (collocation, 1e-5 and below at the default mesh), not the integrator's, so
// the integrator must be two or more orders more accurate over the whole run. BDF's global error
// grows about linearly with the number of periods; at rtol = 1e-10 over a few hundred periods the
// period and the amplitudes keep 1e-7 relative or better. atol = 1e-12 only matters for components
// passing through zero and is far below any amplitude worth comparing (state units: SI for the
// built-in models). Output: 200 samples per period, on which cont::settle refines extremes and
// crossings to ~1e-9.
#include "aerobif/campaigns/verify_integration.hpp"

#include <algorithm>
#include <chrono>
#include <fmt/format.h>

#include "aerobif/rundir/output_files.hpp"
#include "aerobif/rundir/stop_signals.hpp"

namespace aerobif::verify {
namespace fs = std::filesystem;

/// Relative distance from the limit cycle implied by the amplitude change per period of the main
/// state and the slowest multiplier (monotone approach: change = (1 - |mu|) x distance); 0 when
/// not applicable (no multiplier, unstable orbit, not periodic).
double remaining_distance(const std::vector<cont::Settled>& settled, const IntegrationPlan& plan) {
  if (!(plan.slowest < 1) || plan.main_state < 0 || static_cast<std::size_t>(plan.main_state) >= settled.size()) return 0.0;
  const cont::Settled& s = settled[static_cast<std::size_t>(plan.main_state)];
  if (s.kind != cont::SettleKind::periodic || !std::isfinite(s.amplitude_change)) return 0.0;
  const double per_period = s.amplitude_change / std::max(1, s.cycles - 1);
  return per_period / std::max(1.0 - plan.slowest, 1e-4);
}

/// Quantities (states and monitors) whose settled period is a multiple (> 1.5 x) of `period`.
std::vector<int> slower_quantities(const std::vector<cont::Settled>& settled, double period) {
  std::vector<int> out;
  if (!(period > 0)) return out;
  for (std::size_t i = 0; i < settled.size(); ++i)
    if (settled[i].kind == cont::SettleKind::periodic && settled[i].period > 1.5 * period)
      out.push_back(static_cast<int>(i));
  return out;
}

namespace {

void analyse(RunOutput& r, const Context& c, const IntegrationPlan& plan) {
  r.settled.clear();
  std::vector<cont::Settled> states;
  for (int i = 0; i < c.names.size(); ++i) {
    // Variations below the integrator's error scale (rtol·|x| + atol, with margin) are noise.
    const auto& x = r.x[static_cast<std::size_t>(i)];
    double big = 0.0;
    for (double v : x) big = std::max(big, std::abs(v));
    cont::SettleOptions so = plan.settle;
    so.absolute_tolerance = 100.0 * plan.atol + 10.0 * plan.rtol * big;
    r.settled.push_back(cont::settle(r.t, x, so));
    if (i < c.names.n) states.push_back(r.settled.back());
  }
  r.overall = cont::combine(states);
}

}  // namespace

RunOutput integrate_run(const RunSetup& setup, const Context& c, const IntegrationPlan& plan,
                        const fs::path& dir, Progress& progress, const std::string& what) {
  RunOutput r;
  r.setup = setup;
  const int n = c.names.n, nm = c.names.n_mon;
  r.x.assign(static_cast<std::size_t>(c.names.size()), {});
  OutputFile csv(dir / setup.file);
  csv << 't';
  for (const auto& s : c.names.all) csv << ',' << s;
  csv << '\n';
  const double chunk = plan.periods * plan.t_ref;
  r.t_max = plan.max_periods * plan.t_ref;
  cont::IntegrateOptions io;
  io.rtol = plan.rtol;
  io.atol = plan.atol;
  io.method = cont::Method::bdf;
  io.dt_output = plan.t_ref / kSamplesPerPeriod;
  // Budget per chunk: 5000 internal steps per period (of the fastest oscillation of the diagram) is
  // ~3x what the HGW needs at rtol 1e-10 (up to 1300 steps/s) and ~10x what the test models need;
  // a run creeping towards a singularity stops in seconds instead of hours.
  const double t_step = std::min(plan.t_ref, plan.t_fast);
  io.max_steps = std::max<long>(100'000, static_cast<long>(std::ceil(kStepsPerPeriod * chunk / t_step)));
  cont::Vec mon, row(n + nm);
  bool skip_first = false;
  std::size_t unflushed = 0;
  fmt::memory_buffer line;
  const auto observer = [&](double t, cont::CVecRef u) {
    if (skip_first) {  // the first sample of a continuation chunk repeats the last one
      skip_first = false;
      return true;
    }
    row.head(n) = u;
    if (nm > 0) {
      c.model.monitors(u, c.params, mon);
      row.tail(nm) = mon;
    }
    line.clear();
    fmt::format_to(std::back_inserter(line), "{:.15g}", t);
    for (int i = 0; i < row.size(); ++i) fmt::format_to(std::back_inserter(line), ",{:.15g}", row[i]);
    line.push_back('\n');
    csv.stream().write(line.data(), static_cast<std::streamsize>(line.size()));
    if (++unflushed >= kSamplesPerPeriod) {
      csv.flush();
      unflushed = 0;
    }
    r.t.push_back(t);
    for (int i = 0; i < row.size(); ++i) r.x[static_cast<std::size_t>(i)].push_back(row[i]);
    ++r.samples;
    progress.update(fmt::format("verify {}: {} run, t = {:.6g} (up to {:.6g})", what, setup.name, t, r.t_max));
    if (plan.centre.size() == u.size() && (u - plan.centre).lpNorm<Eigen::Infinity>() > plan.bound) {
      r.escaped = true;
      r.t_escape = t;
      return false;
    }
    return !stop_requested();
  };
  const auto t0 = std::chrono::steady_clock::now();
  double t = 0.0;
  cont::Vec u = setup.u0;
  for (;;) {
    io.t0 = t;
    io.t_end = std::min(t + chunk, r.t_max);
    skip_first = r.chunks > 0;
    const cont::IntegrateResult res = cont::integrate(*c.model.system, u, c.params, io, observer);
    ++r.chunks;
    r.stats.steps += res.stats.steps;
    r.stats.rhs_evals += res.stats.rhs_evals;
    r.stats.jacobian_evals += res.stats.jacobian_evals;
    r.stats.error_test_failures += res.stats.error_test_failures;
    r.stats.nonlinear_failures += res.stats.nonlinear_failures;
    r.t_reached = res.t_reached;
    r.u_final = res.u_final;
    r.status = res.status;
    r.message = res.message;
    if (!res.ok() && !r.escaped && plan.centre.size() == res.u_final.size() && res.u_final.allFinite() &&
        (res.u_final - plan.centre).lpNorm<Eigen::Infinity>() > plan.bound) {
      // The integrator gave up out there: the motion diverged (between two output samples).
      r.escaped = true;
      r.t_escape = res.t_reached;
    }
    if (!res.ok()) {
      r.interrupted = res.status == cont::IntegrateStatus::stopped && !r.escaped;
      if (r.interrupted) r.message = "interrupted";
      break;
    }
    analyse(r, c, plan);
    const bool slower = r.overall.kind == cont::SettleKind::periodic &&
                        !slower_quantities(r.settled, plan.expected_period).empty();
    const bool approaching = remaining_distance(r.settled, plan) > plan.settle.cycle_tolerance;
    if (r.overall.kind != cont::SettleKind::transient && !slower && !approaching) break;
    if (!plan.extend_when_decaying && r.overall.trend == cont::Trend::decaying) break;
    if (res.t_reached >= r.t_max * (1 - 1e-12)) break;
    t = res.t_reached;
    u = res.u_final;
  }
  csv.close();
  if (r.status != cont::IntegrateStatus::complete || r.settled.empty()) analyse(r, c, plan);  // what was computed
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace aerobif::verify
