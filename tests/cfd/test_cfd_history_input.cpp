// The history.csv that `aerobif cfd --restart` reads back (issue 14, item 7): a garbage line was
// "internal error: stol"; every row is now checked, and a bad one is bad input (exit 2) naming
// history.csv, the line and the reason. Rows after the checkpoint's iteration are dropped as before.
// Run: build/tests/test_cfd -ts=cfd-restart
#include <doctest/doctest.h>

#include "tests/cfd/cfd_run_helpers.hpp"

namespace fs = std::filesystem;
using namespace cfd_run;

TEST_CASE("cfd-restart: a garbage line in history.csv is bad input naming the file and line" *
          doctest::test_suite("cfd-restart")) {
  const fs::path dir = fresh_dir("cfd-history");
  const fs::path f = write_file(dir / "tiny.toml", tiny_case("max_iterations = 10\ncheckpoint_every = 10\n"));
  const std::string out = (dir / "run").string();
  REQUIRE(run({f.string(), "--out", out}, dir).code == 3);
  const fs::path hist = dir / "run" / "history.csv";
  const std::string good = read_text(hist);
  REQUIRE(history_rows(hist) == 10);
  // Line n of the file (1: the header).
  auto with_line = [&](int n, const std::string& text) {
    std::istringstream in(good);
    std::string all, line;
    for (int k = 1; std::getline(in, line); ++k) all += (k == n ? text : line) + "\n";
    write_file(hist, all);
  };
  struct Bad {
    int line;
    std::string text, reason;
  };
  const Bad cases[] = {
      {4, "garbage", "expected 7 comma-separated values"},
      {4, "x3,1,1,1,1,1,1", "expected an iteration number >= 1, got \"x3\""},
      {4, "3x,1,1,1,1,1,1", "expected an iteration number >= 1, got \"3x\""},
      {4, ",1,1,1,1,1,1", "expected an iteration number >= 1, got \"\""},
      {4, "99999999999999999999999,1,1,1,1,1,1", "expected an iteration number >= 1"},
      {4, "", "an empty line"},
      {4, "2,1,1,1,1,1,1", "iteration 2 after iteration 2"},
      {1, "not,a,header", "expected the header"},
  };
  for (const Bad& b : cases) {
    CAPTURE(b.text);
    with_line(b.line, b.text);
    const Result r = run({f.string(), "--out", out, "--restart"}, dir);
    CHECK(r.code == 2);
    CHECK(r.err.find(fmt::format("{}: line {}: {}", hist.string(), b.line, b.reason)) != std::string::npos);
    CHECK(r.err.find("internal error") == std::string::npos);
  }
  // The good history restarts (and the refusals above changed nothing the restart needs).
  write_file(hist, good);
  const Result r = run({f.string(), "--out", out, "--restart", "--set", "cfd.solver.max_iterations=12"}, dir);
  CHECK(r.code == 3);
  CHECK(history_rows(hist) == 12);
  fs::remove_all(dir);
}
