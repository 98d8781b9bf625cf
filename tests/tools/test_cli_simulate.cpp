// End to end: `aerobif simulate` writes simulation.csv/json and manifest.toml; the Hopf normal form
// settles on its circle; every bad [simulate] value is a one-line error (exit 2, nothing written);
// a failing integration keeps its partial data (exit 3); the HGW above flutter reaches its LCO.
#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <nlohmann/json.hpp>

#include "cli_cases.hpp"
#include "cli_harness.hpp"
#include "tests/approx_rel.hpp"

using aerobif_test::half_unit;
using clitest::Scratch;
using clitest::replaced;
using nlohmann::json;

namespace {
// μ = 0.5, ω = 3, σ = −2: a stable circle of radius √(−μ/σ) = 0.5 with period 2π/3.
const std::string kHopf = R"toml([model]
states = ["x", "y"]
[model.parameters]
mu = 0.5
omega = 3.0
sigma = -2.0
[model.equations]
x = "mu*x - omega*y + sigma*x*(x^2 + y^2)"
y = "omega*x + mu*y + sigma*y*(x^2 + y^2)"
[simulate]
t_end = 60.0
perturb = 0.05
)toml";

bool have_matplotlib() {
  return clitest::fs::exists("/usr/bin/python3") &&
         std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") == 0;
}

/// Runs `simulate` on a bad case and checks the one-line message carries every fragment.
void expect_bad(const std::string& name, const std::string& text,
                std::initializer_list<const char*> fragments, const std::string& extra = "") {
  CAPTURE(name);
  Scratch s("sim-err-" + name);
  s.write("case.toml", text);
  const auto r = s.run("simulate case.toml --out run --quiet --no-plot " + extra);
  CAPTURE(r.err);
  CHECK(r.code == 2);
  CHECK(clitest::line_count(r.err) == 1);
  for (const char* f : fragments) CHECK(r.err.find(f) != std::string::npos);
  CHECK(!clitest::fs::exists(s.dir / "run"));
}
}  // namespace

TEST_CASE("simulate the Hopf normal form: settles at radius sqrt(-mu/sigma) with period 2pi/omega") {
  Scratch s("sim-hopf");
  s.write("hopf.toml", kHopf);
  const auto r = s.run("simulate hopf.toml --out run --quiet");
  REQUIRE(r.code == 0);
  CHECK(r.err.empty());
  const json doc = json::parse(clitest::slurp(s.dir / "run/simulation.json"));
  CHECK(doc["status"] == "complete");
  CHECK(doc["states"] == json({"x", "y"}));
  CHECK(doc["parameters"]["mu"] == 0.5);
  CHECK(doc["integration"]["status"] == "complete");
  CHECK(doc["integration"]["jacobian"] == "exact");
  CHECK(doc["initial"]["from"] == "equilibrium");
  // Perturbation along the rightmost eigenvector (λ = μ ± iω), largest component = perturb.
  CHECK(doc["initial"]["eigenvalue"][0].get<double>() == doctest::Approx(0.5));
  CHECK(std::abs(doc["initial"]["eigenvalue"][1].get<double>()) == doctest::Approx(3.0));
  const double radius = 0.5, period = 2 * std::numbers::pi / 3.0;
  const json& st = doc["settled"];
  CHECK(st["kind"] == "periodic");
  CHECK(std::abs(st["period"].get<double>() - period) <= 1e-6 * period);
  for (const char* v : {"x", "y"}) {
    CAPTURE(v);
    const json& e = st["states"][v];
    CHECK(e["kind"] == "periodic");
    // Mission-level accuracy: 1e-6 relative (integration at rtol 1e-8, extremes refined).
    CHECK(std::abs(e["max"].get<double>() - radius) <= 1e-6 * radius);
    CHECK(std::abs(e["min"].get<double>() + radius) <= 1e-6 * radius);
    CHECK(std::abs(e["period"].get<double>() - period) <= 1e-6 * period);
  }
  // simulation.csv: header and one row per sample (t_end/2000 default spacing, t = 0 included).
  const std::string csv = clitest::slurp(s.dir / "run/simulation.csv");
  CHECK(csv.rfind("t,x,y\n", 0) == 0);
  CHECK(clitest::line_count(csv) == 1 + 2001);
  const std::string manifest = clitest::slurp(s.dir / "run/manifest.toml");
  CHECK(manifest.find("[simulate]") != std::string::npos);
  CHECK(manifest.find("dt_output = 0.03\n") != std::string::npos);  // the default t_end/2000, resolved, shortest
  CHECK(manifest.find("method = \"bdf\"") != std::string::npos);
  if (have_matplotlib()) {
    CHECK(clitest::fs::exists(s.dir / "run/simulation.png"));
    CHECK(clitest::fs::exists(s.dir / "run/simulation.svg"));
  }
  SUBCASE("the manifest re-runs to the same result") {
    const auto r2 = s.run("simulate run/manifest.toml --out run2 --quiet --no-plot");
    REQUIRE(r2.code == 0);
    const json doc2 = json::parse(clitest::slurp(s.dir / "run2/simulation.json"));
    CHECK(doc2["settled"]["period"].get<double>() == doctest::Approx(st["period"].get<double>()).epsilon(1e-12));
  }
}

TEST_CASE("simulate from an initial table with t_end from --set next to a continuation table") {
  Scratch s("sim-initial");
  const std::string text =
      replaced(replaced(kHopf, "t_end = 60.0\nperturb = 0.05\n", "initial = { x = 1.0, y = 0.0 }\nmethod = \"adams\"\n"),
               "[simulate]", "[continuation]\nparameter = \"mu\"\nrange = [-1.0, 1.0]\n[simulate]");
  s.write("hopf.toml", text);
  const auto r = s.run("simulate hopf.toml --out run --quiet --no-plot --set simulate.t_end=40 --set mu=0.32");
  REQUIRE(r.code == 0);
  const json doc = json::parse(clitest::slurp(s.dir / "run/simulation.json"));
  CHECK(doc["initial"]["from"] == "initial");
  CHECK(doc["integration"]["method"] == "adams");
  CHECK(doc["parameters"]["mu"] == 0.32);  // [continuation].range does not override it
  CHECK(doc["settled"]["kind"] == "periodic");
  CHECK(doc["settled"]["states"]["x"]["max"].get<double>() == doctest::Approx(0.4).epsilon(1e-6));  // √(0.32/2)
  SUBCASE("the same file still runs the diagram") {
    const auto d = s.run("diagram hopf.toml --out dg --quiet --no-plot");
    CHECK(d.code == 0);
  }
}

TEST_CASE("bad simulate tables are one-line errors with exit code 2") {
  const std::string noSim = kHopf.substr(0, kHopf.find("[simulate]"));
  expect_bad("missing-table", noSim, {"case.toml: simulate: missing table [simulate]"});
  expect_bad("missing-t_end", replaced(kHopf, "t_end = 60.0\n", ""), {"case.toml: simulate.t_end: missing"});
  expect_bad("t_end-negative", replaced(kHopf, "t_end = 60.0", "t_end = -1.0"), {"case.toml: simulate.t_end: must be > 0"});
  expect_bad("t_end-zero", replaced(kHopf, "t_end = 60.0", "t_end = 0"), {"case.toml: simulate.t_end: must be > 0"});
  expect_bad("t_end-type", replaced(kHopf, "t_end = 60.0", "t_end = \"long\""),
             {"case.toml: simulate.t_end: expected a number"});
  expect_bad("set-t_end", kHopf, {"case.toml: simulate.t_end: must be > 0"}, "--set simulate.t_end=-5");
  expect_bad("dt-too-big", replaced(kHopf, "t_end = 60.0", "t_end = 60.0\ndt_output = 100.0"),
             {"case.toml: simulate.dt_output: must not exceed t_end"});
  expect_bad("dt-negative", replaced(kHopf, "t_end = 60.0", "t_end = 60.0\ndt_output = -0.1"),
             {"case.toml: simulate.dt_output: must be > 0"});
  expect_bad("unknown-key", replaced(kHopf, "t_end = 60.0", "t_end = 60.0\nt_start = 1.0"),
             {"case.toml: simulate.t_start: unknown key"});
  expect_bad("no-start", replaced(kHopf, "perturb = 0.05\n", ""), {"case.toml: simulate: give initial", "or perturb"});
  expect_bad("perturb-type", replaced(kHopf, "perturb = 0.05", "perturb = [0.05]"),
             {"case.toml: simulate.perturb: expected a number"});
  expect_bad("initial-partial", replaced(kHopf, "perturb = 0.05", "initial = { x = 1.0 }"),
             {"case.toml: simulate.initial: partial table", "missing: y"});
  expect_bad("initial-unknown", replaced(kHopf, "perturb = 0.05", "initial = { x = 1.0, z = 0.0 }"),
             {"case.toml: simulate.initial.z: unknown state"});
  expect_bad("initial-type", replaced(kHopf, "perturb = 0.05", "initial = { x = \"one\", y = 0.0 }"),
             {"case.toml: simulate.initial.x: expected a number"});
  expect_bad("initial-not-table", replaced(kHopf, "perturb = 0.05", "initial = 1.0"),
             {"case.toml: simulate.initial: expected a table"});
  expect_bad("method", replaced(kHopf, "perturb = 0.05", "perturb = 0.05\nmethod = \"rk4\""),
             {"case.toml: simulate.method: unknown method \"rk4\""});
  expect_bad("rtol", replaced(kHopf, "perturb = 0.05", "perturb = 0.05\nrtol = 2.0"),
             {"case.toml: simulate.rtol: must lie in [1e-14, 0.1]"});
  expect_bad("atol", replaced(kHopf, "perturb = 0.05", "perturb = 0.05\natol = 0"), {"case.toml: simulate.atol: must be > 0"});
  expect_bad("max_steps", replaced(kHopf, "perturb = 0.05", "perturb = 0.05\nmax_steps = 0"),
             {"case.toml: simulate.max_steps: must lie in [1, 1000000000000] (got 0)"});
  expect_bad("max_step", replaced(kHopf, "perturb = 0.05", "perturb = 0.05\nmax_step = -1"),
             {"case.toml: simulate.max_step: must be > 0"});
  // x' = 1 + x² has no equilibrium: perturb cannot start.
  expect_bad("no-equilibrium",
             replaced(replaced(kHopf, "x = \"mu*x - omega*y + sigma*x*(x^2 + y^2)\"", "x = \"1 + x^2 + 0*mu*omega*sigma\""),
                      "y = \"omega*x + mu*y + sigma*y*(x^2 + y^2)\"", "y = \"-y\""),
             {"case.toml: simulate.perturb: no equilibrium found by Newton"});
}

TEST_CASE("a failing integration writes its partial data and exits with code 3") {
  // y' = √(1 − x) with x = t: f is NaN beyond t = 1.
  Scratch s("sim-fail");
  s.write("cliff.toml", R"toml([model]
states = ["x", "y"]
[model.parameters]
c = 1.0
[model.equations]
x = "c"
y = "sqrt(1 - x)"
[simulate]
t_end = 2.0
dt_output = 0.01
initial = { x = 0.0, y = 0.0 }
)toml");
  const auto r = s.run("simulate cliff.toml --out run --quiet --no-plot");
  CHECK(r.code == 3);
  CAPTURE(r.err);
  CHECK(r.err.find("warning: integration stopped early at t = ") != std::string::npos);
  CHECK(r.err.find("non_finite") != std::string::npos);
  const json doc = json::parse(clitest::slurp(s.dir / "run/simulation.json"));
  CHECK(doc["status"] == "partial");
  CHECK(doc["integration"]["status"] == "non_finite");
  CHECK(doc["integration"]["t_reached"].get<double>() == doctest::Approx(1.0).epsilon(1e-3));
  CHECK(doc["warnings"].size() >= 1);
  // Every sample up to the failure is in the CSV: t = 0, 0.01, …, 0.99 (and 1.0 when CVODE lands
  // on x = 1 exactly, where √(1 − x) = 0 is still finite).
  const std::string csv = clitest::slurp(s.dir / "run/simulation.csv");
  CHECK(clitest::line_count(csv) >= 1 + 100);
  CHECK(clitest::line_count(csv) <= 1 + 101);
  CHECK(clitest::fs::exists(s.dir / "run/manifest.toml"));
}

TEST_CASE("simulate the HGW at 70 ft/s above flutter: settles on the LCO") {
  // targets.md row 17 (2+2+2 modes, zeta = 0.003): Hopf at 59.66 ft/s; at 70 ft/s a stable LCO with
  // period 1.471 s and peak-to-peak q_v1 = 0.0356, v(L/2) = 0.110 m, q_phi1 = 0.461 rad.
  Scratch s("sim-hgw");
  s.write("hgw.toml", R"toml([model]
builtin = "hgw"
[model.parameters]
L = 30.48
beta_eta = 144.0
alpha0_deg = 0.0
zeta = 0.003
V = 21.336
[model.options]
modes_v = 2
modes_w = 2
modes_phi = 2
[simulate]
t_end = 150.0
dt_output = 0.02
perturb = 0.01
)toml");
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = s.run("simulate hgw.toml --out run --quiet");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  REQUIRE(r.code == 0);
  const json doc = json::parse(clitest::slurp(s.dir / "run/simulation.json"));
  const json& st = doc["settled"];
  REQUIRE(st["kind"] == "periodic");
  const double period = st["period"];
  auto p2p = [&](const json& e) { return e["max"].get<double>() - e["min"].get<double>(); };
  const double qv1 = p2p(st["states"]["q_v1"]), qphi1 = p2p(st["states"]["q_phi1"]),
               vmid = p2p(st["monitors"]["v_mid"]);
  MESSAGE("HGW 70 ft/s (2+2+2): period ", period, " s, peak-to-peak q_v1 ", qv1, ", q_phi1 ", qphi1,
          " rad, v_mid ", vmid, " m; integration ", doc["integration"]["wall_time_s"].get<double>(), " s (",
          doc["integration"]["steps"].get<long>(), " steps), command ", wall, " s");
  // The LCO's period from continuation (1.471 s, 4 digits) and its amplitudes (3 digits): the
  // simulation is converged to ~1e-5 in amplitude after 150 s, so the targets' rounding governs.
  // Each to half a unit of its last digit (Approx(...).epsilon(5e-3) was absolute: q_v1 to ±15 %).
  CHECK_REL(period, 1.471, half_unit(1.471, 3));
  CHECK_REL(qv1, 0.0356, half_unit(0.0356, 4));
  CHECK_REL(vmid, 0.110, half_unit(0.110, 3));
  CHECK_REL(qphi1, 0.461, half_unit(0.461, 3));
  CHECK(st["states"]["q_w1"]["period"].get<double>() == doctest::Approx(period / 2).epsilon(1e-4));  // in-plane: 2ω
  CHECK(doc["phase"] == json({"q_phi1", "dq_phi1"}));
  CHECK(doc["units"]["t"] == "s");
  CHECK(doc["integration"]["jacobian"] == "exact");
}
