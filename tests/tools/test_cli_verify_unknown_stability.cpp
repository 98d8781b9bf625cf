// End to end: `aerobif verify` on orbits whose stability the diagram leaves open (`stable` null in
// diagram.json, where the Floquet multipliers could not be trusted), and `aerobif simulate` at an
// equilibrium whose Jacobian is infinite. An orbit of unknown stability is started inside and
// outside, as an unstable one, and the simulation says which it is; nothing reads null as false.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <nlohmann/json.hpp>

#include "cli_harness.hpp"
#include "tests/approx_rel.hpp"

using clitest::Scratch;
using nlohmann::json;

namespace {
// Bautin normal form in polar form r' = r(mu + r² − r⁴), theta' = 1: for −1/4 < mu < 0 an unstable
// cycle r² = (1 − √(1 + 4mu))/2 inside a stable one r² = (1 + √(1 + 4mu))/2, both of period 2π;
// for mu > 0 only the stable one. Labels at mu = −0.1 on both cycles.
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

/// The radius of the Bautin cycle at mu: the large (stable) one or the small (unstable) one.
double bautin_radius(double mu, bool large) {
  const double s = std::sqrt(1 + 4 * mu);
  return std::sqrt((1 + (large ? s : -s)) / 2);
}

/// A Bautin run whose periodic points all have `stable` and `n_unstable` null, as the engine
/// writes them where the multipliers are not accurate enough; returns the diagram as edited.
json bautin_with_unknown_stability(const Scratch& s) {
  s.write("bautin.toml", kBautin);
  REQUIRE(s.run("diagram bautin.toml --out run --quiet --no-plot").code == 0);
  json d = json::parse(clitest::slurp(s.dir / "run/diagram.json"));
  for (json& br : d["branches"])
    if (br["kind"] == "periodic") {
      for (json& pt : br["points"]) pt["stable"] = pt["n_unstable"] = nullptr;
      for (json& sp : br["special"]) sp["stable"] = sp["n_unstable"] = nullptr;
    }
  s.write("run/diagram.json", d.dump(1));
  return d;
}

/// The UZ label of the periodic branch at mu whose x peak-to-peak is nearest 2 r.
std::string uz_label_with_radius(const json& d, double r) {
  std::string best;
  double err = INFINITY;
  for (const json& br : d["branches"])
    if (br["kind"] == "periodic")
      for (const json& sp : br["special"])
        if (sp["type"] == "UZ") {
          const double p2p = sp["max"][0].get<double>() - sp["min"][0].get<double>();
          if (std::abs(p2p - 2 * r) < err) {
            err = std::abs(p2p - 2 * r);
            best = sp["label"].get<std::string>();
          }
        }
  return best;
}

json verify_json(const Scratch& s, const std::string& dir) {
  return json::parse(clitest::slurp(s.dir / "run" / dir / "verify.json"));
}
}  // namespace

TEST_CASE("verify a stable orbit of unknown stability: both starts return and it is confirmed stable") {
  Scratch s("verify-unknown-stable");
  const json d = bautin_with_unknown_stability(s);
  const std::string label = uz_label_with_radius(d, bautin_radius(-0.1, true));
  REQUIRE(!label.empty());
  const auto r = s.run("verify run/" + label + " --no-plot");
  CAPTURE(r.out);
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  const json v = verify_json(s, "verify-" + label);
  CHECK(v["mode"] == "orbit_unknown_stability");
  CHECK(v["branch_stability"] == "unknown");
  CHECK(v["branch_values"]["stable"].is_null());
  CHECK(v["simulated_stability"] == "stable");
  CHECK(v["verdict"]["result"] == "confirmed");
  CHECK(v["verdict"]["text"].get<std::string>().find("stability unknown") != std::string::npos);
  REQUIRE(v["runs"].size() == 2);
  for (const json& run : v["runs"]) {
    CHECK(run["outcome"]["direction"] == "stays");
    // Settled on the large cycle: peak-to-peak x = 2r, period 2π (1e-6 relative: the settle test's
    // cycle tolerance is 1e-4 of the amplitude, far looser than the integration's 1e-10).
    CHECK(run["settled"]["period"].get<double>() == doctest::Approx(2 * std::numbers::pi).epsilon(1e-6));
  }
}

TEST_CASE("verify an unstable orbit of unknown stability: both starts leave it and the verdict says unstable") {
  Scratch s("verify-unknown-unstable");
  const json d = bautin_with_unknown_stability(s);
  const std::string label = uz_label_with_radius(d, bautin_radius(-0.1, false));
  REQUIRE(!label.empty());
  const auto r = s.run("verify run/" + label + " --no-plot");
  CAPTURE(r.out);
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  const json v = verify_json(s, "verify-" + label);
  CHECK(v["branch_stability"] == "unknown");
  CHECK(v["simulated_stability"] == "unstable");
  // Leaving an orbit shows it unstable, not that it is there: consistent, not confirmed.
  CHECK(v["verdict"]["result"] == "consistent");
  CHECK(v["verdict"]["text"].get<std::string>().find("finds it unstable") != std::string::npos);
  REQUIRE(v["runs"].size() == 2);
  CHECK(v["runs"][0]["outcome"]["kind"] == "equilibrium");
  CHECK(v["runs"][1]["outcome"]["direction"] == "outwards");
  // The outside start reaches the large cycle; its match on the branch has unknown stability.
  CHECK(v["runs"][1]["outcome"]["match"]["stable"].is_null());
}

TEST_CASE("verify a branch point of unknown stability from the perturbed equilibrium") {
  Scratch s("verify-unknown-branch");
  bautin_with_unknown_stability(s);
  const auto r = s.run("verify run --branch 2 --p 0.1 --no-plot");
  CAPTURE(r.out);
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  const json v = verify_json(s, "verify-b2-p0.1");
  CHECK(v["mode"] == "branch_periodic");
  CHECK(v["branch_stability"] == "unknown");
  CHECK(v["verdict"]["result"] == "confirmed");
  CHECK(v["simulated_stability"] == "stable");
  // The only cycle at mu = 0.1 is the large one (5e-3 relative: the branch is interpolated between
  // its points, which verify.json reports uncertain to a few 1e-3).
  MESSAGE("peak-to-peak x ", v["simulated"]["peak_to_peak"]["x"].get<double>(), ", closed form ", 2 * bautin_radius(0.1, true));
  CHECK_REL(v["simulated"]["peak_to_peak"]["x"].get<double>(), 2 * bautin_radius(0.1, true), 5e-3);
}

TEST_CASE("simulate from an equilibrium with an infinite Jacobian is a one line error naming the entry") {
  Scratch s("simulate-infinite-jacobian");
  // x' = −x^0.5 − y, y' = x − y: the origin is an equilibrium, where ∂(x')/∂x = −0.5 x^−0.5 = −∞.
  s.write("sqrt.toml", R"(
[model]
states = ["x", "y"]
[model.parameters]
k = 1.0
[model.equations]
x = "-k*x^0.5 - y"
y = "x - y"
[simulate]
t_end = 1.0
perturb = 0.01
initial = { x = 0.0, y = 0.0 }
)");
  const auto r = s.run("simulate sqrt.toml --out sim --no-plot");
  CAPTURE(r.err);
  CHECK(r.code == 2);
  CHECK(clitest::line_count(r.err) == 1);
  CHECK(r.err.rfind("sqrt.toml: simulate.perturb: ", 0) == 0);
  CHECK(r.err.find("the Jacobian is not finite at the equilibrium") != std::string::npos);
  CHECK(r.err.find("d(x')/dx = -inf") != std::string::npos);
  CHECK(!clitest::fs::exists(s.dir / "sim"));
}

TEST_CASE("verify an equilibrium label where the Jacobian is infinite is a one line error naming the entry") {
  Scratch s("verify-infinite-jacobian");
  // A linear focus x' = −x − y, y' = x + (b − 1) y, labelled at b = 0.25 (the origin); then the
  // manifest's model is changed to x' = −x^0.5 − y, whose ∂(x')/∂x is −∞ at that equilibrium.
  s.write("lin.toml", R"(
[model]
states = ["x", "y"]
[model.parameters]
b = 0.0
[model.equations]
x = "-x - y"
y = "x + (b - 1)*y"
[continuation]
parameter = "b"
range     = [0.0, 0.5]
start     = { x = 0.0, y = 0.0 }
at        = [0.25]
[continuation.periodic]
enabled = false
)");
  REQUIRE(s.run("diagram lin.toml --out run --quiet --no-plot").code == 0);
  const std::string manifest = clitest::slurp(s.dir / "run/manifest.toml");
  const std::string from = "x = \"-x - y\"";
  const auto at = manifest.find(from);
  REQUIRE(at != std::string::npos);
  s.write("run/manifest.toml", std::string(manifest).replace(at, from.size(), "x = \"-x^0.5 - y\""));
  const json d = json::parse(clitest::slurp(s.dir / "run/diagram.json"));
  std::string label;
  for (const json& sp : d["branches"][0]["special"])
    if (sp["type"] == "UZ") label = sp["label"].get<std::string>();
  REQUIRE(!label.empty());
  const auto r = s.run("verify run/" + label + " --no-plot");
  CAPTURE(r.err);
  CHECK(r.code == 2);
  CHECK(clitest::line_count(r.err) == 1);
  CHECK(r.err.find("manifest.toml: " + label + ": the Jacobian is not finite at the equilibrium") != std::string::npos);
  CHECK(r.err.find("d(x')/dx = -inf") != std::string::npos);
  CHECK(!clitest::fs::exists(s.dir / "run" / ("verify-" + label)));
}
