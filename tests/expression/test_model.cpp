// ExpressionModel evaluation: rhs against hand-written C++ for the Brusselator and a model using
// every function; names, defaults, copies, and argument checks.
#include <doctest/doctest.h>

#include <memory>
#include <random>

#include "tests/expression/helpers.hpp"
#include "tests/expression/models_fixture.hpp"

using expr_test::close;

TEST_CASE("Brusselator rhs equals the C++ formula (relative 1e-14)" * doctest::test_suite("expression")) {
  // Same operations in the same order up to commutation (exact in IEEE) and x^2 = x*x: the
  // results agree to the last bit or so; 1e-14 of the term magnitude covers one-ulp differences.
  const models::ExpressionModel m = expr_test::brusselator();
  std::mt19937 rng(1);
  Eigen::VectorXd f(2);
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd x = expr_test::random_vector(rng, 2, -3, 3);
    const Eigen::VectorXd p = expr_test::random_vector(rng, 2, 0, 4);
    m.rhs(x, p, f);
    const Eigen::Vector2d want = expr_test::brusselator_ref(x, p);
    const double scale = 1 + std::abs(p[0]) + (std::abs(p[1]) + 1) * std::abs(x[0]) + x[0] * x[0] * std::abs(x[1]);
    CHECK(close(f[0], want[0], 1e-14, scale));
    CHECK(close(f[1], want[1], 1e-14, scale));
  }
}

TEST_CASE("3-state model with every function: rhs equals the C++ formula (relative 1e-14)" *
          doctest::test_suite("expression")) {
  // Tolerance as above, relative to the sum of the term magnitudes (all_functions_scale).
  const models::ExpressionModel m = expr_test::all_functions();
  std::mt19937 rng(2);
  Eigen::VectorXd f(3);
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd x = expr_test::random_vector(rng, 3, -1.5, 1.5);
    const Eigen::VectorXd p = expr_test::random_vector(rng, 2, -1, 1);
    m.rhs(x, p, f);
    const Eigen::Vector3d want = expr_test::all_functions_ref(x, p);
    const double scale = expr_test::all_functions_scale(x, p);
    for (int i = 0; i < 3; ++i) CHECK(close(f[i], want[i], 1e-14, scale));
  }
}

TEST_CASE("names and defaults keep the given order and equations are matched by name" *
          doctest::test_suite("expression")) {
  const models::ExpressionModel m = expr_test::all_functions();
  CHECK(m.dim() == 3);
  CHECK(m.state_names() == std::vector<std::string>{"x", "y", "z"});
  CHECK(m.param_names() == std::vector<std::string>{"a", "b"});
  CHECK(m.default_params() == Eigen::Vector2d(0.7, -0.3));
  CHECK(m.equation(0) == "exp(-x^2)*sin(y) + log(1 + z^2) - sqrt(abs(x) + 1)*a");  // given 2nd
  const models::ExpressionModel none({"x"}, {}, {{"x", "-x"}});
  CHECK(none.param_names().empty());
  CHECK(none.default_params().size() == 0);
}

TEST_CASE("a copy is an independent instance that outlives the original" *
          doctest::test_suite("expression")) {
  auto original = std::make_unique<models::ExpressionModel>(expr_test::brusselator());
  const Eigen::Vector2d x(0.5, 1.5), y(2.0, -1.0);
  const Eigen::VectorXd p = original->default_params();
  Eigen::VectorXd fx(2), fy(2), f(2);
  original->rhs(x, p, fx);
  original->rhs(y, p, fy);
  const models::ExpressionModel copy = *original;
  original->rhs(x, p, f);  // leaves x's values in the original's buffers
  copy.rhs(y, p, f);
  CHECK(f == fy);
  original.reset();
  copy.rhs(x, p, f);
  CHECK(f == fx);
}

TEST_CASE("wrong sizes and parameter indices throw instead of reading out of bounds" *
          doctest::test_suite("expression")) {
  const models::ExpressionModel m = expr_test::brusselator();
  Eigen::VectorXd f(2);
  Eigen::MatrixXd J(2, 2);
  CHECK_THROWS_AS(m.rhs(Eigen::VectorXd::Zero(3), m.default_params(), f), std::invalid_argument);
  CHECK_THROWS_AS(m.jacobian(Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(1), J), std::invalid_argument);
  CHECK_THROWS_AS(m.param_derivative(Eigen::VectorXd::Zero(2), m.default_params(), 2, f), std::out_of_range);
}

TEST_CASE("a parameter-free constant equation and an unused parameter work" * doctest::test_suite("expression")) {
  const models::ExpressionModel m({"x", "y"}, {{"unused", 5.0}, {"k", 2.0}}, {{"x", "3"}, {"y", "k*x"}});
  Eigen::VectorXd f(2), df(2);
  Eigen::MatrixXd J(2, 2);
  m.rhs(Eigen::Vector2d(1.5, 0.0), m.default_params(), f);
  CHECK(f == Eigen::Vector2d(3.0, 3.0));
  m.jacobian(Eigen::Vector2d(1.5, 0.0), m.default_params(), J);
  CHECK(J == (Eigen::Matrix2d() << 0, 0, 2, 0).finished());
  m.param_derivative(Eigen::Vector2d(1.5, 0.0), m.default_params(), 0, df);
  CHECK(df == Eigen::Vector2d::Zero());
  m.param_derivative(Eigen::Vector2d(1.5, 0.0), m.default_params(), 1, df);
  CHECK(df == Eigen::Vector2d(0.0, 1.5));
}
