// Findings of the fuzz pass over case files and arguments (tools/fuzz/fuzz_cli.py, issue 14), one
// test each: every one was bad input answered by more than one line or by "internal error"; bad
// input is exit 2 and one line "FILE: KEY: reason".
#include <doctest/doctest.h>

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
