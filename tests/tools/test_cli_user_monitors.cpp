// User-defined models with declared monitors ([model.monitors], [model.units]; issue 15 §6): the
// monitors go where the built-in model's go — diagram.json (`monitors`, units, per point and per
// special point), the branch CSVs (a column on equilibrium branches, min_/max_ on LCO branches),
// `aerobif plot --measure`, the manifest (so that `verify` rebuilds them), verify's history,
// branch values and comparison, and `aerobif simulate`'s CSV and settled values. The case is the
// supercritical Hopf normal form, whose LCOs are known in closed form: x = √μ cos t, y = √μ sin t,
// so r2 = x² + y² = μ all along the orbit and x·y = (μ/2) sin 2t has extremes ±μ/2. Bad
// definitions are one-line errors naming the file and the key.
#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_cases.hpp"
#include "cli_harness.hpp"
#include "tests/approx_rel.hpp"

using clitest::Scratch;
using clitest::replaced;
using nlohmann::json;

namespace {
// r' = r(μ − r²), θ' = 1: Hopf at μ = 0 (l1 < 0), stable LCO r² = μ, period 2π for μ > 0.
const std::string kHopf = R"toml([model]
states = ["x", "y"]
[model.parameters]
mu = -0.5
[model.equations]
x = "mu*x - y - x*(x^2 + y^2)"
y = "x + mu*y - y*(x^2 + y^2)"
[model.monitors]
r2 = { expression = "x^2 + y^2", unit = "m^2" }
xy = "x*y"
[model.units]
x  = "m"
y  = "m"
mu = "1/s"
xy = "m^2"
[continuation]
parameter = "mu"
range     = [-0.5, 0.5]
at        = [0.25]
)toml";

/// A CSV file as columns by header name.
std::map<std::string, std::vector<double>> read_csv(const clitest::fs::path& file) {
  std::istringstream in(clitest::slurp(file));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::istringstream h(line); std::getline(h, line, ',');) names.push_back(line);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string cell;
    for (std::size_t i = 0; i < names.size() && std::getline(row, cell, ','); ++i)
      cols[names[i]].push_back(cell.empty() ? std::nan("") : std::strtod(cell.c_str(), nullptr));
  }
  return cols;
}

std::string header_of(const clitest::fs::path& file) {
  const std::string text = clitest::slurp(file);
  return text.substr(0, text.find('\n'));
}

bool have_matplotlib() {
  return clitest::fs::exists("/usr/bin/python3") &&
         std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") == 0;
}

void expect_bad(const clitest::Result& r, std::initializer_list<std::string> fragments) {
  CAPTURE(r.err);
  CHECK(r.code == 2);
  CHECK(clitest::line_count(r.err) == 1);
  for (const std::string& f : fragments) CHECK(r.err.find(f) != std::string::npos);
}
}  // namespace

TEST_CASE("user monitors: on the Hopf normal form's LCOs max r2 = mu and max xy = mu/2 in every output") {
  Scratch s("user-monitors");
  s.write("hopf.toml", kHopf);
  const auto r = s.run("diagram hopf.toml --out run --quiet --no-plot");
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  const json d = json::parse(clitest::slurp(s.dir / "run/diagram.json"));
  CHECK(d["monitors"] == json({"r2", "xy"}));
  CHECK(d["units"]["r2"] == "m^2");  // the monitor's own unit
  CHECK(d["units"]["xy"] == "m^2");  // from [model.units]
  CHECK(d["units"]["x"] == "m");
  CHECK(d["units"]["mu"] == "1/s");

  // The equilibrium branch: the origin, where both monitors vanish.
  const auto eq = read_csv(s.dir / "run/branches/1.csv");
  REQUIRE(eq.count("r2") == 1);
  REQUIRE(!eq.at("r2").empty());
  for (double v : eq.at("r2")) CHECK(std::abs(v) <= 1e-20);

  // The LCO branch: min_ and max_ columns of each monitor. r2 is constant on the orbit, so its
  // sampled extremes are μ to the collocation's accuracy (1e-6 is far above it at the default
  // mesh); x·y peaks between samples, whose spacing (1280 per period) leaves up to ~3e-5.
  const std::string header = header_of(s.dir / "run/branches/2.csv");
  CHECK(header.find(",min_r2,max_r2,min_xy,max_xy") != std::string::npos);
  const auto lco = read_csv(s.dir / "run/branches/2.csv");
  int checked = 0;
  for (std::size_t k = 0; k < lco.at("mu").size(); ++k) {
    const double mu = lco.at("mu")[k];
    if (mu < 0.01) continue;  // next to the Hopf point the orbit is tiny: relative checks say little
    CAPTURE(mu);
    CHECK_REL(lco.at("max_r2")[k], mu, 1e-6);
    CHECK_REL(lco.at("min_r2")[k], mu, 1e-6);
    CHECK_REL(lco.at("max_xy")[k], mu / 2, 1e-4);
    CHECK_REL(lco.at("min_xy")[k], -mu / 2, 1e-4);
    ++checked;
  }
  CHECK(checked >= 5);

  // The special point: the UZ label of the LCO branch at μ = 0.25 carries the monitors' extremes.
  std::string uz;
  for (const json& br : d["branches"])
    if (br["kind"] == "periodic")
      for (const json& sp : br["special"])
        if (sp["type"] == "UZ") {
          uz = sp["label"];
          CHECK_REL(sp["monitors"]["r2"]["max"].get<double>(), 0.25, 1e-6);
          CHECK_REL(sp["monitors"]["xy"]["max"].get<double>(), 0.125, 1e-4);
        }
  REQUIRE(!uz.empty());

  // The manifest keeps the definitions, so that verify and restarts rebuild the same monitors.
  const std::string manifest = clitest::slurp(s.dir / "run/manifest.toml");
  CHECK(manifest.find("[model.monitors]") != std::string::npos);
  CHECK(manifest.find("[model.units]") != std::string::npos);

  if (have_matplotlib()) {  // the monitor is a measure the plot accepts
    const auto rp = s.run("plot run --measure r2");
    CAPTURE(rp.err);
    CHECK(rp.code == 0);
    CHECK(clitest::fs::exists(s.dir / "run/diagram.png"));
  }

  // verify: the monitors are in the history, in the branch values and in the comparison.
  const auto rv = s.run("verify run/" + uz + " --quiet --no-plot");
  CAPTURE(rv.out);
  CAPTURE(rv.err);
  REQUIRE(rv.code == 0);
  const clitest::fs::path vdir = s.dir / "run" / ("verify-" + uz);
  CHECK(header_of(vdir / "history.csv") == "t,x,y,r2,xy");
  CHECK(header_of(vdir / "orbit.csv") == "t,x,y,r2,xy");
  const json v = json::parse(clitest::slurp(vdir / "verify.json"));
  CHECK(v["monitors"] == json({"r2", "xy"}));
  CHECK(v["units"]["r2"] == "m^2");
  CHECK_REL(v["branch_values"]["max"]["r2"].get<double>(), 0.25, 1e-6);
  // The simulation's x·y swings over μ = 0.25 peak to peak, as the orbit's does (the check's
  // tolerance, 1e-3).
  CHECK_REL(v["simulated"]["peak_to_peak"]["xy"].get<double>(), 0.25, 1e-3);
  CHECK(v["relative_difference"]["peak_to_peak"]["xy"].get<double>() <= 1e-3);
  MESSAGE("verify " << uz << ": " << v["verdict"]["result"].get<std::string>() << ": "
                    << v["verdict"]["text"].get<std::string>());
  CHECK(v["verdict"]["result"] == "confirmed");

  {  // A coarse mesh (ntst = 10): r2's swing on the orbit is its collocation error, ~1e-6 of μ, and
     // comparing it with the simulation's (~1e-10) would say "mismatch". Not judged: nearly constant.
    s.write("coarse.toml", replaced(kHopf, "at        = [0.25]", "at        = [0.25]\n[continuation.periodic]\nntst = 10"));
    REQUIRE(s.run("diagram coarse.toml --out coarse --quiet --no-plot").code == 0);
    const auto rc = s.run("verify coarse/" + uz + " --quiet --no-plot");
    CAPTURE(rc.err);
    REQUIRE(rc.code == 0);
    const json vc = json::parse(clitest::slurp(s.dir / "coarse" / ("verify-" + uz) / "verify.json"));
    const json& rel = vc["relative_difference"];
    REQUIRE(rel["not_judged"].contains("r2"));
    CHECK(rel["not_judged"]["r2"].get<std::string>().rfind("nearly constant on the orbit", 0) == 0);
    CHECK(!rel["not_judged"].contains("xy"));
    CHECK(rel["peak_to_peak"]["xy"].get<double>() <= 1e-3);
    CHECK(vc["verdict"]["result"] == "confirmed");
  }
}

TEST_CASE("user monitors: on the Brusselator's equilibria xy = b and da = 0") {
  Scratch s("user-monitors-bru");
  // The equilibrium is (x, y) = (a, b/a): the monitors xy = x*y and da = x - a are b and 0 along
  // the whole branch (to the Newton tolerance, far below 1e-9).
  s.write("bru.toml", replaced(clitest::kBrusselatorCase, "[continuation]",
                               "[model.monitors]\nxy = \"x*y\"\nda = \"x - a\"\n[continuation]"));
  const auto r = s.run("diagram bru.toml --out run --quiet --no-plot");
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  const auto eq = read_csv(s.dir / "run/branches/1.csv");
  REQUIRE(eq.count("xy") == 1);
  REQUIRE(eq.at("b").size() >= 10);
  for (std::size_t k = 0; k < eq.at("b").size(); ++k) {
    CAPTURE(eq.at("b")[k]);
    CHECK_REL(eq.at("xy")[k], eq.at("b")[k], 1e-9);
    CHECK(std::abs(eq.at("da")[k]) <= 1e-9);
  }
  const json d = json::parse(clitest::slurp(s.dir / "run/diagram.json"));
  CHECK(d["monitors"] == json({"da", "xy"}));  // a TOML table has no order: by name
  CHECK(d["units"]["xy"] == "-");             // no unit given
  for (const json& sp : d["branches"][0]["special"]) {
    CAPTURE(sp["label"]);
    CHECK_REL(sp["monitors"]["xy"].get<double>(), sp["p"].get<double>(), 1e-9);
  }
}

TEST_CASE("user monitors: simulate tabulates them and settles r2 on mu") {
  Scratch s("user-monitors-simulate");
  // From r = 0.1 at mu = 0.25: r² → μ at the rate 2μ, e^(-2μt) ≈ 3e-14 after t = 62.8 (ten periods),
  // so the settled r2 is μ to the integrator's tolerance (1e-6 relative is ample).
  s.write("sim.toml", replaced(kHopf, "mu = -0.5", "mu = 0.25") +
                          "[simulate]\nt_end = 62.83\ndt_output = 0.1\ninitial = { x = 0.1, y = 0.0 }\n");
  const auto r = s.run("simulate sim.toml --out sim --quiet --no-plot");
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  CHECK(header_of(s.dir / "sim/simulation.csv") == "t,x,y,r2,xy");
  const json j = json::parse(clitest::slurp(s.dir / "sim/simulation.json"));
  CHECK(j["monitors"] == json({"r2", "xy"}));
  CHECK(j["units"]["r2"] == "m^2");
  CHECK_REL(j["settled"]["monitors"]["r2"]["max"].get<double>(), 0.25, 1e-6);
  CHECK_REL(j["settled"]["monitors"]["xy"]["max"].get<double>(), 0.125, 1e-6);
}

TEST_CASE("user monitors: a bad definition is one line naming the file and the key and the reason") {
  Scratch s("user-monitors-bad");
  const std::string mon = "[model.monitors]\nr2 = { expression = \"x^2 + y^2\", unit = \"m^2\" }\nxy = \"x*y\"\n";
  auto bad = [&](const std::string& name, const std::string& text, std::initializer_list<std::string> fragments) {
    CAPTURE(name);
    s.write(name + ".toml", text);
    expect_bad(s.run("diagram " + name + ".toml --out " + name + " --quiet --no-plot"), fragments);
    CHECK(!clitest::fs::exists(s.dir / name));  // nothing written
  };
  bad("unknown-name", replaced(kHopf, "xy = \"x*y\"", "xy = \"x*z\""),
      {"unknown-name.toml: model.monitors.xy: position 3: unknown name 'z'"});
  bad("unknown-name-inline", replaced(kHopf, "\"x^2 + y^2\"", "\"x^2 + w^2\""),
      {"unknown-name-inline.toml: model.monitors.r2.expression: position 7: unknown name 'w'"});
  bad("no-expression", replaced(kHopf, "expression = \"x^2 + y^2\", ", ""),
      {"no-expression.toml: model.monitors.r2.expression: missing"});
  bad("unknown-key", replaced(kHopf, "unit = \"m^2\"", "units = \"m^2\""),
      {"unknown-key.toml: model.monitors.r2.units: unknown key (expected one of: expression, unit)"});
  bad("not-a-string", replaced(kHopf, "xy = \"x*y\"", "xy = 3"), {"not-a-string.toml: model.monitors.xy: expected a string"});
  bad("a-state", replaced(kHopf, "xy = \"x*y\"", "y = \"x*y\""),
      {"a-state.toml: model.monitors.y: 'y' is a state: a monitor needs a name of its own"});
  bad("a-parameter", replaced(kHopf, "xy = \"x*y\"", "mu = \"x*y\""),
      {"a-parameter.toml: model.monitors.mu: 'mu' is a parameter"});
  bad("taken", replaced(kHopf, "xy = \"x*y\"", "norm = \"x*y\""), {"taken.toml: model.monitors.norm: the name 'norm' is taken"});
  bad("taken-column", replaced(kHopf, "xy = \"x*y\"", "max_x = \"x*y\""),
      {"taken-column.toml: model.monitors.max_x: the name 'max_x' is taken"});
  bad("unit-unknown", replaced(kHopf, "mu = \"1/s\"", "nu = \"1/s\""),
      {"unit-unknown.toml: model.units.nu: not a state, parameter or monitor of the model"});
  bad("unit-twice", replaced(kHopf, "xy = \"m^2\"", "r2 = \"m^2\""),
      {"unit-twice.toml: model.units.r2: the unit of monitor 'r2' is given twice"});
  bad("unit-empty", replaced(kHopf, "xy = \"m^2\"", "xy = \"\""), {"unit-empty.toml: model.units.xy: empty unit"});
  bad("unit-empty-inline", replaced(kHopf, "unit = \"m^2\"", "unit = \"\""),
      {"unit-empty-inline.toml: model.monitors.r2.unit: empty unit"});
  bad("builtin", "[model]\nbuiltin = \"hgw\"\n" + mon + "[continuation]\nparameter = \"V\"\nrange = [6.0, 24.0]\n",
      {"builtin.toml: model.monitors: unknown key"});
}
