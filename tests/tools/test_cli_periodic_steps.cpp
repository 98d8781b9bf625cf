// Periodic branches of `aerobif diagram` at the default settings: their steps come from the
// periodic arclength norm (not from the equilibrium's parameter range), the first step from a
// subcritical Hopf point does not jump over the fold of cycles, and a branch stopped by its point
// budget is reported as stopped early.
#include <doctest/doctest.h>

#include <cmath>
#include <sstream>
#include <nlohmann/json.hpp>

#include "cli_harness.hpp"
#include "tests/approx_rel.hpp"

using clitest::Scratch;
using nlohmann::json;

namespace {
/// Supercritical Hopf at p = 0 with large cycles r² = 100 p, ω = 1 (T = 2π), and a transverse
/// focus (z, w) whose rate on the cycle is r²/15 − 1 = (100 p)/15 − 1: its multipliers
/// e^{(rate ± 0.7i)2π} leave the unit circle at p = 0.15 exactly (a torus point NS), far from the
/// Hopf point in arclength (radius √15 ≈ 3.9) while the parameter range is only 0.3 wide.
const char* kWideCycles = R"(
[model]
states = ["x", "y", "z", "w"]
[model.parameters]
p = -0.1
[model.equations]
x = "p*x - y - 0.01*(x^2 + y^2)*x"
y = "x + p*y - 0.01*(x^2 + y^2)*y"
z = "((x^2 + y^2)/15 - 1)*z - 0.7*w"
w = "0.7*z + ((x^2 + y^2)/15 - 1)*w"
[continuation]
parameter = "p"
range     = [-0.1, 0.2]
start     = { x = 0.0, y = 0.0, z = 0.0, w = 0.0 }
)";

/// r' = r(μ + r² − 5000 r⁴), θ' = 1: subcritical Hopf at μ = 0 (l1 > 0); the cycles
/// μ = 5000 r⁴ − r² fold (LPC) at r² = 1/10000, μ = −1/20000, and are stable beyond. The fold's
/// radius 0.01 is below the first step of either the old (0.02) or the new default steps, over the
/// wide range μ ∈ [−1, 1].
const char* kSubcritical = R"(
[model]
states = ["x", "y"]
[model.parameters]
mu = -1.0
[model.equations]
x = "(mu + (x^2 + y^2) - 5000*(x^2 + y^2)^2)*x - y"
y = "x + (mu + (x^2 + y^2) - 5000*(x^2 + y^2)^2)*y"
[continuation]
parameter = "mu"
range     = [-1.0, 1.0]
start     = { x = 0.0, y = 0.0 }
)";

const json* periodic_branch(const json& doc) {
  for (const json& b : doc["branches"])
    if (b["kind"] == "periodic") return &b;
  return nullptr;
}
}  // namespace

TEST_CASE("a periodic branch reaches a torus point far from its Hopf point at default steps") {
  Scratch s("wide-cycles");
  s.write("case.toml", kWideCycles);
  const auto r = s.run("diagram case.toml --out run --quiet --no-plot");
  CAPTURE(r.err);
  CHECK(r.code == 0);
  const json doc = json::parse(clitest::slurp(s.dir / "run/diagram.json"));
  CHECK(doc["status"] == "complete");
  const json* lco = periodic_branch(doc);
  REQUIRE(lco);
  CHECK((*lco)["complete"] == true);
  CHECK((*lco)["stop_reason"] == "left the parameter range");
  int ns = 0;
  for (const json& sp : (*lco)["special"])
    if (sp["type"] == "NS") {
      ++ns;
      // Mission tolerance for special points: |Δp| ≤ 1e-6·max(1, |p|).
      CHECK(std::abs(sp["p"].get<double>() - 0.15) <= 1e-6);
      const double re = sp["multiplier"][0], im = sp["multiplier"][1];
      CHECK(std::hypot(re, im) == doctest::Approx(1.0).epsilon(1e-6));
    }
  CHECK(ns == 1);
  // The defaults are resolved and written: 1 %, 1e-9 and 5 % of (range width + period at the
  // start) = 0.3 + 2π.
  const std::string manifest = clitest::slurp(s.dir / "run/manifest.toml");
  const double scale = 0.3 + 2 * M_PI;
  CHECK(manifest.find("[continuation.periodic]") != std::string::npos);
  // The value of `key` in that table (its lines may be indented); NaN if absent.
  const auto value_of = [&](const std::string& key) {
    std::istringstream in(manifest.substr(manifest.find("[continuation.periodic]")));
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      const auto start = line.find_first_not_of(' ');
      if (start != std::string::npos && line[start] == '[') break;  // the next table
      if (start != std::string::npos && line.compare(start, key.size() + 3, key + " = ") == 0)
        return std::stod(line.substr(start + key.size() + 3));
    }
    return std::nan("");
  };
  // Relative claims (doctest's Approx would be absolute at ds_min's 1e-9 scale).
  CHECK_REL(value_of("ds"), 0.01 * scale, 1e-6);
  CHECK_REL(value_of("ds_max"), 0.05 * scale, 1e-6);
  CHECK_REL(value_of("ds_min"), 1e-9 * scale, 1e-6);
}

TEST_CASE("a periodic branch stopped by max_points is reported as stopped early") {
  Scratch s("po-budget");
  s.write("case.toml", std::string(kWideCycles) + "[continuation.periodic]\nmax_points = 5\n");
  const auto r = s.run("diagram case.toml --out run --quiet --no-plot");
  CHECK(r.code == 3);
  CHECK(r.err.find("max_points reached") != std::string::npos);
  const json doc = json::parse(clitest::slurp(s.dir / "run/diagram.json"));
  CHECK(doc["status"] == "partial");
  bool warned = false;
  for (const json& w : doc["warnings"]) warned = warned || w.get<std::string>().find("max_points reached") != std::string::npos;
  CHECK(warned);
  const json* lco = periodic_branch(doc);
  REQUIRE(lco);
  CHECK((*lco)["complete"] == false);
  CHECK((*lco)["stop_reason"] == "max_points reached");
}

TEST_CASE("bad periodic steps are errors naming the key") {
  const std::string base(kWideCycles);
  struct Bad {
    std::string table, message;
  };
  for (const Bad& b : {Bad{"ds = 0", "case.toml: continuation.periodic.ds: must not be 0"},  // < 0: direction down
                       Bad{"ds_min = 0.5\nds_max = 0.1", "case.toml: continuation.periodic.ds_min: must not exceed ds_max"},
                       Bad{"ds = 1.0\nds_max = 0.5", "case.toml: continuation.periodic.ds: must not exceed ds_max"},
                       Bad{"ds_max = \"big\"", "case.toml: continuation.periodic.ds_max: expected a number"}}) {
    CAPTURE(b.table);
    Scratch s("po-bad-steps");
    s.write("case.toml", base + "[continuation.periodic]\n" + b.table + "\n");
    const auto r = s.run("diagram case.toml --out run --quiet --no-plot");
    CHECK(r.code == 2);
    CHECK(clitest::line_count(r.err) == 1);
    CAPTURE(r.err);
    CHECK(r.err.find(b.message) != std::string::npos);
  }
}

TEST_CASE("the fold of cycles of a subcritical Hopf point is found although the first step reaches past it") {
  Scratch s("subcritical");
  s.write("case.toml", kSubcritical);
  const auto r = s.run("diagram case.toml --out run --quiet --no-plot");
  CAPTURE(r.err);
  CHECK(r.code == 0);
  const json doc = json::parse(clitest::slurp(s.dir / "run/diagram.json"));
  bool subcritical = false;
  for (const json& sp : doc["branches"][0]["special"])
    if (sp["type"] == "HB") subcritical = sp["l1"].get<double>() > 0;
  CHECK(subcritical);
  const json* lco = periodic_branch(doc);
  REQUIRE(lco);
  int lpc = 0;
  for (const json& sp : (*lco)["special"])
    if (sp["type"] == "LPC") {
      ++lpc;
      // Mission tolerance |Δp| ≤ 1e-6·max(1, |p|); the fold's radius r = 0.01 to 1e-4 relative
      // (p is flat in the arclength there, r is not).
      CHECK(std::abs(sp["p"].get<double>() + 1.0 / 20000) <= 1e-6);
      CHECK_REL(sp["max"][0].get<double>(), 0.01, 1e-4);
      CHECK(sp["located"] == "converged");
    }
  CHECK(lpc == 1);
  // Between the Hopf point and the fold the small cycles are unstable, beyond it stable.
  for (const json& pt : (*lco)["points"]) {
    const double r2 = std::pow(pt["max"][0].get<double>(), 2);
    // (Skipped: the Hopf point itself, neutral, and points at the fold.)
    if (pt.contains("label") && pt["label"].get<std::string>().rfind("HB", 0) == 0) continue;
    if (pt["stable"].is_null() || std::abs(r2 - 1e-4) < 1e-6) continue;
    CHECK(pt["stable"].get<bool>() == (r2 > 1e-4));
  }
}
