// CompiledExpression: one expression, its value tape and its gradient tape.
#include "models/expression/compiled_expression.hpp"

#include <stdexcept>
#include <unordered_set>

#include "models/expression/graph.hpp"
#include "models/expression/parser.hpp"

namespace models {

CompiledExpression::CompiledExpression(std::string_view text, std::vector<std::string> variables,
                                       std::string key)
    : variables_(std::move(variables)) {
  std::unordered_set<std::string> seen;
  for (const std::string& v : variables_) {
    if (!seen.insert(v).second) throw ExpressionError(key, 0, expr_detail::cat("duplicate variable name '", v, "'"));
  }
  ExprGraph g;
  const NodeId root = parse_expression(g, text, variables_, key);
  simplified_ = g.to_string(root, variables_);
  const int n = static_cast<int>(variables_.size());
  std::vector<NodeId> grad;
  for (int i = 0; i < n; ++i) grad.push_back(g.derivative(root, i));
  const NodeId roots[] = {root};
  value_ = Tape(g, roots, n);
  gradient_ = Tape(g, grad, n);
  value_.prepare(value_slots_);
  gradient_.prepare(gradient_slots_);
}

void CompiledExpression::load(std::span<const double> values, std::vector<double>& slots) const {
  if (values.size() != variables_.size()) {
    throw std::invalid_argument(expr_detail::cat("CompiledExpression: ", std::to_string(values.size()),
                                                 " values for ", std::to_string(variables_.size()),
                                                 " variables"));
  }
  std::copy(values.begin(), values.end(), slots.begin());
}

double CompiledExpression::operator()(std::span<const double> values) const {
  load(values, value_slots_);
  value_.run(value_slots_.data());
  return value_slots_[static_cast<std::size_t>(value_.output_slot(0))];
}

void CompiledExpression::gradient(std::span<const double> values, std::span<double> grad) const {
  load(values, gradient_slots_);
  if (grad.size() != variables_.size()) throw std::invalid_argument("CompiledExpression::gradient: wrong size");
  gradient_.run(gradient_slots_.data());
  for (std::size_t i = 0; i < grad.size(); ++i) {
    grad[i] = gradient_slots_[static_cast<std::size_t>(gradient_.output_slot(static_cast<int>(i)))];
  }
}

double evaluate_expression(std::string_view text, std::span<const std::pair<std::string, double>> values,
                           const std::string& key) {
  std::vector<std::string> names;
  std::vector<double> v;
  for (const auto& [name, value] : values) {
    names.push_back(name);
    v.push_back(value);
  }
  return CompiledExpression(text, std::move(names), key)(v);
}

}  // namespace models
