// End to end, issue 15 §6: the starts AUTO and MatCont users expect. Continuation downwards
// ([continuation] direction = "down" or a negative ds) finds the same points as a run upwards;
// `aerobif diagram CASE --from SIM_RUN` turns the settled cycle of `aerobif simulate` into a
// collocation orbit and continues it both ways, so that an isolated family (no Hopf point in the
// range) is reached; simulations that do not fit are bad input naming the file.
#include <doctest/doctest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "cli_cases.hpp"
#include "cli_harness.hpp"
#include "tests/approx_rel.hpp"

using clitest::Scratch;
using nlohmann::json;

namespace {
json diagram(const Scratch& s, const std::string& run) { return json::parse(clitest::slurp(s.dir / run / "diagram.json")); }

/// The special point `label` of a run, or null.
json special(const json& doc, const std::string& label) {
  for (const json& br : doc["branches"])
    for (const json& sp : br["special"])
      if (sp["label"] == label) return sp;
  return nullptr;
}

/// The Brusselator with UZ points at b = 2.5 and a [simulate] table starting off the cycle.
const std::string kBrusselatorSim = clitest::kBrusselatorCase + "at        = [2.5]\n" + R"([simulate]
t_end = 300.0
dt_output = 0.05
initial = { x = 1.0, y = 3.0 }
)";

/// r' = r(mu + r^2 - r^4), theta' = 1 in Cartesian form: a subcritical Hopf point at mu = 0 (out of
/// the range), an inner unstable and an outer stable cycle of period 2π for mu in (-1/4, 0), r² =
/// (1 ± sqrt(1 + 4 mu))/2, joined at the fold of cycles LPC at mu = -1/4. No Hopf point lies in the
/// range [-0.5, -0.05]: the family is reached only from a simulation.
const std::string kIsolatedFamily = R"([model]
states = ["x", "y"]
[model.parameters]
mu = -0.1
[model.equations]
x = "x*(mu + (x^2 + y^2) - (x^2 + y^2)^2) - y"
y = "y*(mu + (x^2 + y^2) - (x^2 + y^2)^2) + x"
[continuation]
parameter = "mu"
range     = [-0.5, -0.05]
[continuation.periodic]
ntst = 40
[simulate]
t_end = 100.0
dt_output = 0.02
initial = { x = 1.2, y = 0.0 }
)";
}  // namespace

TEST_CASE("direction down on the Brusselator starts at range[1] and finds HB1 at b = 2 as the run up does") {
  Scratch s("dir-down");
  s.write("bru.toml", clitest::kBrusselatorCase);
  REQUIRE(s.run("diagram bru.toml --out up --quiet --no-plot").code == 0);
  const auto r = s.run("diagram bru.toml --out down --quiet --no-plot --set 'continuation.direction=\"down\"'");
  REQUIRE(r.code == 0);
  const json up = diagram(s, "up"), down = diagram(s, "down");
  const json& eq = down["branches"][0];
  CHECK(eq["points"][0]["p"].get<double>() == doctest::Approx(3.0));  // the top of the range
  CHECK(eq["points"][1]["p"].get<double>() < 3.0);                   // going down
  REQUIRE(special(down, "HB1").is_object());
  REQUIRE(special(down, "EP1").is_object());
  CHECK(special(down, "EP1")["p"].get<double>() == doctest::Approx(1.0));
  // Located to the mission tolerance |Δp| ≤ 1e-6·max(1, |p|) either way.
  CHECK(std::abs(special(down, "HB1")["p"].get<double>() - special(up, "HB1")["p"].get<double>()) <= 1e-6 * 2.0);
  CHECK(std::abs(special(down, "HB1")["p"].get<double>() - 2.0) <= 1e-6 * 2.0);
  // The LCO branch from the Hopf point is the same: it goes where the cycles are (l1 < 0: b > 2).
  REQUIRE(down["branches"].size() == 2);
  CHECK(down["branches"][1]["from"] == "HB1");
  CHECK(clitest::slurp(s.dir / "down/manifest.toml").find("direction = \"down\"") != std::string::npos);
}

TEST_CASE("a negative continuation.ds runs the pitchfork-fold case down to the same BP and LP points") {
  Scratch s("dir-negds");
  const std::string pf = std::string(AEROBIF_SOURCE_DIR) + "/models/cases/pitchfork-fold.toml";
  REQUIRE(s.run("diagram " + pf + " --out up --quiet --no-plot").code == 0);
  REQUIRE(s.run("diagram " + pf + " --out down --quiet --no-plot --set continuation.ds=-0.01").code == 0);
  const json up = diagram(s, "up"), down = diagram(s, "down");
  CHECK(down["branches"][0]["points"][0]["p"].get<double>() == doctest::Approx(0.5));
  for (const char* label : {"BP1", "LP1", "LP2"}) {
    CAPTURE(label);
    REQUIRE(special(up, label).is_object());
    REQUIRE(special(down, label).is_object());
    CHECK(std::abs(special(down, label)["p"].get<double>() - special(up, label)["p"].get<double>()) <= 1e-6);
  }
  CHECK(std::abs(special(down, "BP1")["p"].get<double>()) <= 1e-6);
  CHECK(std::abs(special(down, "LP1")["p"].get<double>() + 0.25) <= 1e-6);
}

TEST_CASE("direction up with a negative ds and an unknown direction are bad input naming the key") {
  Scratch s("dir-bad");
  s.write("bru.toml", clitest::kBrusselatorCase + "ds = -0.02\ndirection = \"up\"\n");
  auto r = s.run("diagram bru.toml --out run --quiet --no-plot");
  CHECK(r.code == 2);
  CHECK(r.err.find("bru.toml: continuation.direction:") != std::string::npos);
  s.write("bru2.toml", clitest::kBrusselatorCase + "direction = \"sideways\"\n");
  r = s.run("diagram bru2.toml --out run2 --quiet --no-plot");
  CHECK(r.code == 2);
  CHECK(r.err.find("bru2.toml: continuation.direction: unknown value") != std::string::npos);
  s.write("bru3.toml", clitest::kBrusselatorCase + "ds = 0\n");
  r = s.run("diagram bru3.toml --out run3 --quiet --no-plot");
  CHECK(r.code == 2);
  CHECK(r.err.find("bru3.toml: continuation.ds:") != std::string::npos);
}

TEST_CASE("--from SIM_RUN: the simulated Brusselator cycle at b = 2.5 has the Hopf-started branch's period") {
  Scratch s("fromsim-bru");
  s.write("bru.toml", kBrusselatorSim);
  REQUIRE(s.run("diagram bru.toml --out hopf --quiet --no-plot").code == 0);
  REQUIRE(s.run("simulate bru.toml --set b=2.5 --out sim --quiet --no-plot").code == 0);
  const auto r = s.run("diagram bru.toml --from sim --out fromsim --no-plot");
  REQUIRE(r.code == 0);
  const json hopf = diagram(s, "hopf"), doc = diagram(s, "fromsim");
  const json uz = special(hopf, "UZ2");  // b = 2.5 on the LCO branch from HB1
  REQUIRE(uz.is_object());
  REQUIRE(doc["branches"].size() == 2);  // both ways from the cycle, no equilibria
  for (const json& br : doc["branches"]) {
    CHECK(br["kind"] == "periodic");
    CHECK(br["from"] == "sim");
    const json& first = br["points"][0];
    CHECK(first["p"].get<double>() == doctest::Approx(2.5));
    // Both are collocation orbits with the case's NTST and NCOL: the same discretisation, so the
    // periods agree to its error (far below 1e-6), not only to the simulation's.
    CHECK_REL(first["period"].get<double>(), uz["period"].get<double>(), 1e-6);
    CHECK(first["stable"] == true);
  }
  // One branch goes up to the end of the range, the other down to the Hopf point at b = 2, where
  // the cycles shrink onto the equilibrium: it ends there (no false fold, no second pass).
  const double end0 = doc["branches"][0]["points"].back()["p"];
  CHECK(end0 == doctest::Approx(3.0));
  const json& down = doc["branches"][1];
  CHECK(down["stop_reason"].get<std::string>().find("shrank onto an equilibrium") != std::string::npos);
  CHECK(std::abs(down["points"].back()["p"].get<double>() - 2.0) < 1e-3);
  CHECK(special(doc, "LPC1").is_null());
}

TEST_CASE("--from SIM_RUN reaches the isolated cycle family of r' = r(mu + r^2 - r^4) and its LPC at mu = -1/4") {
  Scratch s("fromsim-iso");
  s.write("iso.toml", kIsolatedFamily);
  REQUIRE(s.run("simulate iso.toml --out sim --quiet --no-plot").code == 0);
  const auto r = s.run("diagram iso.toml --from sim --out run --quiet --no-plot");
  REQUIRE(r.code == 0);
  const json doc = diagram(s, "run");
  REQUIRE(doc["branches"].size() == 2);
  const json& first = doc["branches"][0]["points"][0];
  CHECK(first["p"].get<double>() == doctest::Approx(-0.1));
  // The outer cycle: max x = r with r² = (1 + sqrt(1 + 4 mu))/2. "max" is the largest value at the
  // 161 collocation nodes, which can miss the crest by half a node spacing (π/161 in phase):
  // 1 − cos(π/161) = 1.9e-4 relative at worst; the collocation error itself is far smaller.
  const double kNodeSampling = 2.5e-4;
  const double r_outer = std::sqrt((1.0 + std::sqrt(1.0 - 0.4)) / 2.0);
  CHECK_REL(first["max"][0].get<double>(), r_outer, kNodeSampling);
  CHECK_REL(first["period"].get<double>(), 2 * M_PI, 1e-6);  // θ' = 1
  CHECK(first["stable"] == true);
  // Upwards: the default first step (1 % of range + period, 0.067 in the arclength norm) would
  // jump past mu = -0.05; it is shortened, and the branch ends at the bound, not at its start.
  const json& up = doc["branches"][0]["points"];
  CHECK(up.size() > 2);
  CHECK(up.back()["p"].get<double>() == doctest::Approx(-0.05));
  const json lpc = special(doc, "LPC1");
  REQUIRE(lpc.is_object());
  CHECK(std::abs(lpc["p"].get<double>() + 0.25) <= 1e-6);  // mission tolerance 1e-6·max(1, |p|)
  CHECK(lpc["located"] == "converged");
  // Past the fold the inner, unstable cycles, up to the end of the range.
  const json& down = doc["branches"][1];
  const json& last = down["points"].back();
  CHECK(last["p"].get<double>() == doctest::Approx(-0.05));
  CHECK(last["stable"] == false);
  const double mu = last["p"].get<double>();  // the end as located (the radius moves 3.5x faster than mu there)
  CHECK_REL(last["max"][0].get<double>(), std::sqrt((1.0 - std::sqrt(1.0 + 4.0 * mu)) / 2.0), kNodeSampling);
}

TEST_CASE("--from SIM_RUN refuses simulations on an equilibrium or not settled or of another model or parameters") {
  Scratch s("fromsim-bad");
  s.write("bru.toml", kBrusselatorSim);
  SUBCASE("settled onto an equilibrium (b = 1.5, before the Hopf point)") {
    REQUIRE(s.run("simulate bru.toml --set b=1.5 --out sim --quiet --no-plot").code == 0);
    const auto r = s.run("diagram bru.toml --from sim --out run --quiet --no-plot");
    CHECK(r.code == 2);
    CHECK(r.err.find("sim/simulation.json: settled.kind: the simulation settled onto an equilibrium") != std::string::npos);
    CHECK(clitest::line_count(r.err) == 1);
  }
  SUBCASE("not settled (too short)") {
    REQUIRE(s.run("simulate bru.toml --set b=2.5 --set simulate.t_end=8 --out sim --quiet --no-plot").code == 0);
    const auto r = s.run("diagram bru.toml --from sim --out run --quiet --no-plot");
    CHECK(r.code == 2);
    CHECK(r.err.find("sim/simulation.json: settled.kind: the simulation did not settle onto a cycle") != std::string::npos);
  }
  SUBCASE("another value of a parameter that is not continued") {
    REQUIRE(s.run("simulate bru.toml --set b=2.5 --set a=1.1 --out sim --quiet --no-plot").code == 0);
    const auto r = s.run("diagram bru.toml --from sim --out run --quiet --no-plot");
    CHECK(r.code == 2);
    CHECK(r.err.find("sim/simulation.json: parameters.a: 1.1 in the simulation, 1 in the case") != std::string::npos);
  }
  SUBCASE("other equations") {
    REQUIRE(s.run("simulate bru.toml --set b=2.5 --out sim --quiet --no-plot").code == 0);
    s.write("other.toml", clitest::replaced(kBrusselatorSim, "b*x - x^2*y", "b*x - x^2*y + 0"));
    const auto r = s.run("diagram other.toml --from sim --out run --quiet --no-plot");
    CHECK(r.code == 2);
    CHECK(r.err.find("sim/manifest.toml: model.equations.y:") != std::string::npos);
  }
  SUBCASE("outside the periodic range") {
    REQUIRE(s.run("simulate bru.toml --set b=2.5 --out sim --quiet --no-plot").code == 0);
    const auto r = s.run("diagram bru.toml --from sim --out run --quiet --no-plot --set 'continuation.periodic.range=[2.6, 3.0]'");
    CHECK(r.code == 2);
    CHECK(r.err.find("sim/simulation.json: parameters.b: 2.5 lies outside the periodic range") != std::string::npos);
  }
}

TEST_CASE("--from a missing run or a diagram run without a label says so in one line with exit 2") {
  Scratch s("from-missing");
  s.write("bru.toml", kBrusselatorSim);
  auto one_line = [](const clitest::Result& r, const std::string& text) {
    CHECK(r.code == 2);
    CHECK(clitest::line_count(r.err) == 1);
    CHECK(r.err.find(text) != std::string::npos);
  };
  clitest::fs::create_directories(s.dir / "runs");
  one_line(s.run("diagram bru.toml --from runs/nowhere --out run --quiet --no-plot"),
           "--from: runs/nowhere: no such run: neither a simulation run runs/nowhere nor a diagram run runs (with diagram.json)");
  REQUIRE(s.run("diagram bru.toml --out runs/bru --quiet --no-plot").code == 0);
  one_line(s.run("diagram bru.toml --from runs/bru --out run --quiet --no-plot"),
           "--from: runs/bru: a diagram run: give one of its labels (aerobif list runs/bru), e.g. runs/bru/HB1");
  one_line(s.run("diagram bru.toml --from runs --out run --quiet --no-plot"),
           "--from: runs: neither a simulation run (no simulation.json) nor RUN_DIR/LABEL of a diagram run");
  one_line(s.run("diagram bru.toml --from runs/bru/HB9 --out run --quiet --no-plot"), "no label HB9 in runs/bru/diagram.json");
}

TEST_CASE("periodic direction down continues a simulated cycle only downwards") {
  Scratch s("fromsim-down");
  s.write("iso.toml", kIsolatedFamily + "");
  REQUIRE(s.run("simulate iso.toml --out sim --quiet --no-plot").code == 0);
  const auto r = s.run("diagram iso.toml --from sim --out run --quiet --no-plot --set continuation.periodic.ds=-0.01");
  REQUIRE(r.code == 0);
  const json doc = diagram(s, "run");
  REQUIRE(doc["branches"].size() == 1);
  CHECK(doc["branches"][0]["points"][1]["p"].get<double>() < -0.1);
  CHECK(special(doc, "LPC1").is_object());
}

TEST_CASE("--from LABEL on an equilibrium goes both ways or only down with direction down") {
  Scratch s("from-label-down");
  s.write("bru.toml", clitest::kBrusselatorCase + "at        = [2.5]\n[continuation.periodic]\nenabled = false\n");
  REQUIRE(s.run("diagram bru.toml --out first --quiet --no-plot").code == 0);
  REQUIRE(s.run("diagram bru.toml --from first/UZ1 --out both --quiet --no-plot").code == 0);
  REQUIRE(s.run("diagram bru.toml --from first/UZ1 --out down --quiet --no-plot --set 'continuation.direction=\"down\"'").code == 0);
  const json both = diagram(s, "both"), down = diagram(s, "down");
  CHECK(both["branches"].size() == 2);
  REQUIRE(down["branches"].size() == 1);
  const json& pts = down["branches"][0]["points"];
  CHECK(pts[0]["p"].get<double>() == doctest::Approx(2.5));
  CHECK(pts[1]["p"].get<double>() < 2.5);
  CHECK(pts.back()["p"].get<double>() == doctest::Approx(1.0));
  // The earlier run's labels are not reused (HB1 is taken): the Hopf point is HB2 here.
  REQUIRE(special(down, "HB2").is_object());
  CHECK(std::abs(special(down, "HB2")["p"].get<double>() - 2.0) <= 1e-6 * 2.0);
}

TEST_CASE("--from SIM_RUN on the HGW wing at 70 ft/s finds the torus point NS1 of the Hopf-started branch") {
  // models/cases/hgw-simulate-70fts.toml (2+2+2 modes, the LCO reached after ~110 s) and the same
  // model with a [continuation] table: the branch through the simulated LCO and the branch from
  // the Hopf point are one family, whose torus point (row 17 of the targets: 71.46 ft/s) both find.
  Scratch s("fromsim-hgw");
  const std::string sim_case = std::string(AEROBIF_SOURCE_DIR) + "/models/cases/hgw-simulate-70fts.toml";
  std::string text = clitest::slurp(sim_case);
  text = text.substr(0, text.find("[simulate]")) + R"([continuation]
parameter = "V"
range     = [6.096, 24.384]
[continuation.periodic]
range = [17.0, 24.384]
)";
  s.write("wing.toml", text);
  REQUIRE(s.run("simulate " + sim_case + " --out sim --quiet --no-plot").code == 0);
  REQUIRE(s.run("diagram wing.toml --out hopf --quiet --no-plot").code == 0);
  REQUIRE(s.run("diagram wing.toml --from sim --out fromsim --quiet --no-plot").code == 0);
  const json hopf = diagram(s, "hopf"), doc = diagram(s, "fromsim");
  const json ns_hopf = special(hopf, "NS1"), ns_sim = special(doc, "NS1");
  REQUIRE(ns_hopf.is_object());
  REQUIRE(ns_sim.is_object());
  CHECK(doc["branches"][0]["points"][0]["p"].get<double>() == doctest::Approx(21.336));  // 70 ft/s
  // Both located to the mission tolerance on the same discretisation: within 1e-6 relative.
  CHECK_REL(ns_sim["p"].get<double>(), ns_hopf["p"].get<double>(), 1e-6);
  CHECK_REL(ns_sim["p"].get<double>() / 0.3048, 71.46, 1e-4);  // the target's 4 digits
}
