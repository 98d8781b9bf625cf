// ExpressionModel: a user-defined vector field dx/dt = f(x, p) from equations in a case file.
//
//   [model]
//   states = ["x", "y"]
//   [model.parameters]
//   a = 1.0
//   b = 1.0
//   [model.equations]
//   x = "a - (b + 1)*x + x^2*y"
//   y = "b*x - x^2*y"
//
// becomes ExpressionModel({"x","y"}, {{"a",1.0},{"b",1.0}}, {{"x","a - (b + 1)*x + x^2*y"},
// {"y","b*x - x^2*y"}}). The equations are parsed once into one DAG (parser.hpp, graph.hpp),
// differentiated symbolically, and compiled to flat tapes (tape.hpp) for f, ∂f/∂x, f with ∂f/∂x,
// and ∂f/∂p_k. The exact 2nd and 3rd derivative forms B, C (for the first Lyapunov coefficient)
// evaluate the f tape in Taylor arithmetic along directions and polarise.
//
// The class fits cont::VectorField, HasJacobian, HasParamDerivative, HasSecondDerivative and
// HasThirdDerivative structurally (it never names them: models/ does not include cont/).
#pragma once
#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "models/common/taylor.hpp"
#include "models/expression/error.hpp"
#include "models/expression/tape.hpp"

namespace models {

/// dx/dt = f(x, p) with f given as expression text per state.
/// Evaluation reuses internal scratch buffers: NOT thread-safe, use one instance per thread
/// (copies are fully independent).
class ExpressionModel {
 public:
  /// `states`: state names in vector order. `parameters`: (name, default value) in vector order.
  /// `equations`: (state name, expression text), any order, exactly one per state.
  /// Errors are ExpressionError. Expression errors have key `key_prefix + "." + state` and the
  /// column in the text. Definition errors have position 0 and a key derived from the parent of
  /// key_prefix (for "model.equations": "model.states", "model.parameters.<name>",
  /// "model.equations.<state>"): empty state list, invalid or reserved name (a function name
  /// or `pi`), duplicate state or parameter, a name that is both, an equation for an unknown
  /// state or given twice, a state without an equation.
  ExpressionModel(std::vector<std::string> states,
                  std::vector<std::pair<std::string, double>> parameters,
                  std::vector<std::pair<std::string, std::string>> equations,
                  std::string key_prefix = "model.equations");

  /// n, the number of states.
  int dim() const { return static_cast<int>(states_.size()); }
  /// State names, in the order of x.
  const std::vector<std::string>& state_names() const { return states_; }
  /// Parameter names, in the order of p.
  const std::vector<std::string>& param_names() const { return params_; }
  /// The parameter values given with the definition, in param_names() order.
  Eigen::VectorXd default_params() const { return defaults_; }
  /// Expression text of the equation of state i, as given.
  const std::string& equation(int i) const { return equations_[static_cast<std::size_t>(i)]; }

  /// f = f(x, p) (n).
  void rhs(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& p,
           Eigen::Ref<Eigen::VectorXd> f) const;
  /// J = ∂f/∂x (n × n), exact (symbolic). Structural zeros are written as 0.
  void jacobian(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& p,
                Eigen::Ref<Eigen::MatrixXd> J) const;
  /// f and J in one pass (subexpressions shared by f and J are evaluated once).
  void rhs_and_jacobian(const Eigen::Ref<const Eigen::VectorXd>& x,
                        const Eigen::Ref<const Eigen::VectorXd>& p, Eigen::Ref<Eigen::VectorXd> f,
                        Eigen::Ref<Eigen::MatrixXd> J) const;
  /// df = ∂f/∂p_k (n), exact; 0 <= k < number of parameters.
  void param_derivative(const Eigen::Ref<const Eigen::VectorXd>& x,
                        const Eigen::Ref<const Eigen::VectorXd>& p, int k,
                        Eigen::Ref<Eigen::VectorXd> df) const;
  /// out = B(a, b) = D²_x f(x, p)[a, b] (symmetric bilinear), exact up to rounding: Taylor
  /// arithmetic along a ± b and polarisation B(a, b) = (D²f[a+b] − D²f[a−b]) / 4.
  void second_derivative(const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::VectorXd>& p,
                         const Eigen::Ref<const Eigen::VectorXd>& a,
                         const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> out) const;
  /// out = C(a, b, c) = D³_x f(x, p)[a, b, c] (symmetric trilinear), exact up to rounding:
  /// C(a, b, c) = (1/24) Σ_{s,t=±1} s·t·D³f[a + s·b + t·c] (four Taylor passes).
  void third_derivative(const Eigen::Ref<const Eigen::VectorXd>& x,
                        const Eigen::Ref<const Eigen::VectorXd>& p,
                        const Eigen::Ref<const Eigen::VectorXd>& a,
                        const Eigen::Ref<const Eigen::VectorXd>& b,
                        const Eigen::Ref<const Eigen::VectorXd>& c, Eigen::Ref<Eigen::VectorXd> out) const;

  /// Structurally nonzero entries (row, column) of ∂f/∂x, row-major order.
  const std::vector<std::pair<int, int>>& jacobian_pattern() const { return jac_pattern_; }
  /// The compiled tapes, for diagnostics and benchmarks.
  const Tape& rhs_tape() const { return f_.tape; }
  const Tape& jacobian_tape() const { return jac_.tape; }

 private:
  /// A tape with its own workspace (the mutable part of a const evaluation).
  struct Compiled {
    Tape tape;
    mutable std::vector<double> slots;
    void load(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& p) const;
  };
  /// Size checks: a few comparisons per call, cheap next to the tape, while a wrong size would
  /// read or write out of bounds. Throws std::invalid_argument.
  static void check_size(const char* where, const char* what, Eigen::Index got, Eigen::Index want) {
    if (got != want) size_error(where, what, got, want);
  }
  [[noreturn]] static void size_error(const char* where, const char* what, Eigen::Index got, Eigen::Index want);
  void check_xp(const char* where, const Eigen::Ref<const Eigen::VectorXd>& x,
                const Eigen::Ref<const Eigen::VectorXd>& p) const {
    check_size(where, "x", x.size(), dim());
    check_size(where, "p", p.size(), static_cast<Eigen::Index>(params_.size()));
  }
  /// Loads x + t·(d0 + s1·d1 + s2·d2) and p into the Taylor workspace and runs the f tape.
  template <int N>
  void run_taylor(std::vector<Taylor<N>>& slots, const Eigen::Ref<const Eigen::VectorXd>& x,
                  const Eigen::Ref<const Eigen::VectorXd>& p, const Eigen::Ref<const Eigen::VectorXd>& d0,
                  double s1, const Eigen::Ref<const Eigen::VectorXd>& d1, double s2,
                  const Eigen::Ref<const Eigen::VectorXd>& d2) const;

  std::vector<std::string> states_;
  std::vector<std::string> params_;
  std::vector<std::string> equations_;  // text, in state order
  Eigen::VectorXd defaults_;

  Compiled f_;                                   // outputs: f_0..f_{n-1}
  Compiled jac_;                                 // outputs: J entries of jac_pattern_
  Compiled f_jac_;                               // outputs: f then J entries
  std::vector<Compiled> dp_;                     // per parameter: nonzero entries of ∂f/∂p_k
  std::vector<std::vector<int>> dp_rows_;        // per parameter: the rows of those entries
  std::vector<std::pair<int, int>> jac_pattern_;
  bool jac_dense_ = false;                       // every entry structurally nonzero: no setZero
  mutable std::vector<Taylor<2>> taylor2_;       // f tape workspace for B
  mutable std::vector<Taylor<3>> taylor3_;       // f tape workspace for C
  mutable Eigen::VectorXd scratch_;              // n: partial sums of B and C
};

}  // namespace models
