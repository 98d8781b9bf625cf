// CompiledExpression: one expression over named variables, parsed once, evaluated many times.
// For tools and tests that need a single formula (a monitor, a check against <cmath>), without
// building an ExpressionModel.
//
//   models::CompiledExpression e("a*sin(x)^2", {"x", "a"});
//   double v = e(std::array{0.3, 2.0});             // values in variable order
//   double w = models::evaluate_expression("2^3^2"); // 512
#pragma once
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "models/expression/error.hpp"
#include "models/expression/tape.hpp"

namespace models {

/// A parsed, simplified and compiled scalar expression with its gradient.
/// Evaluation reuses a scratch buffer: not thread-safe, one instance per thread (copies are
/// independent).
class CompiledExpression {
 public:
  /// Parses `text`; names other than `variables` and `pi` are errors. Throws ExpressionError
  /// with `key` (and position 0, reason "duplicate variable name ..." for repeated names).
  CompiledExpression(std::string_view text, std::vector<std::string> variables,
                     std::string key = "expression");

  /// Value at `values` (values[i] = variable i; size = variables().size(), else
  /// std::invalid_argument).
  double operator()(std::span<const double> values) const;
  /// Exact (symbolic) gradient: grad[i] = ∂/∂variable i at `values`.
  void gradient(std::span<const double> values, std::span<double> grad) const;

  /// Variable names, in the order of `values`.
  const std::vector<std::string>& variables() const { return variables_; }
  /// The simplified expression, fully parenthesised (e.g. "x*1 + 0" -> "x").
  const std::string& simplified() const { return simplified_; }

 private:
  void load(std::span<const double> values, std::vector<double>& slots) const;
  std::vector<std::string> variables_;
  std::string simplified_;
  Tape value_;
  Tape gradient_;
  mutable std::vector<double> value_slots_;
  mutable std::vector<double> gradient_slots_;
};

/// Parses and evaluates `text` once with the given (name, value) pairs.
double evaluate_expression(std::string_view text,
                           std::span<const std::pair<std::string, double>> values = {},
                           const std::string& key = "expression");

}  // namespace models
