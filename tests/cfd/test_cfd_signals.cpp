// `aerobif cfd` under signals (issue 14, items 1, 5 and 11): SIGTERM (a batch scheduler's time
// limit) and SIGHUP stop a run like Ctrl-C (exit 3, forces.json "status": "partial", a checkpoint
// to restart from); while the run goes forces.json is absent. A new run removes the previous run's
// results first, so one killed with SIGKILL before its first checkpoint leaves no old forces.json
// and no old checkpoint for --restart. A signal while Gmsh meshes stops the run at once (exit 3,
// "interrupted during meshing"): Gmsh is killed and its work directory removed. Gmsh is found
// through PATH, so a fake gmsh that only sleeps makes the meshing last.
// Run: build/tests/test_cfd -ts=cfd-signals
#include <doctest/doctest.h>

#include <cerrno>

#include "tests/cfd/cfd_run_helpers.hpp"

namespace fs = std::filesystem;
using namespace cfd_run;

namespace {
/// Runs until stopped: the drop is never reached, the iteration limit is far.
const std::string kEndless = "max_iterations = 1000000\nresidual_drop = 1e-15\ncheckpoint_every = 10\n";
}  // namespace

TEST_CASE("cfd-signals: SIGTERM or SIGHUP or SIGINT mid-run exits 3 with an honest forces.json and restarts" *
          doctest::test_suite("cfd-signals")) {
  const fs::path dir = fresh_dir("cfd-signals-run");
  const fs::path f = write_file(dir / "endless.toml", tiny_case(kEndless));
  const fs::path out = dir / "run";
  for (const int sig : {SIGTERM, SIGHUP, SIGINT}) {
    CAPTURE(sig);
    fs::remove_all(out);  // the previous signal's run (the next test case checks what a new run removes)
    Child child({f.string(), "--out", out.string()}, dir);
    bool forces_seen_while_running = false;
    REQUIRE(child.wait_for([&] {
      forces_seen_while_running |= fs::exists(out / "forces.json");
      return fs::exists(out / "checkpoint.bin") && history_rows(out / "history.csv") >= 12;
    }));
    CHECK_FALSE(forces_seen_while_running);
    REQUIRE(::kill(child.pid, sig) == 0);
    CHECK(child.finish(60) == 3);
    CHECK(child.stderr_text().find("interrupted at iteration") != std::string::npos);
    const auto j = read_json(out / "forces.json");
    CHECK(j["status"] == "partial");
    CHECK(j["converged"] == false);
    CHECK(j["stopped"].get<std::string>().find("interrupted at iteration") != std::string::npos);
    CHECK(j["iterations"].get<int>() == history_rows(out / "history.csv"));
    if (sig == SIGINT) {  // restartable: 5 more iterations from the final checkpoint
      const int done = j["iterations"].get<int>();
      const Result r = run({f.string(), "--out", out.string(), "--restart", "--set",
                            fmt::format("cfd.solver.max_iterations={}", done + 5)}, dir);
      CHECK(r.code == 3);
      CHECK(read_json(out / "forces.json")["iterations"] == done + 5);
      CHECK(history_rows(out / "history.csv") == done + 5);
    }
  }
  fs::remove_all(dir);
}

TEST_CASE("cfd-signals: a new run killed before its first checkpoint leaves no old checkpoint nor old forces.json" *
          doctest::test_suite("cfd-signals")) {
  const fs::path dir = fresh_dir("cfd-signals-kill");
  const fs::path old_case = write_file(dir / "old.toml", tiny_case("max_iterations = 10\ncheckpoint_every = 10\n"));
  const fs::path out = dir / "run";
  REQUIRE(run({old_case.string(), "--out", out.string()}, dir).code == 3);
  REQUIRE(fs::exists(out / "forces.json"));
  REQUIRE(fs::exists(out / "checkpoint.bin"));

  auto new_case_toml = [&] {  // toml++ writes 0.7 as 0.69999999999999996
    const std::string t = read_text(out / "case.toml");
    return t.find("mach = 0.7") != std::string::npos || t.find("mach = 0.69999") != std::string::npos;
  };
  const fs::path new_case = write_file(dir / "new.toml", tiny_case("max_iterations = 1000000\nresidual_drop = 1e-15\n"
                                                                    "checkpoint_every = 100000\n"));
  {
    Child child({new_case.string(), "--out", out.string(), "--set", "cfd.flow.mach=0.7"}, dir);
    // case.toml is written after the previous run's files are removed, the history after it.
    REQUIRE(child.wait_for([&] { return new_case_toml() && history_rows(out / "history.csv") >= 2; }));
    CHECK_FALSE(fs::exists(out / "forces.json"));
    REQUIRE(::kill(child.pid, SIGKILL) == 0);
    CHECK(child.finish() == 128 + SIGKILL);
  }
  CHECK_FALSE(fs::exists(out / "forces.json"));
  CHECK_FALSE(fs::exists(out / "checkpoint.bin"));
  CHECK_FALSE(fs::exists(out / "solution.vtu"));
  CHECK(new_case_toml());
  const Result r = run({new_case.string(), "--out", out.string(), "--set", "cfd.flow.mach=0.7", "--restart"}, dir);
  CHECK(r.code == 2);
  CHECK(r.err.find((out / "checkpoint.bin").string() + ": --restart: no checkpoint to restart from") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("cfd-signals: a signal during Gmsh meshing stops the run and removes the Gmsh work directory" *
          doctest::test_suite("cfd-signals")) {
  const fs::path dir = fresh_dir("cfd-signals-gmsh");
  fs::create_directories(dir / "bin");
  const fs::path pid_file = dir / "gmsh.pid";
  const fs::path fake = write_file(dir / "bin" / "gmsh", fmt::format("#!/bin/sh\necho $$ > '{}'\nexec sleep 60\n", pid_file.string()));
  fs::permissions(fake, fs::perms::owner_all);
  const fs::path f = write_file(dir / "tiny.toml", tiny_case(kEndless));
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "/usr/bin:/bin";
  for (const int sig : {SIGTERM, SIGINT, SIGHUP}) {
    CAPTURE(sig);
    const fs::path tmp = dir / fmt::format("tmp-{}", sig);  // the child's temporary directory, to see it emptied
    fs::create_directories(tmp);
    fs::remove(pid_file);
    Child child({f.string(), "--out", (dir / "run").string()}, dir,
                {"PATH=" + (dir / "bin").string() + ":" + path, "TMPDIR=" + tmp.string()});
    REQUIRE(child.wait_for([&] { return fs::exists(pid_file) && !fs::is_empty(tmp); }, 60));
    const pid_t gmsh = std::stoi(read_text(pid_file));
    const auto t0 = std::chrono::steady_clock::now();
    REQUIRE(::kill(child.pid, sig) == 0);
    CHECK(child.finish(20) == 3);
    CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 10);  // not after the sleep
    CHECK(child.stderr_text().find("aerobif cfd: interrupted during meshing") != std::string::npos);
    CHECK(fs::is_empty(tmp));  // the Gmsh work directory is gone
    errno = 0;
    CHECK(::kill(gmsh, 0) == -1);  // and Gmsh with it
    CHECK(errno == ESRCH);
    CHECK_FALSE(fs::exists(dir / "run" / "forces.json"));
  }
  fs::remove_all(dir);
}
