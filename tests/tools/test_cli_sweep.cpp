// End to end: `aerobif sweep` on the Bogdanov-Takens normal form x' = y, y' = b1 + b2 x + x² + s x y,
// whose curves are known exactly: Hopf b1 = 0 (b2 < 0) ending at BT = (0, 0), fold b1 = b2²/4
// through BT. Codimension-2 points must be located to 1e-6 (mission.md "Tolerances").
#include <doctest/doctest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "cli_cases.hpp"
#include "cli_harness.hpp"

using clitest::Scratch;
using clitest::replaced;
using nlohmann::json;

namespace {
const std::string kBT = R"([model]
states = ["x", "y"]
[model.parameters]
b1 = -1.0
b2 = -1.0
s  = -1.0
[model.equations]
x = "y"
y = "b1 + b2*x + x^2 + s*x*y"
[continuation]
parameter = "b1"
range     = [-1.0, 1.0]
start     = { x = -0.6, y = 0.0 }
[sweep]
parameter = "b2"
range     = [-1.5, 1.0]
seeds     = [-0.5]
)";

const json* curve_of_type(const json& curves, const std::string& type) {
  for (const json& c : curves)
    if (c["type"] == type) return &c;
  return nullptr;
}

std::vector<json> special_of_type(const json& curve, const std::string& type) {
  std::vector<json> out;
  for (const json& sp : curve["special"])
    if (sp["type"] == type) out.push_back(sp);
  return out;
}

void check_near(double got, double want, double tol = 1e-6) {
  CHECK(std::abs(got - want) <= tol * std::max(1.0, std::abs(want)));
}

/// Runs a bad sweep case: exit 2, one line carrying every fragment, nothing written.
void expect_bad(const std::string& name, const std::string& text, std::initializer_list<const char*> fragments,
                const std::string& extra = "") {
  CAPTURE(name);
  Scratch s("sweep-err-" + name);
  s.write("case.toml", text);
  const auto r = s.run("sweep case.toml --out run --quiet --no-plot " + extra);
  CAPTURE(r.err);
  CHECK(r.code == 2);
  CHECK(clitest::line_count(r.err) == 1);
  for (const char* f : fragments) CHECK(r.err.find(f) != std::string::npos);
  CHECK(!clitest::fs::exists(s.dir / "run"));
}
}  // namespace

TEST_CASE("sweep of the Bogdanov-Takens normal form: Hopf curve ends at BT and the fold curve passes it") {
  Scratch s("sweep-bt");
  s.write("bt.toml", kBT);
  const auto r = s.run("sweep bt.toml --out run --quiet --no-plot");
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  CHECK(r.err.empty());
  const json doc = json::parse(clitest::slurp(s.dir / "run/sweep.json"));
  CHECK(doc["parameters"] == json({"b1", "b2"}));
  CHECK(doc["status"] == "complete");
  REQUIRE(doc["curves"].size() == 2);  // one Hopf and one fold curve, each once
  const json* hb = curve_of_type(doc["curves"], "HB");
  const json* lp = curve_of_type(doc["curves"], "LP");
  REQUIRE(hb);
  REQUIRE(lp);

  SUBCASE("the Hopf curve b1 = 0 with omega^2 = -b2 ends at BT = (0, 0)") {
    CHECK((*hb)["from"] == json({"HB1", "HB2"}));  // found again by the seed diagram at b2 = -0.5
    for (const json& pt : (*hb)["points"]) {
      const double b1 = pt["p"][0], b2 = pt["p"][1];
      CHECK(std::abs(b1) < 1e-8);
      CHECK(pt["u"].size() == 2);
      CHECK(pt.contains("l1"));
      if (b2 < -1e-3) CHECK(std::abs(pt["omega"].get<double>() - std::sqrt(-b2)) < 1e-8);
    }
    const auto bt = special_of_type(*hb, "BT");
    REQUIRE(bt.size() == 1);
    check_near(bt[0]["p"][0], 0.0);
    check_near(bt[0]["p"][1], 0.0);
    CHECK((*hb)["points"].back()["label"] == bt[0]["label"]);  // the curve ends there
    CHECK((*hb)["points"].front()["p"][1].get<double>() == doctest::Approx(-1.5));  // the b2 bound
  }
  SUBCASE("the fold curve b1 = b2^2/4 passes BT and ends on both b2 bounds") {
    CHECK((*lp)["from"] == json({"LP1", "LP2"}));
    for (const json& pt : (*lp)["points"]) {
      const double b1 = pt["p"][0], b2 = pt["p"][1];
      CHECK(std::abs(b1 - b2 * b2 / 4) < 1e-8);
      CHECK(pt["omega"].is_null());
      CHECK(pt["l1"].is_null());
    }
    const auto bt = special_of_type(*lp, "BT");
    REQUIRE(bt.size() == 1);
    check_near(bt[0]["p"][0], 0.0);
    check_near(bt[0]["p"][1], 0.0);
    CHECK((*lp)["points"].front()["p"][1].get<double>() == doctest::Approx(-1.5));
    CHECK((*lp)["points"].back()["p"][1].get<double>() == doctest::Approx(1.0));
  }
  SUBCASE("outputs: a CSV per curve, the diagrams, the manifest with the defaults") {
    for (const json& c : doc["curves"]) {
      const std::string csv = clitest::slurp(s.dir / "run" / c["csv"].get<std::string>());
      CHECK(csv.rfind("row,label,type,b1,b2,arclength,x,y,omega", 0) == 0);
      CHECK(clitest::line_count(csv) == static_cast<int>(c["points"].size()) + 1);
    }
    REQUIRE(doc["diagrams"].size() == 2);
    CHECK(doc["diagrams"][0]["value"] == -1.0);
    CHECK(doc["diagrams"][1]["value"] == -0.5);
    CHECK(doc["diagrams"][1]["seed"] == true);
    const json d1 = json::parse(clitest::slurp(s.dir / "run/diagrams/1/diagram.json"));
    CHECK(d1["branches"].size() == 1);  // equilibria only: no LCO branch in a sweep
    const std::string manifest = clitest::slurp(s.dir / "run/manifest.toml");
    CHECK(manifest.find("[sweep]") != std::string::npos);
    CHECK(manifest.find("ds_max") != std::string::npos);
    CHECK(manifest.find("aerobif sweep manifest.toml") != std::string::npos);
  }
  SUBCASE("the summary names the parameters of a curve's points in the order of its ranges") {
    const auto t = s.run("sweep bt.toml --out run-text --no-plot");
    REQUIRE(t.code == 0);
    // "b2 in [...], b1 in [...]; BT1 at b2 = ..., b1 = ...": not an unnamed pair in the other order.
    CHECK(t.out.find(" at b2 = ") != std::string::npos);
    CHECK(t.out.find(" at (") == std::string::npos);
  }
  SUBCASE("aerobif list shows the codimension-2 points") {
    const auto l = s.run("list run");
    CHECK(l.code == 0);
    CHECK(l.out.find("BT") != std::string::npos);
  }
}

TEST_CASE("sweep with a family runs every member in its own directory") {
  Scratch s("sweep-family");
  s.write("bt.toml", replaced(kBT, "seeds     = [-0.5]", "family = { s = [-1.0, -0.5] }"));
  const auto r = s.run("sweep bt.toml --out run --quiet --no-plot --jobs 2");
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  const json doc = json::parse(clitest::slurp(s.dir / "run/sweep.json"));
  CHECK(!doc.contains("curves"));
  REQUIRE(doc["members"].size() == 2);
  for (int k = 0; k < 2; ++k) {
    const json& m = doc["members"][k];
    CHECK(m["set"]["s"] == (k == 0 ? -1.0 : -0.5));
    CHECK(m["status"] == "complete");
    REQUIRE(m["curves"].size() == 2);
    const json* hb = curve_of_type(m["curves"], "HB");
    REQUIRE(hb);
    const auto bt = special_of_type(*hb, "BT");
    REQUIRE(bt.size() == 1);
    check_near(bt[0]["p"][1], 0.0);
    CHECK(clitest::fs::exists(s.dir / "run" / (*hb)["csv"].get<std::string>()));
    CHECK(clitest::fs::exists(s.dir / "run" / m["diagrams"][0]["dir"].get<std::string>() / "diagram.json"));
  }
}

TEST_CASE("sweep stops early with exit 3 and keeps what it computed") {
  Scratch s("sweep-partial");
  // Steps fixed at 2: the fold parabola turns too much within one step (the tangent test
  // rejects it) and the step cannot shrink.
  s.write("bt.toml", replaced(kBT, "seeds     = [-0.5]", "seeds = [-0.5]\nds_min = 2.0\nds = 2.0\nds_max = 2.0"));
  const auto r = s.run("sweep bt.toml --out run --quiet --no-plot");
  CAPTURE(r.err);
  CHECK(r.code == 3);
  CHECK(r.err.find("stopped early: ") != std::string::npos);
  const json doc = json::parse(clitest::slurp(s.dir / "run/sweep.json"));
  CHECK(doc["status"] == "partial");
  CHECK(!doc["warnings"].empty());
  const json* lp = curve_of_type(doc["curves"], "LP");
  REQUIRE(lp);
  CHECK((*lp)["complete"] == false);
  CHECK(clitest::fs::exists(s.dir / "run" / (*lp)["csv"].get<std::string>()));
}

TEST_CASE("bad sweep input gives exit 2 and a one-line message") {
  expect_bad("no-table", replaced(kBT, "[sweep]", "[sweepy]"), {"case.toml: sweepy: unknown key"});
  expect_bad("missing", kBT.substr(0, kBT.find("[sweep]")), {"case.toml: sweep: missing table [sweep]"});
  expect_bad("unknown-key", replaced(kBT, "seeds     = [-0.5]", "seeds = [-0.5]\nstep = 1"),
             {"case.toml: sweep.step: unknown key"});
  expect_bad("unknown-param", replaced(kBT, "parameter = \"b2\"", "parameter = \"c\""),
             {"case.toml: sweep.parameter: unknown parameter 'c'"});
  expect_bad("same-param", replaced(kBT, "parameter = \"b2\"", "parameter = \"b1\""),
             {"case.toml: sweep.parameter: must differ from continuation.parameter"});
  expect_bad("range", replaced(kBT, "range     = [-1.5, 1.0]", "range = [1.0, -1.5]"),
             {"case.toml: sweep.range: empty range"});
  expect_bad("base-outside",
             replaced(replaced(kBT, "range     = [-1.5, 1.0]", "range = [0.0, 1.0]"), "seeds     = [-0.5]", "seeds = [0.5]"),
             {"case.toml: sweep.range: does not contain b2 = -1"});
  expect_bad("seed-outside", replaced(kBT, "seeds     = [-0.5]", "seeds = [2.0]"),
             {"case.toml: sweep.seeds[0]: 2 lies outside sweep.range"});
  expect_bad("family-unknown", replaced(kBT, "seeds     = [-0.5]", "family = { q = [1.0] }"),
             {"case.toml: sweep.family.q: unknown parameter"});
  expect_bad("family-empty", replaced(kBT, "seeds     = [-0.5]", "family = { s = [] }"),
             {"case.toml: sweep.family.s: needs at least one value"});
  expect_bad("family-self", replaced(kBT, "seeds     = [-0.5]", "family = { b2 = [0.0] }"),
             {"case.toml: sweep.family.b2: is a parameter of the sweep itself"});
  expect_bad("ds", replaced(kBT, "seeds     = [-0.5]", "ds = -1"), {"case.toml: sweep.ds: must be > 0"});
  expect_bad("max-points", replaced(kBT, "seeds     = [-0.5]", "max_points = 1"),
             {"case.toml: sweep.max_points: must lie in [2, 10000000]"});
  expect_bad("set", kBT, {"--set: q: unknown parameter"}, "--set q=1");
  // A diagram case file with a [sweep] table still runs as a diagram.
  Scratch s("sweep-diagram");
  s.write("bt.toml", kBT);
  CHECK(s.run("diagram bt.toml --out run --quiet --no-plot").code == 0);
}
