#include "aerobif/campaigns/verify_context.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <fstream>

#include "aerobif/input/input_check.hpp"
#include "aerobif/input/input_error.hpp"
#include "aerobif/rundir/output_files.hpp"

namespace aerobif::verify {
namespace fs = std::filesystem;
using nlohmann::json;

json read_json_file(const fs::path& path) {
  if (!fs::exists(path)) throw InputError(path.string(), "-", "no such file (not a run directory?)");
  check_input_file(path, path.string(), "-", kMaxRunFileBytes);
  std::ifstream in(path);
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(path.string(), "-", fmt::format("unreadable JSON: {}", e.what()));
  }
}

Context open_run(const std::string& run_dir) {
  Context c;
  c.run_dir = run_dir;
  c.diagram_path = fs::path(c.run_dir) / "diagram.json";
  c.doc = read_json_file(c.diagram_path);
  c.manifest_path = fs::path(c.run_dir) / "manifest.toml";
  const fs::path& manifest = c.manifest_path;
  if (!fs::exists(manifest)) throw InputError(manifest.string(), "-", "no such file (the run directory has no resolved case)");
  c.spec = read_case_file(manifest.string());
  c.model = make_model(c.spec);
  const std::string where = c.diagram_path.string();
  try {
    c.pname = c.doc.at("parameter").get<std::string>();
    c.free = c.model.param_index(c.pname);
    if (c.free < 0) throw InputError(where, "parameter", fmt::format("'{}' is not a parameter of the manifest's model", c.pname));
    if (c.doc.at("states").get<std::vector<std::string>>() != c.model.state_names)
      throw InputError(where, "states", "do not match the states of the manifest's model");
    c.names.all = c.model.state_names;
    for (const auto& m : c.model.monitor_names) c.names.all.push_back(m);
    c.names.n = static_cast<int>(c.model.state_names.size());
    c.names.n_mon = static_cast<int>(c.model.monitor_names.size());
    const std::string dm = c.doc.value("default_measure", "");
    c.measure = std::find(c.names.all.begin(), c.names.all.end(), dm) != c.names.all.end() ? dm : "";
  } catch (const json::exception& e) {
    throw InputError(where, "-", fmt::format("unexpected content: {}", e.what()));
  }
  return c;
}

/// "b = 2.5" with the unit when there is one.
std::string param_text(const Context& c, double p) {
  const std::string u = c.model.unit_of(c.pname);
  return fmt::format("{} = {:.10g}{}", c.pname, p, u == "-" ? "" : " " + u);
}

}  // namespace aerobif::verify
