#include "cont/equilibrium_problem.hpp"

#include <fmt/format.h>

#include <Eigen/LU>
#include <cmath>
#include <limits>

namespace cont {

EquilibriumProblem::EquilibriumProblem(std::shared_ptr<const System> system, Vec params, int free)
    : system_(std::move(system)), params_(std::move(params)), free_(free), scratch_params_(params_) {
  if (!system_) throw std::invalid_argument("EquilibriumProblem: no system");
  if (free_ < 0 || free_ >= params_.size())
    throw std::invalid_argument("EquilibriumProblem: free parameter index out of range");
  if (params_.size() != system_->n_params())
    throw std::invalid_argument("EquilibriumProblem: parameter vector has the wrong size");
}

const Vec& EquilibriumProblem::params_at(const Vec& y) const {
  scratch_params_ = params_;
  scratch_params_[free_] = y[n()];
  return scratch_params_;
}

void EquilibriumProblem::residual(const Vec& y, Vec& F) const {
  F.resize(n());
  const Vec& p = params_at(y);
  system_->rhs(y.head(n()), p, F);
}

void EquilibriumProblem::extended_jacobian(const Vec& y, Mat& Fy) const {
  Fy.resize(n(), n() + 1);
  const Vec& p = params_at(y);
  system_->extended_jacobian(y.head(n()), p, free_, Fy);
}

Mat EquilibriumProblem::state_jacobian(const Vec& y) const {
  Mat J(n(), n());
  const Vec& p = params_at(y);
  system_->jacobian(y.head(n()), p, J);
  return J;
}

namespace {
bool finite(const Vec& v) { return v.allFinite(); }
double scale_of(const Vec& y) { return std::max(1.0, y.lpNorm<Eigen::Infinity>()); }
/// "f is not finite after 2 Newton steps (entry 2 = nan)": where, and which entry.
std::string non_finite_value(const std::string& what, const Vec& v, int iterate) {
  int i = 0;
  while (i < v.size() && std::isfinite(v[i])) ++i;
  const std::string at = iterate <= 1 ? "at the guess" : fmt::format("after {} Newton step{}", iterate - 1, iterate == 2 ? "" : "s");
  return i < v.size() ? fmt::format("{} is not finite {} (entry {} = {})", what, at, i + 1, v[i])
                      : fmt::format("{} is not finite {}", what, at);
}
}  // namespace

std::string non_finite_entry(const std::string& what, const Mat& M) {
  for (int j = 0; j < M.cols(); ++j)
    for (int i = 0; i < M.rows(); ++i)
      if (!std::isfinite(M(i, j)))
        return fmt::format("{} is not finite (entry ({}, {}) = {})", what, i + 1, j + 1, M(i, j));
  return what + " is finite";
}

NewtonResult newton_at_fixed_parameter(const EquilibriumProblem& prob, Vec& y, const Settings& s) {
  NewtonResult r;
  const int n = prob.n();
  Vec F;
  for (r.iterations = 1; r.iterations <= s.max_newton_iterations; ++r.iterations) {
    prob.residual(y, F);
    if (!finite(F)) {
      r.reason = non_finite_value("f", F, r.iterations);
      r.residual = std::numeric_limits<double>::infinity();
      return r;
    }
    const Mat J = prob.state_jacobian(y);
    if (!J.allFinite()) {
      r.reason = non_finite_entry("the Jacobian", J);
      return r;
    }
    Eigen::PartialPivLU<Mat> lu(J);
    const Vec du = lu.solve(-F);
    if (!finite(du)) {
      r.reason = "singular Jacobian";
      return r;
    }
    y.head(n) += du;
    r.residual = F.lpNorm<Eigen::Infinity>();
    if (du.lpNorm<Eigen::Infinity>() <= s.tolerance * scale_of(y)) {
      prob.residual(y, F);
      r.residual = F.lpNorm<Eigen::Infinity>();
      r.converged = finite(F);
      if (!r.converged) r.reason = non_finite_value("f", F, r.iterations + 1);
      return r;
    }
  }
  r.reason = "no convergence";
  return r;
}

NewtonResult correct_on_plane(const EquilibriumProblem& prob, Vec& y, const Vec& plane,
                              const Vec& y_pred, const Settings& s) {
  NewtonResult r;
  const int n = prob.n();
  Vec F, G(n + 1);
  Mat Fy, A(n + 1, n + 1);
  double prev_step = std::numeric_limits<double>::infinity();
  for (r.iterations = 1; r.iterations <= s.max_newton_iterations; ++r.iterations) {
    prob.residual(y, F);
    if (!finite(F)) {
      r.reason = non_finite_value("f", F, r.iterations);
      r.residual = std::numeric_limits<double>::infinity();
      return r;
    }
    prob.extended_jacobian(y, Fy);
    if (!Fy.allFinite()) {
      r.reason = non_finite_entry("the Jacobian [f_u f_p]", Fy);
      return r;
    }
    A.topRows(n) = Fy;
    A.row(n) = plane.transpose();
    G.head(n) = F;
    G[n] = plane.dot(y - y_pred);
    Eigen::PartialPivLU<Mat> lu(A);
    const Vec dy = lu.solve(-G);
    if (!finite(dy)) {
      r.reason = "singular corrector matrix";
      return r;
    }
    y += dy;
    r.residual = F.lpNorm<Eigen::Infinity>();
    const double step = dy.lpNorm<Eigen::Infinity>();
    if (step <= s.tolerance * scale_of(y)) {
      prob.residual(y, F);
      r.residual = F.lpNorm<Eigen::Infinity>();
      r.converged = finite(F);
      if (!r.converged) r.reason = non_finite_value("f", F, r.iterations + 1);
      return r;
    }
    // Divergence guard: Newton steps that grow after the third iteration will not converge.
    if (r.iterations > 3 && step > 2.0 * prev_step) {
      r.reason = "diverging";
      return r;
    }
    prev_step = step;
  }
  r.reason = "no convergence";
  return r;
}

bool branch_tangent(const EquilibriumProblem& prob, const Vec& y, const Vec& t_ref, Vec& t) {
  const int n = prob.n();
  Mat Fy, A(n + 1, n + 1);
  prob.extended_jacobian(y, Fy);
  A.topRows(n) = Fy;
  A.row(n) = t_ref.transpose();
  Vec rhs = Vec::Zero(n + 1);
  rhs[n] = 1.0;
  Eigen::PartialPivLU<Mat> lu(A);
  t = lu.solve(rhs);
  if (!t.allFinite() || t.norm() == 0.0) return false;
  t.normalize();
  if (t.dot(t_ref) < 0) t = -t;
  return true;
}

}  // namespace cont
