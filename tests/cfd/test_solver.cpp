// The steady Euler solver (cfd/solver): free-stream preservation, symmetry, NACA 0012 at M = 0.5
// and 0.8, restart, divergence and bad input. The default cases run on a coarse slab in seconds;
// the CI-size validations to a residual drop of 1e-8 are skipped here and run by ctest -L long.
// Run: build-cfd/tests/test_cfd -ts=cfd-solver       (long ones: -ts=cfd-solver-long --no-skip)
#include <doctest/doctest.h>

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cfd/mesh/wing_mesh.hpp"
#include "slab_and_wing_meshes.hpp"
#include "cfd/solver/forces.hpp"
#include "cfd/solver/output.hpp"
#include "cfd/solver/steady.hpp"

using namespace cfd;
using solver::Conserved;

namespace {

solver::SteadySettings lusgs(int max_iterations, double drop = 1e-8) {
  return {.scheme = solver::TimeScheme::lusgs, .cfl = 20, .max_iterations = max_iterations, .residual_drop = drop,
          .lusgs_omega = 1.1};
}

struct Run {
  solver::Forces forces;
  int iterations = 0;
  double drop = 1, seconds = 0;
};

Run solve(const mesh::EdgeMesh& m, solver::FreeStream inf, solver::SteadySettings st, solver::ResidualOptions ro = {}) {
  const solver::Level level(m);
  solver::SteadySolver s(level, inf, ro, st);
  s.initialise_free_stream();
  const auto t0 = std::chrono::steady_clock::now();
  while (!s.converged() && s.iteration() < st.max_iterations) s.iterate();
  Run r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.forces = solver::compute_forces(level, s.state(), inf, cfd_test::slab_ref);
  r.iterations = s.iteration();
  r.drop = s.last_drop();
  return r;
}

/// max_i |r_i| / (sum of |face area| around i): the residual relative to the fluxes it sums.
double relative_residual(const mesh::EdgeMesh& m, const solver::Level& level, std::span<const Conserved> w,
                         const solver::FreeStream& inf, const solver::ResidualOptions& ro) {
  solver::Workspace ws;
  std::vector<Conserved> r(m.n_nodes());
  solver::compute_residual(level, w, inf, ro, ws, r);
  std::vector<double> area(m.n_nodes(), 0.0);
  const auto edges = m.edges();
  for (std::size_t e = 0; e < edges.size(); ++e) {
    area[edges[e].n0] += m.edge_area(int(e)).norm();
    area[edges[e].n1] += m.edge_area(int(e)).norm();
  }
  double worst = 0;
  for (int i = 0; i < m.n_nodes(); ++i)
    for (double x : r[i]) worst = std::max(worst, std::abs(x) / area[i]);
  return worst;
}

}  // namespace

TEST_CASE("cfd-solver: free stream is preserved on the layered slab and wing" * doctest::test_suite("cfd-solver")) {
  // Walls treated as far field: a uniform flow is then the exact discrete solution, because every
  // dual control volume closes (sum of its face areas = 0) and the gradients of a uniform field vanish.
  const solver::FreeStream inf{.mach = 0.8, .alpha_deg = 1.25};
  const solver::BoundaryMap open{.wall = solver::BoundaryKind::far_field};
  for (const mesh::BuiltMesh* b : {&cfd_test::coarse_slab(), &cfd_test::small_wing()}) {
    const mesh::EdgeMesh& m = b->mesh;
    const solver::Level level(m, open);
    const std::vector<Conserved> w(m.n_nodes(), inf.conserved());
    for (int order : {1, 2}) {
      const double rel = relative_residual(m, level, w, inf, {.order = order});
      MESSAGE(fmt::format("{} nodes, order {}: max |r_i| / sum |s| = {:.2e}", m.n_nodes(), order, rel));
      CHECK(rel < 1e-13);
    }
    // Twenty implicit iterations keep it uniform to round-off.
    solver::SteadySolver s(level, inf, {}, lusgs(20));
    s.initialise_free_stream();
    for (int k = 0; k < 20; ++k) s.iterate();
    double dev = 0;
    const Conserved w0 = inf.conserved();
    for (const Conserved& wi : s.state())
      for (int c = 0; c < solver::n_vars; ++c) dev = std::max(dev, std::abs(wi[c] - w0[c]));
    MESSAGE(fmt::format("after 20 LU-SGS iterations: max |w - w_inf| = {:.2e}", dev));
    CHECK(dev < 1e-12);
  }
}

TEST_CASE("cfd-solver: NACA 0012 at zero incidence has zero lift and moment on the symmetric mesh" *
          doctest::test_suite("cfd-solver")) {
  // M = 0.8: shocks on both surfaces, limiter active. The mesh is mirror-symmetric to the last bit;
  // only the summation order differs between mirrored nodes, so CL and CM stay at round-off.
  // Explicit stages update every node from the old state alone, so the iterates stay symmetric
  // (the Gauss–Seidel sweeps of LU-SGS are symmetric only once converged).
  const Run r = solve(cfd_test::coarse_slab().mesh, {.mach = 0.8, .alpha_deg = 0},
                      {.scheme = solver::TimeScheme::rk5, .cfl = 2, .max_iterations = 300});
  MESSAGE(fmt::format("300 RK5 iterations: CL = {:.2e}, CM = {:.2e}, CD = {:.5f}", r.forces.CL, r.forces.CM, r.forces.CD));
  CHECK(std::abs(r.forces.CL) < 1e-11);
  CHECK(std::abs(r.forces.CM) < 1e-11);
  CHECK(r.forces.CD > 0.005);  // wave drag of the two shocks
}

TEST_CASE("cfd-solver: NACA 0012 at M 0.5 and 1.25 deg on the coarse slab" * doctest::test_suite("cfd-solver")) {
  // Quick check; the CI-size run to 1e-8 with the published band is the long test below.
  const Run r = solve(cfd_test::coarse_slab().mesh, {.mach = 0.5, .alpha_deg = 1.25}, lusgs(1500, 1e-6));
  MESSAGE(fmt::format("{} nodes: {} iterations ({:.1f} s) to a drop of {:.2e}: CL = {:.4f}, CD = {:.5f}, CM = {:.5f}",
                      cfd_test::coarse_slab().mesh.n_nodes(), r.iterations, r.seconds, r.drop, r.forces.CL, r.forces.CD,
                      r.forces.CM));
  CHECK(r.drop <= 1e-6);
  CHECK(r.forces.CL > 0.15);
  CHECK(r.forces.CL < 0.19);
  CHECK(std::abs(r.forces.CD) < 0.01);
}

TEST_CASE("cfd-solver: the JST flux keeps the free stream and zero lift at zero incidence" *
          doctest::test_suite("cfd-solver")) {
  const solver::ResidualOptions jst{.flux = solver::FluxScheme::jst};
  const solver::FreeStream inf{.mach = 0.8, .alpha_deg = 1.25};
  const solver::BoundaryMap open{.wall = solver::BoundaryKind::far_field};
  for (const mesh::BuiltMesh* b : {&cfd_test::coarse_slab(), &cfd_test::small_wing()}) {
    const solver::Level level(b->mesh, open);
    const std::vector<Conserved> w(b->mesh.n_nodes(), inf.conserved());
    // Uniform: the central flux sums to F . (closed faces) = 0 and every difference vanishes.
    const double rel = relative_residual(b->mesh, level, w, inf, jst);
    MESSAGE(fmt::format("JST, {} nodes: max |r_i| / sum |s| = {:.2e}", b->mesh.n_nodes(), rel));
    CHECK(rel < 1e-13);
  }
  // Symmetric mesh at zero incidence, shocks on both sides (the pressure switch on): CL = CM = 0
  // to round-off, as with Roe (explicit stages keep the iterates symmetric).
  const Run r = solve(cfd_test::coarse_slab().mesh, {.mach = 0.8, .alpha_deg = 0},
                      {.scheme = solver::TimeScheme::rk5, .cfl = 2, .max_iterations = 300}, jst);
  MESSAGE(fmt::format("JST, 300 RK5 iterations: CL = {:.2e}, CM = {:.2e}, CD = {:.5f}", r.forces.CL, r.forces.CM,
                      r.forces.CD));
  CHECK(std::abs(r.forces.CL) < 1e-11);
  CHECK(std::abs(r.forces.CM) < 1e-11);
  CHECK(r.forces.CD > 0.005);
}

TEST_CASE("cfd-solver: JST and Roe agree on NACA 0012 at M 0.5 on the coarse slab and JST has less numerical drag" *
          doctest::test_suite("cfd-solver")) {
  // Two independent discretisations of the same flow. JST needs more diagonal weight in LU-SGS
  // than Roe (omega 1.5 at CFL 10; omega 1.1 at CFL 20 does not converge). Measured on this slab:
  // see the messages; on the CI slab to 1e-8: JST CL 0.1759, CD -6e-6 in 5926 iterations
  // against Roe's 0.1734, 8.3e-4 (exact CD = 0: JST's central flux dissipates less).
  solver::SteadySettings st = lusgs(4000, 1e-7);
  st.lusgs_omega = 1.5;
  st.cfl = 10;
  const Run jst = solve(cfd_test::coarse_slab().mesh, {.mach = 0.5, .alpha_deg = 1.25}, st, {.flux = solver::FluxScheme::jst});
  const Run roe = solve(cfd_test::coarse_slab().mesh, {.mach = 0.5, .alpha_deg = 1.25}, lusgs(4000, 1e-7));
  MESSAGE(fmt::format("JST: {} iterations, CL {:.4f}, CD {:.5f}; Roe: {} iterations, CL {:.4f}, CD {:.5f}",
                      jst.iterations, jst.forces.CL, jst.forces.CD, roe.iterations, roe.forces.CL, roe.forces.CD));
  REQUIRE(jst.drop <= 1e-7);
  REQUIRE(roe.drop <= 1e-7);
  CHECK(jst.forces.CL > 0.15);
  CHECK(jst.forces.CL < 0.19);
  // Measured 0.0076 (4 % of CL) on these 5 430 nodes, 0.0025 on the CI slab: the two schemes'
  // truncation errors, shrinking with refinement.
  CHECK(std::abs(jst.forces.CL - roe.forces.CL) < 0.01);
  CHECK(std::abs(jst.forces.CD) < std::abs(roe.forces.CD));
}

TEST_CASE("cfd-solver: NACA 0012 at M 0.8 and 1.25 deg on the coarse slab has a lifting transonic solution" *
          doctest::test_suite("cfd-solver")) {
  // Quick check on 96 x 12 cells; the CI-size bands of targets.md are the long test below.
  const Run r = solve(cfd_test::coarse_slab().mesh, {.mach = 0.8, .alpha_deg = 1.25}, lusgs(2000, 1e-4));
  MESSAGE(fmt::format("{} iterations ({:.1f} s) to a drop of {:.2e}: CL = {:.4f}, CD = {:.5f}, CM = {:.5f}",
                      r.iterations, r.seconds, r.drop, r.forces.CL, r.forces.CD, r.forces.CM));
  CHECK(r.drop <= 1e-4);
  CHECK(r.forces.CL > 0.25);
  CHECK(r.forces.CL < 0.40);
  CHECK(r.forces.CD > 0.012);
  CHECK(r.forces.CD < 0.035);
}

TEST_CASE("cfd-solver: a stopped and restarted run ends where an uninterrupted one ends" *
          doctest::test_suite("cfd-solver")) {
  const mesh::EdgeMesh& m = cfd_test::coarse_slab().mesh;
  const solver::Level level(m);
  const solver::FreeStream inf{.mach = 0.8, .alpha_deg = 1.25};
  solver::SteadySettings st = lusgs(60);
  st.freeze_limiter_drop = 0.2;   // the limiter freezes before the checkpoint: its values travel with it
  solver::SteadySolver whole(level, inf, {}, st);
  whole.initialise_free_stream();
  for (int k = 0; k < 60; ++k) whole.iterate();
  REQUIRE(whole.workspace().limiter_frozen);

  const auto file = std::filesystem::temp_directory_path() / "aerobif-test-cfd-restart.bin";
  {
    solver::SteadySolver first(level, inf, {}, st);
    first.initialise_free_stream();
    for (int k = 0; k < 30; ++k) first.iterate();
    first.write_checkpoint(file);
  }
  solver::SteadySolver second(level, inf, {}, st);
  second.read_checkpoint(file);
  CHECK(second.iteration() == 30);
  for (int k = 0; k < 30; ++k) second.iterate();
  double diff = 0;
  for (int i = 0; i < m.n_nodes(); ++i)
    for (int c = 0; c < solver::n_vars; ++c) diff = std::max(diff, std::abs(second.state()[i][c] - whole.state()[i][c]));
  MESSAGE(fmt::format("max |w_restarted - w_uninterrupted| = {:.1e}", diff));
  CHECK(diff == 0.0);  // same operations in the same order: bit for bit
  CHECK(second.last_drop() == whole.last_drop());

  SUBCASE("a checkpoint of another mesh is refused") {
    solver::Level wing(cfd_test::small_wing().mesh);
    solver::SteadySolver other(wing, inf, {}, st);
    CHECK_THROWS_WITH_AS(other.read_checkpoint(file), doctest::Contains("nodes, the mesh has"), solver::CheckpointError);
  }
  SUBCASE("a file that is not a checkpoint is refused") {
    const auto junk = std::filesystem::temp_directory_path() / "aerobif-test-cfd-junk.bin";
    std::ofstream(junk) << "not a checkpoint\n";
    CHECK_THROWS_WITH_AS(second.read_checkpoint(junk), doctest::Contains("not an aerobif cfd checkpoint"),
                         solver::CheckpointError);
  }
}

TEST_CASE("cfd-solver: a diverging run names the iteration and node and keeps the last good state" *
          doctest::test_suite("cfd-solver")) {
  const mesh::EdgeMesh& m = cfd_test::coarse_slab().mesh;
  const solver::Level level(m);
  const solver::FreeStream inf{.mach = 0.8, .alpha_deg = 1.25};
  // Explicit Runge–Kutta far above its stability limit.
  solver::SteadySolver s(level, inf, {}, {.scheme = solver::TimeScheme::rk5, .cfl = 60, .max_iterations = 200});
  s.initialise_free_stream();
  bool diverged = false;
  try {
    while (s.iteration() < 200) s.iterate();
  } catch (const solver::DivergenceError& e) {
    diverged = true;
    MESSAGE(std::string(e.what()));
    CHECK(std::string(e.what()).find("diverged at iteration") != std::string::npos);
    CHECK(std::string(e.what()).find("node") != std::string::npos);
    CHECK(e.iteration == s.iteration() + 1);
    CHECK(e.node >= 0);
  }
  REQUIRE(diverged);
  for (const Conserved& w : s.state()) {
    REQUIRE(w[0] > 0);
    REQUIRE(solver::pressure(w) > 0);
  }
}

TEST_CASE("cfd-solver: surface Cp and the volume solution are written" * doctest::test_suite("cfd-solver")) {
  const mesh::EdgeMesh& m = cfd_test::coarse_slab().mesh;
  const solver::Level level(m);
  const solver::FreeStream inf{.mach = 0.5, .alpha_deg = 0};
  const std::vector<Conserved> w(m.n_nodes(), inf.conserved());
  const auto dir = std::filesystem::temp_directory_path() / "aerobif-test-cfd-output";
  std::filesystem::create_directories(dir);
  solver::write_surface_cp(dir / "surface_cp.csv", level, w, inf);
  solver::write_solution_vtu(dir / "solution.vtu", level, w, inf);
  std::ifstream cp(dir / "surface_cp.csv");
  std::string header;
  std::getline(cp, header);
  CHECK(header == "node,layer,x,y,z,cp");
  int rows = 0;
  for (std::string line; std::getline(cp, line);) ++rows;
  CHECK(rows == 2 * 96);  // the surface ring of both layers
  std::stringstream vtu;
  vtu << std::ifstream(dir / "solution.vtu").rdbuf();
  for (const char* name : {"\"density\"", "\"velocity\"", "\"pressure\"", "\"Mach\"", "\"Cp\""})
    CHECK(vtu.str().find(name) != std::string::npos);
}

// ---- long validation (ctest -L long; skipped in the default suite) ----

TEST_CASE("cfd-solver-long: NACA 0012 M 0.5 at 1.25 deg CI slab converges to 1e-8 with CL in the published band" *
          doctest::test_suite("cfd-solver-long") * doctest::skip()) {
  const Run r = solve(cfd_test::ci_slab().mesh, {.mach = 0.5, .alpha_deg = 1.25}, lusgs(20000));
  MESSAGE(fmt::format("{} iterations ({:.1f} s) to a drop of {:.2e}: CL = {:.5f}, CD = {:.5f}, CM = {:.5f}",
                      r.iterations, r.seconds, r.drop, r.forces.CL, r.forces.CD, r.forces.CM));
  CHECK(r.drop <= 1e-8);
  CHECK(r.forces.CL >= 0.17);
  CHECK(r.forces.CL <= 0.18);
}

TEST_CASE("cfd-solver-long: NACA 0012 M 0.8 at 1.25 deg CI slab converges to 1e-8 with CL and CD in the targets bands" *
          doctest::test_suite("cfd-solver-long") * doctest::skip()) {
  // LU-SGS alone stalls between 1e-6 and 1e-5 here; the Newton finish from the limiter's freezing
  // takes it to 1e-8 (cfd/README.md).
  solver::SteadySettings st = lusgs(8000);
  st.newton_finish_drop = 1e-4;
  const Run r = solve(cfd_test::ci_slab().mesh, {.mach = 0.8, .alpha_deg = 1.25}, st);
  MESSAGE(fmt::format("{} iterations ({:.1f} s) to a drop of {:.2e}: CL = {:.5f}, CD = {:.5f}, CM = {:.5f}",
                      r.iterations, r.seconds, r.drop, r.forces.CL, r.forces.CD, r.forces.CM));
  CHECK(r.drop <= 1e-8);
  CHECK(r.forces.CL >= 0.32);
  CHECK(r.forces.CL <= 0.37);
  CHECK(r.forces.CD >= 0.019);
  CHECK(r.forces.CD <= 0.026);
}
