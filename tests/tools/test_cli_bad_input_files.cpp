// Bad input, files (issue 14, items 9 and 12): only regular files of bounded size are read — a FIFO
// as the case file used to block forever, /dev/zero as a section file read ~1 GB for 14 s — and a
// case file whose name has no stem ("...toml") no longer makes runs/.. (the working directory) the
// run directory. Each is exit 2 with one line "FILE: KEY: reason". The commands run under
// `timeout` so that a regression fails instead of hanging the suite.
#include <doctest/doctest.h>

#include <sys/stat.h>

#include <chrono>

#include "cli_harness.hpp"

using clitest::Scratch;

namespace {
const std::string kGood = R"([model]
states = ["x"]
[model.parameters]
p = 0.0
[model.equations]
x = "p - x"
[continuation]
parameter = "p"
range     = [0.0, 1.0]
)";

const std::string kCfd = R"([cfd.mesh]
section_file = "SECTION"
points_around = 64
quasi_2d = true
[cfd.flow]
mach = 0.5
)";

/// `aerobif ARGS` in the scratch directory under `timeout 20`: a command that blocks on a FIFO
/// ends with exit 124 instead of hanging the test.
clitest::Result run_timed(const Scratch& s, const std::string& args) {
  const std::string out = (s.dir / "stdout.txt").string(), err = (s.dir / "stderr.txt").string();
  const std::string cmd = "cd '" + s.dir.string() + "' && timeout 20 " + AEROBIF_BINARY + " " + args + " >'" + out +
                          "' 2>'" + err + "' </dev/null";
  const int status = std::system(cmd.c_str());
  clitest::Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = clitest::slurp(out);
  r.err = clitest::slurp(err);
  return r;
}

/// Exit 2 and one line with every fragment.
void expect_bad(const clitest::Result& r, std::initializer_list<std::string> fragments) {
  CAPTURE(r.err);
  CHECK(r.code == 2);
  CHECK(clitest::line_count(r.err) == 1);
  for (const std::string& f : fragments) CHECK(r.err.find(f) != std::string::npos);
}
}  // namespace

TEST_CASE("a FIFO as the case file is refused at once instead of blocking") {
  Scratch s("files-fifo");
  REQUIRE(::mkfifo((s.dir / "case.toml").c_str(), 0600) == 0);
  for (const char* command : {"diagram", "simulate", "sweep", "flutter", "cfd"}) {
    CAPTURE(command);
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = run_timed(s, std::string(command) + " case.toml --out run --quiet");
    CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10));
    expect_bad(r, {"case.toml: -: a FIFO: only a regular file is read"});
    CHECK(!clitest::fs::exists(s.dir / "run"));
  }
}

TEST_CASE("a directory or a device as the case file is refused") {
  Scratch s("files-dir");
  clitest::fs::create_directories(s.dir / "dir.toml");
  expect_bad(s.run("diagram dir.toml --out run --quiet"), {"dir.toml: -: a directory: only a regular file is read"});
  expect_bad(run_timed(s, "diagram /dev/zero --out run --quiet"),
             {"/dev/zero: -: a character device: only a regular file is read"});
  CHECK(!clitest::fs::exists(s.dir / "run"));
}

TEST_CASE("a case file above 16 MiB is refused without being read") {
  Scratch s("files-big");
  {
    std::ofstream out(s.dir / "big.toml");
    out << kGood;
    const std::string comment = "# " + std::string(1000, 'x') + "\n";
    for (int i = 0; i < 17 * 1024; ++i) out << comment;
  }
  expect_bad(s.run("diagram big.toml --out run --quiet --no-plot"), {"big.toml: -: too large: ", " MiB (at most 16 MiB)"});
}

TEST_CASE("a section file that is not a regular file is refused naming the key") {
  Scratch s("files-section");
  REQUIRE(::mkfifo((s.dir / "fifo.dat").c_str(), 0600) == 0);
  auto with = [](const std::string& section) {
    std::string t = kCfd;
    return t.replace(t.find("SECTION"), 7, section);
  };
  // Before: /dev/zero was read for 14 s (about 1 GB) and a FIFO blocked forever.
  s.write("zero.toml", with("/dev/zero"));
  const auto t0 = std::chrono::steady_clock::now();
  expect_bad(run_timed(s, "cfd zero.toml --out run --quiet"),
             {"zero.toml: cfd.mesh.section_file: /dev/zero: a character device: only a regular file is read"});
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5));
  s.write("fifo.toml", with("fifo.dat"));
  expect_bad(run_timed(s, "cfd fifo.toml --out run --quiet"),
             {"fifo.toml: cfd.mesh.section_file:", "fifo.dat: a FIFO: only a regular file is read"});
  CHECK(!clitest::fs::exists(s.dir / "run"));
}

TEST_CASE("a FIFO or a device as diagram.json is refused by list and plot and verify") {
  Scratch s("files-json");
  clitest::fs::create_directories(s.dir / "run");
  REQUIRE(::mkfifo((s.dir / "run/diagram.json").c_str(), 0600) == 0);
  for (const char* command : {"list run", "plot run", "verify run/UZ1 --no-plot"}) {
    CAPTURE(command);
    expect_bad(run_timed(s, command),
               {"run/diagram.json: -: a FIFO: only a regular file is read"});
  }
  s.write("case.toml", kGood);
  expect_bad(run_timed(s, "diagram case.toml --from run/EP1 --out run2 --quiet"),
             {"run/diagram.json: -: a FIFO: only a regular file is read"});
}

TEST_CASE("a case file named by dots only is refused: runs/.. would be the working directory") {
  Scratch s("files-stem");
  for (const char* name : {"...toml", "..toml", ".toml"}) {
    CAPTURE(name);
    s.write(name, kGood);
    expect_bad(s.run(std::string("diagram ") + name + " --quiet --no-plot"),
               {std::string(name) + ": -: the file name \"" + name + "\" has no stem to name the run directory"});
    // Nothing written into the working directory (the scratch holds the case and the captured output).
    CHECK(!clitest::fs::exists(s.dir / "diagram.json"));
    CHECK(!clitest::fs::exists(s.dir / "manifest.toml"));
    CHECK(!clitest::fs::exists(s.dir / "runs"));
  }
  s.write("...toml", kGood + "[cfd.flow]\nmach = 0.5\n");
  expect_bad(s.run("cfd ...toml --quiet"), {"...toml: -: the file name \"...toml\" has no stem"});
}
