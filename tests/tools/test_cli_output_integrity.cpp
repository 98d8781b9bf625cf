// A run directory never claims more than it holds (README "Run directories"): stopped by a
// signal, killed outright, out of disk space, raced by a second run, planted with symbolic
// links, or reused by another case.
#include <doctest/doctest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sys/mount.h>

#include "cli_cases.hpp"
#include "cli_harness.hpp"
#include "cli_process.hpp"

using clitest::Scratch;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {
/// The Brusselator with a long, finely stepped LCO branch (about 40 s to its end): a run that is
/// surely still inside its second branch when a test signals it.
const std::string kSlowCase = clitest::kBrusselatorCase + R"(at        = [2.5]
[continuation.periodic]
ntst = 300
ds = 0.001
ds_max = 0.001
max_points = 5000
)";

/// A quick run of another model: one stable equilibrium branch x = sqrt(mu), no LCO.
const std::string kOtherCase = R"([model]
states = ["x"]
[model.parameters]
mu = -0.5
[model.equations]
x = "mu - x^2"
[continuation]
parameter = "mu"
range     = [0.1, 1.0]
start     = { x = 0.5 }
[continuation.periodic]
enabled = false
)";

// A stable limit cycle of radius 1/2, sampled 100 times a unit of time up to t = 2e4 (far
// longer than the test waits).
const std::string kSimCase = R"toml([model]
states = ["x", "y"]
[model.parameters]
mu = 0.5
[model.equations]
x = "mu*x - 3*y - 2*x*(x^2 + y^2)"
y = "3*x + mu*y - 2*y*(x^2 + y^2)"
[continuation]
parameter = "mu"
range = [-1.0, 1.0]
[simulate]
t_end = 2e4
dt_output = 0.01
perturb = 0.05
)toml";

json read_json(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

/// Waits until the run in `dir` is inside its LCO branch (branch 2 has rows on disk).
bool inside_second_branch(const fs::path& dir) {
  return clitest::wait_for(
      [&] {
        std::error_code ec;
        return fs::file_size(dir / "branches" / "2.csv", ec) > 4000 && !ec;
      },
      60);
}

/// No JSON result in `dir` claims a complete run: each present file parses, and says
/// "running" or "partial" (the run was cut short), or is absent.
void check_nothing_claims_complete(const fs::path& dir) {
  for (const char* f : {"diagram.json", "simulation.json", "verify.json", "sweep.json", "optimize.json"}) {
    if (!fs::exists(dir / f)) continue;
    CAPTURE(f);
    json doc;
    REQUIRE_NOTHROW(doc = read_json(dir / f));
    CHECK(doc.value("status", "") != "complete");
  }
}
}  // namespace

TEST_CASE("a diagram stopped by SIGTERM SIGHUP or SIGINT mid-branch is partial says why and exits 3") {
  for (int sig : {SIGTERM, SIGHUP, SIGINT}) {
    const std::string name = sig == SIGTERM ? "SIGTERM" : sig == SIGHUP ? "SIGHUP" : "SIGINT";
    CAPTURE(name);
    Scratch s("sig-" + std::to_string(sig));
    s.write("slow.toml", kSlowCase);
    const pid_t pid = clitest::spawn(s.dir, "diagram slow.toml --out run --quiet --no-plot");
    REQUIRE(inside_second_branch(s.dir / "run"));
    ::kill(pid, sig);
    CHECK(clitest::wait_exit(pid) == 3);
    const json doc = read_json(s.dir / "run" / "diagram.json");
    CHECK(doc["status"] == "partial");
    REQUIRE(doc["branches"].size() == 2);
    CHECK(doc["branches"][0]["complete"] == true);  // the equilibrium branch had ended
    CHECK(doc["branches"][1]["kind"] == "periodic");
    CHECK(doc["branches"][1]["complete"] == false);
    CHECK(doc["branches"][1]["points"].size() > 10);
    bool said = false;
    for (const auto& w : doc["warnings"]) said = said || w.get<std::string>().find("interrupted by " + name) != std::string::npos;
    CHECK(said);
    // Every point of the interrupted branch is in its table too (header + rows).
    const std::string table = clitest::slurp(s.dir / "run" / "branches" / "2.csv");
    CHECK(clitest::line_count(table) == static_cast<int>(doc["branches"][1]["points"].size()) + 1);
  }
}

TEST_CASE("a diagram killed by SIGKILL mid-branch says running holds the ended branches and restarts") {
  Scratch s("sigkill");
  s.write("slow.toml", kSlowCase);
  const pid_t pid = clitest::spawn(s.dir, "diagram slow.toml --out run --quiet --no-plot");
  REQUIRE(inside_second_branch(s.dir / "run"));
  ::kill(pid, SIGKILL);
  CHECK(clitest::wait_exit(pid) == 128 + SIGKILL);
  const json doc = read_json(s.dir / "run" / "diagram.json");
  CHECK(doc["status"] == "running");
  REQUIRE(doc["branches"].size() == 1);  // the LCO branch had not ended: not claimed
  CHECK(doc["branches"][0]["kind"] == "equilibrium");
  CHECK(doc["branches"][0]["complete"] == true);
  const auto listed = s.run("list run");
  CHECK(listed.code == 0);
  CHECK(listed.out.find("HB1") != std::string::npos);
  CHECK(listed.out.find("killed or crashed") != std::string::npos);
  // The killed run's HB1 restarts its LCO branch (a short one here).
  const auto again = s.run("diagram slow.toml --from run/HB1 --out run2 --quiet --no-plot "
                           "--set continuation.periodic.max_points=20 --set continuation.periodic.ds_max=0.05");
  CHECK((again.code == 0 || again.code == 3));
  const json re = read_json(s.dir / "run2" / "diagram.json");
  CHECK(re["status"] != "running");
  REQUIRE(re["branches"].size() >= 1);
  CHECK(re["branches"].back()["kind"] == "periodic");
}

TEST_CASE("a second run into a locked run directory is refused and the first run goes on") {
  Scratch s("lock");
  s.write("slow.toml", kSlowCase);
  s.write("other.toml", kOtherCase);
  const pid_t pid = clitest::spawn(s.dir, "diagram slow.toml --out run --quiet --no-plot");
  REQUIRE(inside_second_branch(s.dir / "run"));
  const auto second = s.run("diagram other.toml --out run --quiet --no-plot");
  CHECK(second.code == 2);
  CHECK(clitest::line_count(second.err) == 1);
  CHECK(second.err.find("--out: run: another aerobif run is writing into this directory") != std::string::npos);
  CHECK(second.err.find("slow.toml") != std::string::npos);  // who holds it
  ::kill(pid, SIGTERM);
  CHECK(clitest::wait_exit(pid) == 3);
  const json doc = read_json(s.dir / "run" / "diagram.json");
  CHECK(doc["parameter"] == "b");  // the first run's, whole
  CHECK(doc["status"] == "partial");
  CHECK(clitest::slurp(s.dir / "run" / "manifest.toml").find("slow.toml") != std::string::npos);
  // Once the first has ended, the directory is free again.
  CHECK(s.run("diagram other.toml --out run --quiet --no-plot").code == 0);
}

TEST_CASE("a reused run directory keeps nothing of the previous run") {
  Scratch s("reuse");
  s.write("slow.toml", kSlowCase);
  s.write("other.toml", kOtherCase);
  const auto first = s.run("diagram slow.toml --out run --quiet --no-plot --set continuation.periodic.ntst=20 "
                           "--set continuation.periodic.ds_max=0.05 --set continuation.periodic.ds=0.01");
  REQUIRE(first.code == 0);
  REQUIRE(!fs::is_empty(s.dir / "run" / "orbits"));
  fs::create_directories(s.dir / "run" / "verify-UZ2");  // a verify of the old diagram
  std::ofstream(s.dir / "run" / "verify-UZ2" / "verify.json") << "{}";
  const auto second = s.run("diagram other.toml --out run --quiet --no-plot");
  REQUIRE(second.code == 0);
  CHECK(fs::is_empty(s.dir / "run" / "orbits"));
  CHECK(!fs::exists(s.dir / "run" / "verify-UZ2"));
  CHECK(!fs::exists(s.dir / "run" / "branches" / "2.csv"));
  CHECK(fs::exists(s.dir / "run" / "branches" / "1.csv"));
  CHECK(read_json(s.dir / "run" / "diagram.json")["parameter"] == "mu");
  const auto plot = s.run("plot run --orbit UZ2");
  CHECK(plot.code == 2);
  CHECK(plot.err.find("UZ2") != std::string::npos);
}

TEST_CASE("symbolic links planted in a run directory are removed and never followed") {
  Scratch s("links");
  s.write("other.toml", kOtherCase);
  REQUIRE(s.run("diagram other.toml --out run --quiet --no-plot").code == 0);
  const fs::path victim = s.dir / "victim";
  fs::create_directories(victim);
  std::ofstream(victim / "keep.txt") << "keep";
  std::ofstream(victim / "target.txt") << "precious";
  std::ofstream(victim / "log-target.txt") << "precious log";
  fs::remove_all(s.dir / "run" / "branches");
  fs::create_directory_symlink(victim, s.dir / "run" / "branches");
  fs::remove_all(s.dir / "run" / "orbits");
  fs::create_directory_symlink(victim, s.dir / "run" / "orbits");
  fs::create_symlink(victim / "target.txt", s.dir / "run" / "diagram.json.tmp");
  fs::create_symlink(victim / "target.txt", s.dir / "run" / "special_points.csv.tmp");
  fs::remove(s.dir / "run" / "log.txt");
  fs::create_symlink(victim / "log-target.txt", s.dir / "run" / "log.txt");
  const auto r = s.run("diagram other.toml --out run --quiet --no-plot");
  CAPTURE(r.err);
  CHECK(r.code == 0);
  CHECK(clitest::slurp(victim / "keep.txt") == "keep");
  CHECK(clitest::slurp(victim / "target.txt") == "precious");
  CHECK(clitest::slurp(victim / "log-target.txt") == "precious log");
  CHECK(!fs::exists(victim / "1.csv"));
  CHECK(!fs::is_symlink(s.dir / "run" / "branches"));
  CHECK(fs::is_directory(s.dir / "run" / "branches"));
  CHECK(!fs::is_symlink(s.dir / "run" / "log.txt"));
  CHECK(fs::exists(s.dir / "run" / "branches" / "1.csv"));
  CHECK(read_json(s.dir / "run" / "diagram.json")["status"] == "complete");
}

TEST_CASE("a directory that is not an aerobif run is not overwritten without --force") {
  Scratch s("foreign");
  s.write("other.toml", kOtherCase);
  fs::create_directories(s.dir / "mine");
  std::ofstream(s.dir / "mine" / "log.txt") << "my notes";
  const auto r = s.run("diagram other.toml --out mine --quiet --no-plot");
  CHECK(r.code == 2);
  CHECK(clitest::line_count(r.err) == 1);
  CHECK(r.err.find("--out: mine: holds log.txt") != std::string::npos);
  CHECK(r.err.find("--force") != std::string::npos);
  CHECK(clitest::slurp(s.dir / "mine" / "log.txt") == "my notes");
  CHECK(!fs::exists(s.dir / "mine" / "diagram.json"));
  const auto forced = s.run("diagram other.toml --out mine --quiet --no-plot --force");
  CHECK(forced.code == 0);
  CHECK(clitest::slurp(s.dir / "mine" / "log.txt") != "my notes");
  // A directory with other files only is no conflict: ours are added beside them.
  fs::create_directories(s.dir / "project");
  std::ofstream(s.dir / "project" / "notes.md") << "x";
  CHECK(s.run("diagram other.toml --out project --quiet --no-plot").code == 0);
  CHECK(clitest::slurp(s.dir / "project" / "notes.md") == "x");
}

TEST_CASE("an unwritable --out is bad input in one line") {
  Scratch s("unwritable");
  s.write("other.toml", kOtherCase);
  s.write("afile", "x");
  auto r = s.run("diagram other.toml --out afile --quiet --no-plot");
  CHECK(r.code == 2);
  CHECK(clitest::line_count(r.err) == 1);
  CHECK(r.err.find("--out: afile: exists and is not a directory") != std::string::npos);
  s.write("sim.toml", kSimCase);
  r = s.run("simulate sim.toml --out afile/sub --quiet --no-plot --set simulate.t_end=1");
  CHECK(r.code == 2);
  CHECK(clitest::line_count(r.err) == 1);
  CHECK(r.err.find("--out: afile/sub") != std::string::npos);
  r = s.run("diagram other.toml --out /proc/self/aerobif-run --quiet --no-plot");  // no file system takes it
  CHECK(r.code == 2);
  CHECK(clitest::line_count(r.err) == 1);
  CHECK(r.err.find("--out: /proc/self/aerobif-run: cannot") != std::string::npos);
  // A read-only file system, where this test may mount one (root with CAP_SYS_ADMIN).
  fs::create_directories(s.dir / "ro");
  if (::mount("tmpfs", (s.dir / "ro").c_str(), "tmpfs", MS_RDONLY, "size=64k") == 0) {
    r = s.run("diagram other.toml --out ro/run --quiet --no-plot");
    ::umount((s.dir / "ro").c_str());
    CHECK(r.code == 2);
    CHECK(clitest::line_count(r.err) == 1);
    CHECK(r.err.find("--out: ro/run: cannot create the directory") != std::string::npos);
  } else {
    MESSAGE("no read-only mount here (not privileged): that part is not run");
  }
}

TEST_CASE("a write that fails for want of space is an error naming the file and never a complete result") {
  // The file-size limit makes every write past 8 KiB fail (EFBIG), as a full disk fails them;
  // SIGXFSZ is ignored so that the write returns the error instead of killing the process.
  Scratch s("full");
  s.write("slow.toml", kSlowCase);
  const std::string args = "diagram slow.toml --out run --quiet --no-plot --set continuation.periodic.ntst=20 "
                           "--set continuation.periodic.ds_max=0.05 --set continuation.periodic.ds=0.01";
  const std::string cmd = "cd '" + s.dir.string() + "' && trap '' XFSZ && ulimit -f 16 && " + AEROBIF_BINARY + " " +
                          args + " >stdout.txt 2>stderr.txt </dev/null";
  const int status = std::system(cmd.c_str());
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 1);
  const std::string err = clitest::slurp(s.dir / "stderr.txt");
  CAPTURE(err);
  CHECK(err.find("aerobif: cannot write run/") != std::string::npos);
  CHECK(err.find("File too large") != std::string::npos);
  CHECK(err.find("internal error") == std::string::npos);
  check_nothing_claims_complete(s.dir / "run");
  // A real small file system, where this test may mount one: full in the middle of the LCO branch.
  fs::create_directories(s.dir / "small");
  if (::mount("tmpfs", (s.dir / "small").c_str(), "tmpfs", 0, "size=400k") == 0) {
    const auto r = s.run("diagram slow.toml --out small/run --quiet --no-plot --set continuation.periodic.max_points=3000");
    check_nothing_claims_complete(s.dir / "small" / "run");
    ::umount2((s.dir / "small").c_str(), MNT_DETACH);
    CAPTURE(r.err);
    CHECK(r.code == 1);
    CHECK(r.err.find("No space left on device") != std::string::npos);
  } else {
    MESSAGE("no tmpfs mount here (not privileged): the small file system part is not run");
  }
}

TEST_CASE("a simulation stopped by SIGTERM is partial and one killed by SIGKILL has no simulation json") {
  for (int sig : {SIGTERM, SIGKILL}) {
    CAPTURE(sig);
    Scratch s("simsig-" + std::to_string(sig));
    s.write("sim.toml", kSimCase);
    const pid_t pid = clitest::spawn(s.dir, "simulate sim.toml --out run --quiet --no-plot");
    REQUIRE(clitest::wait_for(
        [&] {
          std::error_code ec;
          return fs::file_size(s.dir / "run" / "simulation.csv", ec) > 20000 && !ec;
        },
        60));
    ::kill(pid, sig);
    const int code = clitest::wait_exit(pid);
    if (sig == SIGTERM) {
      CHECK(code == 3);
      const json doc = read_json(s.dir / "run" / "simulation.json");
      CHECK(doc["status"] == "partial");
    } else {
      CHECK(code == 128 + SIGKILL);
      CHECK(!fs::exists(s.dir / "run" / "simulation.json"));
    }
  }
}

TEST_CASE("a sweep stopped by SIGTERM is partial and one killed by SIGKILL says running") {
  for (int sig : {SIGTERM, SIGKILL}) {
    CAPTURE(sig);
    Scratch s("sweepsig-" + std::to_string(sig));
    // The Bogdanov-Takens case with curve steps so fine that its first curve takes far longer
    // than the test waits.
    const pid_t pid = clitest::spawn(s.dir, std::string("sweep ") + AEROBIF_SOURCE_DIR +
                                                "/models/cases/bt-sweep.toml --out run --quiet --no-plot "
                                                "--set sweep.ds=1e-5 --set sweep.ds_max=1e-5 --set sweep.max_points=10000000");
    REQUIRE(clitest::wait_for(
        [&] {
          std::error_code ec;
          return fs::file_size(s.dir / "run" / "curves" / "1.csv", ec) > 4000 && !ec;
        },
        60));
    ::kill(pid, sig);
    const int code = clitest::wait_exit(pid);
    const json doc = read_json(s.dir / "run" / "sweep.json");
    if (sig == SIGTERM) {
      CHECK(code == 3);
      CHECK(doc["status"] == "partial");
    } else {
      CHECK(code == 128 + SIGKILL);
      CHECK(doc["status"] == "running");
    }
  }
}
