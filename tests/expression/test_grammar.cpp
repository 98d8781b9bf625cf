// Grammar of case-file expressions: precedence, associativity, unary minus, numbers, functions
// against <cmath>, the constant pi, and the simplifications applied while parsing.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "models/expression/compiled_expression.hpp"
#include "models/expression/parser.hpp"
#include "tests/expression/helpers.hpp"

using models::CompiledExpression;
using models::evaluate_expression;

namespace {
double eval_xy(const std::string& text, double x, double y) {
  const std::array<std::pair<std::string, double>, 2> v{{{"x", x}, {"y", y}}};
  return evaluate_expression(text, v);
}
}  // namespace

// Exact comparisons below: every case is a short computation on small integers or powers of
// two, so the double result is exact whatever the evaluation order.

TEST_CASE("^ is right-associative: 2^3^2 = 2^9 = 512" * doctest::test_suite("expression")) {
  CHECK(evaluate_expression("2^3^2") == 512.0);
  CHECK(evaluate_expression("(2^3)^2") == 64.0);
  CHECK(evaluate_expression("2^2^-1") == std::pow(2.0, 0.5));  // 2^(2^(-1))
}

TEST_CASE("^ binds tighter than unary minus: -x^2 = -(x^2)" * doctest::test_suite("expression")) {
  CHECK(eval_xy("-x^2", 3.0, 0.0) == -9.0);
  CHECK(eval_xy("(-x)^2", 3.0, 0.0) == 9.0);
  CHECK(evaluate_expression("-2^2") == -4.0);
  CHECK(evaluate_expression("-2^-2") == -0.25);
  CHECK(eval_xy("2 - x^2", 3.0, 0.0) == -7.0);
}

TEST_CASE("a signed exponent parses: 2^-1 = 0.5 and 2^-x = 2^(-x) and 2^-1^2 = 2^(-(1^2))" *
          doctest::test_suite("expression")) {
  CHECK(evaluate_expression("2^-1") == 0.5);
  CHECK(evaluate_expression("2^+3") == 8.0);
  CHECK(eval_xy("2^-x", 2.0, 0.0) == 0.25);
  CHECK(evaluate_expression("2^-1^2") == 0.5);
  CHECK(evaluate_expression("2^--1") == 2.0);
}

TEST_CASE("* / bind tighter than + - and ^ tighter than * / and all binary ops but ^ group left" *
          doctest::test_suite("expression")) {
  CHECK(evaluate_expression("2 + 3 * 4") == 14.0);
  CHECK(evaluate_expression("(2 + 3) * 4") == 20.0);
  CHECK(evaluate_expression("2 * 3 ^ 2") == 18.0);
  CHECK(evaluate_expression("2 ^ 3 * 2") == 16.0);
  CHECK(evaluate_expression("1 - 2 - 3") == -4.0);
  CHECK(evaluate_expression("8 / 4 / 2") == 1.0);
  CHECK(evaluate_expression("8 / 4 * 2") == 4.0);
  CHECK(evaluate_expression("2 - 3 + 4") == 3.0);
  CHECK(evaluate_expression("((((1))))") == 1.0);
}

TEST_CASE("unary minus and plus forms" * doctest::test_suite("expression")) {
  CHECK(eval_xy("-x", 2.0, 0.0) == -2.0);
  CHECK(eval_xy("--x", 2.0, 0.0) == 2.0);
  CHECK(eval_xy("-(-x)", 2.0, 0.0) == 2.0);
  CHECK(eval_xy("+x", 2.0, 0.0) == 2.0);
  CHECK(eval_xy("x - -y", 2.0, 3.0) == 5.0);
  CHECK(eval_xy("x--y", 2.0, 3.0) == 5.0);
  CHECK(eval_xy("x*-y", 2.0, 3.0) == -6.0);
  CHECK(eval_xy("-x*y", 2.0, 3.0) == -6.0);
  CHECK(eval_xy("x/-y", 3.0, 2.0) == -1.5);
  CHECK(eval_xy("-3 * -2", 0.0, 0.0) == 6.0);
  CHECK(eval_xy("-sin(x)", 0.5, 0.0) == -std::sin(0.5));
}

TEST_CASE("number forms 1e-3 .5 1. 1.5E+2 and whitespace" * doctest::test_suite("expression")) {
  CHECK(evaluate_expression("1e-3") == 1e-3);
  CHECK(evaluate_expression(".5") == 0.5);
  CHECK(evaluate_expression("1.") == 1.0);
  CHECK(evaluate_expression("1.5E+2") == 150.0);
  CHECK(evaluate_expression("3e2") == 300.0);
  CHECK(evaluate_expression("0.1") == 0.1);  // from_chars: correctly rounded, as the C++ literal
  CHECK(eval_xy(" \tx +\n y ", 1.0, 2.0) == 3.0);
}

TEST_CASE("pi is the constant std::numbers::pi" * doctest::test_suite("expression")) {
  CHECK(evaluate_expression("pi") == std::numbers::pi);
  CHECK(evaluate_expression("2*pi") == 2.0 * std::numbers::pi);
  CHECK(evaluate_expression("cos(pi)") == -1.0);
}

TEST_CASE("functions agree with <cmath> at random points (relative 1e-14)" * doctest::test_suite("expression")) {
  // One function call on the tape calls the same libm routine as the reference, so agreement is
  // expected to the last bit; 1e-14 relative leaves room for a different but equally valid
  // instruction sequence. Domains avoid poles and branch points.
  struct Case {
    const char* text;
    std::function<double(double, double)> ref;
    double lo, hi;
  };
  const std::vector<Case> cases{
      {"exp(x)", [](double x, double) { return std::exp(x); }, -5, 5},
      {"log(x)", [](double x, double) { return std::log(x); }, 1e-3, 10},
      {"sqrt(x)", [](double x, double) { return std::sqrt(x); }, 0, 10},
      {"sin(x)", [](double x, double) { return std::sin(x); }, -7, 7},
      {"cos(x)", [](double x, double) { return std::cos(x); }, -7, 7},
      {"tan(x)", [](double x, double) { return std::tan(x); }, -1.5, 1.5},
      {"asin(x)", [](double x, double) { return std::asin(x); }, -1, 1},
      {"acos(x)", [](double x, double) { return std::acos(x); }, -1, 1},
      {"atan(x)", [](double x, double) { return std::atan(x); }, -10, 10},
      {"sinh(x)", [](double x, double) { return std::sinh(x); }, -5, 5},
      {"cosh(x)", [](double x, double) { return std::cosh(x); }, -5, 5},
      {"tanh(x)", [](double x, double) { return std::tanh(x); }, -5, 5},
      {"abs(x)", [](double x, double) { return std::abs(x); }, -5, 5},
      {"atan2(y, x)", [](double x, double y) { return std::atan2(y, x); }, -3, 3},
      {"min(x, y)", [](double x, double y) { return std::min(x, y); }, -3, 3},
      {"max(x, y)", [](double x, double y) { return std::max(x, y); }, -3, 3},
      {"x^y", [](double x, double y) { return std::pow(x, y); }, 0.1, 3},
      {"x^3", [](double x, double) { return x * x * x; }, -3, 3},
      {"x^-2", [](double x, double) { return 1.0 / (x * x); }, 0.5, 3},
      {"x^0.5", [](double x, double) { return std::pow(x, 0.5); }, 0, 3},
      {"exp(-x^2)*sin(3*y) + log(1 + x^2)/cosh(y)",
       [](double x, double y) { return std::exp(-x * x) * std::sin(3 * y) + std::log(1 + x * x) / std::cosh(y); },
       -2, 2},
  };
  std::mt19937 rng(20240613);
  for (const Case& c : cases) {
    CAPTURE(c.text);
    const CompiledExpression e(c.text, {"x", "y"});
    std::uniform_real_distribution<double> u(c.lo, c.hi);
    for (int k = 0; k < 50; ++k) {
      const std::array<double, 2> v{u(rng), u(rng)};
      const double want = c.ref(v[0], v[1]);
      CAPTURE(v[0]);
      CAPTURE(v[1]);
      CHECK(expr_test::close(e(v), want, 1e-14, 1.0));
    }
  }
}

TEST_CASE("min and max keep the first argument on a tie like std::min and std::max" *
          doctest::test_suite("expression")) {
  CHECK(std::signbit(eval_xy("min(x, y)", -0.0, 0.0)));
  CHECK(!std::signbit(eval_xy("max(x, y)", 0.0, -0.0)));
}

TEST_CASE("light simplification while parsing: x*1+0 x*0 x^1 x^0 x-x -(-x) and constant folding" *
          doctest::test_suite("expression")) {
  const std::vector<std::string> xy{"x", "y"};
  CHECK(CompiledExpression("x*1 + 0", xy).simplified() == "x");
  CHECK(CompiledExpression("0 + 1*x", xy).simplified() == "x");
  CHECK(CompiledExpression("x*0 + y*0", xy).simplified() == "0");
  CHECK(CompiledExpression("x^1", xy).simplified() == "x");
  CHECK(CompiledExpression("x^0", xy).simplified() == "1");
  CHECK(CompiledExpression("1^x", xy).simplified() == "1");
  CHECK(CompiledExpression("x - x", xy).simplified() == "0");
  CHECK(CompiledExpression("-(-x)", xy).simplified() == "x");
  CHECK(CompiledExpression("x/1", xy).simplified() == "x");
  CHECK(CompiledExpression("0/x", xy).simplified() == "0");
  CHECK(CompiledExpression("2*3 + 4^0.5", xy).simplified() == "8");
  CHECK(CompiledExpression("x + -y", xy).simplified() == "(x - y)");
  CHECK(CompiledExpression("x - -y", xy).simplified() == CompiledExpression("x + y", xy).simplified());
}

TEST_CASE("hash-consing: equal subexpressions are one node (y*exp(x) and exp(x)*y too)" *
          doctest::test_suite("expression")) {
  models::ExprGraph g;
  const std::vector<std::string> names{"x", "y"};
  const models::NodeId r = models::parse_expression(g, "exp(x)*y + y*exp(x)", names, "k");
  CHECK(g.size() == 5);  // x, exp(x), y, exp(x)*y, sum
  const int before = g.size();
  CHECK(models::parse_expression(g, "y * exp(x) + exp(x) * y", names, "k") == r);
  CHECK(g.size() == before);
}

TEST_CASE("CompiledExpression gradient is the exact derivative of every function" *
          doctest::test_suite("expression")) {
  // Symbolic derivative vs the textbook formula, evaluated in double: both are a handful of
  // correctly rounded operations, so they agree to ~10 ulp; 1e-13 relative (scale 1) is safe
  // at points away from poles.
  struct Case {
    const char* text;
    std::function<double(double)> d;  // d/dx at x (y = 0.7 where used)
    double lo, hi;
  };
  const double y = 0.7;
  const std::vector<Case> cases{
      {"exp(x)", [](double x) { return std::exp(x); }, -3, 3},
      {"log(x)", [](double x) { return 1 / x; }, 0.1, 5},
      {"sqrt(x)", [](double x) { return 0.5 / std::sqrt(x); }, 0.1, 5},
      {"sin(x)", [](double x) { return std::cos(x); }, -3, 3},
      {"cos(x)", [](double x) { return -std::sin(x); }, -3, 3},
      {"tan(x)", [](double x) { return 1 / (std::cos(x) * std::cos(x)); }, -1.2, 1.2},
      {"asin(x)", [](double x) { return 1 / std::sqrt(1 - x * x); }, -0.9, 0.9},
      {"acos(x)", [](double x) { return -1 / std::sqrt(1 - x * x); }, -0.9, 0.9},
      {"atan(x)", [](double x) { return 1 / (1 + x * x); }, -3, 3},
      {"sinh(x)", [](double x) { return std::cosh(x); }, -3, 3},
      {"cosh(x)", [](double x) { return std::sinh(x); }, -3, 3},
      {"tanh(x)", [](double x) { return 1 / (std::cosh(x) * std::cosh(x)); }, -3, 3},
      {"abs(x)", [](double x) { return x > 0 ? 1.0 : -1.0; }, -3, 3},
      {"atan2(y, x)", [y](double x) { return -y / (x * x + y * y); }, -3, 3},
      {"atan2(x, y)", [y](double x) { return y / (x * x + y * y); }, -3, 3},
      {"min(x, y)", [y](double x) { return x < y ? 1.0 : 0.0; }, -3, 3},
      {"max(x, y)", [y](double x) { return x > y ? 1.0 : 0.0; }, -3, 3},
      {"x^3", [](double x) { return 3 * x * x; }, -3, 3},
      {"x^2.5", [](double x) { return 2.5 * std::pow(x, 1.5); }, 0.1, 3},
      {"y^x", [y](double x) { return std::pow(y, x) * std::log(y); }, -3, 3},
      {"x^x", [](double x) { return std::pow(x, x) * (std::log(x) + 1); }, 0.1, 3},
      {"x/(1 + x^2)", [](double x) { return (1 - x * x) / ((1 + x * x) * (1 + x * x)); }, -3, 3},
  };
  std::mt19937 rng(7);
  for (const Case& c : cases) {
    CAPTURE(c.text);
    const CompiledExpression e(c.text, {"x", "y"});
    std::uniform_real_distribution<double> u(c.lo, c.hi);
    for (int k = 0; k < 30; ++k) {
      const std::array<double, 2> v{u(rng), y};
      std::array<double, 2> g{};
      e.gradient(v, g);
      CAPTURE(v[0]);
      CHECK(expr_test::close(g[0], c.d(v[0]), 1e-13, 1.0));
    }
  }
}

TEST_CASE("reserved names are the function names and pi and identifiers are letters digits and underscores" *
          doctest::test_suite("expression")) {
  CHECK(models::expression_functions().size() == 16);
  for (const auto& f : models::expression_functions()) CHECK(models::is_reserved_name(f.name));
  CHECK(models::is_reserved_name("pi"));
  CHECK(!models::is_reserved_name("x"));
  CHECK(models::is_identifier("_a1"));
  CHECK(!models::is_identifier("1a"));
  CHECK(!models::is_identifier("a-b"));
  CHECK(!models::is_identifier(""));
}
