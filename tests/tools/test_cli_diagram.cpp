// End to end: `aerobif diagram` on a case file writes diagram.json per mission.md, with the
// special points located to the mission tolerance (|Δp| ≤ 1e-6·max(1, |p|)).
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include "cli_cases.hpp"
#include "cli_harness.hpp"

using clitest::Scratch;
using nlohmann::json;

namespace {
const std::string kBrusselator = clitest::kBrusselatorCase + "at        = [2.5]\n";
}  // namespace

TEST_CASE("diagram on the Brusselator: diagram.json - CSVs - manifest and plot") {
  Scratch s("bru");
  s.write("bru.toml", kBrusselator);
  const auto r = s.run("diagram bru.toml --out run --quiet");
  REQUIRE(r.code == 0);
  CHECK(r.err.empty());
  const json doc = json::parse(clitest::slurp(s.dir / "run/diagram.json"));
  CHECK(doc["parameter"] == "b");
  CHECK(doc["states"] == json({"x", "y"}));
  CHECK(doc["status"] == "complete");
  REQUIRE(doc["branches"].size() == 2);  // the equilibria, then the LCO branch from HB1
  const json& br = doc["branches"][0];
  const json& lco = doc["branches"][1];
  CHECK(lco["kind"] == "periodic");
  CHECK(lco["from"] == "HB1");
  for (const json& pt : lco["points"]) {
    CHECK(pt.contains("period"));
    CHECK(pt["min"].size() == 2);
    CHECK(pt["max"].size() == 2);
    CHECK(pt["multipliers_abs"].size() == 2);
    CHECK(pt["stable"] == true);  // supercritical: the LCOs are stable
  }
  // Born at the Hopf point with the period 2π/ω = 2π.
  CHECK(lco["points"][0]["period"].get<double>() == doctest::Approx(2 * M_PI).epsilon(1e-6));
  CHECK(br["id"] == 1);
  CHECK(br["kind"] == "equilibrium");
  CHECK(br["from"] == "start");
  CHECK(br["points"][0]["p"].get<double>() == doctest::Approx(1.0));
  bool hb = false, uz = false, ep = false;
  for (const json& sp : br["special"]) {
    if (sp["label"] == "HB1") {
      hb = true;
      CHECK(std::abs(sp["p"].get<double>() - 2.0) <= 1e-6 * 2.0);
      CHECK(sp["omega"].get<double>() == doctest::Approx(1.0).epsilon(1e-8));
      CHECK(sp["l1"].get<double>() < 0);
      CHECK(sp["u"][0].get<double>() == doctest::Approx(1.0).epsilon(1e-8));
      CHECK(sp["critical_vectors"].size() >= 1);
      CHECK(sp["eigenvalues"].size() == 2);
    }
    if (sp["label"] == "UZ1") {
      uz = true;
      CHECK(sp["p"].get<double>() == doctest::Approx(2.5));
    }
    if (sp["label"] == "EP1") {
      ep = true;
      CHECK(sp["p"].get<double>() == doctest::Approx(3.0));
    }
  }
  CHECK(hb);
  CHECK(uz);
  CHECK(ep);
  // Stability along the branch: stable before b = 2, unstable after.
  for (const json& pt : br["points"]) {
    const double b = pt["p"];
    if (b < 1.99) CHECK(pt["stable"] == true);
    if (b > 2.01) CHECK(pt["stable"] == false);
  }
  CHECK(clitest::fs::exists(s.dir / "run/branches/1.csv"));
  CHECK(clitest::fs::exists(s.dir / "run/special_points.csv"));
  const std::string manifest = clitest::slurp(s.dir / "run/manifest.toml");
  CHECK(manifest.find("ds_max") != std::string::npos);  // defaults are filled in
  CHECK(manifest.find("ntst") != std::string::npos);
  if (clitest::fs::exists("/usr/bin/python3") && std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") == 0) {
    CHECK(clitest::fs::exists(s.dir / "run/diagram.png"));
    CHECK(clitest::fs::exists(s.dir / "run/diagram.svg"));
  }
  SUBCASE("the manifest re-runs to the same result") {
    const auto r2 = s.run("diagram run/manifest.toml --out run2 --quiet --no-plot");
    REQUIRE(r2.code == 0);
    const json doc2 = json::parse(clitest::slurp(s.dir / "run2/diagram.json"));
    CHECK(doc2["branches"][0]["special"][0]["p"].get<double>() ==
          doctest::Approx(br["special"][0]["p"].get<double>()).epsilon(1e-12));
  }
  SUBCASE("list shows the labels") {
    const auto l = s.run("list run");
    CHECK(l.code == 0);
    CHECK(l.out.find("HB1") != std::string::npos);
    CHECK(l.out.find("supercritical") != std::string::npos);
  }
}

TEST_CASE("--set overrides a model parameter and a dotted setting") {
  Scratch s("set");
  s.write("bru.toml", kBrusselator);
  const auto r = s.run("diagram bru.toml --out run --quiet --no-plot --set a=2 --set continuation.range=[1.0,6.0]");
  REQUIRE(r.code == 0);
  const json doc = json::parse(clitest::slurp(s.dir / "run/diagram.json"));
  bool found = false;
  for (const json& sp : doc["branches"][0]["special"])
    if (sp["type"] == "HB") {
      found = true;
      CHECK(std::abs(sp["p"].get<double>() - 5.0) <= 5e-6);  // b = 1 + a²
      CHECK(sp["omega"].get<double>() == doctest::Approx(2.0).epsilon(1e-8));
    }
  CHECK(found);
}

TEST_CASE("a branch that ends early keeps its points: exit code 3 - status partial") {
  // x = sqrt(0.5 − b) ends at b = 0.5 where f stops being defined: the corrector fails and the
  // step shrinks below ds_min.
  Scratch s("partial");
  s.write("end.toml", R"(
[model]
states = ["x"]
[model.parameters]
b = 0.0
[model.equations]
x = "sqrt(0.5 - b) - x"
[continuation]
parameter = "b"
range = [0.0, 1.0]
ds_min = 1e-6
start = { x = 0.7 }
)");
  const auto r = s.run("diagram end.toml --out run --quiet --no-plot");
  CHECK(r.code == 3);
  CHECK(r.err.find("stopped early") != std::string::npos);
  const json doc = json::parse(clitest::slurp(s.dir / "run/diagram.json"));
  CHECK(doc["status"] == "partial");
  CHECK(doc["branches"][0]["points"].size() > 5);
  const double last = doc["branches"][0]["points"].back()["p"];
  CHECK(last > 0.45);
  CHECK(last <= 0.5);
}

TEST_CASE("plot --out NAME.pdf writes NAME.pdf as the format the extension names and no NAME.pdf.png") {
  if (!clitest::fs::exists("/usr/bin/python3") || std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") != 0)
    return;  // no matplotlib: nothing is drawn
  Scratch s("plot-out-ext");
  s.write("bru.toml", clitest::kBrusselatorCase);
  REQUIRE(s.run("diagram bru.toml --out run --quiet --no-plot").code == 0);
  const auto r = s.run("plot run --out fig.pdf");
  REQUIRE(r.code == 0);
  CHECK(r.out == "fig.pdf\n");
  CHECK(clitest::fs::exists(s.dir / "fig.pdf"));
  CHECK(!clitest::fs::exists(s.dir / "fig.pdf.pdf"));
  CHECK(!clitest::fs::exists(s.dir / "fig.pdf.png"));
  SUBCASE("--format still decides when given") {
    const auto r2 = s.run("plot run --out fig.png --format svg");
    REQUIRE(r2.code == 0);
    CHECK(clitest::fs::exists(s.dir / "fig.svg"));
    CHECK(!clitest::fs::exists(s.dir / "fig.png.svg"));
  }
}
