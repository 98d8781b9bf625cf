#include "aerobif/campaigns/lco_from_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <toml++/toml.h>

#include <cont/po/collocation.hpp>
#include <cont/po/floquet.hpp>
#include <cont/po/periodic_problem.hpp>

#include "aerobif/input/input_check.hpp"
#include "aerobif/input/input_error.hpp"

namespace aerobif {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

/// simulation.csv of `aerobif simulate` is at most 1 GiB (cmd_simulate refuses larger outputs).
constexpr std::uintmax_t kMaxSimulationCsvBytes = std::uintmax_t{1} << 30;

json read_json(const fs::path& path) {
  if (!fs::exists(path)) throw InputError(path.string(), "-", "no such file (not a run directory of aerobif simulate?)");
  check_input_file(path, path.string(), "-", kMaxRunFileBytes);
  try {
    std::ifstream in(path);
    return json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(path.string(), "-", fmt::format("unreadable JSON: {}", e.what()));
  }
}

/// Two values of one parameter are the same when they agree to round-off of their decimal form.
bool same_value(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max({1.0, std::abs(a), std::abs(b)}); }

/// The simulation's model, states and parameters against the case's (all but the free parameter).
void check_fits_case(const json& doc, const std::string& file, const ModelInstance& model, int free,
                     const CaseSpec& spec, const fs::path& run) {
  const std::string kind = doc.value("model", "");
  if (kind != model.kind)
    throw InputError(file, "model", fmt::format("the simulation is of model '{}', the case of '{}'", kind, model.kind));
  if (!doc.contains("states") || doc["states"] != json(model.state_names))
    throw InputError(file, "states",
                     fmt::format("the simulation's states {} are not the case's {}",
                                 doc.contains("states") ? doc["states"].dump() : "(none)", json(model.state_names).dump()));
  const json& params = doc.contains("parameters") ? doc["parameters"] : json::object();
  for (std::size_t i = 0; i < model.param_names.size(); ++i) {
    const std::string& name = model.param_names[i];
    if (!params.contains(name) || !params[name].is_number())
      throw InputError(file, "parameters." + name, "missing (the simulation is of another model)");
    if (static_cast<int>(i) == free) continue;
    const double sim = params[name].get<double>(), here = model.params[static_cast<int>(i)];
    if (!same_value(sim, here))
      throw InputError(file, "parameters." + name,
                       fmt::format("{:.10g} in the simulation, {:.10g} in the case (simulate with the case's "
                                   "parameters, or --set {}={:.10g} here)", sim, here, name, sim));
  }
  // The equations (user models) or options (built-in ones) as the simulation's manifest resolved them.
  const fs::path manifest = run / "manifest.toml";
  if (!fs::exists(manifest)) return;
  check_input_file(manifest, manifest.string(), "-", kMaxRunFileBytes);
  toml::table m;
  try {
    m = toml::parse_file(manifest.string());
  } catch (const toml::parse_error& e) {
    throw InputError(manifest.string(), "-", fmt::format("malformed TOML: {}", e.description()));
  }
  if (spec.model.builtin.empty()) {
    for (const auto& [state, rhs] : spec.model.equations) {
      const auto* saved = m.at_path("model.equations." + state).as_string();
      if (!saved || saved->get() != rhs)
        throw InputError(manifest.string(), "model.equations." + state,
                         fmt::format("the simulation integrated '{}', the case has '{}'",
                                     saved ? saved->get() : std::string("(none)"), rhs));
    }
  } else {
    for (const auto& [name, text] : model.options) {
      const toml::node* saved = m.at_path("model.options." + name).node();
      const toml::table here = toml::parse("v = " + text);
      std::ostringstream a, b;
      if (saved) saved->visit([&](auto&& x) { a << x; });
      here.get("v")->visit([&](auto&& x) { b << x; });
      if (!saved || a.str() != b.str())
        throw InputError(manifest.string(), "model.options." + name,
                         fmt::format("{} in the simulation, {} in the case", saved ? a.str() : "(not given)", b.str()));
    }
  }
}

/// The samples of simulation.csv (t, then the states) over its last `span` of time.
struct Samples {
  std::vector<double> t;
  std::vector<cont::Vec> u;
};

Samples read_tail(const fs::path& path, int n_states, double span) {
  if (!fs::exists(path)) throw InputError(path.string(), "-", "no such file (the simulation's time series)");
  check_input_file(path, path.string(), "-", kMaxSimulationCsvBytes);
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line) || line.rfind("t,", 0) != 0)
    throw InputError(path.string(), "line 1", "expected the header t,STATE,...");
  std::deque<std::pair<double, cont::Vec>> rows;
  long number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    const char* s = line.c_str();
    char* end = nullptr;
    const double t = std::strtod(s, &end);
    cont::Vec u(n_states);
    bool ok = end != s && std::isfinite(t);
    for (int i = 0; i < n_states && ok; ++i) {
      if (*end != ',') {
        ok = false;
        break;
      }
      s = end + 1;
      u[i] = std::strtod(s, &end);
      ok = end != s && std::isfinite(u[i]);
    }
    if (!ok)
      throw InputError(path.string(), fmt::format("line {}", number),
                       fmt::format("expected t and {} finite state values", n_states));
    if (!rows.empty() && !(t > rows.back().first))
      throw InputError(path.string(), fmt::format("line {}", number), "times must increase");
    rows.emplace_back(t, std::move(u));
    while (rows.size() > 8 && rows.front().first < t - span) rows.pop_front();
  }
  Samples out;
  for (auto& [t, u] : rows) {
    out.t.push_back(t);
    out.u.push_back(std::move(u));
  }
  return out;
}

/// u(t) by the cubic through the four samples around t (error O(dt⁴), as the period's crossings).
cont::Vec interpolate(const Samples& s, double t) {
  const auto n = static_cast<long>(s.t.size());
  long i = std::upper_bound(s.t.begin(), s.t.end(), t) - s.t.begin() - 2;
  i = std::clamp(i, 0L, std::max(0L, n - 4));
  const long last = std::min(n, i + 4);
  cont::Vec u = cont::Vec::Zero(s.u.front().size());
  for (long a = i; a < last; ++a) {
    double w = 1.0;
    for (long b = i; b < last; ++b)
      if (b != a) w *= (t - s.t[b]) / (s.t[a] - s.t[b]);
    u += w * s.u[a];
  }
  return u;
}

}  // namespace

bool is_simulation_run(const std::string& path) {
  std::error_code ec;
  return fs::is_directory(path, ec) && fs::exists(fs::path(path) / "simulation.json", ec);
}

SimulatedCycle cycle_from_simulation(const std::string& run_dir, const ModelInstance& model, int free,
                                     const CaseSpec& spec) {
  SimulatedCycle out;
  out.run_dir = run_dir;
  const fs::path run(run_dir);
  const std::string file = (run / "simulation.json").string();
  const json doc = read_json(run / "simulation.json");
  check_fits_case(doc, file, model, free, spec, run);

  // What the motion settled to (cont::settle over every state, combined).
  const json settled = doc.contains("settled") ? doc["settled"] : json::object();
  const std::string kind = settled.value("kind", "");
  if (kind == "equilibrium")
    throw InputError(file, "settled.kind",
                     "the simulation settled onto an equilibrium: no cycle to start from (simulate where the "
                     "motion oscillates, or start the LCO branch from a Hopf point)");
  if (kind != "periodic") {
    const std::string trend = settled.contains("trend") && settled["trend"].is_string() ? settled["trend"].get<std::string>() : "";
    throw InputError(file, "settled.kind",
                     fmt::format("the simulation did not settle onto a cycle ({}{}): simulate longer (simulate.t_end) "
                                 "or from nearer the cycle (simulate.initial)",
                                 kind.empty() ? "no verdict" : kind, trend.empty() ? "" : ", " + trend));
  }
  if (!settled.contains("period") || !settled["period"].is_number() || !(settled["period"].get<double>() > 0))
    throw InputError(file, "settled.period", "missing or not a positive number");
  const double T = settled["period"].get<double>();
  out.simulated_period = T;
  const double p = doc["parameters"][model.param_names[static_cast<std::size_t>(free)]].get<double>();
  const cont::po::PeriodicSettings ps = periodic_settings(spec, T);
  if (p < ps.p_min || p > ps.p_max)
    throw InputError(file, "parameters." + model.param_names[static_cast<std::size_t>(free)],
                     fmt::format("{:.10g} lies outside the periodic range [{:.10g}, {:.10g}] of the case", p, ps.p_min,
                                 ps.p_max));

  // One period of samples, the last one: resampled at the collocation nodes.
  const int n = static_cast<int>(model.state_names.size());
  const Samples s = read_tail(run / "simulation.csv", n, 1.5 * T);
  const fs::path csv = run / "simulation.csv";
  if (s.t.size() < 8 || s.t.back() - s.t.front() < T)
    throw InputError(csv.string(), "-", fmt::format("holds less than one period ({:.6g}) of samples", T));
  const double t0 = s.t.back() - T;
  const auto first = std::lower_bound(s.t.begin(), s.t.end(), t0);
  out.samples_per_period = static_cast<double>(s.t.end() - first);
  cont::po::Orbit o;
  o.mesh = cont::po::uniform_mesh(ps.ntst);
  o.m = ps.ncol;
  o.U.resize(n, ps.ntst * ps.ncol + 1);
  for (int c = 0; c < o.nodes(); ++c) {
    const int j = std::min(c / o.m, ps.ntst - 1);
    const double tau = c == o.nodes() - 1 ? 1.0 : o.mesh[j] + (c - j * o.m) * o.h(j) / o.m;
    o.U.col(c) = interpolate(s, t0 + tau * T);
  }
  o.T = T;
  o.p = p;
  const double amplitude = (o.U.rowwise().maxCoeff() - o.U.rowwise().minCoeff()).maxCoeff();

  // Newton at the simulated parameter: the pseudo-arclength row with tangent (0, 0, 1) fixes p.
  cont::Vec params = model.params;
  params[free] = p;
  const cont::po::PeriodicProblem prob(model.system, params, free, ps.ncol);
  cont::po::Orbit along_p = o;
  along_p.U.setZero();
  along_p.T = 0.0;
  along_p.p = 1.0;
  const cont::po::Orbit guess = o;
  const cont::po::CorrectorResult r = prob.correct(o, guess, guess, along_p, ps.corrector);
  if (!r.converged)
    throw InputError(csv.string(), "-",
                     fmt::format("Newton on the collocation orbit from the simulated cycle does not converge ({}): "
                                 "the samples may resolve the period too coarsely ({:.0f} per period: lower "
                                 "simulate.dt_output) or the mesh the orbit (raise continuation.periodic.ntst = {})",
                                 r.reason, out.samples_per_period, ps.ntst));
  out.newton_iterations = r.iterations;
  const double corrected = (o.U.rowwise().maxCoeff() - o.U.rowwise().minCoeff()).maxCoeff();
  if (!(corrected > 1e-3 * amplitude))
    throw InputError(csv.string(), "-",
                     fmt::format("Newton from the simulated cycle (amplitude {:.3g}) converged onto the equilibrium "
                                 "(amplitude {:.3g}): the simulation is too far from a cycle", amplitude, corrected));
  if (std::abs(o.T - T) > 1e-2 * T)
    out.warnings.push_back(fmt::format(
        "the corrected period {:.10g} differs from the simulated {:.10g} by {:.2g} % (more than sampling explains): "
        "Newton may have found another cycle", o.T, T, 100 * std::abs(o.T - T) / T));
  cont::po::Orbit tangent;
  cont::po::FloquetResult fl;
  if (prob.tangent_and_floquet(o, o, along_p, tangent, fl) && fl.ok) {
    const int unstable = cont::po::count_unstable_multipliers(fl, ps.floquet_tolerance);
    if (unstable > 0)
      out.warnings.push_back(fmt::format(
          "the cycle corrected from the simulation has {} unstable multiplier{}: a simulation settles onto stable "
          "cycles, so Newton may have found another one (or the mesh is too coarse)", unstable, unstable == 1 ? "" : "s"));
  }
  out.orbit = std::move(o);
  return out;
}

std::vector<cont::po::PeriodicBranch> run_lco_from_simulation(const ModelInstance& model, int free,
                                                              const CaseSpec& spec,
                                                              const SimulatedCycle& cycle,
                                                              cont::Labeler& labels, int first_id,
                                                              const LcoObserver& observer) {
  // The first row is the simulated cycle itself: no label of its own (it is no special point).
  return run_lco_from_orbit(model, free, spec, cycle.orbit, cycle.run_dir, cont::PointType::EP, labels, first_id,
                            observer, /*label_first_row=*/false);
}

}  // namespace aerobif
