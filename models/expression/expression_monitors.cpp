// ExpressionMonitors: validation of the names, compilation, evaluation.
#include "models/expression/expression_monitors.hpp"

#include <algorithm>
#include <stdexcept>

#include "models/expression/parser.hpp"

namespace models {
namespace {
using expr_detail::cat;
}  // namespace

ExpressionMonitors::ExpressionMonitors(const std::vector<std::string>& states, const std::vector<std::string>& parameters,
                                       const std::vector<MonitorDefinition>& monitors)
    : n_states_(static_cast<int>(states.size())), n_params_(static_cast<int>(parameters.size())) {
  std::vector<std::string> variables = states;
  variables.insert(variables.end(), parameters.begin(), parameters.end());
  auto is_in = [](const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); };
  for (const MonitorDefinition& m : monitors) {
    if (!is_identifier(m.name))
      throw ExpressionError(m.key, 0, cat("monitor name '", m.name, "' is not a valid name (letters, digits, '_'; not starting with a digit)"));
    if (is_reserved_name(m.name))
      throw ExpressionError(m.key, 0, cat("monitor name '", m.name, "' is reserved (a function or the constant pi)"));
    if (is_in(states, m.name)) throw ExpressionError(m.key, 0, cat("'", m.name, "' is a state: a monitor needs a name of its own"));
    if (is_in(parameters, m.name))
      throw ExpressionError(m.key, 0, cat("'", m.name, "' is a parameter: a monitor needs a name of its own"));
    if (is_in(names_, m.name)) throw ExpressionError(m.key, 0, cat("duplicate monitor name '", m.name, "'"));
    expressions_.emplace_back(m.expression, variables, m.key);
    names_.push_back(m.name);
  }
  values_.resize(variables.size());
}

void ExpressionMonitors::evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& p,
                                  Eigen::VectorXd& out) const {
  if (x.size() != n_states_ || p.size() != n_params_)
    throw std::invalid_argument(cat("ExpressionMonitors::evaluate: x has size ", std::to_string(x.size()), " and p ",
                                    std::to_string(p.size()), ", expected ", std::to_string(n_states_), " and ",
                                    std::to_string(n_params_)));
  for (int i = 0; i < n_states_; ++i) values_[static_cast<std::size_t>(i)] = x[i];
  for (int k = 0; k < n_params_; ++k) values_[static_cast<std::size_t>(n_states_ + k)] = p[k];
  out.resize(size());
  for (int j = 0; j < size(); ++j) out[j] = expressions_[static_cast<std::size_t>(j)](values_);
}

}  // namespace models
