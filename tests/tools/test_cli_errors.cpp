// Bad input: one line on stderr "FILE: KEY: reason", exit code 2, and no run directory.
#include <doctest/doctest.h>

#include "cli_cases.hpp"
#include "cli_harness.hpp"

using clitest::Scratch;
using clitest::replaced;

namespace {
const std::string kGood = clitest::kBrusselatorCase;

/// Runs a bad case and checks the one-line message carries every fragment.
void expect_bad(const std::string& name, const std::string& text,
                std::initializer_list<const char*> fragments, const std::string& extra = "") {
  CAPTURE(name);
  Scratch s("err-" + name);
  s.write("case.toml", text);
  const auto r = s.run("diagram case.toml --out run --quiet --no-plot " + extra);
  CHECK(r.code == 2);
  CHECK(clitest::line_count(r.err) == 1);
  for (const char* f : fragments) {
    CAPTURE(r.err);
    CHECK(r.err.find(f) != std::string::npos);
  }
  CHECK(!clitest::fs::exists(s.dir / "run"));
}
}  // namespace

TEST_CASE("malformed TOML names the file and the line") {
  expect_bad("toml", replaced(kGood, "a = 1.0", "a = = 1.0"), {"case.toml: line 4", "malformed TOML"});
}
TEST_CASE("unknown keys are errors") {
  expect_bad("key", replaced(kGood, "parameter = \"b\"", "parameter = \"b\"\nstep = 0.1"),
             {"case.toml: continuation.step: unknown key"});
  expect_bad("table", kGood + "[solver]\nx = 1\n", {"case.toml: solver: unknown key"});
}
TEST_CASE("wrong types are errors") {
  expect_bad("type", replaced(kGood, "range     = [1.0, 3.0]", "range = [1.0, 3.0]\nds = \"big\""),
             {"case.toml: continuation.ds: expected a number"});
  expect_bad("type2", replaced(kGood, "a = 1.0", "a = \"one\""), {"case.toml: model.parameters.a: expected a number"});
}
TEST_CASE("nonsense values are errors") {
  // A negative ds runs downwards (test_cli_starts.cpp); zero is no step at all.
  expect_bad("zero-ds", replaced(kGood, "range     = [1.0, 3.0]", "range = [1.0, 3.0]\nds = 0"),
             {"case.toml: continuation.ds: must not be 0"});
  expect_bad("empty-range", replaced(kGood, "[1.0, 3.0]", "[3.0, 1.0]"),
             {"case.toml: continuation.range: empty range"});
  expect_bad("max-points", replaced(kGood, "range     = [1.0, 3.0]", "range = [1.0, 3.0]\nmax_points = 0"),
             {"case.toml: continuation.max_points"});
}
TEST_CASE("unknown names are errors naming the key and position") {
  expect_bad("param", replaced(kGood, "parameter = \"b\"", "parameter = \"c\""),
             {"case.toml: continuation.parameter: unknown parameter 'c'"});
  expect_bad("expr", replaced(kGood, "x^2*y\"\ny", "x^2*z\"\ny"),
             {"case.toml: model.equations.x: position 21: unknown name 'z'"});
  expect_bad("syntax", replaced(kGood, "b*x - x^2*y", "b*x - * y"), {"case.toml: model.equations.y: position 7"});
  expect_bad("start", replaced(kGood, "{ x = 1.0, y = 1.0 }", "{ x = 1.0, w = 1.0 }"),
             {"case.toml: continuation.start.w: unknown state"});
}
TEST_CASE("wrong number of equations and a partial start are errors") {
  expect_bad("equations", replaced(kGood, "y = \"b*x - x^2*y\"\n", ""), {"case.toml: model.equations"});
  expect_bad("partial-start", replaced(kGood, "{ x = 1.0, y = 1.0 }", "{ x = 1.0 }"),
             {"case.toml: continuation.start: partial table", "missing: y"});
}
TEST_CASE("a start where Newton fails or the Jacobian is singular") {
  const std::string none = R"([model]
states = ["x"]
[model.parameters]
p = 0.0
[model.equations]
x = "1 + x^2 + p^2"
[continuation]
parameter = "p"
range = [0.0, 1.0]
)";
  expect_bad("newton", none, {"case.toml: continuation.start: start: Newton did not converge"});
  expect_bad("singular", replaced(none, "1 + x^2 + p^2", "p*x"),
             {"case.toml: continuation.start: start:"});
}
TEST_CASE("bad --set is an error") {
  expect_bad("set-unknown", kGood, {"--set: zz: unknown parameter"}, "--set zz=1");
  expect_bad("set-type", kGood, {"case.toml: model.parameters.a: expected a number"}, "--set a=true");
}
TEST_CASE("a missing case file is an error") {
  Scratch s("missing");
  const auto r = s.run("diagram nope.toml --quiet");
  CHECK(r.code == 2);
  CHECK(r.err.find("nope.toml: -: no such file") != std::string::npos);
}
