// `aerobif simulate`: see cmd_simulate.hpp. The parameters are the case's [model.parameters] with
// --set applied ([continuation], if present, is read and validated but not applied: its range[0]
// does not override a parameter here).
#include "aerobif/commands/cmd_simulate.hpp"
#include "aerobif/rundir/output_files.hpp"
#include "aerobif/rundir/manifest_model.hpp"

#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <toml++/toml.h>

#include <cont/integrate/integrate.hpp>
#include <cont/integrate/settle.hpp>

#include "aerobif/campaigns/simulate_start.hpp"
#include "aerobif/input/case_file.hpp"
#include "aerobif/input/input_error.hpp"
#include "aerobif/model_adapters/model_registry.hpp"
#include "aerobif/input/plot_settings.hpp"
#include "aerobif/rundir/plotting.hpp"
#include "aerobif/rundir/progress.hpp"
#include "aerobif/rundir/run_directory_lock.hpp"
#include "aerobif/rundir/stop_signals.hpp"
#include "aerobif/version.hpp"

namespace aerobif {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;


/// Samples kept in memory for the settled analysis (the CSV has them all): the most recent ones.
constexpr std::size_t kMaxHistory = 1'000'000;

/// simulation.csv holds t_end/dt_output + 1 rows of `columns` numbers written "{:.15g}," (at most
/// 23 bytes each: sign, 15 digits, point, exponent, comma), and the run keeps them in memory too
/// (8 bytes each) to find what the motion settles to. Above 1 GiB of CSV the case is refused as
/// bad input rather than warned about: the run would fill a disk and its memory before the user
/// could act on a warning, and a larger dt_output (or a shorter t_end) is what was meant.
void check_output_size(const CaseSpec& spec, const cont::IntegrateOptions& io, int columns) {
  constexpr double kBytesPerNumber = 23.0, kLimit = 1024.0 * 1024.0 * 1024.0;
  const double rows = std::floor(io.t_end / io.dt_output) + 1.0;
  const double bytes = rows * columns * kBytesPerNumber;
  if (bytes > kLimit)
    throw InputError(spec.path, "simulate.dt_output",
                     fmt::format("simulation.csv would take about {:.3g} GiB ({:.3g} rows of {} columns; at most 1 GiB): "
                                 "raise dt_output to at least {:.3g}", bytes / kLimit, rows, columns,
                                 io.t_end * columns * kBytesPerNumber / kLimit));
}

/// The most recent samples of t and of every series (states, then monitors).
struct History {
  std::vector<double> t;
  std::vector<std::vector<double>> series;
  explicit History(std::size_t n) : series(n) {}
  void push(double time, const cont::Vec& values) {
    if (t.size() >= 2 * kMaxHistory) {
      t.erase(t.begin(), t.begin() + static_cast<long>(kMaxHistory));
      for (auto& s : series) s.erase(s.begin(), s.begin() + static_cast<long>(kMaxHistory));
    }
    t.push_back(time);
    for (std::size_t i = 0; i < series.size(); ++i) series[i].push_back(values[static_cast<int>(i)]);
  }
};

json settled_json(const cont::Settled& s, bool with_values) {
  json j;
  j["kind"] = std::string(cont::to_string(s.kind));
  j["trend"] = s.kind == cont::SettleKind::transient ? json(std::string(cont::to_string(s.trend))) : json(nullptr);
  j["period"] = number_or_null(s.period);
  if (with_values) {
    j["min"] = number_or_null(s.min);
    j["max"] = number_or_null(s.max);
    j["mean"] = number_or_null(s.mean);
    j["crossings_per_period"] = s.crossings_per_period;
    j["window"] = {number_or_null(s.t_from), number_or_null(s.t_to)};
  }
  j["cycles"] = s.cycles;
  j["period_change"] = number_or_null(s.period_change);
  j["amplitude_change"] = number_or_null(s.amplitude_change);
  return j;
}

std::string describe(const cont::Settled& s, const std::string& tunit) {
  const std::string u = tunit == "-" ? "" : " " + tunit;
  switch (s.kind) {
    case cont::SettleKind::equilibrium: return "equilibrium";
    case cont::SettleKind::periodic:
      return fmt::format("periodic, period {:.7g}{} ({} cycles, spread {:.1e})", s.period, u, s.cycles,
                         std::max(s.period_change, s.amplitude_change));
    case cont::SettleKind::transient:
      return fmt::format("not settled ({}{})", cont::to_string(s.trend),
                         std::isfinite(s.period) ? fmt::format(", period about {:.5g}{}", s.period, u) : "");
  }
  return "?";
}

void write_manifest(const fs::path& dir, const CaseSpec& spec, const ModelInstance& model,
                    double dt_output, const std::vector<std::string>& argv) {
  toml::table root, mt, params;
  if (!spec.model.builtin.empty()) mt.insert("builtin", spec.model.builtin);
  else {
    toml::array states;
    for (const auto& s : model.state_names) states.push_back(s);
    mt.insert("states", states);
  }
  for (std::size_t i = 0; i < model.param_names.size(); ++i)
    params.insert(model.param_names[i], model.params[static_cast<int>(i)]);
  mt.insert("parameters", params);
  if (spec.model.builtin.empty()) {
    toml::table eqs;
    for (const auto& [s, e] : spec.model.equations) eqs.insert(s, e);
    mt.insert("equations", eqs);
    add_user_monitors_and_units(mt, spec.model);
  } else {
    toml::table opts;
    for (const auto& [k, v] : model.options) opts.insert(k, *toml::parse("v = " + v).get("v"));
    mt.insert("options", opts);
  }
  root.insert("model", mt);
  if (spec.has_continuation) {  // kept so the manifest still runs `aerobif diagram`
    const auto& c = spec.continuation;
    toml::table ct;
    ct.insert("parameter", c.parameter);
    ct.insert("range", toml::array{c.lo, c.hi});
    toml::table start;
    for (const auto& [n, x] : c.start) start.insert(n, x);
    if (!start.empty()) ct.insert("start", start);
    ct.insert("ds", c.settings.ds);
    ct.insert("ds_min", c.settings.ds_min);
    ct.insert("ds_max", c.settings.ds_max);
    ct.insert("max_points", c.settings.max_points);
    ct.insert("tolerance", c.settings.tolerance);
    root.insert("continuation", ct);
  }
  const SimulateSpec& sim = spec.simulate;
  toml::table st;
  st.insert("t_end", sim.t_end);
  st.insert("dt_output", dt_output);
  if (!sim.initial.empty()) {
    toml::table init;
    for (const auto& [n, x] : sim.initial) init.insert(n, x);
    st.insert("initial", init);
  }
  if (sim.perturb) st.insert("perturb", *sim.perturb);
  st.insert("rtol", sim.rtol);
  st.insert("atol", sim.atol);
  st.insert("method", sim.method);
  if (sim.max_step > 0) st.insert("max_step", sim.max_step);
  st.insert("max_steps", sim.max_steps);
  root.insert("simulate", st);
  root.insert("plot", plot_settings_table(spec.plot, model.default_measure));
  std::ostringstream os;
  os << "# Resolved case written by aerobif " << version() << " (commit " << git_commit() << ") on " << now_iso() << "\n";
  os << "# source: " << spec.path << "\n# command:";
  for (const auto& a : argv) os << ' ' << a;
  os << "\n# Re-run exactly this simulation with: aerobif simulate manifest.toml\n\n" << toml_text(root) << "\n";
  write_atomically(dir / "manifest.toml", os.str());
}

}  // namespace

int run_simulate(const SimulateOptions& opt) {
  const CaseSpec spec = read_case_file(opt.case_file, opt.set, CaseUse::simulate);
  const ModelInstance model = make_model(spec);
  if (const std::string bad = model.check_params(model.params); !bad.empty()) {
    const auto colon = bad.find(':');
    throw InputError(spec.path, "model.parameters." + bad.substr(0, colon),
                     colon == std::string::npos ? bad : bad.substr(colon + 2));
  }
  const SimulateSpec& sim = spec.simulate;
  const Start start = initial_state(spec, model);
  const int n = static_cast<int>(model.state_names.size());
  const int n_mon = static_cast<int>(model.monitor_names.size());
  // Built-in models are in SI units: time in seconds. User models carry no units.
  const std::string tunit = model.kind == "user" ? "-" : "s";

  cont::IntegrateOptions io;
  io.t_end = sim.t_end;
  io.dt_output = sim.dt_output > 0 ? sim.dt_output : sim.t_end / 2000.0;
  io.rtol = sim.rtol;
  io.atol = sim.atol;
  io.method = sim.method == "adams" ? cont::Method::adams : cont::Method::bdf;
  io.max_step = sim.max_step;
  io.max_steps = sim.max_steps;
  check_output_size(spec, io, 1 + n + n_mon);

  // The input is sound: from here on results are written as they come.
  const fs::path dir = opt.out_dir.empty() ? fs::path("runs") / (spec.name + "-simulate") : fs::path(opt.out_dir);
  // simulation.json is written once, at the end: while it is absent the run is going or was killed.
  const RunDirectoryLock lock(dir, {{"simulation.csv", "simulation.json", "simulation.png", "simulation.svg",
                                     "manifest.toml"}, {}},
                              opt.force, "--out", joined_command(opt.argv));
  write_manifest(dir, spec, model, io.dt_output, opt.argv);

  OutputFile csv(dir / "simulation.csv");
  csv << 't';
  for (const auto& s : model.state_names) csv << ',' << s;
  for (const auto& m : model.monitor_names) csv << ',' << m;
  csv << '\n';
  History history(static_cast<std::size_t>(n + n_mon));
  cont::Vec row(n + n_mon), mon, u(n);
  Progress progress(opt.quiet);
  const StopSignals stop_signals;  // Ctrl-C, SIGTERM, SIGHUP: stop at the next sample, "partial"
  const auto observer = [&](double t, cont::CVecRef state) {
    u = state;
    model.monitors(u, model.params, mon);
    row.head(n) = u;
    if (n_mon > 0) row.tail(n_mon) = mon;
    std::string line = fmt::format("{:.15g}", t);
    for (int i = 0; i < row.size(); ++i) line += fmt::format(",{:.15g}", row[i]);
    csv << line << '\n';
    csv.flush();
    history.push(t, row);
    progress.update(fmt::format("t = {:.6g} of {:.6g}{} ({:.0f} %)", t, io.t_end,
                                tunit == "-" ? "" : " " + tunit, 100.0 * t / io.t_end));
    return !stop_requested();
  };
  const auto t0 = std::chrono::steady_clock::now();
  const cont::IntegrateResult res = cont::integrate(*model.system, start.u0, model.params, io, observer);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  progress.finish();
  csv.close();

  // What the motion settled to (over the samples computed, also after a failure).
  cont::SettleOptions so;
  so.absolute_tolerance = 10.0 * sim.atol;  // smaller variations are integration noise
  std::vector<cont::Settled> per_state, per_monitor;
  for (int i = 0; i < n; ++i) per_state.push_back(cont::settle(history.t, history.series[static_cast<std::size_t>(i)], so));
  for (int i = 0; i < n_mon; ++i)
    per_monitor.push_back(cont::settle(history.t, history.series[static_cast<std::size_t>(n + i)], so));
  const cont::Settled overall = cont::combine(per_state);

  std::vector<std::string> warnings;
  const bool complete = res.ok();
  if (!complete) {
    const std::string why = res.status == cont::IntegrateStatus::stopped && stop_requested()
                                ? fmt::format("interrupted by {}", stop_signal_name())
                                : res.message;
    warnings.push_back(fmt::format("integration stopped early at t = {:.10g} of {:.10g} ({}): {}",
                                   res.t_reached, io.t_end, cont::to_string(res.status), why));
  }

  // A period resolved by few samples makes extremes and verdicts of harmonic-rich states unreliable.
  double shortest = INFINITY;
  for (const auto* group : {&per_state, &per_monitor})
    for (const cont::Settled& st : *group)
      if (st.kind != cont::SettleKind::equilibrium && std::isfinite(st.period)) shortest = std::min(shortest, st.period);
  if (std::isfinite(shortest) && shortest / io.dt_output < 20.0) {
    warnings.push_back(fmt::format("coarse output: {:.1f} samples per period {:.6g}; set simulate.dt_output "
                                   "<= {:.3g} (period/50) for reliable extremes and verdicts",
                                   shortest / io.dt_output, shortest, shortest / 50.0));
    fmt::print(stderr, "aerobif: warning: {}\n", warnings.back());
  }

  // Phase portrait: the two states that vary most over the analysed window (state order kept).
  std::vector<int> order(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
  auto range_of = [&](int i) {
    const cont::Settled& s = per_state[static_cast<std::size_t>(i)];
    const double r = s.max - s.min;
    return std::isfinite(r) ? r : 0.0;
  };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return range_of(a) > range_of(b); });
  json phase = json::array();
  if (n >= 2) {
    const int a = std::min(order[0], order[1]), b = std::max(order[0], order[1]);
    phase = {model.state_names[static_cast<std::size_t>(a)], model.state_names[static_cast<std::size_t>(b)]};
  }

  json doc;
  doc["case"] = spec.name;
  doc["model"] = model.kind;
  doc["states"] = model.state_names;
  doc["monitors"] = model.monitor_names;
  json units = json::object();
  units["t"] = tunit;
  for (const auto& s : model.param_names) units[s] = model.unit_of(s);
  for (const auto& s : model.state_names) units[s] = model.unit_of(s);
  for (const auto& m : model.monitor_names) units[m] = model.unit_of(m);
  doc["units"] = units;
  json params = json::object();
  for (std::size_t i = 0; i < model.param_names.size(); ++i)
    params[model.param_names[i]] = model.params[static_cast<int>(i)];
  doc["parameters"] = params;
  doc["status"] = complete ? "complete" : "partial";
  json integ;
  integ["method"] = std::string(cont::to_string(io.method));
  integ["rtol"] = io.rtol;
  integ["atol"] = io.atol;
  integ["t_end"] = io.t_end;
  integ["dt_output"] = io.dt_output;
  integ["max_step"] = io.max_step > 0 ? json(io.max_step) : json(nullptr);
  integ["max_steps"] = io.max_steps;
  integ["status"] = std::string(cont::to_string(res.status));
  integ["message"] = res.message;
  integ["t_reached"] = res.t_reached;
  integ["t_last_sample"] = res.t_last_sample;
  integ["samples"] = res.samples;
  put_integrate_stats(integ, res.stats);
  integ["jacobian"] = res.jacobian == cont::Derivative::exact ? "exact" : "finite_difference";
  integ["wall_time_s"] = wall;
  doc["integration"] = integ;
  json init;
  init["from"] = start.from_equilibrium ? "equilibrium" : "initial";
  init["u0"] = vec_json(start.u0);
  if (start.from_equilibrium) {
    init["equilibrium"] = vec_json(start.equilibrium);
    init["perturb"] = *sim.perturb;
    init["direction"] = vec_json(start.direction);
    init["eigenvalue"] = {start.eigenvalue.real(), start.eigenvalue.imag()};
    init["newton_iterations"] = start.newton_iterations;
  }
  doc["initial"] = init;
  doc["final"] = {{"t", res.t_reached}, {"u", vec_json(res.u_final)}};
  json settled = settled_json(overall, false);
  json js = json::object(), jm = json::object();
  for (int i = 0; i < n; ++i) js[model.state_names[static_cast<std::size_t>(i)]] = settled_json(per_state[static_cast<std::size_t>(i)], true);
  for (int i = 0; i < n_mon; ++i)
    jm[model.monitor_names[static_cast<std::size_t>(i)]] = settled_json(per_monitor[static_cast<std::size_t>(i)], true);
  settled["states"] = js;
  settled["monitors"] = jm;
  settled["cycle_tolerance"] = so.cycle_tolerance;
  doc["settled"] = settled;
  doc["default_measure"] = spec.plot.measure.empty() ? model.default_measure : spec.plot.measure;
  doc["plot_units"] = spec.plot.units;
  doc["phase"] = phase;
  doc["warnings"] = warnings;
  doc["aerobif_version"] = version();
  doc["aerobif_commit"] = git_commit();
  write_atomically(dir / "simulation.json", doc.dump(1));

  if (!opt.quiet) {
    fmt::print("simulation of {} to t = {:.6g}{} in {} ({:.2f} s, {} steps): {}\n", spec.name, res.t_reached,
               tunit == "-" ? "" : " " + tunit, dir.string(), wall, res.stats.steps, describe(overall, tunit));
    const std::string measure = doc["default_measure"];
    for (int i = 0; i < n + n_mon; ++i) {
      const std::string& name = i < n ? model.state_names[static_cast<std::size_t>(i)]
                                      : model.monitor_names[static_cast<std::size_t>(i - n)];
      if (name != measure) continue;
      const cont::Settled& s = i < n ? per_state[static_cast<std::size_t>(i)] : per_monitor[static_cast<std::size_t>(i - n)];
      const std::string unit = model.unit_of(name);
      fmt::print("  {}: min {:.7g} max {:.7g}{} over t = [{:.6g}, {:.6g}]\n", name, s.min, s.max,
                 unit == "-" ? "" : " " + unit, s.t_from, s.t_to);
    }
  }
  if (opt.plot) {
    const std::string warn = run_plot_script("plot_simulation.py", plot_script_args(dir.string(), spec.plot));
    if (!warn.empty()) {
      warnings.push_back(warn);
      fmt::print(stderr, "aerobif: warning: {}\n", warn);
    } else if (!opt.quiet) {
      fmt::print("  plot: {}\n", (dir / "simulation.png").string());
    }
  }
  if (!complete) {
    fmt::print(stderr, "aerobif: warning: {}\n", warnings.front());
    return exit_partial;
  }
  return exit_ok;
}

}  // namespace aerobif
