// The test models: the Brusselator, a 3-state model that uses every function, and a polynomial
// model whose derivative forms are known in closed form; each with the same field as a C++ lambda.
#pragma once
#include <Eigen/Core>
#include <cmath>
#include <numbers>

#include "models/expression/expression_model.hpp"

namespace expr_test {

/// Brusselator: x' = a - (b+1) x + x² y, y' = b x - x² y.
inline models::ExpressionModel brusselator() {
  return models::ExpressionModel({"x", "y"}, {{"a", 1.0}, {"b", 3.0}},
                                 {{"x", "a - (b + 1)*x + x^2*y"}, {"y", "b*x - x^2*y"}});
}
inline Eigen::Vector2d brusselator_ref(const Eigen::VectorXd& u, const Eigen::VectorXd& p) {
  const double x = u[0], y = u[1], a = p[0], b = p[1];
  return {a - (b + 1) * x + x * x * y, b * x - x * x * y};
}

/// Every function of the grammar and pi, in three equations (the lambda is the same formula).
inline models::ExpressionModel all_functions() {
  return models::ExpressionModel(
      {"x", "y", "z"}, {{"a", 0.7}, {"b", -0.3}},
      {{"z", "atan2(y, x + 2) + sinh(0.2*z)*cosh(0.1*x) + min(x, y)*max(y, z) + b*pi + x^3/(1 + y^2)"},
       {"x", "exp(-x^2)*sin(y) + log(1 + z^2) - sqrt(abs(x) + 1)*a"},
       {"y", "cos(x)*tan(0.3*y) + asin(0.5*tanh(z)) + acos(0.4*sin(x)) - atan(y)*a*b"}});
}
inline Eigen::Vector3d all_functions_ref(const Eigen::VectorXd& u, const Eigen::VectorXd& p) {
  const double x = u[0], y = u[1], z = u[2], a = p[0], b = p[1];
  return {std::exp(-x * x) * std::sin(y) + std::log(1 + z * z) - std::sqrt(std::abs(x) + 1) * a,
          std::cos(x) * std::tan(0.3 * y) + std::asin(0.5 * std::tanh(z)) + std::acos(0.4 * std::sin(x)) -
              std::atan(y) * a * b,
          std::atan2(y, x + 2) + std::sinh(0.2 * z) * std::cosh(0.1 * x) + std::min(x, y) * std::max(y, z) +
              b * std::numbers::pi + x * x * x / (1 + y * y)};
}
/// Sum of the magnitudes of the terms of all_functions_ref: the scale of its rounding error.
inline double all_functions_scale(const Eigen::VectorXd& u, const Eigen::VectorXd& p) {
  const double x = u[0], y = u[1], z = u[2], a = p[0], b = p[1];
  return 1.0 + std::abs(std::sqrt(std::abs(x) + 1) * a) + std::log(1 + z * z) + std::abs(std::tan(0.3 * y)) +
         std::abs(std::atan(y) * a * b) + 3.0 + std::abs(std::sinh(0.2 * z) * std::cosh(0.1 * x)) +
         std::abs(std::min(x, y) * std::max(y, z)) + std::abs(b) * 4 + std::abs(x * x * x);
}

/// Polynomial model: f1 = x² y, f2 = x³ + c·x y² (c a parameter), so that
/// B and C are known exactly (see the derivative tests).
inline models::ExpressionModel polynomial() {
  return models::ExpressionModel({"x", "y"}, {{"c", 2.0}}, {{"x", "x^2*y"}, {"y", "x^3 + c*x*y^2"}});
}

}  // namespace expr_test
