// `aerobif optimize`: an end-to-end run (history.csv streamed, optimize.json, manifest.toml that
// re-runs), the partial exit when the budget runs out, and the error paths of [optimize] (one line
// "FILE: KEY: reason", exit 2, nothing written).
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include "cli_cases.hpp"
#include "cli_harness.hpp"

using clitest::Scratch;
using clitest::replaced;

namespace {
// Flutter at p = 2 - (a - 0.3)^2 - 2 (b - 0.6)^2: the maximum is p = 2 at a = 0.3, b = 0.6.
const std::string kModel = R"toml([model]
states = ["x", "y"]
[model.parameters]
p = 0.0
a = 0.8
b = 0.1
[model.equations]
x = "(p - (2 - (a - 0.3)^2 - 2*(b - 0.6)^2))*x - y - x*(x^2 + y^2)"
y = "x + (p - (2 - (a - 0.3)^2 - 2*(b - 0.6)^2))*y - y*(x^2 + y^2)"
[continuation]
parameter = "p"
range = [0.0, 4.0]
)toml";
const std::string kOptimize = R"([optimize]
objective = "max_flutter"
method = "cobyla"
[optimize.design]
a = { bounds = [0.0, 1.0] }
b = { bounds = [0.0, 1.0] }
)";

void expect_bad(const std::string& name, const std::string& text, std::initializer_list<const char*> fragments,
                const std::string& extra = "") {
  CAPTURE(name);
  Scratch s("optimize-err-" + name);
  s.write("case.toml", text);
  const auto r = s.run("optimize case.toml --out run --quiet --no-plot " + extra);
  CHECK(r.code == 2);
  CHECK(clitest::line_count(r.err) == 1);
  for (const char* f : fragments) {
    CAPTURE(r.err);
    CHECK(r.err.find(f) != std::string::npos);
  }
  CHECK_FALSE(clitest::fs::exists(s.dir / "run"));
}
}  // namespace

TEST_SUITE("cli-optimize") {

TEST_CASE("optimize writes history.csv optimize.json and a manifest that re-runs to the same optimum") {
  Scratch s("optimize-run");
  s.write("case.toml", kModel + kOptimize);
  const auto r = s.run("optimize case.toml --out run --no-plot");
  REQUIRE(r.code == 0);
  CHECK(r.out.find("converged") != std::string::npos);
  const auto doc = nlohmann::json::parse(clitest::slurp(s.dir / "run" / "optimize.json"));
  CHECK(doc["status"] == "converged");
  CHECK(doc["method"] == "cobyla");
  CHECK(doc["flutter_parameter"] == "p");
  const auto& res = doc["result"];
  CHECK(res["converged"] == true);
  CHECK(std::abs(res["design"]["a"].get<double>() - 0.3) < 1e-5);
  CHECK(std::abs(res["design"]["b"].get<double>() - 0.6) < 1e-5);
  CHECK(std::abs(res["flutter"].get<double>() - 2.0) < 1e-9);
  CHECK(res["omega"].get<double>() == doctest::Approx(1.0));
  CHECK(res["l1"].get<double>() < 0);
  CHECK(res["sensitivities"]["d_flutter"]["a"].get<double>() == doctest::Approx(0.0).epsilon(1e-4));
  const int evaluations = res["evaluations"].get<int>();
  CHECK(doc["history"].size() == static_cast<std::size_t>(evaluations));
  CHECK(doc["start"]["source"] == "diagram");
  CHECK(std::abs(doc["start"]["flutter"].get<double>() - 1.25) < 1e-10);  // 2 - 0.25 - 2*0.25
  const std::string csv = clitest::slurp(s.dir / "run" / "history.csv");
  CHECK(csv.rfind("evaluation,iteration,a,b,flutter,omega,l1,cost,objective,feasible,ok,source", 0) == 0);
  CHECK(clitest::line_count(csv) == evaluations + 1);
  // The manifest is the resolved case: it runs again, to the same result.
  const auto r2 = s.run("optimize run/manifest.toml --out run2 --quiet --no-plot");
  REQUIRE(r2.code == 0);
  const auto doc2 = nlohmann::json::parse(clitest::slurp(s.dir / "run2" / "optimize.json"));
  CHECK(doc2["result"]["flutter"].get<double>() == doctest::Approx(res["flutter"].get<double>()).epsilon(1e-12));
}

TEST_CASE("optimize exits 3 with the history written when max_evaluations runs out") {
  Scratch s("optimize-budget");
  s.write("case.toml", kModel + kOptimize);
  const auto r = s.run("optimize case.toml --out run --quiet --no-plot --set optimize.max_evaluations=4");
  CHECK(r.code == 3);
  CHECK(r.err.find("max_evaluations") != std::string::npos);
  const auto doc = nlohmann::json::parse(clitest::slurp(s.dir / "run" / "optimize.json"));
  CHECK(doc["status"] == "partial");
  CHECK(doc["history"].size() == 4);
  CHECK(clitest::line_count(clitest::slurp(s.dir / "run" / "history.csv")) == 5);
}

TEST_CASE("bad optimize tables are one-line errors naming the key") {
  expect_bad("missing", kModel, {"case.toml: optimize: missing table [optimize]"});
  expect_bad("method", replaced(kModel + kOptimize, "\"cobyla\"", "\"newton\""),
             {"case.toml: optimize.method: unknown value \"newton\""});
  expect_bad("set-method", kModel + kOptimize, {"case.toml: optimize.method: unknown value \"simplex\""},
             "--set optimize.method=simplex");
  expect_bad("objective", replaced(kModel + kOptimize, "\"max_flutter\"", "\"max_speed\""),
             {"case.toml: optimize.objective: unknown value"});
  expect_bad("key", replaced(kModel + kOptimize, "method = \"cobyla\"", "method = \"cobyla\"\nsteps = 3"),
             {"case.toml: optimize.steps: unknown key"});
  expect_bad("no-design", replaced(kModel + kOptimize, "[optimize.design]\na = { bounds = [0.0, 1.0] }\nb = { bounds = [0.0, 1.0] }\n", ""),
             {"case.toml: optimize.design: missing table"});
  expect_bad("unknown-param", replaced(kModel + kOptimize, "b = { bounds", "c = { bounds"),
             {"case.toml: optimize.design.c: unknown parameter of model 'user'"});
  expect_bad("flutter-param", replaced(kModel + kOptimize, "b = { bounds", "p = { bounds"),
             {"case.toml: optimize.design.p: is the flutter parameter"});
  expect_bad("bounds", replaced(kModel + kOptimize, "b = { bounds = [0.0, 1.0] }", "b = { bounds = [1.0, 0.0] }"),
             {"case.toml: optimize.design.b.bounds: empty range"});
  expect_bad("start", replaced(kModel + kOptimize, "b = { bounds = [0.0, 1.0] }", "b = { bounds = [0.0, 1.0], start = 2.0 }"),
             {"case.toml: optimize.design.b.start: 2 lies outside the bounds"});
  expect_bad("default-start", replaced(kModel + kOptimize, "b = { bounds = [0.0, 1.0] }", "b = { bounds = [0.5, 1.0] }"),
             {"case.toml: optimize.design.b.start: missing, and the case's value 0.1 lies outside"});
  expect_bad("cost-max", replaced(kModel + kOptimize, "method = \"cobyla\"", "method = \"cobyla\"\ncost = \"a + b\""),
             {"case.toml: optimize.cost: applies to objective = \"min_cost\" only"});
  const std::string min_cost = replaced(kModel + kOptimize, "\"max_flutter\"", "\"min_cost\"");
  expect_bad("no-cost", min_cost, {"case.toml: optimize.cost: missing"});
  expect_bad("no-vreq", replaced(min_cost, "method = \"cobyla\"", "method = \"cobyla\"\ncost = \"a + b\""),
             {"case.toml: optimize.v_required: missing"});
  expect_bad("cost-name", replaced(min_cost, "method = \"cobyla\"", "method = \"cobyla\"\ncost = \"a + z\"\nv_required = 1.5"),
             {"case.toml: optimize.cost: position 5: unknown name 'z'"});
  expect_bad("weights", replaced(min_cost, "method = \"cobyla\"", "method = \"cobyla\"\ncost = { a = 1.0, z = 2.0 }\nv_required = 1.5"),
             {"case.toml: optimize.cost.z: not a design parameter"});
  expect_bad("l1-max", replaced(kModel + kOptimize, "method = \"cobyla\"", "method = \"cobyla\"\nl1_max = -0.1"),
             {"case.toml: optimize.l1_max: applies with supercritical = true only"});
  expect_bad("budget", replaced(kModel + kOptimize, "method = \"cobyla\"", "method = \"cobyla\"\nmax_evaluations = 0"),
             {"case.toml: optimize.max_evaluations: must lie in"});
  // The start design must flutter inside [continuation].range.
  expect_bad("no-flutter", replaced(kModel + kOptimize, "range = [0.0, 4.0]", "range = [0.0, 1.0]"),
             {"case.toml: optimize.design: no flutter point at the start design", "no Hopf point for p in [0, 1]"});
  expect_bad("no-continuation", replaced(kModel + kOptimize, "[continuation]\nparameter = \"p\"\nrange = [0.0, 4.0]\n", ""),
             {"case.toml: continuation: missing table [continuation]"});
}

}  // TEST_SUITE
