#include "aerobif/campaigns/verify_verdict.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "aerobif/campaigns/verify_comparison.hpp"
#include "aerobif/campaigns/verify_growth.hpp"
#include "aerobif/campaigns/verify_report.hpp"
#include "aerobif/rundir/output_files.hpp"

namespace aerobif::verify {
namespace {
using nlohmann::json;

/// The verdict's opening where the diagram has `stable` null for the orbit.
constexpr const char* kUnknownStability =
    "the diagram leaves the orbit's stability unknown here (its Floquet multipliers are not accurate enough to tell)";

/// A stable orbit started on, or a periodic branch at p from the perturbed equilibrium: one run,
/// compared with the branch values.
void judge_settled_orbit(const Evidence& e, Verdict& v, json& doc, std::vector<std::string>& lines, std::vector<std::string>& warnings) {
  const Context& c = e.c;
  const VerifySettings& s = e.settings;
  const IntegrationPlan& plan = e.plan.integration;
  const std::vector<RunOutput>& runs = e.runs;
  const std::vector<Outcome>& outcomes = e.outcomes;
  const int mi = e.mi;
  const std::string& mname = e.mname();
  const std::string tu = e.tu();
  std::string& verdict = v.result;
  std::string& verdict_text = v.text;
  const Mode mode = e.pt.mode;
  const json* special = e.pt.special;
  const std::optional<Leading>& lead = e.plan.lead;
  const BranchValues& reference = e.plan.reference;
  const double p = e.pt.p;
  const RunOutput& r = runs[0];
  const Comparison cmp = compare(r, reference, c, s.tolerance);
  doc["branch_values"] = branch_json(reference, c);
  if (special && special->contains("multipliers_abs")) doc["branch_values"]["multipliers_abs"] = special->at("multipliers_abs");
  if (lead) {
    doc["equilibrium"]["rightmost_eigenvalue"] = {lead->lambda.real(), lead->lambda.imag()};
    doc["equilibrium"]["stable"] = lead->lambda.real() < 0;
  }
  json sim;
  sim["period"] = num(r.overall.period);
  json pp = json::object();
  for (int i = 0; i < c.names.size(); ++i)
    pp[c.names.all[static_cast<std::size_t>(i)]] = num(r.settled[static_cast<std::size_t>(i)].max - r.settled[static_cast<std::size_t>(i)].min);
  sim["peak_to_peak"] = pp;
  sim["kind"] = std::string(cont::to_string(r.overall.kind));
  doc["simulated"] = sim;
  doc["relative_difference"] = comparison_json(cmp, c);
  const bool periodic = r.overall.kind == cont::SettleKind::periodic;
  const bool agree = periodic && cmp.max_rel <= s.tolerance;
  // Periodic only over several of the branch's periods in some quantities: not settled on the orbit.
  const std::vector<int> slower = periodic ? slower_quantities(r.settled, reference.period) : std::vector<int>{};
  if (!slower.empty()) {
    json names = json::array();
    for (int i : slower) names.push_back(c.names.all[static_cast<std::size_t>(i)]);
    doc["simulated"]["slower_quantities"] = names;
  }
  const double remaining = periodic ? remaining_distance(r.settled, plan) : 0.0;
  if (std::isfinite(reference.slowest)) doc["branch_values"]["slowest_multiplier_abs"] = reference.slowest;
  if (remaining > 0) doc["simulated"]["remaining_distance_estimate"] = remaining;
  if (r.failed()) {
    verdict = "incomplete";
    verdict_text = outcomes[0].text;
  } else if (!slower.empty() && (reference.stable || mode == Mode::orbit)) {
    std::string names;
    for (std::size_t k = 0; k < slower.size() && k < 6; ++k)
      names += (k ? ", " : "") + c.names.all[static_cast<std::size_t>(slower[k])];
    if (slower.size() > 6) names += fmt::format(" and {} more", slower.size() - 6);
    double amp_max = 0.0;
    for (int i = 0; i < c.names.size(); ++i)
      if (cmp.excluded[static_cast<std::size_t>(i)].empty() && std::isfinite(cmp.p2p_rel[i]))
        amp_max = std::max(amp_max, cmp.p2p_rel[i]);
    verdict = "not_confirmed";
    verdict_text = fmt::format(
        "after {:.6g}{} the motion repeats only every {:.6g}{} ({:.3g} periods of the branch's orbit) in {}: a slower "
        "motion (a weakly damped mode) has not died out, or this is another orbit; {} repeats every {:.8g}{} "
        "(branch {:.8g}{}) and the peak-to-peak amplitudes agree with the branch to {:.2e}; run longer (--max-periods)",
        r.t_reached, tu, r.overall.period, tu, r.overall.period / reference.period, names, mname,
        r.settled[static_cast<std::size_t>(mi)].period, tu, reference.period, tu, amp_max);
  } else if (!agree && remaining > plan.settle.cycle_tolerance) {
    const std::string& main = c.names.all[static_cast<std::size_t>(plan.main_state)];
    verdict = "not_confirmed";
    verdict_text = fmt::format(
        "still approaching the branch's orbit after {:.6g}{}: the peak-to-peak amplitude of {} changes by {:.2e} per "
        "period, and with the branch's slowest Floquet multiplier |mu| = {:.6g} that leaves a distance of about {:.1e} "
        "to go (the amplitudes now differ from the branch's by up to {:.2e}); run longer (--max-periods){}",
        r.t_reached, tu, main,
        r.settled[static_cast<std::size_t>(plan.main_state)].amplitude_change /
            std::max(1, r.settled[static_cast<std::size_t>(plan.main_state)].cycles - 1),
        reference.slowest, remaining, cmp.max_rel,
        mode == Mode::branch_periodic ? ", or verify a label on the branch (continuation.at) to start on its orbit" : "");
  } else if (mode == Mode::branch_periodic && reference.stable &&
             (outcomes[0].kind == "equilibrium" || outcomes[0].kind == "decays") && lead->lambda.real() < 0) {
    verdict = "consistent";
    verdict_text = fmt::format(
        "the equilibrium is stable at {} too (rightmost eigenvalue {:.6g} {} {:.6g}i): the perturbed equilibrium "
        "returns to it, as the diagram says, and cannot reach the stable LCO that coexists with it; to start on "
        "the orbit, label the point (continuation.at = [{}]) and verify the label",
        param_text(c, p), lead->lambda.real(), lead->lambda.imag() < 0 ? "-" : "+", std::abs(lead->lambda.imag()), e.p_text);
  } else if (reference.stable || mode == Mode::orbit) {
    verdict = agree ? "confirmed" : periodic ? "mismatch" : "not_confirmed";
    verdict_text = agree ? fmt::format("period and every peak-to-peak amplitude agree with the branch to {:.2e} "
                                       "(worst: {}; tolerance {:g}){}", cmp.max_rel, cmp.worst, s.tolerance,
                                       cmp.n_excluded_interpolation == 0 ? std::string()
                                       : fmt::format("; {} amplitude{} not judged: interpolating the branch at p is "
                                                     "less accurate than that for them (for a sharp check label the "
                                                     "point with continuation.at and verify the label)",
                                                     cmp.n_excluded_interpolation,
                                                     cmp.n_excluded_interpolation == 1 ? "" : "s"))
                   : periodic ? fmt::format("periodic, but {} differs from the branch by {:.2e} (tolerance {:g})", cmp.worst,
                                            cmp.max_rel, s.tolerance)
                              : "the motion does not settle on the branch's orbit: " + outcomes[0].text;
  } else if (!reference.stability_known) {
    // The diagram makes no claim: the simulation says which it is.
    verdict = agree ? "confirmed" : "consistent";
    verdict_text = agree ? fmt::format("{}; the simulation settles on the branch's orbit (agreement {:.2e}, worst: {}): "
                                       "it is stable here", kUnknownStability, cmp.max_rel, cmp.worst)
                         : fmt::format("{}; the simulation {}", kUnknownStability, outcomes[0].text);
    doc["simulated_stability"] = agree ? "stable" : "unknown";
  } else if (reference.stability_changes) {
    const std::string where = fmt::format(
        "the branch changes stability between its points at {} = {:.8g} and {:.8g} with no special point between them "
        "(a Floquet multiplier leaves the unit circle undetected)", c.pname, reference.bracket.first, reference.bracket.second);
    verdict = agree ? "confirmed" : "consistent";
    verdict_text = agree ? fmt::format("{}; the simulation settles on the branch's orbit at this {} (agreement {:.2e}, "
                                       "worst: {}): it is stable here", where, c.pname, cmp.max_rel, cmp.worst)
                         : where + "; the simulation " + outcomes[0].text;
  } else {
    verdict = agree ? "mismatch" : "consistent";
    verdict_text = agree ? "the simulation settles on an orbit the branch reports unstable"
                         : "the branch is unstable at this point; the simulation " + outcomes[0].text;
  }
  if (reference.source == "interpolated") {
    const double lin = rel_diff(reference.linear_max[mi] - reference.linear_min[mi], reference.p2p()[mi]);
    if (reference.brackets > 1)
      warnings.push_back(fmt::format("branch {} passes {} = {} {} times; compared with the {} interval [{:.8g}, {:.8g}]",
                                     reference.branch, c.pname, e.p_text, reference.brackets,
                                     reference.stable ? "stable" : "first", reference.bracket.first, reference.bracket.second));
    doc["branch_values"]["interpolation_sensitivity"] = num(std::max(rel_diff(reference.linear_period, reference.period), lin));
  }
  lines.push_back(run_line(r, plan, tu));
  lines.push_back(fmt::format("  started: {}", r.setup.start));
  lines.push_back(fmt::format("  settled: {}", outcomes[0].text));
}

/// An unstable orbit, or one of unknown stability: where the inside and the outside start went.
void judge_unstable_orbit(const Evidence& e, Verdict& v, json& doc, std::vector<std::string>& lines, std::vector<std::string>& warnings) {
  const Context& c = e.c;
  const VerifySettings& s = e.settings;
  const IntegrationPlan& plan = e.plan.integration;
  const std::vector<RunOutput>& runs = e.runs;
  const std::vector<Outcome>& outcomes = e.outcomes;
  const int mi = e.mi;
  const std::string& mname = e.mname();
  const std::string tu = e.tu();
  std::string& verdict = v.result;
  std::string& verdict_text = v.text;
  const Mode mode = e.pt.mode;
  const json* special = e.pt.special;
  const BranchValues& reference = e.plan.reference;
  const double p = e.pt.p;
  bool& left_orbit = v.left_orbit;
  const bool unknown = mode == Mode::orbit_unknown;
  doc["branch_values"] = branch_json(reference, c);
  if (special && special->contains("multipliers_abs")) doc["branch_values"]["multipliers_abs"] = special->at("multipliers_abs");
  const double a_orb = reference.p2p()[mi];
  auto side = [&](const Outcome& o, const RunOutput& r) -> std::string {
    if (o.kind == "equilibrium" || o.kind == "other_equilibrium") return "inwards";
    if (r.escaped) return "outwards";
    const bool have = static_cast<std::size_t>(mi) < r.settled.size();
    const double a = have ? r.settled[static_cast<std::size_t>(mi)].max - r.settled[static_cast<std::size_t>(mi)].min : kNaN;
    const double d = rel_diff(a, a_orb);
    // An integration that stopped early (the HGW's large motions past stall need many small
    // steps) has still answered the question if it had left the orbit's neighbourhood by then.
    if (o.kind == "failed") return std::isfinite(d) && d > 10 * s.epsilon ? (a < a_orb ? "inwards" : "outwards") : "unknown";
    if (o.kind == "periodic" && d <= std::max(s.tolerance, 0.1 * s.epsilon)) return "stays";
    // Not settled but still within 10 offsets of the orbit: quasi-periodic motion on a torus
    // near it (past an NS point) or a departure too slow for the run.
    if (o.kind != "periodic" && d <= 10 * s.epsilon) return "near";
    return a < a_orb ? "inwards" : "outwards";
  };
  std::vector<std::string> sides;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    sides.push_back(side(outcomes[k], runs[k]));
    doc["runs"][k]["outcome"]["direction"] = sides.back();
  }
  if (runs.size() < 2 || sides[0] == "unknown" || sides[1] == "unknown") {
    verdict = "incomplete";
    verdict_text = "a run did not finish";
  } else {
    auto leaves = [](const std::string& d) { return d == "inwards" || d == "outwards"; };
    const bool in_leaves = leaves(sides[0]), out_leaves = leaves(sides[1]);
    if (!in_leaves && !out_leaves && (sides[0] == "near" || sides[1] == "near")) {
      verdict = "inconclusive";
      verdict_text = fmt::format("no start settles or leaves the orbit's neighbourhood within {} periods (amplitude "
                                 "within {:g} % of the orbit's: quasi-periodic motion on a torus near it, or a slow "
                                 "departure; try a larger --max-periods)",
                                 s.max_periods, 1000 * s.epsilon);
    } else if (in_leaves || out_leaves) {
      // Leaving an orbit of unknown stability shows it unstable but not that it is there.
      verdict = unknown ? "consistent" : "confirmed";
      left_orbit = true;
      verdict_text = in_leaves && out_leaves ? "the orbit is unstable: both starts leave it"
                                             : fmt::format("the orbit is unstable on one side only (the {} start {})",
                                                           in_leaves ? "outside" : "inside",
                                                           sides[in_leaves ? 1 : 0] == "stays" ? "returns to it"
                                                                                               : "stays near it without settling");
      if (unknown) {
        doc["simulated_stability"] = in_leaves && out_leaves ? "unstable" : "semi_stable";
        // "the orbit is unstable..." becomes "the simulation finds it unstable...".
        verdict_text = fmt::format("{}; the simulation finds it {}", kUnknownStability,
                                   verdict_text.substr(std::string_view("the orbit is ").size()));
      }
      for (std::size_t k = 0; k < runs.size(); ++k)
        if (runs[k].failed())
          verdict_text += fmt::format("; the {} run's integration stopped early, after leaving the orbit", runs[k].setup.name);
      const bool back = outcomes[0].kind == "equilibrium" || outcomes[0].kind == "decays";
      if (back && outcomes[1].kind == "periodic" && sides[1] == "outwards") {
        verdict_text += fmt::format("; hysteresis: the equilibrium and a larger cycle (peak-to-peak {} {:.6g}) coexist at {} "
                                    "(subcritical)", mname, outcomes[1].p2p[mi], param_text(c, p));
        doc["hysteresis"] = true;
      } else if (back && sides[1] == "outwards") {
        verdict_text += runs[1].escaped
                            ? fmt::format("; hysteresis: the equilibrium is stable at {} but the outside start grows "
                                          "without bound", param_text(c, p))
                            : fmt::format("; hysteresis: the equilibrium and a larger motion (not periodic within the "
                                          "run, peak-to-peak {} {:.6g} at its end) coexist at {}",
                                          mname, outcomes[1].p2p[mi], param_text(c, p));
        doc["hysteresis"] = true;
      } else {
        doc["hysteresis"] = false;
      }
    } else if (unknown) {
      verdict = "confirmed";
      verdict_text = fmt::format("{}; both starts return to the orbit: it is there and stable", kUnknownStability);
      doc["simulated_stability"] = "stable";
    } else {
      verdict = "not_confirmed";
      verdict_text = "both starts return to the orbit: it behaves as stable";
    }
  }
  if (unknown && !doc.contains("simulated_stability")) doc["simulated_stability"] = "unknown";
  lines.push_back(fmt::format("  orbit {} on the branch (period {:.8g}{}, peak-to-peak {} {:.6g}); u_eq + (1 -/+ {:g})(u_orbit(0) - u_eq):",
                              unknown ? "of unknown stability" : "unstable", e.pt.orbit->T, tu, mname, a_orb, s.epsilon));
  for (std::size_t k = 0; k < runs.size(); ++k) {
    lines.push_back(run_line(runs[k], plan, tu));
    lines.push_back(fmt::format("    {} ({}): {}", runs[k].setup.name, sides[k], outcomes[k].text));
  }
}

/// An equilibrium: the growth rate of the perturbed equilibrium against Re λ.
void judge_equilibrium(const Evidence& e, Verdict& v, json& doc, std::vector<std::string>& lines, std::vector<std::string>& warnings) {
  const Context& c = e.c;
  const VerifySettings& s = e.settings;
  const IntegrationPlan& plan = e.plan.integration;
  const std::vector<RunOutput>& runs = e.runs;
  const std::vector<Outcome>& outcomes = e.outcomes;
  const std::string tu = e.tu();
  std::string& verdict = v.result;
  std::string& verdict_text = v.text;
  const std::optional<Leading>& lead = e.plan.lead;
  const double delta = e.plan.delta;
  const cont::Vec& u_eq = e.u_eq;
  const double eq_scale = e.eq_scale;
  const RunOutput& r = runs[0];
  // Rates are judged on the scale |lambda|, or, where lambda is (numerically) zero — a fold or a
  // branch point — on 1/t_ref of the first eigenvalue that sets a time scale.
  const double re = lead->lambda.real();
  const double mod = std::max(std::abs(lead->lambda), 1.0 / lead->t_ref);
  int k = 0;
  lead->d.cwiseAbs().maxCoeff(&k);
  // The linear regime: from 100·δ (growth: nonlinear terms still ~1e-3·scale) down to 1e-3·δ or
  // the integrator's noise (decay), whichever is larger.
  const double lo = std::max({1e-3 * delta, 1e3 * s.atol, 1e3 * s.rtol * eq_scale});
  const Growth g = growth_rate(r, k, u_eq[k], lead->oscillatory, lo, 1e2 * delta, c.names.all[static_cast<std::size_t>(k)]);
  const double neutral = s.tolerance * std::max(mod, 1e-300);
  auto cls = [&](double s) { return s > neutral ? "grows" : s < -neutral ? "decays" : "neutral"; };
  const std::string predicted = cls(re);
  const std::string observed = g.ok ? cls(g.rate)
                                    : (outcomes[0].kind == "grows" || outcomes[0].kind == "periodic") ? "grows"
                                    : (outcomes[0].kind == "equilibrium" || outcomes[0].kind == "decays") ? "decays" : "unknown";
  const double rate_diff = g.ok ? std::abs(g.rate - re) / std::max(mod, 1e-300) : kNaN;
  json je;
  je["u"] = vec_json(u_eq);
  je["eigenvalue"] = {re, lead->lambda.imag()};
  je["eigenvalues"] = json::array();
  for (int i = 0; i < std::min<int>(6, static_cast<int>(lead->values.size())); ++i)
    je["eigenvalues"].push_back({lead->values[i].real(), lead->values[i].imag()});
  je["direction"] = vec_json(lead->d);
  je["perturbation"] = delta;
  je["predicted"] = predicted;
  je["reference_time"] = {{"kind", lead->t_ref_kind}, {"value", lead->t_ref}};
  doc["branch_values"] = je;
  json jg;
  jg["method"] = g.method;
  jg["signal"] = g.signal;
  jg["rate"] = num(g.rate);
  jg["peaks_used"] = g.peaks.size();
  jg["pairwise_spread"] = num(g.spread);
  jg["window"] = {num(g.window_lo), num(g.window_hi)};
  json pk = json::array();
  for (const auto& [tt, a] : g.peaks) pk.push_back({tt, a});
  jg["peaks"] = pk;
  jg["observed"] = observed;
  doc["growth"] = jg;
  doc["simulated"] = {{"rate", num(g.rate)}, {"kind", std::string(cont::to_string(r.overall.kind))}, {"end", outcomes[0].kind}};
  doc["growth"]["rate_scale"] = mod;
  doc["relative_difference"] = {{"rate", num(rate_diff)},
                                {"rate_over_re", num(g.ok && re != 0.0 ? std::abs(g.rate - re) / std::abs(re) : kNaN)}};
  if (r.failed()) {
    verdict = "incomplete";
    verdict_text = outcomes[0].text;
  } else if (observed == predicted && (!g.ok || rate_diff <= s.tolerance || predicted == "neutral")) {
    verdict = "confirmed";
    verdict_text = predicted == "neutral"
                       ? fmt::format("neutral as predicted (Re lambda = {:.3g}): the linear rate {:.3g} is within {:g} x {:.4g} "
                                     "(the rate scale)", re, g.rate, s.tolerance, mod)
                       : fmt::format("{} as predicted: rate {:.8g} vs Re lambda = {:.8g} (difference {:.2e} of the rate "
                                     "scale |lambda|)", predicted, g.rate, re, rate_diff);
    if (!g.ok) verdict_text = fmt::format("{} as predicted (no growth rate: too few peaks in the linear regime)", predicted);
  } else {
    verdict = "mismatch";
    verdict_text = g.ok ? fmt::format("predicted {} (Re lambda = {:.6g}), observed {} (rate {:.6g})", predicted, re, observed, g.rate)
                        : fmt::format("predicted {} (Re lambda = {:.6g}), observed {}", predicted, re, observed);
  }
  lines.push_back(fmt::format("  equilibrium: rightmost eigenvalue {:.8g} {} {:.8g}i ({}), perturbed by {:.3g} along its eigenvector",
                              re, lead->lambda.imag() < 0 ? "-" : "+", std::abs(lead->lambda.imag()), predicted, delta));
  lines.push_back(run_line(r, plan, tu));
  if (g.ok)
    lines.push_back(fmt::format("  growth rate from {} {} of {} - {}: {:.8g} (Re lambda {:.8g}; difference {:.2e} of the rate "
                                "scale {:.4g})", g.peaks.size(), g.method == "peaks" ? "successive peaks" : "samples",
                                g.signal, fmt::format("{}_eq", g.signal), g.rate, re, rate_diff, mod));
  else
    lines.push_back("  growth rate: too few peaks in the linear regime");
  lines.push_back(fmt::format("  end: {}", outcomes[0].text));
}

}  // namespace

std::string run_line(const RunOutput& r, const IntegrationPlan& plan, const std::string& tu) {
  return fmt::format("  {} run: t = 0 to {:.6g}{} ({} periods of {:.6g}{}), {} steps, {:.2f} s", r.setup.name, r.t_reached, tu,
                     static_cast<long>(std::lround(r.t_reached / plan.t_ref)), plan.t_ref, tu, r.stats.steps, r.wall);
}

Verdict judge(const Evidence& e, json& doc, std::vector<std::string>& lines, std::vector<std::string>& warnings) {
  Verdict v;
  if (e.runs.empty()) return v;
  const Mode mode = e.pt.mode;
  if (mode == Mode::orbit || mode == Mode::branch_periodic) judge_settled_orbit(e, v, doc, lines, warnings);
  else if (mode == Mode::orbit_unstable || mode == Mode::orbit_unknown) judge_unstable_orbit(e, v, doc, lines, warnings);
  else judge_equilibrium(e, v, doc, lines, warnings);
  return v;
}

}  // namespace aerobif::verify
