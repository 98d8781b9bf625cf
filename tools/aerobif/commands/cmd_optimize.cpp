// `aerobif optimize`: see cmd_optimize.hpp.
#include "aerobif/commands/cmd_optimize.hpp"

#include <chrono>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <toml++/toml.h>

#include "aerobif/input/case_file.hpp"
#include "aerobif/input/input_error.hpp"
#include "aerobif/model_adapters/model_registry.hpp"
#include "aerobif/campaigns/optimize_ipopt.hpp"
#include "aerobif/campaigns/optimize_nlopt.hpp"
#include "aerobif/campaigns/optimize_problem.hpp"
#include "aerobif/rundir/output_files.hpp"
#include "aerobif/input/plot_settings.hpp"
#include "aerobif/rundir/plotting.hpp"
#include "aerobif/rundir/progress.hpp"
#include "aerobif/rundir/run_directory.hpp"
#include "aerobif/rundir/run_directory_lock.hpp"
#include "aerobif/rundir/stop_signals.hpp"
#include "aerobif/version.hpp"

namespace aerobif {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;


std::string csv_number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : ""; }  // shortest round-trip

json named(const std::vector<std::string>& names, const cont::Vec& v) {
  json j = json::object();
  for (std::size_t i = 0; i < names.size(); ++i)
    j[names[i]] = static_cast<int>(i) < v.size() ? number_or_null(v[static_cast<int>(i)]) : json(nullptr);
  return j;
}

json evaluation_json(const FlutterDesign& d, const DesignEvaluation& ev) {
  json j = {{"evaluation", ev.index},
            {"iteration", ev.iteration},
            {"design", named(d.names(), ev.theta)},
            {"ok", ev.ok},
            {"source", ev.source},
            {"flutter", number_or_null(ev.flutter)},
            {"omega", number_or_null(ev.omega)},
            {"l1", number_or_null(ev.l1)},
            {"cost", number_or_null(ev.cost)},
            {"objective", number_or_null(ev.objective)},
            {"constraints", json::object()},
            {"feasible", ev.feasible},
            {"newton_iterations", ev.newton_iterations},
            {"seconds", ev.seconds}};
  for (int i = 0; i < d.n_constraints(); ++i)
    j["constraints"][d.constraint_names()[static_cast<std::size_t>(i)]] =
        number_or_null(ev.constraints[static_cast<std::size_t>(i)]);
  if (!ev.note.empty()) j["note"] = ev.note;
  return j;
}

std::string design_text(const FlutterDesign& d, const cont::Vec& theta) {
  std::string s;
  for (int k = 0; k < d.n(); ++k)
    s += fmt::format("{}{} = {:.8g}", k ? ", " : "", d.names()[static_cast<std::size_t>(k)], theta[k]);
  return s;
}

/// The [optimize] table as resolved (every default filled in), for manifest.toml.
toml::table optimize_table(const FlutterDesign& d, const OptimizeSpec& o) {
  toml::table t;
  t.insert("objective", o.objective);
  t.insert("method", o.method);
  if (!o.cost.empty()) t.insert("cost", o.cost);
  if (o.v_required) t.insert("v_required", *o.v_required);
  t.insert("supercritical", o.supercritical);
  if (o.supercritical) t.insert("l1_max", o.l1_max);
  t.insert("max_evaluations", o.max_evaluations);
  t.insert("tolerance", o.tolerance);
  t.insert("l1_fd_step", o.l1_fd_step);
  toml::table design;
  for (int k = 0; k < d.n(); ++k) {
    toml::table e;
    e.insert("bounds", toml::array{d.lower()[k], d.upper()[k]});
    e.insert("start", d.start()[k]);
    design.insert(d.names()[static_cast<std::size_t>(k)], e);
  }
  t.insert("design", design);
  return t;
}

}  // namespace

int run_optimize(const OptimizeOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const CaseSpec spec = read_case_file(opt.case_file, opt.set, CaseUse::optimize);
  const OptimizeSpec& os = spec.optimize;
  FlutterDesign design(spec, make_model(spec));
  const ModelInstance& model = design.model();
  const std::string fp = design.flutter_parameter();
  const std::string fu = model.unit_of(fp);

  // The start design must have a flutter point: without one there is nothing to optimise.
  const DesignEvaluation& start = design.evaluate(design.to_x(design.start()));
  if (!start.ok)
    throw InputError(spec.path, "optimize.design", "no flutter point at the start design: " + start.note);

  // The input is sound: from here on results are written as they come.
  const fs::path dir = opt.out_dir.empty() ? fs::path("runs") / (spec.name + "-optimize") : fs::path(opt.out_dir);
  // optimize.json is written once, at the end: while it is absent the run is going or was killed
  // (history.csv holds every evaluation so far).
  const RunDirectoryLock lock(dir, {{"history.csv", "optimize.json", "optimize.png", "optimize.svg", "manifest.toml"}, {}},
                              opt.force, "--out", joined_command(opt.argv));
  {
    std::ostringstream m;
    m << "# Resolved case written by aerobif " << version() << " (commit " << git_commit() << ") on " << now_iso() << "\n# source: " << spec.path
      << "\n# command:";
    for (const auto& a : opt.argv) m << ' ' << a;
    m << "\n# Re-run exactly this optimisation with: aerobif optimize manifest.toml\n\n"
      << resolved_case_text(spec, model) << "\n\n";
    toml::table root;
    root.insert("optimize", optimize_table(design, os));
    m << toml_text(root) << "\n";
    write_atomically(dir / "manifest.toml", m.str());
  }
  OutputFile csv(dir / "history.csv");
  csv << "evaluation,iteration";
  for (const auto& n : design.names()) csv << ',' << n;
  csv << ",flutter,omega,l1,cost,objective";
  for (const auto& c : design.constraint_names()) csv << ",c_" << c;
  csv << ",feasible,ok,source,newton_iterations,seconds\n";
  auto write_row = [&](const DesignEvaluation& ev) {
    csv << ev.index << ',' << ev.iteration;
    for (int k = 0; k < design.n(); ++k) csv << ',' << csv_number(ev.theta[k]);
    csv << ',' << csv_number(ev.flutter) << ',' << csv_number(ev.omega) << ',' << csv_number(ev.l1) << ','
        << csv_number(ev.cost) << ',' << csv_number(ev.objective);
    for (double c : ev.constraints) csv << ',' << csv_number(c);
    csv << ',' << (ev.feasible ? 1 : 0) << ',' << (ev.ok ? 1 : 0) << ',' << ev.source << ',' << ev.newton_iterations
        << ',' << fmt::format("{:.6g}", ev.seconds) << '\n';
    csv.flush();
  };
  write_row(start);

  Progress progress(opt.quiet);
  design.on_evaluation = [&](const DesignEvaluation& ev) {
    write_row(ev);
    progress.update(fmt::format("evaluation {}: {}: {} = {:.8g} {}", ev.index, design_text(design, ev.theta), fp,
                                ev.flutter, fu));
  };
  const StopSignals stop_signals;  // Ctrl-C, SIGTERM, SIGHUP: stop after this evaluation, "partial"
  design.interrupted = [] { return stop_requested(); };
  const OptimizeOutcome out = os.method == "ipopt" ? run_ipopt(design, os) : run_nlopt(design, os);
  progress.finish();

  DesignEvaluation& fin = design.evaluate(out.x);
  if (fin.ok) design.gradients(fin);  // sensitivities at the result, for the report
  design.on_evaluation = nullptr;
  csv.close();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const bool complete = out.converged && fin.ok && fin.feasible;

  json doc;
  doc["case"] = spec.name;
  doc["case_file"] = spec.path;
  doc["command"] = json(opt.argv);
  doc["date"] = now_iso();
  doc["method"] = os.method;
  doc["algorithm"] = os.method == "ipopt" ? "Ipopt (interior point, L-BFGS Hessian; Hopf sensitivities)"
                     : os.method == "cobyla" ? "NLopt LN_COBYLA"
                     : design.n_constraints() > 0 ? "NLopt AUGLAG with LN_BOBYQA"
                                                  : "NLopt LN_BOBYQA";
  doc["objective"] = os.objective;
  if (!os.cost.empty()) doc["cost"] = os.cost;
  doc["flutter_parameter"] = fp;
  doc["v_required"] = os.v_required ? json(*os.v_required) : json(nullptr);
  doc["supercritical"] = os.supercritical;
  doc["l1_max"] = os.l1_max;
  doc["units"] = json::object();
  doc["units"][fp] = fu;
  for (const auto& n : design.names()) doc["units"][n] = model.unit_of(n);
  doc["design_parameters"] = json::array();
  for (int k = 0; k < design.n(); ++k)
    doc["design_parameters"].push_back({{"name", design.names()[static_cast<std::size_t>(k)]},
                                        {"lower", design.lower()[k]},
                                        {"upper", design.upper()[k]},
                                        {"start", design.start()[k]}});
  doc["constraints"] = json::array();
  if (os.v_required) doc["constraints"].push_back({{"name", "flutter"}, {"definition", fmt::format("{} - {} <= 0 ({} >= {})", *os.v_required, fp, fp, *os.v_required)}});
  if (os.supercritical) doc["constraints"].push_back({{"name", "l1"}, {"definition", fmt::format("l1 - {} <= 0", os.l1_max)}});
  doc["settings"] = {{"max_evaluations", os.max_evaluations}, {"tolerance", os.tolerance},
                     {"l1_fd_step", os.l1_fd_step}, {"continuation_range", {spec.continuation.lo, spec.continuation.hi}}};
  doc["history"] = json::array();
  for (const auto& ev : design.history()) doc["history"].push_back(evaluation_json(design, ev));
  json res = evaluation_json(design, fin);
  res["status"] = out.status;
  res["message"] = out.message;
  res["converged"] = out.converged;
  res["iterations"] = out.iterations;
  res["evaluations"] = static_cast<int>(design.history().size());
  res["hopf_solves"] = design.hopf_solves();
  res["diagram_runs"] = design.diagram_runs();
  res["seconds"] = seconds;
  if (fin.has_gradient) {
    res["sensitivities"] = {{"d_flutter", named(design.names(), fin.d_flutter)},
                            {"d_omega", named(design.names(), fin.d_omega)}};
    if (fin.d_l1.size()) res["sensitivities"]["d_l1"] = named(design.names(), fin.d_l1);
    if (!os.cost.empty()) res["sensitivities"]["d_cost"] = named(design.names(), fin.d_cost);
  }
  doc["start"] = evaluation_json(design, design.history().front());
  doc["result"] = res;
  doc["status"] = complete ? "converged" : "partial";
  doc["aerobif_version"] = version();
  doc["aerobif_commit"] = git_commit();
  write_atomically(dir / "optimize.json", doc.dump(1));

  std::vector<std::string> warnings;
  if (!out.converged) warnings.push_back(out.message);
  else if (!fin.feasible) warnings.push_back("the result violates a constraint (see optimize.json: constraints)");
  if (!opt.quiet) {
    fmt::print("optimize {} ({}, {}): {} after {} evaluations, {} iterations ({:.2f} s) -> {}\n", spec.name, os.method,
               os.objective, out.message, design.history().size(), out.iterations, seconds, dir.string());
    const DesignEvaluation& s0 = design.history().front();
    for (const auto& [what, ev] : {std::pair{"start", &s0}, std::pair{"result", static_cast<const DesignEvaluation*>(&fin)}})
      fmt::print("  {:<7} {}: {} = {:.10g} {}, omega = {:.7g}, l1 = {:.5g}{}{}\n", what,
                 design_text(design, ev->theta), fp, ev->flutter, fu, ev->omega, ev->l1,
                 os.cost.empty() ? "" : fmt::format(", cost = {:.10g}", ev->cost), ev->feasible ? "" : " [infeasible]");
  }
  if (opt.plot) {
    const std::string warn = run_plot_script("plot_optimize.py", plot_script_args(dir.string(), spec.plot, false));
    if (!warn.empty()) fmt::print(stderr, "aerobif: warning: {}\n", warn);
    else if (!opt.quiet) fmt::print("  plot: {}\n", (dir / "optimize.png").string());
  }
  for (const auto& w : warnings) fmt::print(stderr, "aerobif: warning: {}\n", w);
  return complete ? exit_ok : exit_partial;
}

}  // namespace aerobif
