#include "aerobif/model_adapters/model_registry.hpp"

#include <algorithm>
#include <fmt/format.h>

#include "aerobif/model_adapters/builtin_hgw.hpp"
#include "aerobif/input/input_error.hpp"
#include "models/expression/expression_model.hpp"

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
  for (const auto& n : m.param_names) m.units.emplace_back(n, "-");
  for (const auto& n : m.state_names) m.units.emplace_back(n, "-");
  m.monitors = [](const cont::Vec&, const cont::Vec&, cont::Vec& out) { out.resize(0); };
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
