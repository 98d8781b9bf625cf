#include "aerobif/model_adapters/model_registry.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <string_view>

#include "aerobif/model_adapters/builtin_hgw.hpp"
#include "aerobif/input/input_error.hpp"
#include "models/expression/expression_model.hpp"
#include "models/expression/expression_monitors.hpp"

namespace aerobif {

int ModelInstance::param_index(const std::string& name) const {
  const auto it = std::find(param_names.begin(), param_names.end(), name);
  return it == param_names.end() ? -1 : static_cast<int>(it - param_names.begin());
}
int ModelInstance::state_index(const std::string& name) const {
  const auto it = std::find(state_names.begin(), state_names.end(), name);
  return it == state_names.end() ? -1 : static_cast<int>(it - state_names.begin());
}
std::string ModelInstance::unit_of(const std::string& name) const {
  for (const auto& [n, u] : units)
    if (n == name) return u;
  return "-";
}

namespace {

/// A monitor name the outputs already use for something else: the measure "norm", a fixed column
/// of the branch tables or of a history (t), a numbered eigenvalue or multiplier column, or the
/// min_/max_ column of a state or of another monitor on a periodic branch. (A state or parameter
/// name is refused by ExpressionMonitors.)
bool taken_by_outputs(const std::string& name, const CaseSpec& spec) {
  static const std::vector<std::string> kColumns{"norm",   "step",   "label", "type", "arclength", "n_unstable",
                                                 "stable", "period", "t",     "trivial_multiplier_error"};
  if (std::find(kColumns.begin(), kColumns.end(), name) != kColumns.end()) return true;
  for (const char* numbered : {"re_lambda", "im_lambda", "abs_mu"}) {
    const std::string_view prefix(numbered);
    if (name.size() > prefix.size() && name.rfind(prefix, 0) == 0 &&
        std::all_of(name.begin() + static_cast<std::ptrdiff_t>(prefix.size()), name.end(), [](char ch) { return ch >= '0' && ch <= '9'; }))
      return true;
  }
  if (name.rfind("min_", 0) == 0 || name.rfind("max_", 0) == 0) {
    const std::string rest = name.substr(4);
    if (std::find(spec.model.states.begin(), spec.model.states.end(), rest) != spec.model.states.end()) return true;
    for (const auto& mon : spec.model.monitors)
      if (mon.name == rest) return true;
  }
  return false;
}

/// [model.monitors] compiled over the model's states and parameters.
std::shared_ptr<const models::ExpressionMonitors> user_monitors(const CaseSpec& spec, const ModelInstance& m) {
  std::vector<models::MonitorDefinition> defs;
  for (const auto& mon : spec.model.monitors) {
    if (taken_by_outputs(mon.name, spec))
      throw InputError(spec.path, "model.monitors." + mon.name,
                       fmt::format("the name '{}' is taken by the outputs (the measure norm, a column of the branch "
                                   "tables or histories, or min_/max_ of a state or monitor)", mon.name));
    defs.push_back({mon.name, mon.expression, mon.key});
  }
  try {
    return std::make_shared<const models::ExpressionMonitors>(m.state_names, m.param_names, defs);
  } catch (const models::ExpressionError& e) {
    const std::string reason =
        e.position() > 0 ? fmt::format("position {}: {}", e.position(), e.reason()) : e.reason();
    throw InputError(spec.path, e.key(), reason);
  }
}

/// Units of the parameters, states and monitors: [model.units], a monitor's own `unit`, else "-".
std::vector<std::pair<std::string, std::string>> user_units(const CaseSpec& spec, const ModelInstance& m) {
  auto known = [&](const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); };
  for (const auto& [name, unit] : spec.model.units) {
    const std::string key = "model.units." + name;
    if (!known(m.param_names, name) && !known(m.state_names, name) && !known(m.monitor_names, name))
      throw InputError(spec.path, key, "not a state, parameter or monitor of the model");
    for (const auto& mon : spec.model.monitors)
      if (mon.name == name && !mon.unit.empty())
        throw InputError(spec.path, key, fmt::format("the unit of monitor '{}' is given twice (here and in model.monitors.{}.unit)",
                                                     name, name));
    if (unit.empty()) throw InputError(spec.path, key, "empty unit (write \"-\" for a dimensionless quantity)");
  }
  auto unit_of = [&](const std::string& name) -> std::string {
    for (const auto& [n, u] : spec.model.units)
      if (n == name) return u;
    for (const auto& mon : spec.model.monitors)
      if (mon.name == name && !mon.unit.empty()) return mon.unit;
    return "-";
  };
  std::vector<std::pair<std::string, std::string>> units;
  for (const auto& n : m.param_names) units.emplace_back(n, unit_of(n));
  for (const auto& n : m.state_names) units.emplace_back(n, unit_of(n));
  for (const auto& n : m.monitor_names) units.emplace_back(n, unit_of(n));
  return units;
}

ModelInstance make_user_model(const CaseSpec& spec) {
  ModelInstance m;
  m.kind = "user";
  std::shared_ptr<const models::ExpressionModel> model;
  try {
    model = std::make_shared<const models::ExpressionModel>(spec.model.states, spec.model.parameters,
                                                            spec.model.equations);
  } catch (const models::ExpressionError& e) {
    const std::string reason =
        e.position() > 0 ? fmt::format("position {}: {}", e.position(), e.reason()) : e.reason();
    throw InputError(spec.path, e.key(), reason);
  }
  m.system = cont::wrap(model);
  m.state_names = model->state_names();
  m.param_names = model->param_names();
  m.params = model->default_params();
  std::shared_ptr<const models::ExpressionMonitors> monitors = user_monitors(spec, m);
  m.monitor_names = monitors->names();
  m.monitors = [monitors](const cont::Vec& u, const cont::Vec& p, cont::Vec& out) { monitors->evaluate(u, p, out); };
  m.units = user_units(spec, m);
  m.check_params = [](const cont::Vec&) { return std::string(); };
  m.default_measure = m.state_names.front();
  return m;
}

}  // namespace

ModelInstance make_model(const CaseSpec& spec) {
  ModelInstance m;
  if (spec.model.builtin.empty()) {
    m = make_user_model(spec);
  } else if (spec.model.builtin == "hgw") {
    m = make_hgw_model(spec);
  } else {
    throw InputError(spec.path, "model.builtin",
                     fmt::format("unknown built-in model '{}' (known: hgw)", spec.model.builtin));
  }
  // Case-file parameter values over the model's defaults (user models already have them).
  for (const auto& [name, value] : spec.model.parameters) {
    const int k = m.param_index(name);
    if (k < 0)
      throw InputError(spec.path, "model.parameters." + name,
                       fmt::format("unknown parameter of model '{}'", spec.model.builtin.empty() ? "user" : spec.model.builtin));
    m.params[k] = value;
  }
  for (const auto& name : spec.set_parameters)
    if (m.param_index(name) < 0)
      throw InputError("--set", name, "unknown parameter (use a dotted key such as continuation.ds for settings)");
  return m;
}

cont::Vec start_vector(const CaseSpec& spec, const ModelInstance& model) {
  const int n = static_cast<int>(model.state_names.size());
  cont::Vec u = cont::Vec::Zero(n);
  const auto& start = spec.continuation.start;
  for (const auto& [name, value] : start) {
    const int k = model.state_index(name);
    if (k < 0) throw InputError(spec.path, "continuation.start." + name, "unknown state");
    u[k] = value;
  }
  if (!start.empty() && static_cast<int>(start.size()) != n) {
    std::string missing;
    for (const auto& s : model.state_names) {
      bool given = false;
      for (const auto& [name, v] : start) given = given || name == s;
      if (!given) missing += (missing.empty() ? "" : ", ") + s;
    }
    throw InputError(spec.path, "continuation.start",
                     fmt::format("partial table: give every state or none (missing: {})", missing));
  }
  return u;
}

}  // namespace aerobif
