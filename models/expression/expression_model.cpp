// ExpressionModel: validation of the definition, compilation of the tapes, evaluation.
#include "models/expression/expression_model.hpp"

#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include "models/expression/graph.hpp"
#include "models/expression/parser.hpp"

namespace models {

namespace {
using expr_detail::cat;
using CVec = Eigen::Ref<const Eigen::VectorXd>;

/// Rejects names an expression could not refer to, or that would shadow a function or pi.
void check_name(const std::string& name, const char* what, const std::string& key) {
  if (!is_identifier(name)) {
    throw ExpressionError(key, 0, cat(what, " name '", name,
                                      "' is not a valid name (letters, digits, '_'; not starting with a digit)"));
  }
  if (is_reserved_name(name)) {
    throw ExpressionError(key, 0, cat(what, " name '", name, "' is reserved (a function or the constant pi)"));
  }
}
}  // namespace

ExpressionModel::ExpressionModel(std::vector<std::string> states,
                                 std::vector<std::pair<std::string, double>> parameters,
                                 std::vector<std::pair<std::string, std::string>> equations,
                                 std::string key_prefix)
    : states_(std::move(states)) {
  // Keys for the definition itself live next to the equations table: "model.equations" ->
  // "model.states", "model.parameters.<name>" (the case-file layout of mission.md).
  const auto dot = key_prefix.rfind('.');
  const std::string root = dot == std::string::npos ? std::string() : key_prefix.substr(0, dot + 1);
  const std::string states_key = root + "states";
  const std::string params_key = root + "parameters";
  const int n = dim();

  if (states_.empty()) throw ExpressionError(states_key, 0, "the model has no states");
  std::unordered_map<std::string, int> state_index;
  for (int i = 0; i < n; ++i) {
    const std::string& s = states_[static_cast<std::size_t>(i)];
    check_name(s, "state", states_key);
    if (!state_index.emplace(s, i).second) throw ExpressionError(states_key, 0, cat("duplicate state name '", s, "'"));
  }
  std::unordered_set<std::string> param_set;
  defaults_.resize(static_cast<Eigen::Index>(parameters.size()));
  for (std::size_t k = 0; k < parameters.size(); ++k) {
    const auto& [name, value] = parameters[k];
    const std::string key = params_key + "." + name;
    check_name(name, "parameter", key);
    if (state_index.count(name)) throw ExpressionError(key, 0, cat("'", name, "' is both a state and a parameter"));
    if (!param_set.insert(name).second) throw ExpressionError(key, 0, cat("duplicate parameter name '", name, "'"));
    params_.push_back(name);
    defaults_[static_cast<Eigen::Index>(k)] = value;
  }
  const int np = static_cast<int>(params_.size());

  std::vector<const std::string*> text(static_cast<std::size_t>(n), nullptr);
  for (const auto& [state, expr] : equations) {
    const std::string key = key_prefix + "." + state;
    const auto it = state_index.find(state);
    if (it == state_index.end()) throw ExpressionError(key, 0, cat("equation for unknown state '", state, "'"));
    if (text[static_cast<std::size_t>(it->second)]) {
      throw ExpressionError(key, 0, cat("more than one equation for state '", state, "'"));
    }
    text[static_cast<std::size_t>(it->second)] = &expr;
  }
  for (int i = 0; i < n; ++i) {
    if (!text[static_cast<std::size_t>(i)]) {
      const std::string& s = states_[static_cast<std::size_t>(i)];
      throw ExpressionError(key_prefix + "." + s, 0,
                            cat("no equation for state '", s, "' (", std::to_string(n), n == 1 ? " state, " : " states, ",
                                std::to_string(equations.size()), equations.size() == 1 ? " equation)" : " equations)"));
    }
  }

  // One graph for everything: f, ∂f/∂x and ∂f/∂p share their common subexpressions.
  std::vector<std::string> variables = states_;  // variables 0..n-1 = x, n..n+np-1 = p
  variables.insert(variables.end(), params_.begin(), params_.end());
  ExprGraph g;
  std::vector<NodeId> f(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    equations_.push_back(*text[static_cast<std::size_t>(i)]);
    f[static_cast<std::size_t>(i)] =
        parse_expression(g, equations_.back(), variables, key_prefix + "." + states_[static_cast<std::size_t>(i)]);
  }
  std::vector<NodeId> jac;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const NodeId d = g.derivative(f[static_cast<std::size_t>(i)], j);
      if (g.is_constant(d, 0.0)) continue;
      jac.push_back(d);
      jac_pattern_.emplace_back(i, j);
    }
  }
  jac_dense_ = jac_pattern_.size() == static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
  std::vector<NodeId> f_jac = f;
  f_jac.insert(f_jac.end(), jac.begin(), jac.end());

  const int n_inputs = n + np;
  f_.tape = Tape(g, f, n_inputs);
  jac_.tape = Tape(g, jac, n_inputs);
  f_jac_.tape = Tape(g, f_jac, n_inputs);
  dp_.resize(static_cast<std::size_t>(np));
  dp_rows_.resize(static_cast<std::size_t>(np));
  for (int k = 0; k < np; ++k) {
    std::vector<NodeId> col;
    for (int i = 0; i < n; ++i) {
      const NodeId d = g.derivative(f[static_cast<std::size_t>(i)], n + k);
      if (g.is_constant(d, 0.0)) continue;
      col.push_back(d);
      dp_rows_[static_cast<std::size_t>(k)].push_back(i);
    }
    dp_[static_cast<std::size_t>(k)].tape = Tape(g, col, n_inputs);
  }
  for (const Compiled* c : {&f_, &jac_, &f_jac_}) c->tape.prepare(c->slots);
  for (const Compiled& c : dp_) c.tape.prepare(c.slots);
  f_.tape.prepare(taylor2_);
  f_.tape.prepare(taylor3_);
  scratch_.resize(n);
}

void ExpressionModel::Compiled::load(const CVec& x, const CVec& p) const {
  double* s = slots.data();
  for (Eigen::Index i = 0; i < x.size(); ++i) *s++ = x[i];
  for (Eigen::Index k = 0; k < p.size(); ++k) *s++ = p[k];
}

void ExpressionModel::size_error(const char* where, const char* what, Eigen::Index got, Eigen::Index want) {
  throw std::invalid_argument(cat("ExpressionModel::", where, ": ", what, " has size ", std::to_string(got),
                                  ", expected ", std::to_string(want)));
}

void ExpressionModel::rhs(const CVec& x, const CVec& p, Eigen::Ref<Eigen::VectorXd> f) const {
  check_xp("rhs", x, p);
  check_size("rhs", "f", f.size(), dim());
  f_.load(x, p);
  f_.tape.run(f_.slots.data());
  for (int i = 0; i < dim(); ++i) f[i] = f_.slots[static_cast<std::size_t>(f_.tape.output_slot(i))];
}

void ExpressionModel::jacobian(const CVec& x, const CVec& p, Eigen::Ref<Eigen::MatrixXd> J) const {
  check_xp("jacobian", x, p);
  check_size("jacobian", "J rows", J.rows(), dim());
  check_size("jacobian", "J cols", J.cols(), dim());
  jac_.load(x, p);
  jac_.tape.run(jac_.slots.data());
  if (!jac_dense_) J.setZero();
  for (std::size_t e = 0; e < jac_pattern_.size(); ++e) {
    J(jac_pattern_[e].first, jac_pattern_[e].second) =
        jac_.slots[static_cast<std::size_t>(jac_.tape.output_slot(static_cast<int>(e)))];
  }
}

void ExpressionModel::rhs_and_jacobian(const CVec& x, const CVec& p, Eigen::Ref<Eigen::VectorXd> f,
                                       Eigen::Ref<Eigen::MatrixXd> J) const {
  check_xp("rhs_and_jacobian", x, p);
  check_size("rhs_and_jacobian", "f", f.size(), dim());
  check_size("rhs_and_jacobian", "J rows", J.rows(), dim());
  check_size("rhs_and_jacobian", "J cols", J.cols(), dim());
  f_jac_.load(x, p);
  f_jac_.tape.run(f_jac_.slots.data());
  const int n = dim();
  for (int i = 0; i < n; ++i) f[i] = f_jac_.slots[static_cast<std::size_t>(f_jac_.tape.output_slot(i))];
  if (!jac_dense_) J.setZero();
  for (std::size_t e = 0; e < jac_pattern_.size(); ++e) {
    J(jac_pattern_[e].first, jac_pattern_[e].second) =
        f_jac_.slots[static_cast<std::size_t>(f_jac_.tape.output_slot(n + static_cast<int>(e)))];
  }
}

void ExpressionModel::param_derivative(const CVec& x, const CVec& p, int k, Eigen::Ref<Eigen::VectorXd> df) const {
  check_xp("param_derivative", x, p);
  check_size("param_derivative", "df", df.size(), dim());
  if (k < 0 || k >= static_cast<int>(params_.size())) {
    throw std::out_of_range(cat("ExpressionModel::param_derivative: parameter index ", std::to_string(k),
                                " out of range [0, ", std::to_string(params_.size()), ")"));
  }
  const Compiled& c = dp_[static_cast<std::size_t>(k)];
  const std::vector<int>& rows = dp_rows_[static_cast<std::size_t>(k)];
  c.load(x, p);
  c.tape.run(c.slots.data());
  df.setZero();
  for (std::size_t e = 0; e < rows.size(); ++e) {
    df[rows[e]] = c.slots[static_cast<std::size_t>(c.tape.output_slot(static_cast<int>(e)))];
  }
}

template <int N>
void ExpressionModel::run_taylor(std::vector<Taylor<N>>& slots, const CVec& x, const CVec& p, const CVec& d0,
                                 double s1, const CVec& d1, double s2, const CVec& d2) const {
  const int n = dim();
  for (int i = 0; i < n; ++i) {
    slots[static_cast<std::size_t>(i)] = Taylor<N>::variable(x[i], d0[i] + s1 * d1[i] + s2 * d2[i]);
  }
  for (Eigen::Index k = 0; k < p.size(); ++k) slots[static_cast<std::size_t>(n + k)] = Taylor<N>(p[k]);
  f_.tape.run(slots.data());
}

void ExpressionModel::second_derivative(const CVec& x, const CVec& p, const CVec& a, const CVec& b,
                                        Eigen::Ref<Eigen::VectorXd> out) const {
  check_xp("second_derivative", x, p);
  check_size("second_derivative", "a", a.size(), dim());
  check_size("second_derivative", "b", b.size(), dim());
  check_size("second_derivative", "out", out.size(), dim());
  const int n = dim();
  auto c2 = [&](int i) { return taylor2_[static_cast<std::size_t>(f_.tape.output_slot(i))].c[2]; };
  // D²f[d, d] = 2·c[2] of f(x + t d).
  if (a == b) {  // B(a, a) directly: one pass instead of two (common in normal-form formulas)
    run_taylor(taylor2_, x, p, a, 0.0, b, 0.0, b);
    for (int i = 0; i < n; ++i) out[i] = 2.0 * c2(i);
    return;
  }
  run_taylor(taylor2_, x, p, a, 1.0, b, 0.0, b);
  for (int i = 0; i < n; ++i) scratch_[i] = c2(i);
  run_taylor(taylor2_, x, p, a, -1.0, b, 0.0, b);
  // (2 c⁺ − 2 c⁻) / 4. Written last, so `out` may alias x, a or b.
  for (int i = 0; i < n; ++i) out[i] = 0.5 * (scratch_[i] - c2(i));
}

void ExpressionModel::third_derivative(const CVec& x, const CVec& p, const CVec& a, const CVec& b,
                                       const CVec& c, Eigen::Ref<Eigen::VectorXd> out) const {
  check_xp("third_derivative", x, p);
  check_size("third_derivative", "a", a.size(), dim());
  check_size("third_derivative", "b", b.size(), dim());
  check_size("third_derivative", "c", c.size(), dim());
  check_size("third_derivative", "out", out.size(), dim());
  const int n = dim();
  // D³f[d, d, d] = 6·c[3]; the sum of four of them over 24 leaves (1/4) Σ s·t·c[3].
  scratch_.setZero();
  for (const double s : {1.0, -1.0}) {
    for (const double t : {1.0, -1.0}) {
      run_taylor(taylor3_, x, p, a, s, b, t, c);
      for (int i = 0; i < n; ++i) {
        scratch_[i] += 0.25 * s * t * taylor3_[static_cast<std::size_t>(f_.tape.output_slot(i))].c[3];
      }
    }
  }
  out = scratch_;  // last, so `out` may alias an input
}

}  // namespace models
