#include "aerobif/campaigns/verify_report.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <sstream>

#include "aerobif/rundir/output_files.hpp"

namespace aerobif::verify {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json settled_json(const cont::Settled& s) {
  json j;
  j["kind"] = std::string(cont::to_string(s.kind));
  j["trend"] = s.kind == cont::SettleKind::transient ? json(std::string(cont::to_string(s.trend))) : json(nullptr);
  j["period"] = num(s.period);
  j["min"] = num(s.min);
  j["max"] = num(s.max);
  j["peak_to_peak"] = num(s.max - s.min);
  j["mean"] = num(s.mean);
  j["cycles"] = s.cycles;
  j["period_change"] = num(s.period_change);
  j["amplitude_change"] = num(s.amplitude_change);
  j["window"] = {num(s.t_from), num(s.t_to)};
  return j;
}

}  // namespace

json run_json(const RunOutput& r, const Context& c, const Outcome& o) {
  json j;
  j["name"] = r.setup.name;
  j["history"] = r.setup.file;
  j["start"] = r.setup.start;
  j["u0"] = vec_json(r.setup.u0);
  json integ;
  integ["status"] = r.escaped ? "left_bound" : std::string(cont::to_string(r.status));
  integ["message"] = r.message;
  integ["t_reached"] = r.t_reached;
  integ["t_max"] = r.t_max;
  integ["chunks"] = r.chunks;
  integ["samples"] = r.samples;
  put_integrate_stats(integ, r.stats);
  integ["wall_time_s"] = r.wall;
  j["integration"] = integ;
  j["final"] = {{"t", r.t_reached}, {"u", r.u_final.size() ? vec_json(r.u_final) : json::array()}};
  json s = json::object();
  s["kind"] = std::string(cont::to_string(r.overall.kind));
  s["trend"] = r.overall.kind == cont::SettleKind::transient ? json(std::string(cont::to_string(r.overall.trend))) : json(nullptr);
  s["period"] = num(r.overall.period);
  json per = json::object();
  for (int i = 0; i < c.names.size(); ++i) per[c.names.all[static_cast<std::size_t>(i)]] = settled_json(r.settled[static_cast<std::size_t>(i)]);
  s["quantities"] = per;
  j["settled"] = s;
  json oj;
  oj["kind"] = o.kind;
  oj["text"] = o.text;
  oj["period"] = num(o.period);
  if (std::isfinite(o.distance)) oj["distance_to_equilibrium"] = o.distance;
  if (o.match)
    oj["match"] = {{"branch", o.match->branch}, {"stable", stability_json(*o.match)}, {"period", num(o.match->period)},
                   {"relative_difference", num(o.match_rel)}};
  if (o.near)
    oj["near"] = {{"branch", o.near->lco.branch}, {"stable", stability_json(o.near->lco)}, {"period", num(o.near->lco.period)},
                  {"relative_difference", num(o.near->rel)}, {"simulated_period", num(r.overall.period)}};
  j["outcome"] = oj;
  return j;
}

json branch_json(const BranchValues& b, const Context& c) {
  json j;
  j["branch"] = b.branch;
  j["source"] = b.source;
  j["p"] = b.p;
  j["period"] = num(b.period);
  j["stable"] = stability_json(b);
  json mn = json::object(), mx = json::object(), pp = json::object();
  for (int i = 0; i < c.names.size(); ++i) {
    const std::string& k = c.names.all[static_cast<std::size_t>(i)];
    mn[k] = num(b.min[i]);
    mx[k] = num(b.max[i]);
    pp[k] = num(b.max[i] - b.min[i]);
  }
  j["min"] = mn;
  j["max"] = mx;
  j["peak_to_peak"] = pp;
  if (b.source == "interpolated") {
    j["stability_changes_in_bracket"] = b.stability_changes;
    j["interpolation"] = b.interpolation;
    j["bracket"] = {b.bracket.first, b.bracket.second};
    j["brackets_found"] = b.brackets;
    json lin = json::object();
    lin["period"] = num(b.linear_period);
    json lpp = json::object();
    for (int i = 0; i < c.names.size(); ++i) lpp[c.names.all[static_cast<std::size_t>(i)]] = num(b.linear_max[i] - b.linear_min[i]);
    lin["peak_to_peak"] = lpp;
    j["linear_interpolation"] = lin;
    json unc = json::object();
    unc["period"] = num(interpolation_uncertainty(b, b.period, b.linear_period));
    for (int i = 0; i < c.names.size(); ++i)
      unc[c.names.all[static_cast<std::size_t>(i)]] =
          num(interpolation_uncertainty(b, b.max[i] - b.min[i], b.linear_max[i] - b.linear_min[i]));
    j["interpolation_uncertainty"] = unc;  // |chosen − linear| / |chosen|
  }
  return j;
}

json comparison_json(const Comparison& cmp, const Context& c) {
  json j;
  j["period"] = num(cmp.period_rel);
  json pp = json::object(), excluded = json::object();
  for (int i = 0; i < c.names.size(); ++i) {
    const std::string& k = c.names.all[static_cast<std::size_t>(i)];
    pp[k] = num(cmp.p2p_rel[i]);
    if (!cmp.excluded[static_cast<std::size_t>(i)].empty()) excluded[k] = cmp.excluded[static_cast<std::size_t>(i)];
  }
  if (!cmp.period_judged) excluded["period"] = "interpolation between branch points uncertain";
  j["peak_to_peak"] = pp;
  j["not_judged"] = excluded;
  j["max"] = num(cmp.max_rel);
  j["worst"] = cmp.worst;
  return j;
}

/// The two states that vary most on `p2p` (in state order), for the phase portrait.
json phase_states(const Context& c, const cont::Vec& p2p) {
  if (c.names.n < 2) return json::array();
  std::vector<int> order(static_cast<std::size_t>(c.names.n));
  for (int i = 0; i < c.names.n; ++i) order[static_cast<std::size_t>(i)] = i;
  auto amp = [&](int i) { return std::isfinite(p2p[i]) ? p2p[i] : 0.0; };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return amp(a) > amp(b); });
  const int a = std::min(order[0], order[1]), b = std::max(order[0], order[1]);
  return {c.names.all[static_cast<std::size_t>(a)], c.names.all[static_cast<std::size_t>(b)]};
}

void write_orbit_csv(const fs::path& file, const SampledOrbit& so, const Context& c) {
  std::ostringstream out;
  out << 't';
  for (const auto& s : c.names.all) out << ',' << s;
  out << '\n';
  for (int k = 0; k < so.samples.cols(); ++k) {
    out << fmt::format("{:.15g}", so.t[k]);
    for (int i = 0; i < so.samples.rows(); ++i) out << fmt::format(",{:.15g}", so.samples(i, k));
    out << '\n';
  }
  write_atomically(file, out.str());
}

void print_comparison_table(const RunOutput& r, const BranchValues& b, const Comparison& cmp, const Context& c,
                            const std::string& branch_head) {
  std::size_t w = 6;
  for (const auto& s : c.names.all) w = std::max(w, s.size());
  fmt::print("  {:<{}}  {:>15} {:>15} {:>10}\n", "", w + 12, branch_head, "simulated", "rel. diff");
  fmt::print("  {:<{}}  {:>15.10g} {:>15.10g} {:>10}{}\n", "period", w + 12, b.period, r.overall.period, fmt_rel(cmp.period_rel),
             cmp.period_judged ? "" : " *");
  const cont::Vec bp = b.p2p();
  for (int i = 0; i < c.names.size(); ++i) {
    const cont::Settled& s = r.settled[static_cast<std::size_t>(i)];
    const std::string unit = c.model.unit_of(c.names.all[static_cast<std::size_t>(i)]);
    const std::string& why = cmp.excluded[static_cast<std::size_t>(i)];
    fmt::print("  {:<{}}  {:>15.8g} {:>15.8g} {:>10}{}\n",
               c.names.all[static_cast<std::size_t>(i)] + (unit == "-" ? " (p2p)" : " (p2p, " + unit + ")"), w + 12, bp[i],
               s.max - s.min, fmt_rel(cmp.p2p_rel[i]), why.empty() ? "" : " * " + why);
  }
  if (!cmp.period_judged) fmt::print("  * period not judged: interpolation between branch points uncertain\n");
}

nlohmann::json report_head(const Evidence& e, const std::string& solver, const std::vector<std::string>& argv) {
  const Context& c = e.c;
  const VerifySettings& s = e.settings;
  const IntegrationPlan& plan = e.plan.integration;
  const Mode mode = e.pt.mode;
  const double p = e.pt.p;
  const int n = c.names.n;
  const cont::Vec& u_eq = e.u_eq;
  const std::string& mname = e.mname();
  const std::string tunit = c.model.kind == "user" ? "-" : "s";
  json doc;
  doc["run_dir"] = c.run_dir;
  doc["point"] = e.label.empty() ? json{{"branch", e.branch_id}, {"p", p}} : json(e.label);
  doc["label"] = e.label.empty() ? json(nullptr) : json(e.label);
  doc["type"] = e.pt.special ? json(e.pt.special->value("type", "")) : json(nullptr);
  doc["branch"] = e.pt.branch->at("id").get<int>();
  doc["branch_kind"] = e.pt.branch->value("kind", "equilibrium");
  doc["parameter"] = c.pname;
  doc["p"] = p;
  doc["solver"] = solver;
  doc["mode"] = mode_name(mode);
  doc["states"] = c.model.state_names;
  doc["monitors"] = c.model.monitor_names;
  json units = json::object();
  units["t"] = tunit;
  units[c.pname] = c.model.unit_of(c.pname);
  for (const auto& name : c.names.all) units[name] = c.model.unit_of(name);
  doc["units"] = units;
  json params = json::object();
  for (std::size_t i = 0; i < c.model.param_names.size(); ++i) params[c.model.param_names[i]] = c.params[static_cast<int>(i)];
  doc["parameters"] = params;
  doc["default_measure"] = c.doc.value("default_measure", "");
  doc["measure"] = mname;
  doc["plot_units"] = c.doc.value("plot_units", "si");
  json inputs;
  inputs["periods"] = s.periods;
  inputs["max_periods"] = plan.max_periods;
  if (e.plan.growth_periods > 0) inputs["growth_periods"] = e.plan.growth_periods;
  inputs["epsilon"] = s.epsilon;
  inputs["perturb"] = s.perturb;
  inputs["tolerance"] = s.tolerance;
  inputs["command"] = argv;
  doc["inputs"] = inputs;
  json integ;
  integ["method"] = "bdf";
  integ["jacobian"] = c.model.system->jacobian_kind() == cont::Derivative::exact ? "exact" : "finite_difference";
  integ["rtol"] = s.rtol;
  integ["atol"] = s.atol;
  integ["t_ref"] = plan.t_ref;
  integ["t_fast"] = num(plan.t_fast);
  integ["max_steps_per_chunk"] = std::max<long>(
      100'000, static_cast<long>(std::ceil(kStepsPerPeriod * plan.periods * plan.t_ref / std::min(plan.t_ref, plan.t_fast))));
  integ["dt_output"] = plan.t_ref / kSamplesPerPeriod;
  integ["escape_bound"] = num(plan.bound);
  integ["settle_cycle_tolerance"] = plan.settle.cycle_tolerance;
  integ["settle_max_crossings_per_period"] = plan.settle.max_crossings_per_period;
  integ["settle_noise_floor"] = "100 atol + 10 rtol max|x| (per state and monitor)";
  doc["integration"] = integ;
  doc["equilibrium"] = {{"u", vec_json(u_eq)}, {"from", e.pt.u_guess.size() == n ? (e.label.empty() ? "branch point" : "label") : "orbit mean"}};
  {
    json at_eq = json::object();
    cont::Vec mon;
    if (c.names.n_mon > 0) c.model.monitors(u_eq, c.params, mon);
    for (int i = 0; i < c.names.size(); ++i)
      at_eq[c.names.all[static_cast<std::size_t>(i)]] = num(i < n ? u_eq[i] : mon[i - n]);
    doc["equilibrium"]["values"] = at_eq;
  }
  json jruns = json::array();
  for (std::size_t k = 0; k < e.runs.size(); ++k) jruns.push_back(run_json(e.runs[k], c, e.outcomes[k]));
  doc["runs"] = jruns;
  doc["orbit_file"] = e.has_orbit_file ? json("orbit.csv") : json(nullptr);

  // Where the diagram has no stability for the orbit (`stable` null), verify.json says so.
  if (mode == Mode::orbit_unknown || ((mode == Mode::branch_periodic) && !e.plan.reference.stability_known))
    doc["branch_stability"] = "unknown";
  else if (mode == Mode::orbit || mode == Mode::orbit_unstable || mode == Mode::branch_periodic)
    doc["branch_stability"] = e.plan.reference.stability_changes ? "changes" : e.plan.reference.stable ? "stable" : "unstable";
  return doc;
}

std::string summary_head(const Evidence& e, const std::filesystem::path& dir) {
  const Context& c = e.c;
  const json& branch = *e.pt.branch;
  if (e.label.empty())
    return fmt::format("verify branch {} ({}) at {} by CVODE BDF (rtol {:g}, atol {:g}) in {}", e.branch_id,
                       branch.value("kind", "equilibrium"), param_text(c, e.pt.p), e.settings.rtol, e.settings.atol, dir.string());
  return fmt::format("verify {} (branch {}, {}, {}) by CVODE BDF (rtol {:g}, atol {:g}) in {}", e.pt.what,
                     branch.at("id").get<int>(), branch.value("kind", "equilibrium"), param_text(c, e.pt.p), e.settings.rtol,
                     e.settings.atol, dir.string());
}

}  // namespace aerobif::verify
