// Shared helpers of the expression tests: random points, scaled comparison, central differences.
#pragma once
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <random>

#include "models/expression/expression_model.hpp"

namespace expr_test {

/// |got - want| <= tol * scale, where `scale` bounds the magnitude of the terms that were summed
/// (so cancellation in `want` does not make a rounding-level difference look large).
inline bool close(double got, double want, double tol, double scale) {
  return std::abs(got - want) <= tol * std::max(scale, std::abs(want));
}

/// Step of a central difference: h = ε^(1/3)·max(1, |v|) balances truncation O(h²) against
/// rounding O(ε/h); the error of the difference is then about ε^(2/3) ≈ 4e-11 (relative).
inline double fd_step(double v) { return std::cbrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(v)); }

/// ∂f/∂x by central differences of rhs.
inline Eigen::MatrixXd fd_jacobian(const models::ExpressionModel& m, const Eigen::VectorXd& x, const Eigen::VectorXd& p) {
  const int n = m.dim();
  Eigen::MatrixXd J(n, n);
  Eigen::VectorXd fp(n), fm(n);
  for (int j = 0; j < n; ++j) {
    const double h = fd_step(x[j]);
    Eigen::VectorXd xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    m.rhs(xp, p, fp);
    m.rhs(xm, p, fm);
    J.col(j) = (fp - fm) / (xp[j] - xm[j]);
  }
  return J;
}

/// ∂f/∂p_k by central differences of rhs.
inline Eigen::VectorXd fd_param(const models::ExpressionModel& m, const Eigen::VectorXd& x, const Eigen::VectorXd& p, int k) {
  const int n = m.dim();
  Eigen::VectorXd fp(n), fm(n);
  const double h = fd_step(p[k]);
  Eigen::VectorXd pp = p, pm = p;
  pp[k] += h;
  pm[k] -= h;
  m.rhs(x, pp, fp);
  m.rhs(x, pm, fm);
  return (fp - fm) / (pp[k] - pm[k]);
}

/// Uniform random vector in [lo, hi]^n from a fixed-seed generator (reproducible tests).
inline Eigen::VectorXd random_vector(std::mt19937& rng, int n, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

}  // namespace expr_test
