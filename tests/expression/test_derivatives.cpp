// Exact derivatives of ExpressionModel: ∂f/∂x and ∂f/∂p (symbolic, compiled) and the derivative
// forms B = D²f[a,b], C = D³f[a,b,c] (Taylor arithmetic + polarisation), against closed forms
// and against central finite differences.
//
// Finite-difference tolerance: central differences with h = ε^(1/3)·max(1,|v|) have error
// ≈ h²·|f'''|/6 + ε·|f|/h ≈ 1e-11..1e-10 (relative) for these O(1) smooth fields, so 1e-7
// (relative to max(1, |value|)) leaves three orders of margin while still catching any wrong
// derivative rule (which is off by O(1)).
#include <doctest/doctest.h>

#include <random>

#include "tests/expression/helpers.hpp"
#include "tests/expression/models_fixture.hpp"

using expr_test::close;

namespace {
constexpr double kFdTol = 1e-7;

/// A random point of all_functions() away from the kinks of abs, min and max (|x|, |x-y|,
/// |y-z| > 0.05), so differences with steps ~1e-5 stay on one smooth piece.
Eigen::VectorXd smooth_point(std::mt19937& rng) {
  for (;;) {
    Eigen::VectorXd u = expr_test::random_vector(rng, 3, -1.5, 1.5);
    if (std::abs(u[0]) > 0.05 && std::abs(u[0] - u[1]) > 0.05 && std::abs(u[1] - u[2]) > 0.05) return u;
  }
}

/// B(a, b) by central differences of the (exact) Jacobian along b.
Eigen::VectorXd fd_second(const models::ExpressionModel& m, const Eigen::VectorXd& x, const Eigen::VectorXd& p,
                          const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const int n = m.dim();
  const double h = expr_test::fd_step(x.norm());
  Eigen::MatrixXd Jp(n, n), Jm(n, n);
  m.jacobian(x + h * b, p, Jp);
  m.jacobian(x - h * b, p, Jm);
  return (Jp - Jm) * a / (2 * h);
}

/// C(a, b, c) by central differences of the (exact) B along c.
Eigen::VectorXd fd_third(const models::ExpressionModel& m, const Eigen::VectorXd& x, const Eigen::VectorXd& p,
                         const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::VectorXd& c) {
  const int n = m.dim();
  const double h = expr_test::fd_step(x.norm());
  Eigen::VectorXd Bp(n), Bm(n);
  m.second_derivative(x + h * c, p, a, b, Bp);
  m.second_derivative(x - h * c, p, a, b, Bm);
  return (Bp - Bm) / (2 * h);
}

void check_fd(const Eigen::VectorXd& got, const Eigen::VectorXd& fd) {
  for (Eigen::Index i = 0; i < got.size(); ++i) CHECK(close(got[i], fd[i], kFdTol, 1.0));
}
}  // namespace

TEST_CASE("Jacobian equals central differences (Brusselator and every-function model)" *
          doctest::test_suite("expression")) {
  std::mt19937 rng(3);
  const models::ExpressionModel bru = expr_test::brusselator();
  const models::ExpressionModel all = expr_test::all_functions();
  for (int k = 0; k < 50; ++k) {
    for (const models::ExpressionModel* m : {&bru, &all}) {
      const Eigen::VectorXd x = m == &all ? smooth_point(rng) : expr_test::random_vector(rng, 2, -2, 2);
      const Eigen::VectorXd p = expr_test::random_vector(rng, 2, -1, 3);
      Eigen::MatrixXd J(m->dim(), m->dim());
      m->jacobian(x, p, J);
      const Eigen::MatrixXd fd = expr_test::fd_jacobian(*m, x, p);
      for (int j = 0; j < m->dim(); ++j) check_fd(J.col(j), fd.col(j));
    }
  }
}

TEST_CASE("Brusselator Jacobian equals the hand-derived matrix to rounding (1e-15)" *
          doctest::test_suite("expression")) {
  // J = [[-(b+1) + 2xy, x²], [b - 2xy, -x²]]: a few roundings, compared relative to the terms.
  const models::ExpressionModel m = expr_test::brusselator();
  std::mt19937 rng(4);
  Eigen::MatrixXd J(2, 2);
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXd u = expr_test::random_vector(rng, 2, -2, 2);
    const Eigen::VectorXd p = expr_test::random_vector(rng, 2, 0, 3);
    const double x = u[0], y = u[1], b = p[1];
    m.jacobian(u, p, J);
    const double s = 2 + b + 2 * std::abs(x * y) + x * x;
    CHECK(close(J(0, 0), -(b + 1) + 2 * x * y, 1e-15, s));
    CHECK(close(J(0, 1), x * x, 1e-15, s));
    CHECK(close(J(1, 0), b - 2 * x * y, 1e-15, s));
    CHECK(close(J(1, 1), -x * x, 1e-15, s));
  }
}

TEST_CASE("rhs_and_jacobian gives exactly rhs and jacobian" * doctest::test_suite("expression")) {
  const models::ExpressionModel m = expr_test::all_functions();
  std::mt19937 rng(5);
  const Eigen::VectorXd x = smooth_point(rng);
  const Eigen::VectorXd p = m.default_params();
  Eigen::VectorXd f1(3), f2(3);
  Eigen::MatrixXd J1(3, 3), J2(3, 3);
  m.rhs(x, p, f1);
  m.jacobian(x, p, J1);
  m.rhs_and_jacobian(x, p, f2, J2);
  CHECK(f1 == f2);  // same DAG nodes, same operations: bitwise equal
  CHECK(J1 == J2);
}

TEST_CASE("structural zeros of the Jacobian are skipped and written as 0" * doctest::test_suite("expression")) {
  const models::ExpressionModel m({"x", "y", "z"}, {{"w", 2.0}}, {{"x", "w*y"}, {"y", "-w*x"}, {"z", "z^2 + x"}});
  const std::vector<std::pair<int, int>> pattern{{0, 1}, {1, 0}, {2, 0}, {2, 2}};
  CHECK(m.jacobian_pattern() == pattern);
  Eigen::MatrixXd J = Eigen::MatrixXd::Constant(3, 3, 99.0);  // stale values must be cleared
  m.jacobian(Eigen::Vector3d(1, 2, 3), m.default_params(), J);
  CHECK(J == (Eigen::Matrix3d() << 0, 2, 0, -2, 0, 0, 1, 0, 6).finished());
}

TEST_CASE("∂f/∂p equals central differences and the Brusselator closed form" * doctest::test_suite("expression")) {
  std::mt19937 rng(6);
  const models::ExpressionModel all = expr_test::all_functions();
  const models::ExpressionModel bru = expr_test::brusselator();
  Eigen::VectorXd df(3), db(2);
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd x = smooth_point(rng);
    const Eigen::VectorXd p = expr_test::random_vector(rng, 2, -1, 1);
    for (int j = 0; j < 2; ++j) {
      all.param_derivative(x, p, j, df);
      check_fd(df, expr_test::fd_param(all, x, p, j));
    }
    const Eigen::Vector2d u = x.head(2);
    bru.param_derivative(u, p, 0, db);  // ∂/∂a = (1, 0)
    CHECK(db == Eigen::Vector2d(1.0, 0.0));
    bru.param_derivative(u, p, 1, db);  // ∂/∂b = (-x, x)
    CHECK(db == Eigen::Vector2d(-u[0], u[0]));
  }
}

TEST_CASE("B and C of the polynomial model equal their closed forms to rounding (1e-13)" *
          doctest::test_suite("expression")) {
  // f1 = x²y:         B1 = 2y a1b1 + 2x(a1b2 + a2b1),            C1 = 2(a1b1c2 + a1b2c1 + a2b1c1)
  // f2 = x³ + c·xy²:  B2 = 6x a1b1 + 2cy(a1b2 + a2b1) + 2cx a2b2,  C2 = 6 a1b1c1 + 2c(a1b2c2 + a2b1c2 + a2b2c1)
  // Taylor arithmetic on polynomials is exact up to rounding; polarisation subtracts values of
  // size |a±b|²·|D²f| (|a±b+c|³·|D³f|), so with O(1) vectors rounding is ~1e-15 of those terms:
  // 1e-13 relative to the term sum `s` is a safe bound.
  const models::ExpressionModel m = expr_test::polynomial();
  std::mt19937 rng(8);
  Eigen::VectorXd B(2), C(2);
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXd u = expr_test::random_vector(rng, 2, -2, 2);
    const Eigen::VectorXd p = expr_test::random_vector(rng, 1, -2, 2);
    const Eigen::VectorXd a = expr_test::random_vector(rng, 2, -1, 1);
    const Eigen::VectorXd b = k % 4 == 0 ? a : expr_test::random_vector(rng, 2, -1, 1);  // a == b: fast path
    const Eigen::VectorXd c = expr_test::random_vector(rng, 2, -1, 1);
    const double x = u[0], y = u[1], cc = p[0];
    const double s = 10 * (1 + std::abs(x) + std::abs(y)) * (1 + std::abs(cc)) * (a.norm() + b.norm() + c.norm() + 1);
    m.second_derivative(u, p, a, b, B);
    CHECK(close(B[0], 2 * y * a[0] * b[0] + 2 * x * (a[0] * b[1] + a[1] * b[0]), 1e-13, s));
    CHECK(close(B[1], 6 * x * a[0] * b[0] + 2 * cc * y * (a[0] * b[1] + a[1] * b[0]) + 2 * cc * x * a[1] * b[1],
                1e-13, s));
    m.third_derivative(u, p, a, b, c, C);
    CHECK(close(C[0], 2 * (a[0] * b[0] * c[1] + a[0] * b[1] * c[0] + a[1] * b[0] * c[0]), 1e-13, s));
    CHECK(close(C[1], 6 * a[0] * b[0] * c[0] + 2 * cc * (a[0] * b[1] * c[1] + a[1] * b[0] * c[1] + a[1] * b[1] * c[0]),
                1e-13, s));
  }
}

TEST_CASE("Brusselator B and C equal their closed forms and C does not depend on x" * doctest::test_suite("expression")) {
  // Only x²y is nonlinear: B = (1, -1)·[2y a1b1 + 2x(a1b2 + a2b1)], C = (1, -1)·2(a1b1c2 + a1b2c1 + a2b1c1).
  const models::ExpressionModel m = expr_test::brusselator();
  const Eigen::Vector2d u(1.3, -0.4), a(0.6, -0.8), b(0.3, 0.9), c(-0.5, 0.2);
  const double s = 10.0;  // term sum bound for these O(1) numbers; tolerance as in the case above
  Eigen::VectorXd B(2), C(2);
  m.second_derivative(u, m.default_params(), a, b, B);
  const double b1 = 2 * u[1] * a[0] * b[0] + 2 * u[0] * (a[0] * b[1] + a[1] * b[0]);
  CHECK(close(B[0], b1, 1e-13, s));
  CHECK(close(B[1], -b1, 1e-13, s));
  const double c1 = 2 * (a[0] * b[0] * c[1] + a[0] * b[1] * c[0] + a[1] * b[0] * c[0]);
  for (const Eigen::Vector2d& x : {Eigen::Vector2d(u), Eigen::Vector2d(-3.0, 7.0)}) {
    m.third_derivative(x, m.default_params(), a, b, c, C);
    CHECK(close(C[0], c1, 1e-13, s));
    CHECK(close(C[1], -c1, 1e-13, s));
  }
}

TEST_CASE("B equals differences of the exact Jacobian and C differences of B (every-function model)" *
          doctest::test_suite("expression")) {
  const models::ExpressionModel m = expr_test::all_functions();
  std::mt19937 rng(9);
  Eigen::VectorXd B(3), C(3);
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd x = smooth_point(rng);
    const Eigen::VectorXd p = expr_test::random_vector(rng, 2, -1, 1);
    const Eigen::VectorXd a = expr_test::random_vector(rng, 3, -1, 1);
    const Eigen::VectorXd b = expr_test::random_vector(rng, 3, -1, 1);
    const Eigen::VectorXd c = expr_test::random_vector(rng, 3, -1, 1);
    m.second_derivative(x, p, a, b, B);
    check_fd(B, fd_second(m, x, p, a, b));
    m.third_derivative(x, p, a, b, c, C);
    check_fd(C, fd_third(m, x, p, a, b, c));
  }
}

TEST_CASE("B is symmetric and C is symmetric in all arguments (1e-13)" * doctest::test_suite("expression")) {
  // Different polarisation sums of the same exact form: they differ by rounding only.
  const models::ExpressionModel m = expr_test::all_functions();
  std::mt19937 rng(10);
  const Eigen::VectorXd x = smooth_point(rng);
  const Eigen::VectorXd p = m.default_params();
  const Eigen::VectorXd a = expr_test::random_vector(rng, 3, -1, 1);
  const Eigen::VectorXd b = expr_test::random_vector(rng, 3, -1, 1);
  const Eigen::VectorXd c = expr_test::random_vector(rng, 3, -1, 1);
  Eigen::VectorXd r1(3), r2(3);
  m.second_derivative(x, p, a, b, r1);
  m.second_derivative(x, p, b, a, r2);
  for (int i = 0; i < 3; ++i) CHECK(close(r1[i], r2[i], 1e-13, 10.0));
  m.third_derivative(x, p, a, b, c, r1);
  for (const auto& [u, v, w] : {std::tuple{b, a, c}, std::tuple{c, b, a}, std::tuple{a, c, b}}) {
    m.third_derivative(x, p, u, v, w, r2);
    for (int i = 0; i < 3; ++i) CHECK(close(r1[i], r2[i], 1e-13, 10.0));
  }
}

TEST_CASE("B and C may write into one of their input vectors" * doctest::test_suite("expression")) {
  const models::ExpressionModel m = expr_test::polynomial();
  const Eigen::VectorXd x = Eigen::Vector2d(0.7, -1.1), p = m.default_params();
  const Eigen::VectorXd a = Eigen::Vector2d(0.3, 0.4), b = Eigen::Vector2d(-0.2, 0.9), c = Eigen::Vector2d(1, 1);
  Eigen::VectorXd want(2), out = a;
  m.second_derivative(x, p, a, b, want);
  m.second_derivative(x, p, out, b, out);
  CHECK(out == want);
  m.third_derivative(x, p, a, b, c, want);
  out = c;
  m.third_derivative(x, p, a, b, out, out);
  CHECK(out == want);
}

TEST_CASE("B and C through pow with real and variable exponents and atan2 in all quadrants" *
          doctest::test_suite("expression")) {
  // These reach Taylor's general pow (x^r with r not an integer, x^y, 2^y) and atan2 in all four
  // quadrants (y, z of either sign), which the every-function model does not. Same
  // finite-difference tolerance as above.
  const models::ExpressionModel m({"x", "y", "z"}, {{"r", 2.5}},
                                  {{"x", "x^r + x^y + 2^y"}, {"y", "atan2(y, z) + x^-1.5*z"}, {"z", "atan2(z, y)*x^0.5"}});
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> mag(0.3, 2.0);
  std::bernoulli_distribution negative(0.5);
  Eigen::VectorXd B(3), C(3);
  Eigen::MatrixXd J(3, 3);
  const Eigen::VectorXd p = m.default_params();
  for (int k = 0; k < 40; ++k) {
    const Eigen::VectorXd x = Eigen::Vector3d(mag(rng), (negative(rng) ? -1 : 1) * mag(rng),
                                              (negative(rng) ? -1 : 1) * mag(rng));  // x > 0: pow base
    const Eigen::VectorXd a = expr_test::random_vector(rng, 3, -1, 1);
    const Eigen::VectorXd b = expr_test::random_vector(rng, 3, -1, 1);
    const Eigen::VectorXd c = expr_test::random_vector(rng, 3, -1, 1);
    m.jacobian(x, p, J);
    const Eigen::MatrixXd fd = expr_test::fd_jacobian(m, x, p);
    for (int j = 0; j < 3; ++j) check_fd(J.col(j), fd.col(j));
    m.second_derivative(x, p, a, b, B);
    check_fd(B, fd_second(m, x, p, a, b));
    m.third_derivative(x, p, a, b, c, C);
    check_fd(C, fd_third(m, x, p, a, b, c));
  }
}
