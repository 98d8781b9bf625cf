#include "aerobif/commands/cmd_inspect.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>

#include "aerobif/rundir/diagram_shape.hpp"
#include "aerobif/input/input_check.hpp"
#include "aerobif/input/input_error.hpp"
#include "aerobif/rundir/plotting.hpp"
#include "aerobif/rundir/run_directory_lock.hpp"

namespace aerobif {
namespace fs = std::filesystem;

namespace {
/// RUN_DIR/diagram.json, checked to have the shape list and plot read (`measure`: see
/// check_diagram_shape).
nlohmann::json read_diagram(const std::string& run_dir, const std::string& measure = "") {
  const fs::path path = fs::path(run_dir) / "diagram.json";
  if (!fs::exists(path)) throw InputError(path.string(), "-", "no such file (not a run directory?)");
  check_input_file(path, path.string(), "-", kMaxRunFileBytes);
  std::ifstream in(path);
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string(), "-", fmt::format("unreadable JSON: {}", e.what()));
  }
  check_diagram_shape(doc, path.string(), measure);
  return doc;
}

/// What a run's "status" means for its reader; "" for a complete run. "running" is told apart by
/// the directory's lock: held by a live process, or left by one that was killed or crashed.
std::string status_note(const nlohmann::json& doc, const std::string& run_dir) {
  const std::string st = doc.value("status", "partial");
  if (st == "complete") return "";
  if (st == "running")
    return run_in_progress(run_dir)
               ? "(run still going: what is listed is from the branches that have ended)"
               : "(run ended without finishing, killed or crashed: what is listed is from the branches that had ended)";
  return fmt::format("({} run)", st);
}

/// A sweep directory (sweep.json, no diagram.json): `aerobif sweep` wrote it.
bool is_sweep(const std::string& run_dir) {
  return !fs::exists(fs::path(run_dir) / "diagram.json") && fs::exists(fs::path(run_dir) / "sweep.json");
}

/// RUN_DIR/sweep.json, checked to have the shape list and plot read.
nlohmann::json read_sweep(const std::string& run_dir) {
  const fs::path path = fs::path(run_dir) / "sweep.json";
  check_input_file(path, path.string(), "-", kMaxRunFileBytes);
  std::ifstream in(path);
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string(), "-", fmt::format("unreadable JSON: {}", e.what()));
  }
  check_sweep_shape(doc, path.string());
  return doc;
}

/// `aerobif list` of a sweep: the codimension-2 points of every curve.
int list_sweep(const std::string& run_dir) {
  const nlohmann::json doc = read_sweep(run_dir);
  const auto& pn = doc.at("parameters");
  fmt::print("{:<7} {:<6} {:<4} {:>5} {:>18} {:>18}  {}\n", "member", "label", "type", "curve",
             pn[0].get<std::string>(), pn[1].get<std::string>(), "status");
  auto list = [](const nlohmann::json& curves, const std::string& member) {
    for (const auto& c : curves)
      for (const auto& sp : c.at("special"))
        fmt::print("{:<7} {:<6} {:<4} {:>5} {:>18.12g} {:>18.12g}  {}\n", member, sp.at("label").get<std::string>(),
                   sp.at("type").get<std::string>(), c.at("id").get<int>(), sp.at("p")[0].get<double>(),
                   sp.at("p")[1].get<double>(), sp.value("located", ""));
  };
  if (doc.contains("members"))
    for (const auto& m : doc["members"]) list(m.at("curves"), std::to_string(m.at("index").get<int>()));
  else
    list(doc.at("curves"), "-");
  if (const std::string note = status_note(doc, run_dir); !note.empty()) fmt::print("{}\n", note);
  return exit_ok;
}

}  // namespace

int run_list(const std::string& run_dir) {
  if (is_sweep(run_dir)) return list_sweep(run_dir);
  const nlohmann::json doc = read_diagram(run_dir);
  const std::string pname = doc.at("parameter").get<std::string>();
  fmt::print("{:<6} {:<4} {:>6} {:>18} {:>14} {:>12}  {}\n", "label", "type", "branch", pname,
             "omega", "l1", "status");
  for (const auto& br : doc.at("branches"))
    for (const auto& sp : br.at("special")) {
      auto num = [&](const char* k) {
        return sp.contains(k) && sp[k].is_number() ? fmt::format("{:.8g}", sp[k].get<double>()) : std::string("");
      };
      fmt::print("{:<6} {:<4} {:>6} {:>18.12g} {:>14} {:>12}  {}{}\n", sp.at("label").get<std::string>(),
                 sp.at("type").get<std::string>(), br.at("id").get<int>(), sp.at("p").get<double>(),
                 num("omega"), num("l1"), sp.value("located", ""),
                 sp.contains("criticality") ? " " + sp["criticality"].get<std::string>() : "");
    }
  if (const std::string note = status_note(doc, run_dir); !note.empty()) fmt::print("{}\n", note);
  return exit_ok;
}

int run_plot(const PlotOptions& opt) {
  if (is_sweep(opt.run_dir)) {  // a sweep: the curves in the parameter plane
    read_sweep(opt.run_dir);  // fail early, with a clear message, on a file of another shape
    std::vector<std::string> args{opt.run_dir};
    if (!opt.units.empty()) args.insert(args.end(), {"--units", opt.units});
    const std::string warn = run_plot_script("plot_sweep.py", args);
    if (!warn.empty()) {
      fmt::print(stderr, "aerobif: {}\n", warn);
      return exit_internal;
    }
    fmt::print("{}\n", (fs::path(opt.run_dir) / "sweep.png").string());
    return exit_ok;
  }
  // Fail early, with a clear message, on a wrong directory, a file of another shape or an unknown
  // --measure.
  read_diagram(opt.run_dir, opt.measure);
  if (!opt.orbit.empty()) {
    if (opt.measure == "norm")
      throw InputError("--measure", opt.measure, "not drawn with --orbit (give a state or a monitor)");
    const fs::path orbit = fs::path(opt.run_dir) / "orbits" / (opt.orbit + ".csv");
    if (!fs::exists(orbit))
      throw InputError(opt.run_dir, opt.orbit, "no orbit stored for this label (orbits are kept for labelled points of LCO branches)");
    check_input_file(orbit, orbit.string(), "-", kMaxRunFileBytes);
    std::vector<std::string> args{opt.run_dir, opt.orbit};
    if (!opt.measure.empty()) args.insert(args.end(), {"--measure", opt.measure});
    const std::string warn = run_plot_script("plot_orbit.py", args);
    if (!warn.empty()) {
      fmt::print(stderr, "aerobif: {}\n", warn);
      return exit_internal;
    }
    fmt::print("{}\n", (fs::path(opt.run_dir) / ("orbit_" + opt.orbit + ".png")).string());
    return exit_ok;
  }
  std::vector<std::string> args{opt.run_dir};
  if (!opt.measure.empty()) args.insert(args.end(), {"--measure", opt.measure});
  if (!opt.units.empty()) args.insert(args.end(), {"--units", opt.units});
  const std::string warn = run_plot_script("plot_diagram.py", args);
  if (!warn.empty()) {
    fmt::print(stderr, "aerobif: {}\n", warn);
    return exit_internal;
  }
  fmt::print("{}\n", (fs::path(opt.run_dir) / "diagram.png").string());
  return exit_ok;
}

}  // namespace aerobif
