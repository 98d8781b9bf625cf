#include "aerobif/cmd_inspect.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>

#include "aerobif/input_error.hpp"
#include "aerobif/plotting.hpp"

namespace aerobif {
namespace fs = std::filesystem;

namespace {
nlohmann::json read_diagram(const std::string& run_dir) {
  const fs::path path = fs::path(run_dir) / "diagram.json";
  if (!fs::exists(path)) throw InputError(path.string(), "-", "no such file (not a run directory?)");
  std::ifstream in(path);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string(), "-", fmt::format("unreadable JSON: {}", e.what()));
  }
}
}  // namespace

int run_list(const std::string& run_dir) {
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
  if (doc.value("status", "") == "partial") fmt::print("(partial run)\n");
  return exit_ok;
}

int run_plot(const PlotOptions& opt) {
  read_diagram(opt.run_dir);  // fail early, with a clear message, on a wrong directory
  if (!opt.orbit.empty()) {
    const fs::path orbit = fs::path(opt.run_dir) / "orbits" / (opt.orbit + ".csv");
    if (!fs::exists(orbit))
      throw InputError(opt.run_dir, opt.orbit, "no orbit stored for this label (orbits are kept for labelled points of LCO branches)");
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
