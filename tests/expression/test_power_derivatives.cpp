// Derivatives of a^b (graph.hpp: b·a^(b-1)·a' when b' = 0, a^b·log(a)·b' when a' = 0, both
// otherwise): x^q with a parameter q at x = 0, where the textbook form a^b·(b'·log a + b·a'/a)
// is NaN, against closed forms; the 2nd and 3rd derivative forms (Taylor arithmetic, the zero
// base in scalar_ops.hpp) at x = 0, finite or infinite as the closed form says; a Hill-type
// model end to end; and central finite differences at random points x > 0.
//
// Tolerances:
//  - kRoundTol: the exact derivatives are a handful of operations (pow, a product or two), each
//    correctly rounded or within an ulp of it, so they agree with the closed form to a few ε
//    (relative); 1e-14 ≈ 45 ε.
//  - kFdTol: central differences with h = ε^(1/3)·max(1, |v|) err by ≈ 1e-11..1e-10 (relative)
//    on these O(1) smooth fields (see test_derivatives.cpp); 1e-7 leaves three orders of margin
//    and still catches a wrong rule (off by O(1)).
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <string>

#include "models/expression/graph.hpp"
#include "models/expression/tape.hpp"
#include "tests/expression/helpers.hpp"

using expr_test::close;

namespace {
constexpr double kRoundTol = 1e-14;
constexpr double kFdTol = 1e-7;

/// dx/dt = x^q with the exponent q a parameter (not a constant folded into the tape).
models::ExpressionModel power_model(double q) { return models::ExpressionModel({"x"}, {{"q", q}}, {{"x", "x^q"}}); }

/// k-th derivative of x^q at x > 0: q(q-1)...(q-k+1)·x^(q-k).
double power_derivative(double q, int k, double x) {
  double falling = 1.0;
  for (int i = 0; i < k; ++i) falling *= q - i;
  return falling * std::pow(x, q - k);
}

struct Forms {
  double jacobian, second, third;  // D f, D²f[1,1], D³f[1,1,1]
};
Forms forms_at(const models::ExpressionModel& m, double x) {
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, x);
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(1);
  Eigen::MatrixXd J(1, 1);
  Eigen::VectorXd B(1), C(1);
  m.jacobian(u, m.default_params(), J);
  m.second_derivative(u, m.default_params(), one, one, B);
  m.third_derivative(u, m.default_params(), one, one, one, C);
  return {J(0, 0), B[0], C[0]};
}

/// True when `got` is the closed form `want` (to rounding) or, for an infinite `want`, also
/// non-finite (the sign of an infinite third derivative is lost to polarisation: NaN).
bool matches(double got, double want) {
  if (!std::isfinite(want)) return !std::isfinite(got);
  return close(got, want, kRoundTol, 1.0);
}

/// The derivative forms of x^q at x = 0, from the limit x -> 0+ of the closed form: 0 below
/// order q, the falling factorial at order q (an integer q), infinite above a non-integer q.
double derivative_at_zero(double q, int k) {
  double falling = 1.0;
  for (int i = 0; i < k; ++i) falling *= q - i;
  if (k < q) return 0.0;
  if (k == q) return falling;
  return falling == 0.0 ? 0.0 : std::copysign(INFINITY, falling);
}
}  // namespace

TEST_CASE("x to a parameter power has the closed form derivatives at x equal to zero" *
          doctest::test_suite("expression")) {
  // q = 2, 3: polynomial, every form finite; q = 1.5, 2.5: J finite (0), a higher form infinite;
  // q = 0.5: J itself infinite, and the model must say so (+inf, not NaN from 0·log 0);
  // q = 0: x^0 ≡ 1, every derivative 0 (not 0·0^(-1) = NaN).
  for (const double q : {0.0, 1.0, 2.0, 3.0, 1.5, 2.5, 0.5}) {
    CAPTURE(q);
    const Forms f = forms_at(power_model(q), 0.0);
    CHECK(matches(f.jacobian, derivative_at_zero(q, 1)));
    CHECK(matches(f.second, derivative_at_zero(q, 2)));
    CHECK(matches(f.third, derivative_at_zero(q, 3)));
  }
  const Forms root = forms_at(power_model(0.5), 0.0);
  CHECK(root.jacobian == INFINITY);  // d/dx sqrt(x) -> +inf: reported as infinite, not as NaN
}

TEST_CASE("x to a parameter power has the closed form derivatives at positive x" *
          doctest::test_suite("expression")) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> xs(0.05, 3.0);
  for (const double q : {2.0, 3.0, 1.5, 0.5, -0.7, 4.25}) {
    const models::ExpressionModel m = power_model(q);
    for (int k = 0; k < 10; ++k) {
      const double x = xs(rng);
      CAPTURE(q);
      CAPTURE(x);
      const Forms f = forms_at(m, x);
      CHECK(close(f.jacobian, power_derivative(q, 1, x), kRoundTol, 1.0));
      CHECK(close(f.second, power_derivative(q, 2, x), kRoundTol, 1.0));
      CHECK(close(f.third, power_derivative(q, 3, x), kRoundTol, 1.0));
    }
  }
}

TEST_CASE("the state derivative of a power whose exponent is free of the state has no log" *
          doctest::test_suite("expression")) {
  // A log in ∂/∂x would be evaluated at x = 0 (log 0 = -inf, times 0 = NaN): it must not be
  // there, whether the exponent is a number, a parameter or an expression of parameters, and
  // constant folding must not bring it back.
  models::ExprGraph g;
  const std::vector<std::string> names = {"x", "q", "k"};
  const models::NodeId x = g.variable(0), q = g.variable(1), k = g.variable(2);
  for (const models::NodeId exponent : {g.constant(3.0), q, g.mul(q, k), g.add(g.constant(2.0), q)}) {
    const std::string d = g.to_string(g.derivative(g.binary(models::Op::Pow, x, exponent), 0), names);
    CAPTURE(d);
    CHECK(d.find("log") == std::string::npos);
  }
  // q·x^(q-1) as the internal op powderiv (0 at q = 0), and the old form for a number.
  CHECK(g.to_string(g.derivative(g.binary(models::Op::Pow, x, q), 0), names) == "powderiv(x, q)");
  CHECK(g.to_string(g.derivative(g.binary(models::Op::Pow, x, g.constant(3.0)), 0), names) == "(3 * (x ^ 2))");
  // a^x with a constant a: the log of the constant is folded to a number.
  const std::string two_x = g.to_string(g.derivative(g.binary(models::Op::Pow, g.constant(2.0), x), 0), names);
  CHECK(two_x == "((2 ^ x) * 0.6931471805599453)");
  CHECK(g.is_constant(g.binary(models::Op::Pow, g.constant(2.0), g.constant(3.0)), 8.0));
}

TEST_CASE("powers with varying bases and exponents match finite differences at positive points" *
          doctest::test_suite("expression")) {
  // Every branch of the rule: b' = 0 (x^q, x^3), a' = 0 (q^y, 2^x) and both (y^x, x^(q*y)), in
  // the states and in the parameter q; also B and C against differences of J and B.
  const models::ExpressionModel m({"x", "y"}, {{"q", 1.7}},
                                  {{"x", "x^q + q^y - x^3*y"}, {"y", "y^x + x^(q*y) + 2^x"}});
  std::mt19937 rng(17);
  Eigen::MatrixXd J(2, 2);
  Eigen::VectorXd dp(2), B(2), Bp(2), Bm(2), C(2);
  for (int k = 0; k < 30; ++k) {
    const Eigen::VectorXd u = expr_test::random_vector(rng, 2, 0.2, 2.0);
    const Eigen::VectorXd p = expr_test::random_vector(rng, 1, 0.3, 3.0);
    const Eigen::VectorXd a = expr_test::random_vector(rng, 2, -1, 1);
    const Eigen::VectorXd b = expr_test::random_vector(rng, 2, -1, 1);
    const Eigen::VectorXd c = expr_test::random_vector(rng, 2, -1, 1);
    m.jacobian(u, p, J);
    const Eigen::MatrixXd fd = expr_test::fd_jacobian(m, u, p);
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) CHECK(close(J(i, j), fd(i, j), kFdTol, 1.0));
    m.param_derivative(u, p, 0, dp);
    const Eigen::VectorXd fdp = expr_test::fd_param(m, u, p, 0);
    for (int i = 0; i < 2; ++i) CHECK(close(dp[i], fdp[i], kFdTol, 1.0));
    // B(a, b) against (J(u + h b) - J(u - h b)) a / 2h; C(a, b, c) against differences of B.
    const double h = expr_test::fd_step(u.norm());
    Eigen::MatrixXd Jp(2, 2), Jm(2, 2);
    m.jacobian(u + h * b, p, Jp);
    m.jacobian(u - h * b, p, Jm);
    m.second_derivative(u, p, a, b, B);
    const Eigen::VectorXd fdB = (Jp - Jm) * a / (2 * h);
    m.second_derivative(u + h * c, p, a, b, Bp);
    m.second_derivative(u - h * c, p, a, b, Bm);
    m.third_derivative(u, p, a, b, c, C);
    const Eigen::VectorXd fdC = (Bp - Bm) / (2 * h);
    for (int i = 0; i < 2; ++i) {
      CHECK(close(B[i], fdB[i], kFdTol, 1.0));
      CHECK(close(C[i], fdC[i], kFdTol, 1.0));
    }
  }
}

TEST_CASE("a base and an exponent that both vary give finite derivatives at a zero base" *
          doctest::test_suite("expression")) {
  // d/dx x^(x+q) = x^(x+q)·log x + (x+q)·x^(x+q-1): at x = 0 with q > 1 both terms vanish
  // (x^b·log x -> 0); with q = 1 the second is 1. 0^x (x > 0) is 0 with derivative 0.
  for (const double q : {1.0, 2.0, 2.5}) {
    CAPTURE(q);
    const models::ExpressionModel m({"x"}, {{"q", q}}, {{"x", "x^(x + q)"}});
    Eigen::MatrixXd J(1, 1);
    m.jacobian(Eigen::VectorXd::Zero(1), m.default_params(), J);
    CHECK(J(0, 0) == (q == 1.0 ? 1.0 : 0.0));
  }
  const models::ExpressionModel zero_base({"x"}, {{"z", 0.0}}, {{"x", "z^x"}});
  Eigen::MatrixXd J(1, 1);
  zero_base.jacobian(Eigen::VectorXd::Constant(1, 0.7), zero_base.default_params(), J);
  CHECK(J(0, 0) == 0.0);
}

TEST_CASE("a Hill model at the origin has the closed form Jacobian and derivative forms" *
          doctest::test_suite("expression")) {
  // x' = a·x^n/(K^n + x^n) - x, y' = x - y with n, K, a parameters. At the origin, for n > 1
  // the Hill term is flat: J = [[-1, 0], [1, -1]]; n = 1 adds a/K to J(0, 0). ∂f/∂n is 0 there
  // (x^n·log x -> 0). B(e_x, e_x) is 2a/K² for n = 2 and 0 for n = 3; C(e_x, e_x, e_x) is 0
  // for n = 2 and 6a/K³ for n = 3 (x^n/K^n + O(x^(2n))).
  const double a = 1.3, K = 0.8;
  for (const double n : {1.0, 2.0, 3.0, 2.6}) {
    CAPTURE(n);
    const models::ExpressionModel m({"x", "y"}, {{"n", n}, {"K", K}, {"a", a}},
                                    {{"x", "a*x^n/(K^n + x^n) - x"}, {"y", "x - y"}});
    const Eigen::VectorXd origin = Eigen::VectorXd::Zero(2);
    const Eigen::VectorXd p = m.default_params();
    Eigen::MatrixXd J(2, 2);
    m.jacobian(origin, p, J);
    Eigen::MatrixXd want(2, 2);
    want << (n == 1.0 ? a / K : 0.0) - 1.0, 0.0, 1.0, -1.0;
    CHECK(J.allFinite());
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) CHECK(close(J(i, j), want(i, j), kRoundTol, 1.0));
    Eigen::VectorXd dn(2);
    m.param_derivative(origin, p, 0, dn);
    CHECK(dn.isZero(0.0));
    const Eigen::VectorXd ex = Eigen::Vector2d(1.0, 0.0);
    Eigen::VectorXd B(2), C(2);
    m.second_derivative(origin, p, ex, ex, B);
    m.third_derivative(origin, p, ex, ex, ex, C);
    if (n == 2.0) {
      CHECK(close(B[0], 2 * a / (K * K), kRoundTol, 1.0));
      CHECK(C[0] == 0.0);
    } else if (n == 3.0) {
      CHECK(B[0] == 0.0);
      CHECK(close(C[0], 6 * a / (K * K * K), kRoundTol, 1.0));
    } else if (n == 2.6) {  // C² but not C³ at 0: B = 0, C infinite (not a finite number)
      CHECK(B[0] == 0.0);
      CHECK(!std::isfinite(C[0]));
    }
    CHECK(B[1] == 0.0);
    CHECK(C[1] == 0.0);
  }
}

TEST_CASE("second symbolic derivatives of powers match finite differences of the first" *
          doctest::test_suite("expression")) {
  // The rules of the internal ops powlog and powderiv (graph.cpp), reached by differentiating
  // a derivative: all second partials of x^(q*y) + y^x + x^q in (x, y, q), at random points
  // with positive bases, against central differences of the (exact) first partials.
  models::ExprGraph g;
  const models::NodeId x = g.variable(0), y = g.variable(1), q = g.variable(2);
  const models::NodeId f = g.add(g.add(g.binary(models::Op::Pow, x, g.mul(q, y)), g.binary(models::Op::Pow, y, x)),
                                 g.binary(models::Op::Pow, x, q));
  std::vector<models::NodeId> first, second;
  for (int i = 0; i < 3; ++i) first.push_back(g.derivative(f, i));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) second.push_back(g.derivative(first[static_cast<std::size_t>(i)], j));
  const models::Tape t1(g, first, 3), t2(g, second, 3);
  std::vector<double> s1, s2;
  t1.prepare(s1);
  t2.prepare(s2);
  auto grad = [&](const Eigen::Vector3d& v, int i) {
    std::copy(v.data(), v.data() + 3, s1.begin());
    t1.run(s1.data());
    return s1[static_cast<std::size_t>(t1.output_slot(i))];
  };
  std::mt19937 rng(19);
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector3d v = expr_test::random_vector(rng, 3, 0.3, 2.0);
    std::copy(v.data(), v.data() + 3, s2.begin());
    t2.run(s2.data());
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        const double h = expr_test::fd_step(v[j]);
        Eigen::Vector3d vp = v, vm = v;
        vp[j] += h;
        vm[j] -= h;
        const double fd = (grad(vp, i) - grad(vm, i)) / (vp[j] - vm[j]);
        CHECK(close(s2[static_cast<std::size_t>(t2.output_slot(3 * i + j))], fd, kFdTol, 1.0));
      }
    }
  }
}
