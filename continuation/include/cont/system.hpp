// The one contract between a model and the continuation engine: du/dt = f(u, p).
//
// A model never includes this header. It only has to fit the shape checked by `cont::VectorField`
// (dim, param_names, rhs) and may add any of jacobian, param_derivative, second_derivative,
// third_derivative; `cont::wrap` turns it into a `cont::System`, using what the model provides and
// finite differences for the rest (as AUTO does by default).
#pragma once
#include <concepts>
#include <memory>
#include <utility>

#include "cont/types.hpp"

namespace cont {

/// How a derivative is obtained; reported with results so a user can judge their accuracy.
enum class Derivative { exact, finite_difference };

/// Vector field u' = f(u, p) with n states and a parameter vector p (all parameters, free or not).
/// Implementations are not required to be thread-safe; use one instance per thread.
class System {
 public:
  virtual ~System() = default;
  virtual int dim() const = 0;
  virtual int n_params() const = 0;
  /// f(u, p).
  virtual void rhs(CVecRef u, CVecRef p, VecRef f) const = 0;
  /// J = ∂f/∂u (n × n). Default: central differences, step h_j = ε^(1/3)·max(1, |u_j|).
  virtual void jacobian(CVecRef u, CVecRef p, MatRef J) const;
  /// ∂f/∂p_k. Default: central differences, step ε^(1/3)·max(1, |p_k|).
  virtual void param_derivative(CVecRef u, CVecRef p, int k, VecRef df) const;
  /// B(a, b) = D²_u f(u, p)[a, b], symmetric bilinear. Default: central differences of the
  /// Jacobian when it is exact, else a four-point second difference of f (step ε^(1/4)).
  virtual void second_derivative(CVecRef u, CVecRef p, CVecRef a, CVecRef b, VecRef out) const;
  /// C(a, b, c) = D³_u f(u, p)[a, b, c], symmetric trilinear. Default: central differences of
  /// the exact second derivative, else polarisation of fifth-order-stencil directional differences.
  virtual void third_derivative(CVecRef u, CVecRef p, CVecRef a, CVecRef b, CVecRef c,
                                VecRef out) const;

  virtual Derivative jacobian_kind() const { return Derivative::finite_difference; }
  virtual Derivative second_derivative_kind() const { return Derivative::finite_difference; }
  virtual Derivative third_derivative_kind() const { return Derivative::finite_difference; }

  /// [∂f/∂u | ∂f/∂p_k] (n × (n+1)): the Jacobian of the equilibrium problem in (u, p_k).
  void extended_jacobian(CVecRef u, CVecRef p, int k, MatRef Jx) const;

 private:
  /// D^order f(u)[d, d, ..., d] along one direction, by finite differences of f alone.
  Vec directional_fd(CVecRef u, CVecRef p, CVecRef d, int order) const;
};

/// The shape a model must have: dimension, parameter names and the right-hand side.
template <class F>
concept VectorField = requires(const F& f, CVecRef u, CVecRef p, VecRef out) {
  { f.dim() } -> std::convertible_to<int>;
  { f.param_names().size() } -> std::convertible_to<std::size_t>;
  f.rhs(u, p, out);
};
template <class F>
concept HasJacobian = requires(const F& f, CVecRef u, CVecRef p, MatRef J) { f.jacobian(u, p, J); };
template <class F>
concept HasParamDerivative =
    requires(const F& f, CVecRef u, CVecRef p, int k, VecRef out) { f.param_derivative(u, p, k, out); };
template <class F>
concept HasSecondDerivative = requires(const F& f, CVecRef u, CVecRef p, CVecRef a, VecRef out) {
  f.second_derivative(u, p, a, a, out);
};
template <class F>
concept HasThirdDerivative = requires(const F& f, CVecRef u, CVecRef p, CVecRef a, VecRef out) {
  f.third_derivative(u, p, a, a, a, out);
};

namespace detail {
template <VectorField F>
class ModelSystem final : public System {
 public:
  explicit ModelSystem(std::shared_ptr<const F> model) : model_(std::move(model)) {}
  int dim() const override { return model_->dim(); }
  int n_params() const override { return static_cast<int>(model_->param_names().size()); }
  void rhs(CVecRef u, CVecRef p, VecRef f) const override { model_->rhs(u, p, f); }
  void jacobian(CVecRef u, CVecRef p, MatRef J) const override {
    if constexpr (HasJacobian<F>) model_->jacobian(u, p, J);
    else System::jacobian(u, p, J);
  }
  void param_derivative(CVecRef u, CVecRef p, int k, VecRef df) const override {
    if constexpr (HasParamDerivative<F>) model_->param_derivative(u, p, k, df);
    else System::param_derivative(u, p, k, df);
  }
  void second_derivative(CVecRef u, CVecRef p, CVecRef a, CVecRef b, VecRef out) const override {
    if constexpr (HasSecondDerivative<F>) model_->second_derivative(u, p, a, b, out);
    else System::second_derivative(u, p, a, b, out);
  }
  void third_derivative(CVecRef u, CVecRef p, CVecRef a, CVecRef b, CVecRef c,
                        VecRef out) const override {
    if constexpr (HasThirdDerivative<F>) model_->third_derivative(u, p, a, b, c, out);
    else System::third_derivative(u, p, a, b, c, out);
  }
  Derivative jacobian_kind() const override {
    return HasJacobian<F> ? Derivative::exact : Derivative::finite_difference;
  }
  Derivative second_derivative_kind() const override {
    return HasSecondDerivative<F> ? Derivative::exact : Derivative::finite_difference;
  }
  Derivative third_derivative_kind() const override {
    return HasThirdDerivative<F> ? Derivative::exact : Derivative::finite_difference;
  }
  const F& model() const { return *model_; }

 private:
  std::shared_ptr<const F> model_;
};
}  // namespace detail

/// Wraps any model that fits `VectorField` (shared, so several systems may view one model).
template <VectorField F>
std::shared_ptr<System> wrap(std::shared_ptr<const F> model) {
  return std::make_shared<detail::ModelSystem<F>>(std::move(model));
}
template <VectorField F>
std::shared_ptr<System> wrap(F model) {
  return wrap(std::shared_ptr<const F>(std::make_shared<F>(std::move(model))));
}

}  // namespace cont
