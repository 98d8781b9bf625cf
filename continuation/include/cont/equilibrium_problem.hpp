// The equilibrium problem f(u, p) = 0 in the extended unknown y = (u, p_k), p_k the free parameter.
#pragma once
#include <memory>
#include <stdexcept>
#include <string>

#include "cont/settings.hpp"
#include "cont/system.hpp"

namespace cont {

/// A failure of the problem as posed (bad start, singular start Jacobian): the run cannot begin.
class StartError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class EquilibriumProblem {
 public:
  /// params: every parameter value; free: index of the continuation parameter.
  EquilibriumProblem(std::shared_ptr<const System> system, Vec params, int free);

  int n() const { return system_->dim(); }
  int free() const { return free_; }
  const System& system() const { return *system_; }
  std::shared_ptr<const System> system_ptr() const { return system_; }
  /// All parameters with the free one set to y[n].
  const Vec& params_at(const Vec& y) const;
  const Vec& base_params() const { return params_; }

  void residual(const Vec& y, Vec& F) const;
  /// [∂f/∂u | ∂f/∂p_k] at y.
  void extended_jacobian(const Vec& y, Mat& Fy) const;
  /// ∂f/∂u at y.
  Mat state_jacobian(const Vec& y) const;

 private:
  std::shared_ptr<const System> system_;
  Vec params_;
  int free_;
  mutable Vec scratch_params_;
};

struct NewtonResult {
  bool converged = false;
  int iterations = 0;
  double residual = 0.0;   ///< |f|∞ at the last iterate
  std::string reason;      ///< why it failed, when it did
};

/// "WHAT is not finite (entry (i, j) = nan)" for the first NaN or infinite entry of M (1-based:
/// row = equation, column = state, or the free parameter in column n + 1).
std::string non_finite_entry(const std::string& what, const Mat& M);

/// Newton at fixed parameter: solves f(u, p) = 0 for u (y[n] fixed). Used to correct the start.
NewtonResult newton_at_fixed_parameter(const EquilibriumProblem& prob, Vec& y, const Settings& s);

/// Pseudo-arclength corrector: solves f(y) = 0 and plane·(y − y_pred) = 0 from y = y_pred.
NewtonResult correct_on_plane(const EquilibriumProblem& prob, Vec& y, const Vec& plane,
                              const Vec& y_pred, const Settings& s);

/// Unit tangent of the branch at y: [f_y; t_ref^T] t = e_{n+1}, normalised; oriented like t_ref.
/// Returns false when the bordered matrix is singular (numerically).
bool branch_tangent(const EquilibriumProblem& prob, const Vec& y, const Vec& t_ref, Vec& t);

}  // namespace cont
