// `aerobif cfd --restart` refuses a checkpoint that is not of the case (issue 14, item 5): the
// checkpoint carries the keys and values that define the solution (cfd_case.hpp), and a mismatch
// is bad input naming the keys with both values; keys that only steer the march (max_iterations)
// may change. A damaged checkpoint (truncated, wrong magic, an older format without fingerprint,
// a flipped byte) is bad input naming checkpoint.bin, never a crash nor a silently wrong state.
// Run: build/tests/test_cfd -ts=cfd-restart
#include <doctest/doctest.h>

#include "tests/cfd/cfd_run_helpers.hpp"

namespace fs = std::filesystem;
using namespace cfd_run;

namespace {

/// A finished 10-iteration run of the tiny case (checkpoint at 10) in DIR/run; returns the case file.
fs::path short_run(const fs::path& dir) {
  const fs::path f = write_file(dir / "tiny.toml", tiny_case("max_iterations = 10\ncheckpoint_every = 10\n"));
  const Result r = run({f.string(), "--out", (dir / "run").string()}, dir);
  REQUIRE(r.code == 3);  // 10 iterations do not converge: partial
  REQUIRE(fs::exists(dir / "run" / "checkpoint.bin"));
  return f;
}

bool has(const std::string& text, const std::string& what) {
  if (text.find(what) != std::string::npos) return true;
  MESSAGE("not found: " << what << "\nin: " << text);
  return false;
}

}  // namespace

TEST_CASE("cfd-restart: a checkpoint of another Mach or angle or chord is bad input naming the keys and both values" *
          doctest::test_suite("cfd-restart")) {
  const fs::path dir = fresh_dir("cfd-fingerprint");
  const fs::path f = short_run(dir);
  const std::string out = (dir / "run").string();
  const std::string case_before = read_text(dir / "run" / "case.toml");
  const std::string forces_before = read_text(dir / "run" / "forces.json");
  const std::string ck = (dir / "run" / "checkpoint.bin").string();

  SUBCASE("Mach") {
    const Result r = run({f.string(), "--out", out, "--restart", "--set", "cfd.flow.mach=0.7"}, dir);
    CHECK(r.code == 2);
    CHECK(has(r.err, ck + ": cfd.flow.mach: the checkpoint was computed with 0.8, the case says 0.7"));
  }
  SUBCASE("angle") {
    const Result r = run({f.string(), "--out", out, "--restart", "--set", "cfd.flow.alpha_deg=2"}, dir);
    CHECK(r.code == 2);
    CHECK(has(r.err, ck + ": cfd.flow.alpha_deg: the checkpoint was computed with 1.25, the case says 2"));
  }
  SUBCASE("chord (and the reference values that follow from it)") {
    const Result r = run({f.string(), "--out", out, "--restart", "--set", "cfd.mesh.chord=2"}, dir);
    CHECK(r.code == 2);
    CHECK(has(r.err, ck + ": cfd.mesh.chord, cfd.reference.area, cfd.reference.chord, cfd.reference.moment_center: "));
    CHECK(has(r.err, "computed with cfd.mesh.chord = 1, "));
    CHECK(has(r.err, "the case says cfd.mesh.chord = 2, "));
  }
  SUBCASE("Mach and angle together") {
    const Result r = run({f.string(), "--out", out, "--restart", "--set", "cfd.flow.mach=0.7", "--set",
                          "cfd.flow.alpha_deg=0"}, dir);
    CHECK(r.code == 2);
    CHECK(has(r.err, ck + ": cfd.flow.mach, cfd.flow.alpha_deg: the checkpoint was computed with cfd.flow.mach = 0.8, "
                          "cfd.flow.alpha_deg = 1.25, the case says cfd.flow.mach = 0.7, cfd.flow.alpha_deg = 0"));
  }
  SUBCASE("the mesh resolution (the node count follows)") {
    const Result r = run({f.string(), "--out", out, "--restart", "--set", "cfd.mesh.o_grid_cells=10"}, dir);
    CHECK(r.code == 2);
    CHECK(has(r.err, ck + ": cfd.mesh.o_grid_cells, mesh nodes: "));
  }
  SUBCASE("the flux scheme") {
    const Result r = run({f.string(), "--out", out, "--restart", "--set", "cfd.solver.order=1"}, dir);
    CHECK(r.code == 2);
    CHECK(has(r.err, ck + ": cfd.solver.order: the checkpoint was computed with 2, the case says 1"));
  }
  // A refused restart leaves the run directory as it was.
  CHECK(read_text(dir / "run" / "case.toml") == case_before);
  CHECK(read_text(dir / "run" / "forces.json") == forces_before);
  fs::remove_all(dir);
}

TEST_CASE("cfd-restart: keys that only steer the march may change across a restart" * doctest::test_suite("cfd-restart")) {
  const fs::path dir = fresh_dir("cfd-fingerprint-free");
  const fs::path f = short_run(dir);
  const Result r = run({f.string(), "--out", (dir / "run").string(), "--restart", "--set", "cfd.solver.max_iterations=15",
                        "--set", "cfd.solver.cfl=10", "--set", "cfd.solver.checkpoint_every=5", "--set",
                        "cfd.solver.residual_drop=1e-9"}, dir);
  CHECK(r.code == 3);
  const auto j = read_json(dir / "run" / "forces.json");
  CHECK(j["iterations"] == 15);
  CHECK(j["status"] == "partial");
  CHECK(history_rows(dir / "run" / "history.csv") == 15);
  fs::remove_all(dir);
}

TEST_CASE("cfd-restart: a truncated or damaged or old-format checkpoint is bad input naming the file" *
          doctest::test_suite("cfd-restart")) {
  const fs::path dir = fresh_dir("cfd-checkpoint-damage");
  const fs::path f = short_run(dir);
  const fs::path ck = dir / "run" / "checkpoint.bin";
  const std::string good = read_text(ck);
  REQUIRE(good.size() > 1000);
  auto restart = [&] { return run({f.string(), "--out", (dir / "run").string(), "--restart"}, dir); };
  const std::string prefix = ck.string() + ": --restart: ";

  SUBCASE("truncated in the states") {
    write_file(ck, good.substr(0, good.size() - 100));
    const Result r = restart();
    CHECK(r.code == 2);
    CHECK(has(r.err, prefix));
    CHECK(has(r.err, "truncated or damaged"));
  }
  SUBCASE("truncated in the header") {
    write_file(ck, good.substr(0, 40));
    const Result r = restart();
    CHECK(r.code == 2);
    CHECK(has(r.err, prefix + "truncated checkpoint"));
  }
  SUBCASE("empty") {
    write_file(ck, "");
    const Result r = restart();
    CHECK(r.code == 2);
    CHECK(has(r.err, prefix + "not an aerobif cfd checkpoint"));
  }
  SUBCASE("longer than its nodes") {
    write_file(ck, good + "extra");
    const Result r = restart();
    CHECK(r.code == 2);
    CHECK(has(r.err, "truncated or damaged"));
  }
  SUBCASE("wrong magic") {
    std::string bad = good;
    bad[0] = 'X';
    write_file(ck, bad);
    const Result r = restart();
    CHECK(r.code == 2);
    CHECK(has(r.err, prefix + "not an aerobif cfd checkpoint"));
  }
  SUBCASE("an older format without fingerprint") {
    std::string old = good;
    old[23] = '3';  // "aerobif-cfd-checkpoint-3"
    write_file(ck, old);
    const Result r = restart();
    CHECK(r.code == 2);
    CHECK(has(r.err, prefix + "a checkpoint of an older format (aerobif-cfd-checkpoint-3) without the fingerprint"));
  }
  SUBCASE("a flipped byte in the states") {
    std::string bad = good;
    bad[bad.size() - 200] ^= 0x10;
    write_file(ck, bad);
    const Result r = restart();
    CHECK(r.code == 2);
    CHECK(has(r.err, prefix + "checksum mismatch"));
  }
  SUBCASE("a huge string length in the fingerprint") {
    std::string bad = good;
    const std::size_t at = 25 + 7 * 8 + 5 * 8 + 4;  // magic, header, entry count: the first key's length
    bad[at + 3] = '\x7f';
    write_file(ck, bad);
    const Result r = restart();
    CHECK(r.code == 2);
    CHECK(has(r.err, prefix + "corrupt fingerprint"));
  }
  fs::remove_all(dir);
}
