// Every error path of the parser and of ExpressionModel's validation: the exception type, the
// message shape "key: position N: reason", the key and the 1-based column.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "models/expression/compiled_expression.hpp"
#include "models/expression/expression_model.hpp"

using models::ExpressionError;
using models::ExpressionModel;

namespace {
/// The error thrown by parsing `text` over variables x, y with key "k" (fails the test if none).
ExpressionError parse_error(const std::string& text) {
  try {
    models::CompiledExpression e(text, {"x", "y"}, "k");
  } catch (const ExpressionError& e) {
    return e;
  }
  FAIL("no ExpressionError for: " << text);
  return ExpressionError("", 0, "");
}

struct Expect {
  std::string text;
  int position;
  std::string reason;
};

void check_all(const std::vector<Expect>& cases) {
  for (const Expect& c : cases) {
    CAPTURE(c.text);
    const ExpressionError e = parse_error(c.text);
    CHECK(e.key() == "k");
    CHECK(e.position() == c.position);
    CHECK(e.reason() == c.reason);
    CHECK(std::string(e.what()) == "k: position " + std::to_string(c.position) + ": " + c.reason);
  }
}

/// The error thrown by constructing a model (fails the test if none).
template <class... A>
ExpressionError model_error(A&&... args) {
  try {
    ExpressionModel m(std::forward<A>(args)...);
  } catch (const ExpressionError& e) {
    return e;
  }
  FAIL("no ExpressionError");
  return ExpressionError("", 0, "");
}

using Params = std::vector<std::pair<std::string, double>>;
using Eqs = std::vector<std::pair<std::string, std::string>>;
}  // namespace

TEST_CASE("error message shape: 'model.equations.x: position 7: unknown name 'z''" * doctest::test_suite("expression")) {
  const ExpressionError e = model_error(std::vector<std::string>{"x", "y"}, Params{{"a", 1.0}},
                                        Eqs{{"x", "2*x + z"}, {"y", "a"}});
  CHECK(std::string(e.what()) == "model.equations.x: position 7: unknown name 'z'");
  CHECK(e.key() == "model.equations.x");
  CHECK(e.position() == 7);
  CHECK(e.reason() == "unknown name 'z'");
  static_assert(std::is_base_of_v<std::runtime_error, ExpressionError>);
}

TEST_CASE("syntax error: a missing operand is reported at the offending token" * doctest::test_suite("expression")) {
  check_all({
      {"x + * y", 5, "expected an operand, found '*'"},
      {"x +", 4, "expected an operand, found end of expression"},
      {"2^", 3, "expected an operand, found end of expression"},
      {"()", 2, "expected an operand, found ')'"},
      {"min(x,)", 7, "expected an operand, found ')'"},
      {"* x", 1, "expected an operand, found '*'"},
      {"x + ,", 5, "expected an operand, found ','"},
  });
}

TEST_CASE("unknown name and unknown function are reported at the name's column" * doctest::test_suite("expression")) {
  check_all({
      {"x + z", 5, "unknown name 'z'"},
      {"x*y + sin(zeta)", 11, "unknown name 'zeta'"},
      {"foo(x)", 1, "unknown function 'foo'"},
      {"2 * Sin(x)", 5, "unknown function 'Sin'"},  // names are case-sensitive
      {"x(2)", 1, "'x' is not a function"},
      {"pi(2)", 1, "'pi' is not a function"},
      {"sin x", 1, "function 'sin' needs arguments: sin(...)"},
      {"x + exp", 5, "function 'exp' needs arguments: exp(...)"},
  });
}

TEST_CASE("a wrong argument count is reported at the function name" * doctest::test_suite("expression")) {
  check_all({
      {"sin(x, y)", 1, "function 'sin' takes 1 argument, got 2"},
      {"x + atan2(x)", 5, "function 'atan2' takes 2 arguments, got 1"},
      {"min()", 1, "function 'min' takes 2 arguments, got 0"},
      {"max(x, y, 1)", 1, "function 'max' takes 2 arguments, got 3"},
      {"exp()", 1, "function 'exp' takes 1 argument, got 0"},
  });
}

TEST_CASE("unbalanced parentheses: an unclosed '(' or a stray ')' is reported at its column" *
          doctest::test_suite("expression")) {
  check_all({
      {"(x + 1", 1, "unbalanced parentheses: '(' is never closed"},
      {"x + (y * (x + 1)", 5, "unbalanced parentheses: '(' is never closed"},
      {"sin(x", 4, "unbalanced parentheses: '(' is never closed"},
      {"x + 1)", 6, "unbalanced parentheses: ')' without matching '('"},
      {"(x))", 4, "unbalanced parentheses: ')' without matching '('"},
  });
}

TEST_CASE("empty expression: position 1" * doctest::test_suite("expression")) {
  check_all({
      {"", 1, "empty expression"},
      {"   ", 1, "empty expression"},
  });
}

TEST_CASE("trailing garbage and missing operators" * doctest::test_suite("expression")) {
  check_all({
      {"x y", 3, "unexpected 'y' after a complete expression"},
      {"sin(x) 2", 8, "unexpected '2' after a complete expression"},
      {"(x y)", 4, "expected ')' or an operator, found 'y'"},
      {"min(x y)", 7, "expected ',' or ')' or an operator, found 'y'"},
  });
}

TEST_CASE("bad characters and malformed numbers" * doctest::test_suite("expression")) {
  check_all({
      {"x $ y", 3, "unexpected character '$'"},
      {"x + \xc3\xa9", 5, "unexpected character '\xc3\xa9'"},  // é: one column, shown whole
      {"x == y", 3, "unexpected character '='"},
      {"1e", 1, "malformed number '1e'"},
      {"x + 1e+", 5, "malformed number '1e+'"},
      {"2x", 1, "malformed number '2x'"},
      {"1.2.3", 1, "malformed number '1.2.3'"},
      {"1e999", 1, "number out of range '1e999'"},
  });
}

TEST_CASE("pathological nesting is an error and not a stack overflow" * doctest::test_suite("expression")) {
  const std::string deep = std::string(5000, '(') + "x" + std::string(5000, ')');
  const ExpressionError e = parse_error(deep);
  CHECK(e.reason() == "expression nested too deeply");
  const ExpressionError m = parse_error(std::string(5000, '-') + "x");
  CHECK(m.reason() == "expression nested too deeply");
}

TEST_CASE("model: duplicate state name -> key model.states and position 0" * doctest::test_suite("expression")) {
  const ExpressionError e = model_error(std::vector<std::string>{"x", "x"}, Params{}, Eqs{{"x", "1"}});
  CHECK(std::string(e.what()) == "model.states: position 0: duplicate state name 'x'");
}

TEST_CASE("model: duplicate parameter name -> key model.parameters.<name>" * doctest::test_suite("expression")) {
  const ExpressionError e =
      model_error(std::vector<std::string>{"x"}, Params{{"a", 1.0}, {"a", 2.0}}, Eqs{{"x", "a"}});
  CHECK(std::string(e.what()) == "model.parameters.a: position 0: duplicate parameter name 'a'");
}

TEST_CASE("model: a name that is both a state and a parameter" * doctest::test_suite("expression")) {
  const ExpressionError e = model_error(std::vector<std::string>{"x"}, Params{{"x", 1.0}}, Eqs{{"x", "x"}});
  CHECK(std::string(e.what()) == "model.parameters.x: position 0: 'x' is both a state and a parameter");
}

TEST_CASE("model: names clashing with a function or pi and invalid names" * doctest::test_suite("expression")) {
  CHECK(std::string(model_error(std::vector<std::string>{"sin"}, Params{}, Eqs{{"sin", "1"}}).what()) ==
        "model.states: position 0: state name 'sin' is reserved (a function or the constant pi)");
  CHECK(std::string(model_error(std::vector<std::string>{"x"}, Params{{"pi", 3.0}}, Eqs{{"x", "1"}}).what()) ==
        "model.parameters.pi: position 0: parameter name 'pi' is reserved (a function or the constant pi)");
  CHECK(std::string(model_error(std::vector<std::string>{"x"}, Params{{"max", 3.0}}, Eqs{{"x", "1"}}).what()) ==
        "model.parameters.max: position 0: parameter name 'max' is reserved (a function or the constant pi)");
  const ExpressionError bad = model_error(std::vector<std::string>{"2x"}, Params{}, Eqs{{"2x", "1"}});
  CHECK(bad.key() == "model.states");
  CHECK(bad.position() == 0);
  CHECK(bad.reason().find("'2x' is not a valid name") != std::string::npos);
}

TEST_CASE("model: equation for an unknown state -> key prefix.<name>" * doctest::test_suite("expression")) {
  const ExpressionError e =
      model_error(std::vector<std::string>{"x"}, Params{}, Eqs{{"x", "1"}, {"z", "2"}});
  CHECK(std::string(e.what()) == "model.equations.z: position 0: equation for unknown state 'z'");
}

TEST_CASE("model: a state with no equation (fewer equations than states)" * doctest::test_suite("expression")) {
  const ExpressionError e = model_error(std::vector<std::string>{"x", "y"}, Params{}, Eqs{{"x", "1"}});
  CHECK(std::string(e.what()) == "model.equations.y: position 0: no equation for state 'y' (2 states, 1 equation)");
}

TEST_CASE("model: more equations than states (an extra or repeated equation)" * doctest::test_suite("expression")) {
  CHECK(std::string(model_error(std::vector<std::string>{"x"}, Params{}, Eqs{{"x", "1"}, {"x", "2"}}).what()) ==
        "model.equations.x: position 0: more than one equation for state 'x'");
  CHECK(model_error(std::vector<std::string>{"x", "y"}, Params{}, Eqs{{"x", "1"}, {"y", "1"}, {"w", "1"}}).key() ==
        "model.equations.w");
}

TEST_CASE("model: no states" * doctest::test_suite("expression")) {
  CHECK(std::string(model_error(std::vector<std::string>{}, Params{}, Eqs{}).what()) ==
        "model.states: position 0: the model has no states");
}

TEST_CASE("model: key_prefix sets every key (parent for states and parameters)" * doctest::test_suite("expression")) {
  const std::vector<std::string> xy{"x", "y"};
  CHECK(model_error(xy, Params{}, Eqs{{"x", "1"}, {"y", "x +"}}, "case.eqs").key() == "case.eqs.y");
  CHECK(model_error(std::vector<std::string>{"x", "x"}, Params{}, Eqs{}, "case.eqs").key() == "case.states");
  CHECK(model_error(std::vector<std::string>{"x"}, Params{{"x", 0.0}}, Eqs{}, "eqs").key() == "parameters.x");
}

TEST_CASE("CompiledExpression: duplicate variable names are an error" * doctest::test_suite("expression")) {
  try {
    models::CompiledExpression e("x", {"x", "x"}, "monitor.m");
    FAIL("no error");
  } catch (const ExpressionError& e) {
    CHECK(std::string(e.what()) == "monitor.m: position 0: duplicate variable name 'x'");
  }
}
