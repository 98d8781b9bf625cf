// ExpressionMonitors: monitor values against the same formula in <cmath>, and every refused
// definition with the key it names (the monitor's, so the case-file error points at it).
#include <doctest/doctest.h>

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "models/expression/expression_monitors.hpp"
#include "tests/approx_rel.hpp"

using models::ExpressionError;
using models::ExpressionMonitors;
using models::MonitorDefinition;

namespace {
const std::vector<std::string> kStates{"x", "y"};
const std::vector<std::string> kParams{"mu"};

/// The ExpressionError of defining `monitors` (fails the test if there is none).
ExpressionError definition_error(const std::vector<MonitorDefinition>& monitors) {
  try {
    ExpressionMonitors m(kStates, kParams, monitors);
  } catch (const ExpressionError& e) {
    return e;
  }
  FAIL("no ExpressionError");
  return ExpressionError("", 0, "");
}
}  // namespace

TEST_CASE("monitors evaluate expressions of the states and parameters in definition order") {
  const ExpressionMonitors m(kStates, kParams,
                             {{"r2", "x^2 + y^2", "model.monitors.r2"},
                              {"phase", "atan2(y, x)", "model.monitors.phase.expression"},
                              {"scaled", "mu*x - pi", "model.monitors.scaled"}});
  REQUIRE(m.size() == 3);
  CHECK(m.names() == std::vector<std::string>{"r2", "phase", "scaled"});
  Eigen::VectorXd x(2), p(1), out;
  x << 0.3, -1.7;
  p << 2.5;
  m.evaluate(x, p, out);
  REQUIRE(out.size() == 3);
  // Same operations as <cmath> in the same order: equal to the last bit or nearly.
  CHECK_REL(out[0], 0.3 * 0.3 + 1.7 * 1.7, 1e-15);
  CHECK_REL(out[1], std::atan2(-1.7, 0.3), 1e-15);
  CHECK_REL(out[2], 2.5 * 0.3 - M_PI, 1e-15);
}

TEST_CASE("no monitors give an empty output") {
  const ExpressionMonitors m(kStates, kParams, {});
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2), p = Eigen::VectorXd::Zero(1), out(4);
  m.evaluate(x, p, out);
  CHECK(out.size() == 0);
}

TEST_CASE("a refused monitor names its key and the reason") {
  struct Bad {
    MonitorDefinition def;
    int position;
    std::string reason;
  };
  const std::vector<Bad> cases{
      {{"r2", "x^2 + z^2", "model.monitors.r2"}, 7, "unknown name 'z'"},
      {{"r2", "x^2 +", "model.monitors.r2.expression"}, 6, ""},  // the parser's own reason
      {{"x", "y", "model.monitors.x"}, 0, "'x' is a state: a monitor needs a name of its own"},
      {{"mu", "x", "model.monitors.mu"}, 0, "'mu' is a parameter: a monitor needs a name of its own"},
      {{"sin", "x", "model.monitors.sin"}, 0, "monitor name 'sin' is reserved (a function or the constant pi)"},
      {{"2r", "x", "model.monitors.2r"}, 0,
       "monitor name '2r' is not a valid name (letters, digits, '_'; not starting with a digit)"},
  };
  for (const Bad& b : cases) {
    CAPTURE(b.def.expression);
    const ExpressionError e = definition_error({b.def});
    CHECK(e.key() == b.def.key);
    if (!b.reason.empty()) {
      CHECK(e.position() == b.position);
      CHECK(e.reason() == b.reason);
    } else {
      CHECK(e.position() > 0);
    }
  }
  SUBCASE("a repeated name") {
    const ExpressionError e = definition_error({{"r2", "x^2", "model.monitors.r2"}, {"r2", "y^2", "k2"}});
    CHECK(e.key() == "k2");
    CHECK(e.reason() == "duplicate monitor name 'r2'");
  }
}
