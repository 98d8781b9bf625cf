// End to end: what the equilibrium continuer noticed but did not report as a point (a test function
// that changed sign without vanishing) reaches the user: in the branch's "warnings" in
// diagram.json, in the run's warnings list, and on stderr.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include "cli_harness.hpp"

using clitest::Scratch;
using nlohmann::json;

namespace {
// x' = a x − y, y' = x + a y with a = 0.1 sign(b − 0.37): eigenvalues a ± i, whose real part jumps
// from −0.1 to +0.1 at b = 0.37 without passing through zero: no Hopf point. The default steps
// from b = 0 do not land on 0.37 (where a would be 0/0).
const char* kJump = R"(
[model]
states = ["x", "y"]
[model.parameters]
b = 0.0
[model.equations]
x = "0.1*(b - 0.37)/abs(b - 0.37)*x - y"
y = "x + 0.1*(b - 0.37)/abs(b - 0.37)*y"
[continuation]
parameter = "b"
range     = [0.0, 1.0]
start     = { x = 0.0, y = 0.0 }
[continuation.periodic]
enabled = false
)";

bool has_text(const json& list, const std::string& what) {
  for (const json& w : list)
    if (w.get<std::string>().find(what) != std::string::npos) return true;
  return false;
}
}  // namespace

TEST_CASE("a real part jumping over the axis is no Hopf point and is a warning of the branch and the run") {
  Scratch s("equilibrium-warnings");
  s.write("jump.toml", kJump);
  const auto r = s.run("diagram jump.toml --out run --no-plot");
  CAPTURE(r.out);
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  const json d = json::parse(clitest::slurp(s.dir / "run/diagram.json"));
  REQUIRE(d["branches"].size() == 1);
  const json& br = d["branches"][0];
  for (const json& sp : br["special"]) CHECK(sp["type"] != "HB");
  CHECK(has_text(br["warnings"], "without crossing"));
  CHECK(has_text(d["warnings"], "branch 1: "));
  CHECK(has_text(d["warnings"], "without crossing"));
  CHECK(r.err.find("aerobif: warning: branch 1: ") != std::string::npos);
  CHECK(r.err.find("without crossing") != std::string::npos);
  CHECK(clitest::slurp(s.dir / "run/log.txt").find("without crossing") != std::string::npos);
}

TEST_CASE("an equilibrium branch without events has an empty warnings list") {
  Scratch s("equilibrium-no-warnings");
  // Real part a = b − 2 stays negative over [0, 1]: nothing to warn about.
  s.write("calm.toml", R"(
[model]
states = ["x", "y"]
[model.parameters]
b = 0.0
[model.equations]
x = "(b - 2)*x - y"
y = "x + (b - 2)*y"
[continuation]
parameter = "b"
range     = [0.0, 1.0]
start     = { x = 0.0, y = 0.0 }
[continuation.periodic]
enabled = false
)");
  const auto r = s.run("diagram calm.toml --out run --quiet --no-plot");
  REQUIRE(r.code == 0);
  const json d = json::parse(clitest::slurp(s.dir / "run/diagram.json"));
  REQUIRE(d["branches"].size() == 1);
  CHECK(d["branches"][0]["warnings"].is_array());
  CHECK(d["branches"][0]["warnings"].empty());
  CHECK(d["warnings"].empty());
  CHECK(r.err.find("warning") == std::string::npos);
}
