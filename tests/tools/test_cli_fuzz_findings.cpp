// Findings of the fuzz pass over case files and arguments (tools/fuzz/fuzz_cli.py, issue 14), one
// test each: every one was bad input answered by more than one line or by "internal error"; bad
// input is exit 2 and one line "FILE: KEY: reason".
#include <doctest/doctest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_cases.hpp"
#include "cli_harness.hpp"

using clitest::Scratch;

namespace {
const char* kFold = R"([model]
states = ["x"]
[model.parameters]
p = -1.0
[model.equations]
x = "p - x^2"
[continuation]
parameter = "p"
range = [-1.0, 1.0]
start = { x = 1.0 }
)";

void expect_one_line(const clitest::Result& r, const std::string& fragment) {
  CAPTURE(r.err);
  CHECK(r.code == 2);
  CHECK(clitest::line_count(r.err) == 1);
  CHECK(r.err.find(fragment) != std::string::npos);
}
}  // namespace

// CLI11 printed its message and then "Run with --help for more information." (two lines).
TEST_CASE("fuzz: a command-line error is one line with exit 2") {
  Scratch s("fuzz-cli");
  s.write("case.toml", kFold);
  expect_one_line(s.run("diagram"), "command line: case is required");
  expect_one_line(s.run("diagram case.toml --out a --out b"), "command line: --out");
  expect_one_line(s.run("diagram case.toml --nosuch"), "command line: The following argument was not expected: --nosuch");
  expect_one_line(s.run("sweep case.toml --jobs"), "command line: --jobs");
  expect_one_line(s.run("list a b"), "command line:");
  expect_one_line(s.run("nosuch"), "command line:");
  expect_one_line(s.run("list a 'b\nc'"), "command line: The following argument was not expected: b\\nc");
  SUBCASE("help is still help") {
    const auto r = s.run("diagram --help");
    CHECK(r.code == 0);
    CHECK(r.out.find("--out") != std::string::npos);
  }
}

// std::filesystem threw ("filesystem error: status: Too many levels of symbolic links"), reported
// as an internal error.
TEST_CASE("fuzz: a path that is a symbolic-link loop is bad input naming it") {
  Scratch s("fuzz-loop");
  clitest::fs::create_symlink("loop", s.dir / "loop");
  for (const char* cmd : {"diagram loop --quiet --no-plot", "simulate loop --quiet --no-plot",
                          "optimize loop --quiet --no-plot", "list loop", "plot loop"}) {
    CAPTURE(cmd);
    expect_one_line(s.run(cmd), "loop");
    CHECK(s.run(cmd).err.find("symbolic links") != std::string::npos);
  }
}

namespace {
// Brusselator (a = 1): HB1 at b = 2, UZ labels at b = 2.5; the run directory the tests below edit.
const std::string kBrusselator = clitest::kBrusselatorCase + "at        = [2.5]\n[continuation.periodic]\nmax_points = 5\n";

/// Runs the Brusselator diagram into `run`, then lets `edit` change its diagram.json.
template <class Edit>
void diagram_then_edit(const Scratch& s, Edit edit) {
  s.write("bru.toml", kBrusselator);
  const int code = s.run("diagram bru.toml --out run --quiet --no-plot").code;
  REQUIRE((code == 0 || code == 3));  // 3: the LCO branch stops at max_points
  const auto path = s.dir / "run" / "diagram.json";
  nlohmann::json doc = nlohmann::json::parse(clitest::slurp(path));
  edit(doc);
  std::ofstream(path) << doc.dump();
}

nlohmann::json& special(nlohmann::json& doc, const std::string& label) {
  for (auto& br : doc["branches"])
    for (auto& sp : br["special"])
      if (sp["label"] == label) return sp;
  FAIL("no label " << label);
  throw 0;
}
}  // namespace

// ASan: heap-buffer-overflow reading the critical vector (its re and im of different lengths).
TEST_CASE("fuzz: diagram --from a Hopf point whose saved critical vector is one state short is bad input") {
  Scratch s("fuzz-from-hb");
  diagram_then_edit(s, [](nlohmann::json& doc) { special(doc, "HB1")["critical_vectors"][0]["re"] = {0.4}; });
  expect_one_line(s.run("diagram bru.toml --from run/HB1 --out again --quiet --no-plot"),
                  "--from: run/HB1: the saved critical vector has 1 and 2 states, the model 2");
}

// "internal error: basic_string::substr" for a label shorter than its type's name; "internal
// error: stoi" for a long number, and UBSan's signed overflow when the next label of a type
// numbered 2147483647 was made; "internal error" for a missing key.
TEST_CASE("fuzz: diagram --from a diagram.json with odd labels or keys missing is bad input") {
  Scratch s("fuzz-from-labels");
  SUBCASE("a label shorter than its type") {
    diagram_then_edit(s, [](nlohmann::json& doc) { special(doc, "UZ1")["type"] = "LPC", special(doc, "UZ1")["label"] = "LP"; });
    const auto r = s.run("diagram bru.toml --from run/UZ2 --out again --quiet --no-plot");
    CAPTURE(r.err);
    CHECK(r.code != 1);
    CHECK(r.err.find("internal error") == std::string::npos);
  }
  SUBCASE("a label number of 11 digits") {
    diagram_then_edit(s, [](nlohmann::json& doc) { special(doc, "UZ1")["label"] = "UZ99999999999"; });
    expect_one_line(s.run("diagram bru.toml --from run/UZ2 --out again --quiet --no-plot"),
                    "UZ99999999999: label number out of range");
  }
  SUBCASE("a label number that the next label would overflow") {  // UBSan: signed overflow in cont::Labeler
    diagram_then_edit(s, [](nlohmann::json& doc) { special(doc, "UZ1")["label"] = "UZ2147483647"; });
    expect_one_line(s.run("diagram bru.toml --from run/EP1 --out again --quiet --no-plot"),
                    "UZ2147483647: label number out of range");
  }
  SUBCASE("a branch without its special points") {
    diagram_then_edit(s, [](nlohmann::json& doc) { doc["branches"][1].erase("special"); });
    expect_one_line(s.run("diagram bru.toml --from run/UZ2 --out again --quiet --no-plot"),
                    "run/diagram.json: UZ2: unexpected content:");
  }
}

// ASan: heap-buffer-overflow interpolating between two branch points of different lengths.
TEST_CASE("fuzz: verify --branch between saved points of different lengths is bad input") {
  Scratch s("fuzz-verify-sizes");
  double p = 0;
  diagram_then_edit(s, [&](nlohmann::json& doc) {
    auto& pts = doc["branches"][0]["points"];
    pts[4]["u"] = {1.0};
    p = 0.5 * (pts[3]["p"].get<double>() + pts[4]["p"].get<double>());
  });
  expect_one_line(s.run("verify run --branch 1 --p " + std::to_string(p) + " --out v --quiet --no-plot"),
                  "have 2 and 1 states, the model 2");
}
