// `aerobif cfd`: bad case files fail with one line "FILE: KEY: reason" and exit 2; a short run
// writes its files and exits 3 (not converged); --restart continues it and ends where an
// uninterrupted run ends.
// Run: build-cfd/tests/test_cfd -ts=cfd-command
#include <doctest/doctest.h>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <sys/wait.h>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cfd/solver/cgns_output.hpp"
#include "cfd_run_helpers.hpp"
#include <string>

namespace fs = std::filesystem;

namespace {

struct Result {
  int code;
  std::string err;
};

/// Runs `aerobif cfd ARGS` and returns its exit code and stderr.
Result aerobif_cfd(const std::string& args) {
  // One file per process: ctest -j runs the test cases of this file side by side.
  const fs::path err = fs::temp_directory_path() / fmt::format("aerobif-test-cfd-stderr-{}.txt", getpid());
  const std::string cmd = fmt::format("\"{}\" cfd {} --quiet 2> \"{}\"", AEROBIF_CFD_BINARY, args, err.string());
  const int status = std::system(cmd.c_str());
  std::stringstream ss;
  ss << std::ifstream(err).rdbuf();
  return {WEXITSTATUS(status), ss.str()};
}

/// A tiny quasi-2D case (coarse slab, 40 iterations).
const std::string kTiny = cfd_run::tiny_case("max_iterations = 40\ncheckpoint_every = 10\n");

fs::path write_case(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p;
}

nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(std::ifstream(p)); }

}  // namespace

TEST_CASE("cfd-command: bad input is one line naming file and key with exit 2" * doctest::test_suite("cfd-command")) {
  struct Bad {
    const char* what;
    std::string text;
    const char* key;
  };
  const std::string tiny = kTiny;
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string t = tiny;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  const Bad cases[] = {
      {"Mach zero", replace("mach = 0.8", "mach = 0"), "cfd.flow.mach: must be > 0"},
      {"Mach negative", replace("mach = 0.8", "mach = -0.3"), "cfd.flow.mach: must be > 0"},
      {"unknown key", replace("alpha_deg = 1.25", "alpha = 1.25"), "cfd.flow.alpha: unknown key"},
      {"unknown table", tiny + "[cfd.solvr]\ncfl = 3\n", "cfd.solvr: unknown key"},
      {"no cfd table", "[model]\nbuiltin = \"hgw\"\n", "cfd: missing table [cfd]"},
      {"bad order", replace("max_iterations = 40", "order = 3"), "cfd.solver.order: must be in [1, 2]"},
      {"bad limiter", replace("max_iterations = 40", "limiter = \"minmod\""), "cfd.solver.limiter: unknown limiter"},
      {"bad flux", replace("max_iterations = 40", "flux = \"ausm\""), "cfd.solver.flux: unknown flux"},
      {"JST key without JST", replace("max_iterations = 40", "jst_k4 = 0.03"), "cfd.solver.jst_k4: only for flux = \"jst\""},
      {"far field too finely meshed", replace("far_field_radius = 10", "far_field_radius = 10\nfar_size = 1e-6"),
       "cfd.mesh.far_size:"},
      {"far field inside the body", replace("far_field_radius = 10", "far_field_radius = 0.4"),
       "cfd.mesh.far_field_radius: must be > 1 chord"},
      {"far field inside the O-grid", replace("far_field_radius = 10", "far_field_radius = 1.2"), "cfd.mesh:"},
      {"unknown section", replace("\"naca0012\"", "\"clark-y\""), "cfd.mesh.section: unknown section"},
  };
  for (const Bad& b : cases) {
    CAPTURE(b.what);
    const fs::path f = write_case("aerobif-test-cfd-bad.toml", b.text);
    const Result r = aerobif_cfd(fmt::format("\"{}\" --out \"{}\"", f.string(), (fs::temp_directory_path() / "aerobif-test-cfd-bad").string()));
    CHECK(r.code == 2);
    CHECK(r.err.find(b.key) != std::string::npos);
    CHECK(r.err.find(f.string()) == 0);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
  const Result set = aerobif_cfd(fmt::format("\"{}\" --set cfd.flow.mach=-1", write_case("aerobif-test-cfd-ok.toml", kTiny).string()));
  CHECK(set.code == 2);
  CHECK(set.err.find("cfd.flow.mach: must be > 0") != std::string::npos);
}

TEST_CASE("cfd-command: a run writes its files and a restarted run ends where an uninterrupted one ends" *
          doctest::test_suite("cfd-command")) {
  const fs::path f = write_case("aerobif-test-cfd-tiny.toml", kTiny);
  const fs::path whole = fs::temp_directory_path() / "aerobif-test-cfd-whole";
  const fs::path parts = fs::temp_directory_path() / "aerobif-test-cfd-parts";
  fs::remove_all(whole);
  fs::remove_all(parts);
  const Result r = aerobif_cfd(fmt::format("\"{}\" --out \"{}\"", f.string(), whole.string()));
  CHECK(r.code == 3);  // 40 iterations do not reach 1e-8: a partial result, with a warning
  CHECK(r.err.find("not converged") != std::string::npos);
  for (const char* file : {"history.csv", "forces.json", "surface_cp.csv", "solution.vtu", "checkpoint.bin", "case.toml"})
    CHECK(fs::exists(whole / file));
  CHECK(fs::exists(whole / "solution.cgns") == cfd::solver::cgns_available());
  const auto j = read_json(whole / "forces.json");
  for (const char* key : {"CL", "CD", "CM", "iterations", "residual_drop", "span_loading"}) CHECK(j.contains(key));
  CHECK(j["iterations"] == 40);
  CHECK(j["span_loading"].size() == 2);

  // 25 iterations, then 15 more from the checkpoint.
  CHECK(aerobif_cfd(fmt::format("\"{}\" --out \"{}\" --set cfd.solver.max_iterations=25", f.string(), parts.string())).code == 3);
  const Result again = aerobif_cfd(fmt::format("\"{}\" --out \"{}\" --restart", f.string(), parts.string()));
  CHECK(again.code == 3);
  const auto k = read_json(parts / "forces.json");
  CHECK(k["iterations"] == 40);
  CHECK(k["CL"].get<double>() == j["CL"].get<double>());
  CHECK(k["CD"].get<double>() == j["CD"].get<double>());
  CHECK(k["residual_drop"].get<double>() == j["residual_drop"].get<double>());
  std::ifstream h(parts / "history.csv");
  int rows = 0;
  for (std::string line; std::getline(h, line);) ++rows;
  CHECK(rows == 41);  // header + 25 + 15: the restart appends

  SUBCASE("--restart without a checkpoint is bad input") {
    const Result none = aerobif_cfd(fmt::format("\"{}\" --out \"{}\" --restart", f.string(),
                                                (fs::temp_directory_path() / "aerobif-test-cfd-none").string()));
    CHECK(none.code == 2);
    CHECK(none.err.find("--restart: no checkpoint") != std::string::npos);
  }
}
