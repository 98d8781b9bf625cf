// A branch that runs into a pole (issue 14, item 10) is a partial result: the run warns, says so
// in diagram.json and exits 3, instead of "complete" with all its points crowded at the pole.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include "cli_harness.hpp"

using clitest::Scratch;
using nlohmann::json;

TEST_CASE("diagram: a branch into a pole is a warning and exit code 3") {
  Scratch s("stall-pole");
  s.write("pole.toml", R"toml([model]
states = ["x"]
[model.parameters]
p = 0.0
[model.equations]
x = "-x + 1/(p - 0.5)"
[continuation]
parameter = "p"
range     = [0.0, 1.0]
)toml");
  const auto r = s.run("diagram pole.toml --out run --quiet --no-plot");
  CAPTURE(r.err);
  CHECK(r.code == 3);
  CHECK(r.err.find("aerobif: warning: branch 1 stopped early: the parameter stalls at p = 0.4") != std::string::npos);
  CHECK(r.err.find("grows without bound") != std::string::npos);
  const json doc = json::parse(clitest::slurp(s.dir / "run/diagram.json"));
  CHECK(doc["status"] == "partial");
  REQUIRE(doc["branches"].size() >= 1);
  const json& br = doc["branches"][0];
  CHECK(br["complete"] == false);
  CHECK(br["stop_reason"].get<std::string>().find("the parameter stalls") != std::string::npos);
  CHECK(br["points"].size() < 500);
}
