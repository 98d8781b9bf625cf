// Bad input, numbers (issue 14, items 8 and 12): integers are range-checked before they are
// narrowed (a TOML integer is 64-bit; a cast to int wrapped 4294967297 to 1), numbers of the
// command line must be finite, a t_end too long to integrate and a simulation.csv of gigabytes are
// refused before anything runs. Each is exit 2 with one line "FILE: KEY: reason" naming the value
// and what is allowed, and nothing written.
#include <doctest/doctest.h>

#include "cli_cases.hpp"
#include "cli_harness.hpp"

using clitest::Scratch;

namespace {
const std::string kBrusselator = clitest::kBrusselatorCase + "at        = [2.5]\n";

const std::string kHgw = R"([model]
builtin = "hgw"
[model.parameters]
L = 30.48
[model.options]
modes_v = 2
modes_w = 2
modes_phi = 2
[continuation]
parameter = "V"
range     = [6.096, 24.384]
)";

/// `aerobif COMMAND case.toml` on `text` is exit 2 with one line holding every fragment.
void expect_bad(const std::string& name, const std::string& command, const std::string& text,
                std::initializer_list<std::string> fragments) {
  CAPTURE(name);
  Scratch s("range-" + name);
  s.write("case.toml", text);
  const auto r = s.run(command + " case.toml --out run --quiet --no-plot");
  CAPTURE(r.err);
  CHECK(r.code == 2);
  CHECK(clitest::line_count(r.err) == 1);
  for (const std::string& f : fragments) CHECK(r.err.find(f) != std::string::npos);
  CHECK(!clitest::fs::exists(s.dir / "run"));
}
}  // namespace

TEST_CASE("case-file integers beyond their range are errors naming the key and the value") {
  // Before: 4294967297 wrapped to 1 and 9223372036854775807 to -1 (the run took one point).
  expect_bad("max-points-2^32", "diagram", kBrusselator + "max_points = 4294967297\n",
             {"case.toml: continuation.max_points: must lie in [2, 10000000] (got 4294967297)"});
  expect_bad("max-points-int64", "diagram", kBrusselator + "max_points = 9223372036854775807\n",
             {"case.toml: continuation.max_points: must lie in [2, 10000000] (got 9223372036854775807)"});
  expect_bad("max-points-float", "diagram", kBrusselator + "max_points = 1e300\n",
             {"case.toml: continuation.max_points: must lie in [2, 10000000] (got 1e+300)"});
  expect_bad("ntst", "diagram", kBrusselator + "[continuation.periodic]\nntst = 4294967298\n",
             {"case.toml: continuation.periodic.ntst: must lie in [2, 100000] (got 4294967298)"});
  expect_bad("flutter-points", "diagram", kBrusselator + "[flutter]\npoints = -4294967296\n",
             {"case.toml: flutter.points: must lie in [2, 100000] (got -4294967296)"});
  expect_bad("max-steps", "diagram", kBrusselator + "[simulate]\nt_end = 1.0\nmax_steps = 9223372036854775807\n",
             {"case.toml: simulate.max_steps: must lie in [1, 1000000000000]"});
}

TEST_CASE("a set override beyond the range is an error like the key in the file") {
  Scratch s("range-set");
  s.write("case.toml", kBrusselator);
  const auto r = s.run("diagram case.toml --out run --quiet --no-plot --set continuation.max_points=4294967297");
  CAPTURE(r.err);
  CHECK(r.code == 2);
  CHECK(r.err.find("continuation.max_points: must lie in [2, 10000000] (got 4294967297)") != std::string::npos);
}

TEST_CASE("hgw mode counts beyond int are errors naming the option and its range") {
  // Before: modes_v = 4294967298 became 2 modes.
  std::string text = kHgw;
  text.replace(text.find("modes_v = 2"), 11, "modes_v = 4294967298");
  expect_bad("modes-v", "diagram", text, {"case.toml: model.options.modes_v: must lie in [0, 40] (got 4294967298)"});
  text = kHgw;
  text.replace(text.find("modes_phi = 2"), 13, "modes_phi = -4294967295");
  expect_bad("modes-phi", "diagram", text, {"case.toml: model.options.modes_phi: must lie in [0, 40]"});
}

TEST_CASE("simulate refuses a t_end too long to integrate and a csv of gigabytes") {
  const std::string sim = kBrusselator + "[simulate]\ninitial = { x = 1.0, y = 1.0 }\n";
  // Before: t_end = 1e300 ran and failed blaming the model.
  expect_bad("t-end", "simulate", sim + "t_end = 1e300\n",
             {"case.toml: simulate.t_end: 1e+300 is too long to integrate: at most 1e12"});
  // 1e8 rows of 3 numbers: about 6.4 GiB of CSV (the limit is 1 GiB).
  expect_bad("dt-output", "simulate", sim + "t_end = 1e4\ndt_output = 1e-4\n",
             {"case.toml: simulate.dt_output: simulation.csv would take about 6.43 GiB", "at most 1 GiB",
              "raise dt_output to at least 0.000643"});
}

TEST_CASE("verify: numbers of the command line must be finite and in range and name the option given") {
  Scratch s("range-verify");
  s.write("bru.toml", kBrusselator);
  REQUIRE(s.run("diagram bru.toml --out run --quiet --no-plot").code == 0);
  auto expect_bad_verify = [&](const std::string& args, std::initializer_list<std::string> fragments) {
    CAPTURE(args);
    const auto r = s.run("verify " + args + " --out out --no-plot");
    CAPTURE(r.err);
    CHECK(r.code == 2);
    CHECK(clitest::line_count(r.err) == 1);
    for (const std::string& f : fragments) CHECK(r.err.find(f) != std::string::npos);
    CHECK(!clitest::fs::exists(s.dir / "out"));
  };
  // Before: --atol inf ran and gave "verdict: mismatch" against this correct diagram.
  expect_bad_verify("run/UZ2 --atol inf", {"--atol: inf: must be a finite number > 0"});
  expect_bad_verify("run/UZ2 --atol -1e-12", {"--atol: -1e-12: must be a finite number > 0"});
  expect_bad_verify("run/UZ2 --rtol inf", {"--rtol: inf: must lie in [1e-14, 0.1]"});
  expect_bad_verify("run/UZ2 --tolerance nan", {"--tolerance: nan: must lie in (0, 1)"});
  // Before: 10 x 2147483647 periods overflowed and the error named --max-periods.
  expect_bad_verify("run/UZ2 --periods 2147483647", {"--periods: 2147483647: must be at most 10000"});
  expect_bad_verify("run/UZ2 --max-periods 2147483647", {"--max-periods: 2147483647: must be at most 100000"});
  // Beyond int: CLI11 refuses the conversion itself.
  const auto r = s.run("verify run/UZ2 --periods 4294967297 --out out --no-plot");
  CHECK(r.code == 2);
  CHECK(r.err.find("--periods") != std::string::npos);
}

TEST_CASE("sweep: a job count beyond int is bad input") {
  Scratch s("range-jobs");
  s.write("case.toml", kBrusselator + "[sweep]\nparameter = \"a\"\nrange = [0.5, 1.5]\n");
  const auto r = s.run("sweep case.toml --out run --quiet --no-plot --jobs 4294967297");
  CAPTURE(r.err);
  CHECK(r.code == 2);
  CHECK(r.err.find("--jobs") != std::string::npos);
  CHECK(!clitest::fs::exists(s.dir / "run"));
}
