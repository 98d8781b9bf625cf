// `mpiexec -n N aerobif cfd`: each rank owns a contiguous range of spanwise layers plus two halo
// layers of each neighbour, so every owned node's residual is computed from the same numbers in
// the same order as on one rank. Explicit iterations are then identical on 1, 2 and 3 ranks up to
// the order of the global sums (the residual norm and the forces: a few ulps); LU-SGS sweeps are
// block Jacobi across a rank cut, so there only the converged state agrees. A checkpoint is one
// file in global node order and restarts on any number of ranks.
// Run: build/tests/test_cfd -ts=cfd-mpi (needs a build with MPI and `mpiexec` on PATH; as root
// mpiexec needs --allow-run-as-root, more ranks than cores --oversubscribe).
#include <doctest/doctest.h>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <utility>

#include "cfd/parallel/ranks.hpp"
#include "cfd/solver/checkpoint.hpp"
#include "tests/skip.hpp"

namespace fs = std::filesystem;

namespace {

struct Run {
  int code;
  std::string err;
  nlohmann::json forces;
  std::vector<double> rho_l2;  // per iteration, history.csv
};

/// `aerobif cfd CASE --out DIR ARGS` on n ranks (n = 0: without mpiexec).
Run run_on(int n, const fs::path& case_file, const fs::path& dir, const std::string& args = "") {
  const fs::path err = dir.string() + ".stderr";
  const std::string launcher =
      n == 0 ? "" : fmt::format("mpiexec --allow-run-as-root --oversubscribe -n {} ", n);
  const std::string cmd = fmt::format("{}\"{}\" cfd \"{}\" --out \"{}\" --quiet {} 2> \"{}\"", launcher,
                                      AEROBIF_CFD_BINARY, case_file.string(), dir.string(), args, err.string());
  const int status = std::system(cmd.c_str());
  Run r{WEXITSTATUS(status), "", nullptr, {}};
  std::stringstream ss;
  ss << std::ifstream(err).rdbuf();
  r.err = ss.str();
  if (fs::exists(dir / "forces.json")) r.forces = nlohmann::json::parse(std::ifstream(dir / "forces.json"));
  std::ifstream h(dir / "history.csv");
  std::string line;
  std::getline(h, line);
  while (std::getline(h, line)) r.rho_l2.push_back(std::stod(line.substr(line.find(',') + 1)));
  return r;
}

fs::path write_case(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p;
}

/// A 6-layer slab (the quasi-2D mesh cut into 2 or 3 rank ranges) and a small wing with a tip.
constexpr const char* kSlab = R"(
[cfd.mesh]
points_around = 64
o_grid_cells = 8
first_height = 8e-3
growth = 1.4
far_field_radius = 10
slab_layers = 6
[cfd.flow]
mach = 0.8
alpha_deg = 1.25
[cfd.solver]
scheme = "rk5"
cfl = 2
max_iterations = 40
checkpoint_every = 20
)";

constexpr const char* kWing = R"(
[cfd.mesh]
quasi_2d = false
points_around = 48
o_grid_cells = 6
first_height = 1e-2
growth = 1.4
far_field_radius = 8
semi_span = 2.0
wing_layers = 6
beyond_layers = 4
[cfd.flow]
mach = 0.5
alpha_deg = 2
[cfd.solver]
scheme = "rk5"
cfl = 2
max_iterations = 30
[cfd.reference]
area = 2.0
)";

double max_state_difference(const fs::path& a, const fs::path& b, std::int64_t n) {
  const auto x = cfd::solver::read_checkpoint_file(a / "checkpoint.bin", n);
  const auto y = cfd::solver::read_checkpoint_file(b / "checkpoint.bin", n);
  double d = 0;
  for (std::int64_t i = 0; i < n; ++i)
    for (int k = 0; k < cfd::solver::n_vars; ++k) d = std::max(d, std::abs(x.w[i][k] - y.w[i][k]));
  return d;
}

void check_same_history(const Run& a, const Run& b) {
  REQUIRE(a.rho_l2.size() == b.rho_l2.size());
  double worst = 0;
  for (std::size_t i = 0; i < a.rho_l2.size(); ++i) worst = std::max(worst, std::abs(a.rho_l2[i] / b.rho_l2[i] - 1));
  CHECK(worst < 1e-12);  // only the order of the global sum of squares differs (history has 10 digits)
}

/// The test slab with args on one rank and on two, in base/serial and base/ranks2 (both must end with exit 0).
std::pair<Run, Run> one_and_two_ranks(const std::string& name, const std::string& args) {
  const fs::path f = write_case(name + ".toml", kSlab);
  const fs::path base = fs::temp_directory_path() / name;
  fs::remove_all(base);
  fs::create_directories(base);
  Run one = run_on(0, f, base / "serial", args);
  Run two = run_on(2, f, base / "ranks2", args);
  REQUIRE(one.code == 0);
  REQUIRE(two.code == 0);
  return {std::move(one), std::move(two)};
}

}  // namespace

TEST_CASE("cfd-mpi: explicit iterations on 1 2 and 3 ranks agree to round-off and restart across rank counts" *
          doctest::test_suite("cfd-mpi")) {
  if (!cfd::parallel::built_with_mpi()) return aerobif_test::skip("built without MPI");  // ctest: Skipped
  const fs::path f = write_case("aerobif-test-mpi-slab.toml", kSlab);
  const fs::path base = fs::temp_directory_path() / "aerobif-test-mpi";
  fs::remove_all(base);
  fs::create_directories(base);
  const Run one = run_on(0, f, base / "serial");
  REQUIRE(one.code == 3);  // 40 iterations: not converged, by design
  const std::int64_t n = one.forces["mesh"]["nodes"].get<std::int64_t>();
  CHECK(one.forces["ranks"] == 1);
  for (int ranks : {1, 2, 3}) {
    CAPTURE(ranks);
    const Run r = run_on(ranks, f, base / fmt::format("ranks{}", ranks));
    REQUIRE(r.code == 3);
    CHECK(r.forces["ranks"] == ranks);
    CHECK(r.forces["rank_first_layers"].size() == std::size_t(ranks + 1));
    check_same_history(one, r);
    // The states: the same numbers in the same order on every rank count.
    CHECK(max_state_difference(base / "serial", base / fmt::format("ranks{}", ranks), n) <= 1e-14);
    CHECK(std::abs(r.forces["CL"].get<double>() - one.forces["CL"].get<double>()) <= 1e-13);
    CHECK(std::abs(r.forces["CD"].get<double>() - one.forces["CD"].get<double>()) <= 1e-13);
    CHECK(std::abs(r.forces["CM"].get<double>() - one.forces["CM"].get<double>()) <= 1e-13);
    REQUIRE(r.forces["span_loading"].size() == one.forces["span_loading"].size());
    for (std::size_t k = 0; k < one.forces["span_loading"].size(); ++k) {
      CHECK(r.forces["span_loading"][k]["layer"] == one.forces["span_loading"][k]["layer"]);
      CHECK(std::abs(r.forces["span_loading"][k]["cl"].get<double>() -
                     one.forces["span_loading"][k]["cl"].get<double>()) <= 1e-13);
    }
    CHECK(fs::exists(base / fmt::format("ranks{}", ranks) / "solution.vtu"));
  }
  // 20 iterations on 2 ranks, 20 more restarted on 3: where 40 on one rank end.
  const Run part = run_on(2, f, base / "restart", "--set cfd.solver.max_iterations=20");
  REQUIRE(part.code == 3);
  const Run rest = run_on(3, f, base / "restart", "--restart");
  REQUIRE(rest.code == 3);
  CHECK(rest.forces["iterations"] == 40);
  CHECK(max_state_difference(base / "serial", base / "restart", n) <= 1e-14);
  check_same_history(one, rest);
}

TEST_CASE("cfd-mpi: a wing with its tip on 2 and 3 ranks matches one rank" * doctest::test_suite("cfd-mpi")) {
  if (!cfd::parallel::built_with_mpi()) return aerobif_test::skip("built without MPI");  // ctest: Skipped
  const fs::path f = write_case("aerobif-test-mpi-wing.toml", kWing);
  const fs::path base = fs::temp_directory_path() / "aerobif-test-mpi-wing";
  fs::remove_all(base);
  fs::create_directories(base);
  const Run one = run_on(0, f, base / "serial");
  REQUIRE(one.code == 3);
  const std::int64_t n = one.forces["mesh"]["nodes"].get<std::int64_t>();
  for (int ranks : {2, 3}) {
    CAPTURE(ranks);
    const Run r = run_on(ranks, f, base / fmt::format("ranks{}", ranks));
    REQUIRE(r.code == 3);
    check_same_history(one, r);
    CHECK(max_state_difference(base / "serial", base / fmt::format("ranks{}", ranks), n) <= 1e-14);
    CHECK(std::abs(r.forces["CL"].get<double>() - one.forces["CL"].get<double>()) <= 1e-13);
    CHECK(r.forces["span_loading"].size() == one.forces["span_loading"].size());
  }
}

TEST_CASE("cfd-mpi: lu-sgs on 2 ranks reaches the one-rank forces to the convergence level" * doctest::test_suite("cfd-mpi")) {
  if (!cfd::parallel::built_with_mpi()) return aerobif_test::skip("built without MPI");  // ctest: Skipped
  const std::string args =
      "--set cfd.solver.scheme=\\\"lusgs\\\" --set cfd.solver.cfl=20 --set cfd.solver.lusgs_omega=1.1 "
      "--set cfd.flow.mach=0.5 --set cfd.solver.order=1 --set cfd.solver.residual_drop=1e-7 "
      "--set cfd.solver.max_iterations=6000";
  const auto [one, two] = one_and_two_ranks("aerobif-test-mpi-lusgs", args);
  // Both runs stop at a drop of 1e-7, reached along different paths (1 rank 2476 iterations,
  // 2 ranks 3177 measured), so they agree only as far as the iterates have converged: CL still
  // moves by 3.6e-4 between the drops 1e-6 and 1e-7 here (measured), and the measured gap is
  // 2.2e-5 in CL and 2e-7 in CD. The tolerances are those of the convergence, not round-off.
  CHECK(std::abs(two.forces["CL"].get<double>() - one.forces["CL"].get<double>()) <= 1e-4);
  CHECK(std::abs(two.forces["CD"].get<double>() - one.forces["CD"].get<double>()) <= 1e-5);
  MESSAGE(fmt::format("LU-SGS to 1e-7: {} iterations on 1 rank, {} on 2; CL {:.12f} vs {:.12f}",
                      one.forces["iterations"].get<int>(), two.forces["iterations"].get<int>(),
                      one.forces["CL"].get<double>(), two.forces["CL"].get<double>()));
}

TEST_CASE("cfd-mpi: the newton finish on 2 ranks converges to the one-rank solution" * doctest::test_suite("cfd-mpi")) {
  if (!cfd::parallel::built_with_mpi()) return aerobif_test::skip("built without MPI");  // ctest: Skipped
  // First order: no limiter, so one discrete solution whatever the path. Each rank's ILU(0) covers
  // its own layers (block Jacobi at the cut), so the Newton steps differ, but both runs go to a drop
  // of 1e-11 and must then agree far below the LU-SGS test above: to 1e-8 in CL and CD.
  const std::string args =
      "--set cfd.solver.scheme=\\\"lusgs\\\" --set cfd.solver.cfl=20 --set cfd.solver.lusgs_omega=1.1 "
      "--set cfd.flow.mach=0.5 --set cfd.solver.order=1 --set cfd.solver.residual_drop=1e-11 "
      "--set cfd.solver.newton_finish_drop=1e-3 --set cfd.solver.max_iterations=3000";
  const auto [one, two] = one_and_two_ranks("aerobif-test-mpi-newton", args);
  MESSAGE(fmt::format("Newton to 1e-11: {} iterations on 1 rank, {} on 2; CL {:.12f} vs {:.12f}",
                      one.forces["iterations"].get<int>(), two.forces["iterations"].get<int>(),
                      one.forces["CL"].get<double>(), two.forces["CL"].get<double>()));
  CHECK(one.forces["residual_drop"].get<double>() <= 1e-11);
  CHECK(two.forces["residual_drop"].get<double>() <= 1e-11);
  CHECK(std::abs(two.forces["CL"].get<double>() - one.forces["CL"].get<double>()) <= 1e-8);
  CHECK(std::abs(two.forces["CD"].get<double>() - one.forces["CD"].get<double>()) <= 1e-8);
}

TEST_CASE("cfd-mpi: more ranks than the layers allow is bad input" * doctest::test_suite("cfd-mpi")) {
  if (!cfd::parallel::built_with_mpi()) return aerobif_test::skip("built without MPI");  // ctest: Skipped
  const fs::path f = write_case("aerobif-test-mpi-few.toml", kSlab);
  const fs::path dir = fs::temp_directory_path() / "aerobif-test-mpi-few";
  fs::remove_all(dir);
  const Run r = run_on(4, f, dir);
  CAPTURE(r.err);
  CHECK(r.code == 2);
  // Our one line, from rank 0 only, wherever it is: Open MPI may print its own lines before it (an
  // hwloc warning where /sys is not mounted, as in many containers) and a note on the exit after it.
  const std::size_t at = r.err.find("at least 2");
  REQUIRE(at != std::string::npos);
  const std::size_t begin = r.err.rfind('\n', at) == std::string::npos ? 0 : r.err.rfind('\n', at) + 1;
  const std::string ours = r.err.substr(begin, r.err.find('\n', at) - begin);
  CHECK(ours.find("cfd.mesh") != std::string::npos);
  CHECK(r.err.find("at least 2", at + 1) == std::string::npos);  // not once per rank
}
