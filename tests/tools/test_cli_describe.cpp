// `aerobif describe MODEL_OR_CASE`: the wing's parameters, options, states and monitors from
// models/hgw/descriptions.hpp; a case's resolved model and settings; bad input as one line, exit 2.
#include <doctest/doctest.h>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_cases.hpp"
#include "cli_harness.hpp"

using clitest::Scratch;
using nlohmann::json;

namespace {
const json* find_named(const json& list, const std::string& name) {
  for (const json& e : list)
    if (e["name"] == name) return &e;
  return nullptr;
}
}  // namespace

TEST_SUITE("cli-describe") {

TEST_CASE("describe hgw lists every parameter with unit default range and meaning and 8 options and the states and monitors") {
  Scratch s("describe-hgw");
  const auto r = s.run("describe hgw --json");
  REQUIRE(r.code == 0);
  CHECK(r.err.empty());
  const json d = json::parse(r.out);
  CHECK(d["model"] == "hgw");
  CHECK(d["parameters"].size() == 21);
  const json* V = find_named(d["parameters"], "V");
  REQUIRE(V);
  CHECK((*V)["unit"] == "m/s");
  CHECK((*V)["default"] == 10.0);
  CHECK((*V)["range"] == "(0, 1e4]");
  CHECK((*V)["meaning"] == "free-stream speed");
  for (const json& p : d["parameters"]) {
    CAPTURE(p.dump());
    CHECK(!p["meaning"].get<std::string>().empty());
    CHECK(p["value"] == p["default"]);  // no case: the preset's values
  }
  CHECK(d["options"].size() == 8);
  const json* modes = find_named(d["options"], "modes_v");
  REQUIRE(modes);
  CHECK((*modes)["default"] == "4");
  CHECK((*modes)["value"] == "4");
  CHECK(d["states"].size() == 24);  // 4 + 4 + 4 modal coordinates and their rates
  CHECK(d["states"][0]["name"] == "q_v1");
  CHECK(d["states"][0]["unit"] == "m");
  CHECK(d["states"][23]["name"] == "dq_phi4");
  CHECK(d["states"][23]["unit"] == "rad/s");
  REQUIRE(d["monitors"].size() == 4);
  CHECK(d["monitors"][3]["name"] == "phi_tip_deg");
  CHECK(d["monitors"][3]["unit"] == "deg");
  CHECK(d["participation_groups"] == json({"v", "w", "phi"}));
  CHECK(!d.contains("settings"));
}

TEST_CASE("describe hgw with --set options: the goland preset's defaults and 2+1+1 modes") {
  Scratch s("describe-hgw-set");
  const auto r = s.run("describe hgw --json --set 'model.options.preset=\"goland\"' --set model.options.modes_v=2 "
                       "--set model.options.modes_w=1 --set model.options.modes_phi=1 --set V=50");
  REQUIRE(r.code == 0);
  const json d = json::parse(r.out);
  CHECK(d["states"].size() == 8);
  const json* L = find_named(d["parameters"], "L");
  REQUIRE(L);
  CHECK((*L)["default"] == 6.096);  // Goland: 20 ft
  const json* V = find_named(d["parameters"], "V");
  CHECK((*V)["value"] == 50.0);
  CHECK((*V)["default"] == 100.0);
}

TEST_CASE("describe a user case gives its equations and parameters and continuation settings with defaults filled in") {
  Scratch s("describe-case");
  s.write("bru.toml", clitest::kBrusselatorCase + "[plot]\nmeasure = \"y\"\n");
  const auto r = s.run("describe bru.toml --json --set b=1.5");
  REQUIRE(r.code == 0);
  const json d = json::parse(r.out);
  CHECK(d["model"] == "user");
  CHECK(d["case"] == "bru");
  CHECK(d["equations"]["x"] == "a - (b + 1)*x + x^2*y");
  CHECK(find_named(d["parameters"], "b")->at("value") == 1.5);
  CHECK(d["states"].size() == 2);
  CHECK(d["monitors"].empty());
  CHECK(d["participation_groups"] == json({"x", "y"}));
  CHECK(d["default_measure"] == "y");
  const json& c = d["settings"]["continuation"];
  CHECK(c["parameter"] == "b");
  CHECK(c["range"] == json({1.0, 3.0}));
  CHECK(c["ds"] == 0.02);      // 1 % of the range width
  CHECK(c["ds_max"] == 0.1);   // 5 %
  CHECK(c["max_points"] == 500);
  CHECK(d["settings"]["periodic"]["ntst"] == 40);
  CHECK(!d["settings"].contains("sweep"));
  SUBCASE("the text form has the same tables") {
    const auto t = s.run("describe bru.toml");
    REQUIRE(t.code == 0);
    CHECK(t.out.find("x' = a - (b + 1)*x + x^2*y") != std::string::npos);
    CHECK(t.out.find("[continuation.periodic]") != std::string::npos);
    CHECK(t.out.find("ds_max       = 0.1\n") != std::string::npos);
  }
}

TEST_CASE("describe a user case gives each monitor's expression and the direction of its runs") {
  Scratch s("describe-monitors");
  s.write("mon.toml", clitest::kBrusselatorCase + "direction = \"down\"\n" +
                          "[model.monitors]\nr2 = { expression = \"x^2 + y^2\", unit = \"m^2\" }\nxy = \"x*y\"\n");
  const auto r = s.run("describe mon.toml --json");
  REQUIRE(r.code == 0);
  const json d = json::parse(r.out);
  const json* r2 = find_named(d["monitors"], "r2");
  REQUIRE(r2);
  CHECK((*r2)["expression"] == "x^2 + y^2");
  CHECK((*r2)["unit"] == "m^2");
  CHECK((*r2)["meaning"] == "r2 = x^2 + y^2");
  CHECK(find_named(d["monitors"], "xy")->at("expression") == "x*y");
  CHECK(d["settings"]["continuation"]["direction"] == "down");
  CHECK(d["settings"]["periodic"]["direction"].get<std::string>().rfind("both ways", 0) == 0);
  SUBCASE("the text form lists the expression beside the unit") {
    const auto t = s.run("describe mon.toml");
    REQUIRE(t.code == 0);
    CHECK(t.out.find("r2           m^2      r2 = x^2 + y^2") != std::string::npos);
    CHECK(t.out.find("direction    = down\n") != std::string::npos);
  }
}

TEST_CASE("describe hgw as text shows the units and defaults and meanings") {
  Scratch s("describe-text");
  const auto r = s.run("describe hgw");
  REQUIRE(r.code == 0);
  CHECK(r.out.find("free-stream speed") != std::string::npos);
  CHECK(r.out.find("kg/m^3") != std::string::npos);
  CHECK(r.out.find("tip twist, phi(L)") != std::string::npos);
  CHECK(r.out.find("\"quasi_steady_theodorsen\", \"relative_wind\", \"qs0\"") != std::string::npos);
}

TEST_CASE("describe refuses an unknown name or a flow-solver case or a bad option as one line with exit 2") {
  Scratch s("describe-bad");
  auto one_line = [](const clitest::Result& r, const std::string& text) {
    CHECK(r.code == 2);
    CHECK(r.out.empty());
    CHECK(clitest::line_count(r.err) == 1);
    CHECK(r.err.find(text) != std::string::npos);
  };
  one_line(s.run("describe wing"), "wing: -: no such file, and not a built-in model (known: hgw)");
  s.write("flow.toml", "[cfd.flow]\nmach = 0.5\n");
  one_line(s.run("describe flow.toml"), "flow.toml: cfd: a flow-solver case has no model to describe");
  one_line(s.run("describe hgw --set model.options.modes_v=41"), "model.options.modes_v: must lie in [0, 40]");
  one_line(s.run("describe hgw --set model.options.preset=goland"), "--set: model.options.preset: unreadable value");
}

}  // TEST_SUITE
