// End to end: `aerobif sweep` on a Hopf curve a = 0 through a zero-Hopf point at (a, b) = (0, 0)
// where l1 = −2/b has a pole and changes sign: x' = a x − y + x z, y' = x + a y + y z,
// z' = b z + x² + y² (eliminating z ≈ −r²/b gives r' = a r − r³/b). The sign change is not a
// generalised Hopf point: sweep.json lists a ZH, no GH, keeps the sign change under
// "discontinuities", and no fold-of-cycles curve is started from it. ZH to 1e-6 (mission.md).
#include <doctest/doctest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "cli_harness.hpp"

using clitest::Scratch;
using nlohmann::json;

namespace {
const std::string kZeroHopfPole = R"([model]
states = ["x", "y", "z"]
[model.parameters]
a = -1.0
b = -0.5
[model.equations]
x = "a*x - y + x*z"
y = "x + a*y + y*z"
z = "b*z + x^2 + y^2"
[continuation]
parameter = "a"
range     = [-1.0, 1.0]
start     = { x = 0.0, y = 0.0, z = 0.0 }
[sweep]
parameter = "b"
range     = [-1.0, 1.0]
)";
}  // namespace

TEST_CASE("sweep through a zero-Hopf point where l1 has a pole lists ZH and no GH and starts no LPC curve") {
  Scratch s("sweep-zh-pole");
  s.write("zh.toml", kZeroHopfPole);
  const auto r = s.run("sweep zh.toml --out run --quiet --no-plot");
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  const json doc = json::parse(clitest::slurp(s.dir / "run/sweep.json"));
  REQUIRE(doc["curves"].size() == 1);  // the Hopf curve only: no LPC curve
  const json& hb = doc["curves"][0];
  CHECK(hb["type"] == "HB");
  int n_zh = 0;
  for (const json& sp : hb["special"]) {
    CHECK(sp["type"] != "GH");
    if (sp["type"] != "ZH") continue;
    ++n_zh;
    CHECK(sp["located"] == "converged");
    CHECK(std::abs(sp["p"][0].get<double>()) <= 1e-6);
    CHECK(std::abs(sp["p"][1].get<double>()) <= 1e-6);
  }
  CHECK(n_zh == 1);
  REQUIRE(hb["discontinuities"].size() == 1);
  CHECK(hb["discontinuities"][0]["tested"] == "GH");
  CHECK(std::abs(hb["discontinuities"][0]["p"][1].get<double>()) <= 1e-6);
}
