#include "aerobif/rundir/restart.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>

#include "aerobif/input/input_check.hpp"
#include "aerobif/input/input_error.hpp"

namespace aerobif {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
std::optional<cont::PointType> type_of(const std::string& s) {
  using T = cont::PointType;
  for (T t : {T::EP, T::UZ, T::LP, T::HB, T::BP, T::LPC, T::PD, T::NS, T::BT, T::CP, T::GH, T::ZH, T::HH})
    if (cont::to_string(t) == s) return t;
  return std::nullopt;
}

cont::Vec vec_of(const json& a) {
  cont::Vec v(static_cast<int>(a.size()));
  for (std::size_t i = 0; i < a.size(); ++i) v[static_cast<int>(i)] = a[i].is_number() ? a[i].get<double>() : std::nan("");
  return v;
}
}  // namespace

/// read_restart_point, with the JSON errors of a diagram.json of unexpected shape still thrown.
static RestartPoint read_saved_point(const std::string& from, const ModelInstance& model,
                                     const std::string& parameter) {
  RestartPoint rp;
  // A run directory without a label: say which label is wanted (a simulation run is read elsewhere).
  std::error_code ec;
  if (fs::is_directory(from, ec)) {
    const fs::path dir(from);
    const std::string example = (dir / (fs::exists(dir / "diagram.json", ec) ? "HB1" : "LABEL")).string();
    throw InputError("--from", from,
                     fs::exists(dir / "diagram.json", ec)
                         ? fmt::format("a diagram run: give one of its labels (aerobif list {}), e.g. {}", from, example)
                         : "neither a simulation run (no simulation.json) nor RUN_DIR/LABEL of a diagram run");
  }
  const auto slash = from.find_last_of('/');
  if (slash == std::string::npos || slash + 1 == from.size())
    throw InputError("--from", from, "expected RUN_DIR/LABEL, e.g. runs/hgw-fig7a/HB1");
  rp.run_dir = from.substr(0, slash);
  rp.label = from.substr(slash + 1);
  const fs::path path = fs::path(rp.run_dir) / "diagram.json";
  if (!fs::exists(path, ec) && !fs::exists(from, ec))
    throw InputError("--from", from,
                     fmt::format("no such run: neither a simulation run {} nor a diagram run {} (with diagram.json)",
                                 from, rp.run_dir));
  if (!fs::exists(path)) throw InputError(path.string(), "-", "no such file (not a run directory?)");
  check_input_file(path, path.string(), "-", kMaxRunFileBytes);
  json doc;
  try {
    std::ifstream in(path);
    doc = json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(path.string(), "-", fmt::format("unreadable JSON: {}", e.what()));
  }
  if (doc.value("parameter", "") != parameter)
    throw InputError("--from", from,
                     fmt::format("the run continued '{}', this case continues '{}'", doc.value("parameter", ""), parameter));
  const json* found = nullptr;
  std::string kind;
  for (const json& br : doc.at("branches"))
    for (const json& sp : br.at("special")) {
      const std::string label = sp.value("label", "");
      const auto t = type_of(sp.value("type", ""));
      const std::string prefix(t ? cont::to_string(*t) : std::string_view());
      if (t && label.size() > prefix.size() && label.compare(0, prefix.size(), prefix) == 0) {
        const std::string digits = label.substr(prefix.size());
        if (std::all_of(digits.begin(), digits.end(), ::isdigit)) {
          // New labels count on from this one: at most 9 digits, so that the count cannot overflow.
          if (digits.size() > 9) throw InputError(path.string(), label, "label number out of range");
          rp.used_labels.emplace_back(*t, std::stoi(digits));
        }
      }
      if (label == rp.label && !found) {
        found = &sp;
        kind = br.value("kind", "equilibrium");
        rp.type = t.value_or(cont::PointType::EP);
      }
    }
  if (!found) throw InputError("--from", from, fmt::format("no label {} in {}", rp.label, path.string()));
  const json& sp = *found;
  const int n = static_cast<int>(model.state_names.size());
  rp.p = sp.at("p").get<double>();
  if (kind == "periodic") {
    if (!sp.contains("orbit"))
      throw InputError("--from", from, "this run stored no orbit for the label (rerun it with this version)");
    const json& o = sp["orbit"];
    rp.kind = RestartPoint::Kind::periodic;
    rp.orbit.mesh = vec_of(o.at("mesh"));
    rp.orbit.m = o.at("ncol").get<int>();
    rp.orbit.T = o.at("period").get<double>();
    rp.orbit.p = rp.p;
    const json& nodes = o.at("nodes");
    rp.orbit.U.resize(n, static_cast<int>(nodes.size()));
    for (std::size_t c = 0; c < nodes.size(); ++c) {
      if (static_cast<int>(nodes[c].size()) != n)
        throw InputError("--from", from, fmt::format("the saved orbit has {} states, the model {}", nodes[c].size(), n));
      rp.orbit.U.col(static_cast<int>(c)) = vec_of(nodes[c]);
    }
    if (rp.orbit.nodes() != rp.orbit.intervals() * rp.orbit.m + 1)
      throw InputError("--from", from, "the saved orbit is inconsistent (mesh and nodes)");
    return rp;
  }
  rp.u = vec_of(sp.at("u"));
  if (rp.u.size() != n)
    throw InputError("--from", from, fmt::format("the saved point has {} states, the model {}", rp.u.size(), n));
  if (rp.type == cont::PointType::HB) {
    rp.kind = RestartPoint::Kind::hopf;
    rp.omega = sp.at("omega").get<double>();
    const json& cv = sp.at("critical_vectors").at(0);
    const cont::Vec re = vec_of(cv.at("re")), im = vec_of(cv.at("im"));
    if (re.size() != n || im.size() != n)
      throw InputError("--from", from, fmt::format("the saved critical vector has {} and {} states, the model {}",
                                                   re.size(), im.size(), n));
    rp.q = re.cast<cont::Complex>() + cont::Complex(0, 1) * im.cast<cont::Complex>();
  }
  return rp;
}

RestartPoint read_restart_point(const std::string& from, const ModelInstance& model,
                                const std::string& parameter) {
  try {
    return read_saved_point(from, model, parameter);
  } catch (const json::exception& e) {  // a key missing or of another type: bad input, not a bug
    const auto slash = from.find_last_of('/');
    throw InputError((fs::path(from.substr(0, slash)) / "diagram.json").string(), from.substr(slash + 1),
                     fmt::format("unexpected content: {}", e.what()));
  }
}

}  // namespace aerobif
