// The Newton–Krylov finish of the steady solver (cfd/solver/newton_step.cpp) and its parts:
// FGMRES against a dense solve, the block ILU(0) against the exact Jacobian on a graph where
// ILU(0) is exact (a chain), and the finish itself on the transonic NACA 0012, whose residual
// stalls under pseudo-time marching (cfd/README.md): it must fall to 1e-10, the state must be a
// root of the residual, and a restart inside the Newton phase must be bit for bit.
// Run: build/tests/test_cfd -ts=cfd-newton
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <fmt/core.h>

#include <cmath>
#include <memory>
#include <random>

#include "cfd/solver/block_ilu.hpp"
#include "cfd/solver/fgmres.hpp"
#include "cfd/solver/forces.hpp"
#include "cfd/solver/steady.hpp"
#include "slab_and_wing_meshes.hpp"
#include "tests/approx_rel.hpp"

using namespace cfd;
using solver::Conserved;

namespace {

/// A chain of n nodes (edges i - i+1) with skewed face areas and unit volumes, no boundary.
solver::Level chain_level(int n) {
  auto g = std::make_shared<solver::LevelGraph>();
  g->n_nodes = n;
  for (int i = 0; i + 1 < n; ++i) {
    g->edges.push_back({i, i + 1});
    g->edge_area.emplace_back(1.0 + 0.1 * i, 0.3 - 0.05 * i, 0.2);
  }
  g->volume.assign(n, 1.0);
  for (int i = 0; i < n; ++i) g->coordinates.emplace_back(double(i), 0.0, 0.0);
  return solver::Level(g, {}, {0, n});
}

}  // namespace

TEST_CASE("cfd-newton: fgmres solves a nonsymmetric system to its tolerance and exactly with a full basis" *
          doctest::test_suite("cfd-newton")) {
  const int n = 6, m = n * solver::n_vars;
  const solver::Level level = chain_level(n);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::MatrixXd a(m, m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) a(i, j) = (i == j ? 4.0 : 0.0) + 0.8 * u(rng);
  std::vector<Conserved> b(n), x(n);
  Eigen::VectorXd be(m);
  for (int i = 0; i < m; ++i) be(i) = b[i / 5][i % 5] = u(rng);
  const Eigen::VectorXd exact = a.partialPivLu().solve(be);
  auto flat = [](std::span<const Conserved> v) {
    Eigen::VectorXd f(v.size() * 5);
    for (std::size_t i = 0; i < v.size(); ++i)
      for (int k = 0; k < 5; ++k) f(5 * i + k) = v[i][k];
    return f;
  };
  const solver::NodeOperator apply_a = [&](std::span<const Conserved> v, std::span<Conserved> out) {
    const Eigen::VectorXd y = a * flat(v);
    for (int i = 0; i < m; ++i) out[i / 5][i % 5] = y(i);
  };
  // A diagonal preconditioner that is not the identity (the flexible variant must undo it).
  const solver::NodeOperator apply_m = [&](std::span<const Conserved> v, std::span<Conserved> out) {
    for (int i = 0; i < m; ++i) out[i / 5][i % 5] = v[i / 5][i % 5] / a(i, i);
  };
  solver::FgmresWorkspace ws;
  const solver::FgmresResult full = solver::fgmres(level, b, x, m, 1e-14, apply_a, apply_m, ws);
  CHECK((flat(x) - exact).norm() <= 1e-10 * exact.norm());
  CHECK(full.relative_residual <= 1e-12);

  const solver::FgmresResult loose = solver::fgmres(level, b, x, m, 1e-3, apply_a, apply_m, ws);
  const double true_residual = (a * flat(x) - be).norm() / be.norm();
  MESSAGE(fmt::format("tolerance 1e-3: {} iterations, estimate {:.2e}, true {:.2e}", loose.iterations,
                      loose.relative_residual, true_residual));
  CHECK(loose.iterations < m);
  CHECK(loose.relative_residual <= 1e-3);
  CHECK(true_residual == doctest::Approx(loose.relative_residual).epsilon(1e-6));  // the Arnoldi estimate is exact
}

TEST_CASE("cfd-newton: block ILU(0) inverts the first-order Jacobian exactly on a chain" *
          doctest::test_suite("cfd-newton")) {
  // On a chain the pattern of ILU(0) holds the whole LU (no fill-in), so (LU)^-1 (V/dt + J1) v = v
  // up to the one-sided differences of both sides (1e-7 steps: ~1e-6 relative).
  const int n = 12;
  const solver::Level level = chain_level(n);
  const solver::FreeStream inf{.mach = 0.7, .alpha_deg = 3};
  std::vector<Conserved> w(n);
  for (int i = 0; i < n; ++i) {
    solver::Primitive q = inf.primitive();
    q[0] *= 1 + 0.1 * std::sin(i), q[1] += 0.05 * std::cos(2 * i), q[4] *= 1 - 0.08 * std::sin(3 * i);
    w[i] = solver::to_conserved(q);
  }
  const solver::ResidualOptions first{.order = 1};
  std::vector<double> lambda;
  solver::spectral_radius(level, w, lambda);
  const double cfl = 50;
  solver::BlockIlu ilu(level);
  ilu.assemble_and_factor(level, w, lambda, cfl, inf, first.entropy_fix);

  std::vector<Conserved> v(n), wp(n), r0(n), r1(n), y(n), x(n);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 5; ++k) v[i][k] = std::cos(1.0 + i + 7 * k);
  solver::Workspace ws;
  solver::compute_residual(level, w, inf, first, ws, r0);
  const double eps = 1e-7;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 5; ++k) wp[i][k] = w[i][k] + eps * v[i][k];
  solver::compute_residual(level, wp, inf, first, ws, r1);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 5; ++k) y[i][k] = lambda[i] / cfl * v[i][k] + (r1[i][k] - r0[i][k]) / eps;
  ilu.solve(y, x);
  double err = 0, size = 0;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 5; ++k) err = std::max(err, std::abs(x[i][k] - v[i][k])), size = std::max(size, std::abs(v[i][k]));
  MESSAGE(fmt::format("max |M^-1 A v - v| / max |v| = {:.2e}", err / size));
  CHECK(err <= 1e-5 * size);
}

TEST_CASE("cfd-newton: the newton finish takes the transonic slab to 1e-10 where lu-sgs stalls and restarts bit for bit" *
          doctest::test_suite("cfd-newton")) {
  const mesh::EdgeMesh& m = cfd_test::coarse_slab().mesh;
  const solver::Level level(m);
  const solver::FreeStream inf{.mach = 0.8, .alpha_deg = 1.25};
  solver::SteadySettings st{.scheme = solver::TimeScheme::lusgs, .cfl = 20, .max_iterations = 4000,
                            .residual_drop = 1e-10, .lusgs_omega = 1.1};
  st.newton_finish_drop = 1e-4;  // at the limiter's freezing
  solver::SteadySolver s(level, inf, {}, st);
  s.initialise_free_stream();
  int switched = -1;
  solver::CheckpointData saved;            // 3 Newton steps in
  std::vector<Conserved> three_later;      // 3 more
  double drop_three_later = 0;
  while (!s.converged() && s.iteration() < st.max_iterations) {
    const solver::IterationReport rep = s.iterate();
    if (rep.newton && switched < 0) switched = rep.iteration;
    if (switched > 0 && rep.iteration == switched + 2) saved = s.checkpoint();
    if (switched > 0 && rep.iteration == switched + 5)
      three_later.assign(s.state().begin(), s.state().end()), drop_three_later = s.last_drop();
  }
  const solver::Forces f = solver::compute_forces(level, s.state(), inf, cfd_test::slab_ref);
  MESSAGE(fmt::format("Newton from iteration {}; drop {:.2e} after {} iterations ({:.0f} WU): CL {:.5f} CD {:.5f}",
                      switched, s.last_drop(), s.iteration(), s.work_units(), f.CL, f.CD));
  REQUIRE(switched > 0);
  CHECK(s.converged());
  CHECK(s.iteration() - switched < 150);

  // A root of the residual with the frozen limiter: recomputed from the final state alone (after
  // the last step, whose start the reported drop measures), the density residual is as small.
  solver::Workspace ws = s.workspace();
  std::vector<Conserved> r(m.n_nodes());
  solver::compute_residual(level, s.state(), inf, s.residual_options(), ws, r);
  double l2 = 0;
  for (int i = 0; i < m.n_nodes(); ++i) l2 += std::pow(r[i][0] / m.dual().volume[i], 2);
  CHECK(std::sqrt(l2 / m.n_nodes()) / s.first_residual() <= 1e-9);

  // A restart inside the Newton phase continues bit for bit.
  REQUIRE(saved.newton_finish);
  REQUIRE(!three_later.empty());
  solver::SteadySolver again(level, inf, {}, st);
  again.restore(saved);
  for (int k = 0; k < 3; ++k) again.iterate();
  double diff = 0;
  for (int i = 0; i < m.n_nodes(); ++i)
    for (int c = 0; c < solver::n_vars; ++c) diff = std::max(diff, std::abs(again.state()[i][c] - three_later[i][c]));
  CHECK(diff == 0.0);
  CHECK(again.last_drop() == drop_three_later);

  // Pseudo-time marching alone on the same mesh: the residual stalls, the forces are the same.
  st.newton_finish_drop = 0;
  solver::SteadySolver p(level, inf, {}, st);
  p.initialise_free_stream();
  while (p.iteration() < 2500) p.iterate();
  const solver::Forces fp = solver::compute_forces(level, p.state(), inf, cfd_test::slab_ref);
  MESSAGE(fmt::format("LU-SGS alone: drop {:.2e} after 2500 iterations, CL {:.6f} CD {:.6f} (Newton: CL {:.6f} CD {:.6f})",
                      p.last_drop(), fp.CL, fp.CD, f.CL, f.CD));
  CHECK(p.last_drop() > 1e-8);
  // The same forces as far as LU-SGS converges: it stalls near a drop of 2.5e-6, where its CL and CD
  // still differ from Newton's 1e-10 solution by 5.7e-4 and 1.2e-3 relative (measured: CL 0.33595 /
  // 0.33614, CD 0.02413 / 0.02410). Relative: Approx(fp.CD).epsilon(5e-2) allowed CD ±250 %.
  CHECK_REL(f.CL, fp.CL, 2e-3);
  CHECK_REL(f.CD, fp.CD, 5e-3);
}
