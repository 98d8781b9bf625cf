// ExpressionMonitors: named outputs of a user-defined model, each an expression of its states and
// parameters, e.g. from a case file's
//
//   [model.monitors]
//   r2    = "x^2 + y^2"
//   phase = { expression = "atan2(y, x)", unit = "rad" }
//
// ExpressionMonitors({"x","y"}, {"mu"}, {{"r2", "x^2 + y^2", "model.monitors.r2"}, ...}). Each
// expression is parsed and compiled once (CompiledExpression); the monitors are what the run
// directory tabulates beside the states (branch CSVs, LCO min/max, special points) and what
// `aerobif verify` compares with its simulation.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "models/expression/compiled_expression.hpp"
#include "models/expression/error.hpp"

namespace models {

/// One monitor as defined: its name, its expression text, and the case-file key of that text
/// (named in errors: "model.monitors.r2" or "model.monitors.r2.expression").
struct MonitorDefinition {
  std::string name;
  std::string expression;
  std::string key;
};

/// Monitor values m(x, p) of a model with the given states and parameters.
/// Evaluation reuses a scratch buffer: not thread-safe, one instance per thread.
class ExpressionMonitors {
 public:
  /// Throws ExpressionError with the monitor's key: a name that is not an identifier, is reserved
  /// (a function or pi), repeats another monitor or is a state or parameter (it would be a second
  /// column of the same name); an expression that does not parse or names anything but the
  /// states, the parameters and pi.
  ExpressionMonitors(const std::vector<std::string>& states, const std::vector<std::string>& parameters,
                     const std::vector<MonitorDefinition>& monitors);

  int size() const { return static_cast<int>(names_.size()); }
  /// Monitor names, in the order of evaluate's output.
  const std::vector<std::string>& names() const { return names_; }
  /// out = m(x, p) (resized to size()); x: the states, p: the parameters, in the constructor's order.
  void evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& p,
                Eigen::VectorXd& out) const;

 private:
  int n_states_ = 0, n_params_ = 0;
  std::vector<std::string> names_;
  std::vector<CompiledExpression> expressions_;
  mutable std::vector<double> values_;  // x then p, the variables of every expression
};

}  // namespace models
