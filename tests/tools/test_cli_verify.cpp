// End to end: `aerobif diagram` then `aerobif verify` — a continuation result checked by time
// integration. The Brusselator's stable LCO (a label and a point between labels) agrees with its
// branch; the Bautin normal form's unstable cycle separates decay to the equilibrium from the large
// stable cycle (subcritical hysteresis); an unstable equilibrium grows at Re(lambda); bad input is a
// one-line error with nothing written; a failing integration keeps its data (exit 3); the HGW LCO
// at 70 ft/s (targets.md row 17) is confirmed from its orbit and from the perturbed equilibrium.
// From a perturbed equilibrium: the linear growth time near a Hopf point is allowed for; a stable
// equilibrium beside a stable LCO is consistent; quantities repeating only over several periods
// (a weakly damped mode beating with the LCO) are not settled; a bracket whose stability changes
// with no special point is decided by the simulation.
#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>

#include "cli_cases.hpp"
#include "cli_harness.hpp"
#include "tests/approx_rel.hpp"

using aerobif_test::half_unit;
using clitest::Scratch;
using nlohmann::json;

namespace {
// a = 1: Hopf at b = 1 + a² = 2 (supercritical), stable LCOs for b > 2; UZ labels at b = 2.5 on
// the equilibrium branch (unstable there: lambda = 0.25 ± 0.968i) and on the LCO branch.
const std::string kBrusselator = clitest::kBrusselatorCase + "at        = [2.5]\n";

// Bautin normal form in polar form r' = r(mu + r² − r⁴), theta' = 1: subcritical Hopf at mu = 0
// (l1 > 0); for −1/4 < mu < 0 an unstable cycle r² = (1 − √(1 + 4mu))/2 inside a stable one
// r² = (1 + √(1 + 4mu))/2, joined at the fold of cycles mu = −1/4. At mu = −0.1: r = 0.33571 and
// 0.94197, both with period 2π.
const char* kBautin = R"(
[model]
states = ["x", "y"]
[model.parameters]
mu = -0.5
[model.equations]
x = "x*(mu + (x^2 + y^2) - (x^2 + y^2)^2) - y"
y = "y*(mu + (x^2 + y^2) - (x^2 + y^2)^2) + x"
[continuation]
parameter = "mu"
range     = [-0.5, 0.5]
at        = [-0.1]
[continuation.periodic]
range = [-0.5, 0.2]
)";

bool have_matplotlib() {
  return clitest::fs::exists("/usr/bin/python3") &&
         std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") == 0;
}

/// The label of the first special point of `type` on a branch of `kind` with the given stability.
std::string find_label(const json& diagram, const std::string& kind, const std::string& type,
                       bool stable, double p) {
  for (const json& br : diagram["branches"])
    if (br["kind"] == kind)
      for (const json& sp : br["special"])
        if (sp["type"] == type && sp.value("stable", false) == stable &&
            std::abs(sp["p"].get<double>() - p) < 1e-8)
          return sp["label"];
  return "";
}

double p2p(const json& pp, const char* name) { return pp[name].get<double>(); }
}  // namespace

TEST_CASE("verify a stable Brusselator LCO label: period and amplitudes agree with the branch to 1e-3") {
  Scratch s("verify-bru");
  s.write("bru.toml", kBrusselator);
  REQUIRE(s.run("diagram bru.toml --out run --quiet --no-plot").code == 0);
  const json diagram = json::parse(clitest::slurp(s.dir / "run/diagram.json"));
  const std::string uz = find_label(diagram, "periodic", "UZ", true, 2.5);
  REQUIRE(!uz.empty());

  const auto r = s.run("verify run/" + uz);
  CAPTURE(r.out);
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  CHECK(r.out.find("verdict: confirmed") != std::string::npos);
  const clitest::fs::path dir = s.dir / "run" / ("verify-" + uz);
  const json v = json::parse(clitest::slurp(dir / "verify.json"));
  CHECK(v["mode"] == "orbit");
  CHECK(v["status"] == "complete");
  CHECK(v["solver"] == "rom");
  CHECK(v["integration"]["jacobian"] == "exact");
  CHECK(v["integration"]["rtol"] == 1e-10);
  CHECK(v["verdict"]["result"] == "confirmed");
  CHECK(v["runs"].size() == 1);
  CHECK(v["runs"][0]["settled"]["kind"] == "periodic");
  // What is measured: the settled period and the peak-to-peak amplitude of x and y over the last
  // cycles of a 50-period run started at u(0) of the collocation orbit, against the period and the
  // extremes of that orbit (its polynomials sampled 32 times per mesh interval).
  const json& rel = v["relative_difference"];
  CHECK(rel["period"].get<double>() <= 1e-3);
  CHECK(rel["peak_to_peak"]["x"].get<double>() <= 1e-3);
  CHECK(rel["peak_to_peak"]["y"].get<double>() <= 1e-3);
  MESSAGE("Brusselator " << uz << " (b = 2.5): relative differences period " << rel["period"].get<double>()
                         << ", p2p x " << rel["peak_to_peak"]["x"].get<double>() << ", y "
                         << rel["peak_to_peak"]["y"].get<double>());
  const double T = v["branch_values"]["period"];
  CHECK(std::abs(v["simulated"]["period"].get<double>() - T) <= 1e-3 * T);
  CHECK_REL(p2p(v["simulated"]["peak_to_peak"], "x"), p2p(v["branch_values"]["peak_to_peak"], "x"), 1e-3);
  CHECK(v["runs"][0]["integration"]["t_reached"].get<double>() == doctest::Approx(50 * T).epsilon(1e-9));
  // history.csv: t and the states, 200 samples per period, t = 0 included.
  const std::string csv = clitest::slurp(dir / "history.csv");
  CHECK(csv.rfind("t,x,y\n", 0) == 0);
  CHECK(clitest::line_count(csv) == 1 + 50 * 200 + 1);
  CHECK(clitest::fs::exists(dir / "orbit.csv"));
  if (have_matplotlib()) {
    CHECK(clitest::fs::exists(dir / "verify.png"));
    CHECK(clitest::fs::exists(dir / "verify.svg"));
  }

  // (The parts below run in sequence rather than as SUBCASEs, which would redo the diagram and the
  // plot for each.)
  {  // a point between labels: --branch 2 --p 2.3, from the perturbed equilibrium
    const auto rb = s.run("verify run --branch 2 --p 2.3 --quiet --no-plot");
    CAPTURE(rb.err);
    REQUIRE(rb.code == 0);
    const json vb = json::parse(clitest::slurp(s.dir / "run/verify-b2-p2.3/verify.json"));
    CHECK(vb["mode"] == "branch_periodic");
    CHECK(vb["p"] == 2.3);
    CHECK(vb["branch_values"]["source"] == "interpolated");
    CHECK(vb["branch_values"]["stable"] == true);
    CHECK(vb["runs"][0]["name"] == "perturbed_equilibrium");
    CHECK(vb["verdict"]["result"] == "confirmed");
    const json& rb_rel = vb["relative_difference"];
    CHECK(rb_rel["period"].get<double>() <= 1e-3);
    CHECK(rb_rel["peak_to_peak"]["x"].get<double>() <= 1e-3);
    CHECK(rb_rel["peak_to_peak"]["y"].get<double>() <= 1e-3);
    MESSAGE("Brusselator branch 2 at b = 2.3: relative differences period " << rb_rel["period"].get<double>()
                                                                         << ", p2p x " << rb_rel["peak_to_peak"]["x"].get<double>()
                                                                         << ", y " << rb_rel["peak_to_peak"]["y"].get<double>());
  }
  {  // the unstable equilibrium at b = 2.5 grows at Re(lambda) = 0.25, onto the LCO
    const std::string eq = find_label(diagram, "equilibrium", "UZ", false, 2.5);
    REQUIRE(!eq.empty());
    const auto re = s.run("verify run/" + eq + " --quiet --no-plot");
    REQUIRE(re.code == 0);
    const json ve = json::parse(clitest::slurp(s.dir / "run" / ("verify-" + eq) / "verify.json"));
    CHECK(ve["mode"] == "equilibrium");
    CHECK(ve["branch_values"]["predicted"] == "grows");
    CHECK(ve["branch_values"]["eigenvalue"][0].get<double>() == doctest::Approx(0.25).epsilon(1e-8));
    CHECK(ve["growth"]["observed"] == "grows");
    // From successive peaks while the motion is still linear (perturbation 1e-5): measured 0.249997, so
    // 1e-4 relative (Approx(0.25).epsilon(1e-3) was 5e-3 relative).
    MESSAGE("growth rate ", ve["growth"]["rate"].get<double>(), " (Re lambda 0.25)");
    CHECK_REL(ve["growth"]["rate"].get<double>(), 0.25, 1e-4);
    CHECK(ve["verdict"]["result"] == "confirmed");
    // It ends on the stable LCO of branch 2.
    const json& out = ve["runs"][0]["outcome"];
    CHECK(out["kind"] == "periodic");
    CHECK(out["match"]["branch"] == 2);
    CHECK(out["match"]["relative_difference"].get<double>() <= 1e-3);
  }
}

TEST_CASE("verify an unstable Bautin cycle: inside decays to the equilibrium and outside reaches the large cycle") {
  Scratch s("verify-bautin");
  s.write("bautin.toml", kBautin);
  REQUIRE(s.run("diagram bautin.toml --out run --quiet --no-plot").code == 0);
  const json diagram = json::parse(clitest::slurp(s.dir / "run/diagram.json"));
  const std::string unstable = find_label(diagram, "periodic", "UZ", false, -0.1);
  const std::string stable = find_label(diagram, "periodic", "UZ", true, -0.1);
  REQUIRE(!unstable.empty());
  REQUIRE(!stable.empty());

  const auto r = s.run("verify run/" + unstable + " --no-plot");
  CAPTURE(r.out);
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  const clitest::fs::path dir = s.dir / "run" / ("verify-" + unstable);
  const json v = json::parse(clitest::slurp(dir / "verify.json"));
  CHECK(v["mode"] == "orbit_unstable");
  REQUIRE(v["runs"].size() == 2);
  const json& inside = v["runs"][0];
  const json& outside = v["runs"][1];
  CHECK(inside["name"] == "inside");
  CHECK(outside["name"] == "outside");
  CHECK(inside["outcome"]["kind"] == "equilibrium");
  CHECK(inside["outcome"]["direction"] == "inwards");
  CHECK(outside["outcome"]["kind"] == "periodic");
  CHECK(outside["outcome"]["direction"] == "outwards");
  // The large cycle: r² = (1 + √0.6)/2, peak-to-peak x = 2r; the stable LCO of the same branch.
  const double r_big = std::sqrt((1 + std::sqrt(0.6)) / 2);
  CHECK(p2p(outside["settled"]["quantities"]["x"], "peak_to_peak") == doctest::Approx(2 * r_big).epsilon(1e-6));
  CHECK(outside["settled"]["period"].get<double>() == doctest::Approx(2 * M_PI).epsilon(1e-6));
  CHECK(outside["outcome"]["match"]["stable"] == true);
  CHECK(v["verdict"]["result"] == "confirmed");
  CHECK(v["hysteresis"] == true);
  CHECK(r.out.find("hysteresis") != std::string::npos);
  CHECK(clitest::fs::exists(dir / "history-inside.csv"));
  CHECK(clitest::fs::exists(dir / "history-outside.csv"));
  CHECK(!clitest::fs::exists(dir / "history.csv"));
  // The unstable cycle itself, from the stored orbit: r² = (1 − √0.6)/2.
  const double r_small = std::sqrt((1 - std::sqrt(0.6)) / 2);
  CHECK(p2p(v["branch_values"]["peak_to_peak"], "x") == doctest::Approx(2 * r_small).epsilon(1e-6));

  {  // the stable cycle at the same mu is confirmed
    const auto rs = s.run("verify run/" + stable + " --quiet --no-plot");
    REQUIRE(rs.code == 0);
    const json vs = json::parse(clitest::slurp(s.dir / "run" / ("verify-" + stable) / "verify.json"));
    CHECK(vs["mode"] == "orbit");
    CHECK(vs["verdict"]["result"] == "confirmed");
    CHECK(vs["relative_difference"]["max"].get<double>() <= 1e-6);
  }
}

TEST_CASE("verify errors are one line with exit code 2 and nothing written") {
  Scratch s("verify-err");
  s.write("bru.toml", kBrusselator);
  REQUIRE(s.run("diagram bru.toml --out run --quiet --no-plot").code == 0);
  auto expect_bad = [&](const std::string& args, std::initializer_list<const char*> fragments) {
    CAPTURE(args);
    const auto r = s.run("verify " + args + " --out out --no-plot");
    CAPTURE(r.err);
    CHECK(r.code == 2);
    CHECK(clitest::line_count(r.err) == 1);
    CHECK(r.out.empty());
    for (const char* f : fragments) CHECK(r.err.find(f) != std::string::npos);
    CHECK(!clitest::fs::exists(s.dir / "out"));
  };
  expect_bad("run/HB7", {"run/diagram.json: HB7: no such label", "HB1"});
  expect_bad("nowhere/UZ2", {"nowhere/diagram.json: -: no such file"});
  expect_bad("run/UZ2 --solver cfd", {"--solver: cfd: the CFD solver is not available yet"});
  expect_bad("run/UZ2 --solver fem", {"--solver: fem: unknown solver"});
  expect_bad("run --branch 9 --p 2.3", {"run/diagram.json: --branch: no branch 9 (branches: 1, 2)"});
  expect_bad("run --branch 2 --p 1.5", {"run/diagram.json: --p: b = 1.5 lies outside branch 2"});
  expect_bad("run --branch 2 --p two", {"--p: two: expected a number"});
  expect_bad("run --branch 2", {"--p: -: missing"});
  expect_bad("run", {"run: LABEL: missing"});
  expect_bad("run/UZ2 --periods 0", {"--periods: 0: must be at least 1"});
  expect_bad("run/UZ2 --epsilon 2", {"--epsilon: 2: must lie in (0, 1)"});
  clitest::fs::remove(s.dir / "run/manifest.toml");
  expect_bad("run/UZ2", {"run/manifest.toml: -: no such file"});
}

TEST_CASE("verify keeps what it computed when the integration fails: exit code 3") {
  // x' = mu x grows from the perturbed equilibrium (0, 0); y' stops being defined at |x| = 0.1.
  Scratch s("verify-fail");
  s.write("cliff.toml", R"(
[model]
states = ["x", "y"]
[model.parameters]
mu = 0.1
[model.equations]
x = "mu*x"
y = "-y + sqrt(0.01 - x^2) - 0.1"
[continuation]
parameter = "mu"
range = [0.1, 0.5]
)");
  REQUIRE(s.run("diagram cliff.toml --out run --quiet --no-plot").code == 0);
  const auto r = s.run("verify run/EP1 --quiet --no-plot");
  CAPTURE(r.err);
  CHECK(r.code == 3);
  CHECK(r.err.find("integration stopped early") != std::string::npos);
  const json v = json::parse(clitest::slurp(s.dir / "run/verify-EP1/verify.json"));
  CHECK(v["status"] == "partial");
  CHECK(v["verdict"]["result"] == "incomplete");
  // Before the failure the growth rate was measured: Re(lambda) = mu = 0.5.
  CHECK(v["growth"]["rate"].get<double>() == doctest::Approx(0.5).epsilon(1e-4));
  // The samples up to the cliff: x = 1e-5 e^{0.5 t} reaches 0.1 at t = 2 ln(1e4) = 18.4.
  const double t_end = v["runs"][0]["integration"]["t_reached"];
  CHECK(t_end == doctest::Approx(2 * std::log(1e4)).epsilon(1e-3));
  CHECK(clitest::line_count(clitest::slurp(s.dir / "run/verify-EP1/history.csv")) > 1000);
}

TEST_CASE("verify the HGW LCO at 70 ft/s from its orbit and from the perturbed equilibrium") {
  // targets.md row 17 (2+2+2 modes, zeta = 0.003): Hopf at 59.66 ft/s; at 70 ft/s a stable LCO with
  // period 1.471 s and peak-to-peak v(L/2) = 0.110 m, q_v1 = 0.0356, q_phi1 = 0.461 rad. The LCO
  // branch is bounded to 17-22 m/s (56-72 ft/s), past the torus point at 71.46 ft/s, so that the
  // diagram takes ~6 s.
  Scratch s("verify-hgw");
  s.write("hgw.toml", R"toml([model]
builtin = "hgw"
[model.parameters]
L = 30.48
beta_eta = 144.0
alpha0_deg = 0.0
zeta = 0.003
[model.options]
modes_v = 2
modes_w = 2
modes_phi = 2
[continuation]
parameter = "V"
range = [6.096, 24.384]
at = [21.336]
[continuation.periodic]
range = [17.0, 22.0]
[plot]
measure = "v_mid"
units = "imperial"
)toml");
  auto t0 = std::chrono::steady_clock::now();
  REQUIRE(s.run("diagram hgw.toml --out run --quiet --no-plot").code == 0);
  const double t_diagram = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const json diagram = json::parse(clitest::slurp(s.dir / "run/diagram.json"));
  const std::string uz = find_label(diagram, "periodic", "UZ", true, 21.336);
  REQUIRE(!uz.empty());

  t0 = std::chrono::steady_clock::now();
  const auto r = s.run("verify run/" + uz + " --quiet");
  const double t_verify = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  const json v = json::parse(clitest::slurp(s.dir / "run" / ("verify-" + uz) / "verify.json"));
  CHECK(v["verdict"]["result"] == "confirmed");
  const json& rel = v["relative_difference"];
  const double period = v["simulated"]["period"];
  const json& pp = v["simulated"]["peak_to_peak"];
  MESSAGE("HGW " << uz << " at 70 ft/s: simulated period " << period << " s (orbit "
                 << v["branch_values"]["period"].get<double>() << "), p2p v_mid " << p2p(pp, "v_mid") << " m, q_v1 "
                 << p2p(pp, "q_v1") << ", q_phi1 " << p2p(pp, "q_phi1") << " rad; largest relative difference to the orbit "
                 << rel["max"].get<double>() << " (" << rel["worst"].get<std::string>() << "); diagram " << t_diagram
                 << " s, verify " << t_verify << " s");
  // Against the branch's own orbit: the issue's 1e-3 (in practice ~1e-5, the collocation error).
  CHECK(rel["period"].get<double>() <= 1e-3);
  for (const char* q : {"q_v1", "q_phi1", "dq_phi1", "v_mid", "v_tip", "phi_tip_deg"}) {
    CAPTURE(q);
    CHECK(rel["peak_to_peak"][q].get<double>() <= 1e-3);
  }
  CHECK(rel["max"].get<double>() <= 1e-3);
  // Against targets.md row 17 (given to 3-4 digits): each to half a unit of its last digit
  // (Approx(...).epsilon(5e-3) was absolute: q_v1 to ±15 %).
  CHECK_REL(period, 1.471, half_unit(1.471, 3));
  CHECK_REL(p2p(pp, "v_mid"), 0.110, half_unit(0.110, 3));
  CHECK_REL(p2p(pp, "q_v1"), 0.0356, half_unit(0.0356, 4));
  CHECK_REL(p2p(pp, "q_phi1"), 0.461, half_unit(0.461, 3));
  CHECK(v["phase"] == json({"q_phi1", "dq_phi1"}));
  CHECK(v["units"]["t"] == "s");
  if (have_matplotlib()) CHECK(clitest::fs::exists(s.dir / "run" / ("verify-" + uz) / "verify.png"));

  {  // Fig. 8a: from the perturbed equilibrium at 70 ft/s the wing settles on the branch's LCO
    const auto rb = s.run("verify run --branch 2 --p 21.336 --quiet --no-plot");
    REQUIRE(rb.code == 0);
    const json vb = json::parse(clitest::slurp(s.dir / "run/verify-b2-p21.336/verify.json"));
    CHECK(vb["verdict"]["result"] == "confirmed");
    CHECK(vb["relative_difference"]["max"].get<double>() <= 1e-3);
    CHECK(vb["simulated"]["period"].get<double>() == doctest::Approx(period).epsilon(1e-6));
    MESSAGE("HGW branch 2 at 70 ft/s from the perturbed equilibrium: largest relative difference "
            << vb["relative_difference"]["max"].get<double>() << " ("
            << vb["relative_difference"]["worst"].get<std::string>() << "), run of "
            << vb["runs"][0]["integration"]["t_reached"].get<double>() << " s");
  }
}

TEST_CASE("verify from the perturbed equilibrium allows the linear growth time near a Hopf point") {
  // Brusselator at b = 2.1: Re(lambda) = (b - 1 - a^2)/2 = 0.05, period 6.32. From delta = 1e-5 the
  // oscillation needs ln(A/delta)/0.05 ~ 210 (33 periods) to reach the LCO: more than the
  // default longest run of 10 x --periods 3, so that many periods are added to it.
  Scratch s("verify-growth");
  s.write("bru.toml", kBrusselator);
  REQUIRE(s.run("diagram bru.toml --out run --quiet --no-plot").code == 0);
  const auto r = s.run("verify run --branch 2 --p 2.1 --periods 3 --quiet --no-plot");
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  const json v = json::parse(clitest::slurp(s.dir / "run/verify-b2-p2.1/verify.json"));
  CHECK(v["equilibrium"]["rightmost_eigenvalue"][0].get<double>() == doctest::Approx(0.05).epsilon(1e-8));
  CHECK(v["equilibrium"]["stable"] == false);
  const int growth = v["inputs"]["growth_periods"];
  CHECK(growth >= 30);
  CHECK(growth <= 36);
  CHECK(v["inputs"]["max_periods"] == 30 + growth);
  CHECK(v["verdict"]["result"] == "confirmed");
  CHECK(v["relative_difference"]["period"].get<double>() <= 1e-6);

  {  // an explicit --max-periods is kept: the run ends while still growing
    const auto rs = s.run("verify run --branch 2 --p 2.1 --periods 3 --max-periods 30 --out short --quiet --no-plot");
    REQUIRE(rs.code == 0);
    const json vs = json::parse(clitest::slurp(s.dir / "short/verify.json"));
    CHECK(!vs["inputs"].contains("growth_periods"));
    CHECK(vs["inputs"]["max_periods"] == 30);
    CHECK(vs["runs"][0]["outcome"]["kind"] == "grows");
    CHECK(vs["verdict"]["result"] == "not_confirmed");
  }
}

TEST_CASE("verify a stable LCO beside a stable equilibrium: the perturbed equilibrium returns and that is consistent") {
  // Bautin at mu = -0.1: the equilibrium (lambda = -0.1 +- i) and the large cycle are both stable.
  Scratch s("verify-bistable");
  s.write("bautin.toml", kBautin);
  REQUIRE(s.run("diagram bautin.toml --out run --quiet --no-plot").code == 0);
  const auto r = s.run("verify run --branch 2 --p -0.1 --quiet --no-plot");
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  const json v = json::parse(clitest::slurp(s.dir / "run/verify-b2-p-0.1/verify.json"));
  CHECK(v["branch_values"]["stable"] == true);
  CHECK(v["equilibrium"]["stable"] == true);
  CHECK(v["runs"][0]["outcome"]["kind"] == "equilibrium");
  CHECK(v["verdict"]["result"] == "consistent");
  CHECK(v["verdict"]["text"].get<std::string>().find("continuation.at = [-0.1]") != std::string::npos);

  {  // a run too short to settle: back within 1 % of the start's distance, reported as returning
    // (e^(-0.1 t) from the last quarter of 12 periods on: 3.5e-3)
    const auto rs = s.run("verify run --branch 2 --p -0.1 --periods 12 --max-periods 12 --out short --quiet --no-plot");
    REQUIRE(rs.code == 0);
    const json vs = json::parse(clitest::slurp(s.dir / "short/verify.json"));
    const json& out = vs["runs"][0]["outcome"];
    CHECK(vs["runs"][0]["settled"]["kind"] == "transient");
    CHECK(out["kind"] == "decays");
    CHECK(out["text"].get<std::string>().find("returning to the equilibrium") != std::string::npos);
    CHECK(out["distance_to_equilibrium"].get<double>() <= 1e-2 * 1e-5);
    CHECK(vs["verdict"]["result"] == "consistent");
  }
}

TEST_CASE("verify a point where the branch changes stability between two points with no special point") {
  // The Brusselator's stable LCO branch with the stability flag of one point turned off, as when a
  // Floquet multiplier leaves the unit circle undetected: the bracket's stability is not known and
  // the simulation decides it.
  Scratch s("verify-stability-change");
  s.write("bru.toml", kBrusselator);
  REQUIRE(s.run("diagram bru.toml --out run --quiet --no-plot").code == 0);
  json diagram = json::parse(clitest::slurp(s.dir / "run/diagram.json"));
  bool flipped = false;
  for (json& br : diagram["branches"])
    if (br["id"] == 2) {
      json& pts = br["points"];
      for (std::size_t k = 0; k + 1 < pts.size() && !flipped; ++k)
        if ((pts[k]["p"].get<double>() - 2.3) * (pts[k + 1]["p"].get<double>() - 2.3) <= 0) {
          pts[k + 1]["stable"] = false;
          flipped = true;
        }
    }
  REQUIRE(flipped);
  s.write("run/diagram.json", diagram.dump());
  const auto r = s.run("verify run --branch 2 --p 2.3 --quiet --no-plot");
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  const json v = json::parse(clitest::slurp(s.dir / "run/verify-b2-p2.3/verify.json"));
  CHECK(v["branch_values"]["stable"] == false);
  CHECK(v["branch_values"]["stability_changes_in_bracket"] == true);
  CHECK(v["verdict"]["result"] == "confirmed");
  CHECK(v["verdict"]["text"].get<std::string>().find("changes stability") != std::string::npos);
  CHECK(v["relative_difference"]["period"].get<double>() <= 1e-3);
}

TEST_CASE("verify does not accept a motion that repeats only over several periods of the branch") {
  // A supercritical Hopf normal form (x, y: cycle r = sqrt(mu), period 2 pi) drives a weakly damped
  // oscillator (z, w) of frequency 1/4: its free motion, started while the cycle grows from the
  // perturbed equilibrium, decays only like exp(-zeta t / 8) and repeats every 4 periods of the
  // cycle. Over 40 periods z and w are periodic with 8 pi, not with the branch's 2 pi.
  Scratch s("verify-slower");
  s.write("slow.toml", R"(
[model]
states = ["x", "y", "z", "w"]
[model.parameters]
mu = -0.5
zeta = 1e-5
[model.equations]
x = "x*(mu - x^2 - y^2) - y"
y = "y*(mu - x^2 - y^2) + x"
z = "w"
w = "-0.0625*z - 0.5*zeta*w + x"
[continuation]
parameter = "mu"
range     = [-0.5, 1.5]
)");
  REQUIRE(s.run("diagram slow.toml --out run --quiet --no-plot").code == 0);
  const auto r = s.run("verify run --branch 2 --p 0.2 --periods 10 --max-periods 40 --quiet --no-plot");
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  const json v = json::parse(clitest::slurp(s.dir / "run/verify-b2-p0.2/verify.json"));
  const json& q = v["runs"][0]["settled"]["quantities"];
  CHECK(q["x"]["period"].get<double>() == doctest::Approx(2 * M_PI).epsilon(1e-8));
  CHECK(q["z"]["period"].get<double>() == doctest::Approx(8 * M_PI).epsilon(1e-6));
  // Run to the longest allowed (extended while so), then not confirmed rather than a period mismatch.
  CHECK(v["runs"][0]["integration"]["t_reached"].get<double>() == doctest::Approx(40 * 2 * M_PI).epsilon(1e-6));
  CHECK(v["simulated"]["slower_quantities"] == json({"z", "w"}));
  CHECK(v["verdict"]["result"] == "not_confirmed");
  CHECK(v["verdict"]["text"].get<std::string>().find("repeats only every") != std::string::npos);

  {  // at mu = 1 the free motion is larger: not settled, reported near the branch's LCO
    const auto r1 = s.run("verify run --branch 2 --p 1.0 --periods 10 --max-periods 40 --quiet --no-plot");
    REQUIRE(r1.code == 0);
    const json v1 = json::parse(clitest::slurp(s.dir / "run/verify-b2-p1.0/verify.json"));
    const json& out = v1["runs"][0]["outcome"];
    CHECK(v1["runs"][0]["settled"]["kind"] == "transient");
    REQUIRE(out.contains("near"));
    CHECK(out["near"]["branch"] == 2);
    CHECK(out["near"]["stable"] == true);
    CHECK(out["near"]["relative_difference"].get<double>() <= 1e-4);
    CHECK(out["text"].get<std::string>().find("near the stable LCO of branch 2") != std::string::npos);
  }
}

TEST_CASE("verify an unstable cycle whose outside start stops early after leaving it: still confirmed") {
  // The Bautin cycles (unstable r² = (1 − √0.6)/2, r = 0.336 at mu = −0.1) with a third state whose
  // equation is undefined beyond r = 0.8: the outside start, heading for the large cycle (r = 0.942),
  // fails at r = 0.8, by then far outside the unstable one.
  Scratch s("verify-cliff-cycle");
  s.write("bautin.toml", R"(
[model]
states = ["x", "y", "z"]
[model.parameters]
mu = -0.5
[model.equations]
x = "x*(mu + (x^2 + y^2) - (x^2 + y^2)^2) - y"
y = "y*(mu + (x^2 + y^2) - (x^2 + y^2)^2) + x"
z = "-z + sqrt(0.64 - x^2 - y^2) - 0.8"
[continuation]
parameter = "mu"
range     = [-0.5, 0.5]
at        = [-0.1]
[continuation.periodic]
range = [-0.5, 0.2]
)");
  REQUIRE(s.run("diagram bautin.toml --out run --quiet --no-plot").code != 2);
  const json diagram = json::parse(clitest::slurp(s.dir / "run/diagram.json"));
  const std::string unstable = find_label(diagram, "periodic", "UZ", false, -0.1);
  REQUIRE(!unstable.empty());
  const auto r = s.run("verify run/" + unstable + " --quiet --no-plot");
  CAPTURE(r.err);
  CHECK(r.code == 3);  // an integration failed: data kept
  CHECK(r.err.find("outside run: integration stopped early") != std::string::npos);
  const json v = json::parse(clitest::slurp(s.dir / "run" / ("verify-" + unstable) / "verify.json"));
  CHECK(v["runs"][0]["outcome"]["direction"] == "inwards");
  CHECK(v["runs"][1]["outcome"]["direction"] == "outwards");
  CHECK(v["verdict"]["result"] == "confirmed");
  CHECK(v["verdict"]["text"].get<std::string>().find("stopped early, after leaving the orbit") != std::string::npos);
}
