// Bad input that used to be an "internal error" (issue 14, item 7): a quote or a newline in a model
// option string, degenerate HGW geometry (L = 1e-300), a diagram.json or sweep.json of another
// shape given to `aerobif list` or `aerobif plot`, an unknown `plot --measure`. Each is now exit 2
// with one line "FILE: KEY: reason"; exit 1 is left for bugs.
#include <doctest/doctest.h>

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <vector>

#include "cli_cases.hpp"
#include "cli_harness.hpp"

using clitest::Scratch;
using clitest::replaced;
using nlohmann::json;

namespace {
const std::string kHgw = R"([model]
builtin = "hgw"
[model.parameters]
L = 30.48
[model.options]
modes_v = 1
modes_w = 1
modes_phi = 1
[continuation]
parameter = "V"
range     = [6.096, 24.384]
)";

const std::string kBrusselator = clitest::kBrusselatorCase;

void expect_bad(const clitest::Result& r, std::initializer_list<std::string> fragments) {
  CAPTURE(r.err);
  CHECK(r.code == 2);
  CHECK(clitest::line_count(r.err) == 1);
  CHECK(r.err.find("internal error") == std::string::npos);
  for (const std::string& f : fragments) CHECK(r.err.find(f) != std::string::npos);
}

void expect_bad_case(const std::string& name, const std::string& text, std::initializer_list<std::string> fragments) {
  CAPTURE(name);
  Scratch s("content-" + name);
  s.write("case.toml", text);
  expect_bad(s.run("diagram case.toml --out run --quiet --no-plot"), fragments);
  CHECK(!clitest::fs::exists(s.dir / "run"));
}
}  // namespace

TEST_CASE("a quote or a newline in a model option string is an error naming the option") {
  // Before: "internal error" (the value was written back as "v = " + text and parsed again).
  expect_bad_case("quote", replaced(kHgw, "modes_v = 1", "modes_v = 1\npreset = 'hg\"w'"),
                  {"case.toml: model.options.preset: unknown value \"hg\"w\""});
  expect_bad_case("newline", replaced(kHgw, "modes_v = 1", "modes_v = 1\naero = \"qs0\\nrelative_wind\""),
                  {"case.toml: model.options.aero: unknown value \"qs0\\nrelative_wind\""});
  expect_bad_case("backslash", replaced(kHgw, "modes_v = 1", "modes_v = 1\natmosphere = 'isa\\'"),
                  {"case.toml: model.options.atmosphere: unknown value \"isa\\\""});
}

TEST_CASE("a quote in an option given by set is an error naming the option") {
  Scratch s("content-set-quote");
  s.write("case.toml", kHgw);
  expect_bad(s.run("diagram case.toml --out run --quiet --no-plot --set 'model.options.preset=\"go\"land\"'"),
             {"model.options.preset: unknown value"});
}

TEST_CASE("hgw: degenerate geometry and properties are errors naming the parameter and its range") {
  // Before: L = 1e-300 passed the check (> 0) and the overflowing matrices ended in an internal error.
  expect_bad_case("L-tiny", replaced(kHgw, "L = 30.48", "L = 1e-300"),
                  {"case.toml: model.parameters.L: must lie in [0.001, 100000] m (got 1e-300)", "overflow"});
  expect_bad_case("L-huge", replaced(kHgw, "L = 30.48", "L = 1e300"),
                  {"case.toml: model.parameters.L: must lie in [0.001, 100000] m (got 1e+300)"});
  expect_bad_case("b-tiny", replaced(kHgw, "L = 30.48", "L = 30.48\nb = 1e-200"),
                  {"case.toml: model.parameters.b: must lie in [0.0001, 1000] m"});
  expect_bad_case("D-huge", replaced(kHgw, "L = 30.48", "L = 30.48\nD_zeta = 1e200"),
                  {"case.toml: model.parameters.D_zeta: must lie in [1e-06, 1e+15] N*m^2"});
  expect_bad_case("m-tiny", replaced(kHgw, "L = 30.48", "L = 30.48\nm = 1e-300"),
                  {"case.toml: model.parameters.m: must lie in [1e-06, 1e+08] kg/m"});
  // The existing reasons stay where they were the first to apply.
  expect_bad_case("L-negative", replaced(kHgw, "L = 30.48", "L = -1"), {"case.toml: model.parameters.L: must be > 0"});
}

TEST_CASE("list and plot on a diagram of another shape name the file and the JSON key") {
  Scratch s("content-shape");
  s.write("bru.toml", kBrusselator);
  REQUIRE(s.run("diagram bru.toml --out run --quiet --no-plot").code == 0);
  const json good = json::parse(clitest::slurp(s.dir / "run/diagram.json"));
  auto with = [&](const std::function<void(json&)>& change) {
    json doc = good;
    change(doc);
    clitest::fs::create_directories(s.dir / "bad");
    std::ofstream(s.dir / "bad/diagram.json") << doc.dump();
  };
  struct Case {
    const char* name;
    std::function<void(json&)> change;
    const char* fragment;
  };
  const std::vector<Case> cases{
      {"array", [](json& d) { d = json::array({1, 2}); }, "bad/diagram.json: -: expected an object, got an array"},
      {"no-branches", [](json& d) { d.erase("branches"); }, "bad/diagram.json: branches: missing"},
      {"branches-string", [](json& d) { d["branches"] = "x"; }, "bad/diagram.json: branches: expected an array, got a string"},
      {"parameter-number", [](json& d) { d["parameter"] = 3; }, "bad/diagram.json: parameter: expected a string, got a number"},
      {"label-number", [](json& d) { d["branches"][0]["special"][0]["label"] = 7; },
       "bad/diagram.json: branches[0].special[0].label: expected a string, got a number"},
      {"p-string", [](json& d) { d["branches"][0]["points"][1]["p"] = "one"; },
       "bad/diagram.json: branches[0].points[1].p: expected a number, got a string"},
      {"u-short", [](json& d) { d["branches"][0]["points"][0]["u"] = json::array({1.0}); },
       "bad/diagram.json: branches[0].points[0].u: expected 2 numbers (one per state), got 1"},
      {"id-float", [](json& d) { d["branches"][0]["id"] = 1.5; }, "bad/diagram.json: branches[0].id: expected an integer"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.name);
    with(c.change);
    for (const char* command : {"list bad", "plot bad"}) {
      CAPTURE(command);
      expect_bad(s.run(command), {c.fragment});
    }
  }
  // A sweep.json of another shape.
  clitest::fs::remove_all(s.dir / "bad");
  clitest::fs::create_directories(s.dir / "bad");
  std::ofstream(s.dir / "bad/sweep.json") << R"({"parameters": ["a"], "units": {}, "ranges": [[0, 1], [0, 1]], "curves": []})";
  expect_bad(s.run("list bad"), {"bad/sweep.json: parameters: expected two names, got 1"});
  expect_bad(s.run("plot bad"), {"bad/sweep.json: parameters: expected two names, got 1"});
  std::ofstream(s.dir / "bad/sweep.json") << R"({"parameters": ["a", "b"], "units": {}, "ranges": [[0, 1], [0, 1]],
      "curves": [{"id": 1, "type": "HB", "points": [{"p": [0.5]}], "special": []}]})";
  expect_bad(s.run("list bad"), {"bad/sweep.json: curves[0].points[0].p: expected 2 numbers (one per parameter), got 1"});
}

TEST_CASE("plot with an unknown measure names the known measures") {
  Scratch s("content-measure");
  s.write("bru.toml", kBrusselator);
  REQUIRE(s.run("diagram bru.toml --out run --quiet --no-plot").code == 0);
  // Before: the plot script's refusal came back as exit 1 "internal error".
  expect_bad(s.run("plot run --measure nosuch"), {"--measure: unknown measure 'nosuch' (known: norm, x, y)"});
  CHECK(!clitest::fs::exists(s.dir / "run/diagram.png"));
}

TEST_CASE("diagram --from a diagram of another shape names the file and the label") {
  Scratch s("content-from");
  s.write("bru.toml", kBrusselator);
  REQUIRE(s.run("diagram bru.toml --out run --quiet --no-plot").code == 0);
  json doc = json::parse(clitest::slurp(s.dir / "run/diagram.json"));
  for (json& br : doc["branches"])
    for (json& sp : br["special"])
      if (sp["label"] == "HB1") sp["p"] = "two";
  std::ofstream(s.dir / "run/diagram.json") << doc.dump();
  // Before: the json type error was an internal error.
  expect_bad(s.run("diagram bru.toml --from run/HB1 --out run2 --quiet --no-plot"),
             {"run/diagram.json: HB1: unexpected content:", "type must be number"});
  CHECK(!clitest::fs::exists(s.dir / "run2"));
}

TEST_CASE("a plot measure that is no state nor monitor of the model is an error before the run") {
  // Caught when the model is known, so a mistyped measure costs no run and no silent "no plot".
  expect_bad_case("plot-measure", kBrusselator + "[plot]\nmeasure = [\"y\", \"z\"]\n",
                  {"case.toml", "plot.measure", "unknown measure 'z'", "known: x, y, norm"});
}
