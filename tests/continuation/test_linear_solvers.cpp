// The two linear-algebra routes of collocation (condensation + sparse LU of the mesh-point
// system, or one sparse LU of the whole uncondensed system) solve the same equations: their
// Newton corrections and their branches agree to round-off (checked at 1e-9 relative).
#include <doctest/doctest.h>

#include <cont/equilibrium_run.hpp>
#include <cont/po/periodic_continuer.hpp>

#include "problems.hpp"

using namespace cont;
using namespace cont::po;

namespace {
/// The Hopf normal form (μ0 = 0.5, ω = 2, σ = −1) with z' = −z + x²: ∂f_z/∂x = 2x is zero at
/// the equilibrium and not on the cycle, so the sparse route's pattern must grow between solves.
struct DrivenNormalForm {
  std::vector<std::string> names{"mu"};
  int dim() const { return 3; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const double x = u[0], y = u[1], r2 = x * x + y * y, m = p[0] - 0.5;
    f << m * x - 2 * y - x * r2, 2 * x + m * y - y * r2, -u[2] + x * x;
  }
  void jacobian(CVecRef u, CVecRef p, MatRef J) const {
    const double x = u[0], y = u[1], r2 = x * x + y * y, m = p[0] - 0.5;
    J << m - r2 - 2 * x * x, -2 - 2 * x * y, 0, 2 - 2 * x * y, m - r2 - 2 * y * y, 0, 2 * x, 0, -1;
  }
};

/// A distorted, not quite periodic cycle of radius ~ r (its last node is off by 1e-3).
Orbit guess(double r, int ntst, int m) {
  Orbit o;
  o.mesh = uniform_mesh(ntst);
  o.m = m;
  o.U.resize(3, o.intervals() * m + 1);
  for (int c = 0; c < o.nodes(); ++c) {
    const double t = double(c) / (o.nodes() - 1), a = 2 * M_PI * t;
    o.U.col(c) << r * (1 + 0.1 * std::sin(2 * a)) * std::cos(a), r * std::sin(a), 0.2 * r * std::cos(a);
  }
  o.U.col(o.nodes() - 1).array() += 1e-3;
  o.T = 3.0;
  o.p = 0.5 + r * r;
  return o;
}

/// One Newton correction at o by both routes, with a phase row against `ref` and a
/// pseudo-arclength row along (o, T, p) itself: the relative difference max|Δ1 − Δ2| / max|Δ1|.
double correction_difference(const PeriodicProblem& prob, const Orbit& o, const Orbit& ref,
                             CondensedSolver& cs, SparseLuSolver& ss) {
  const int n = prob.n(), m = o.m;
  const auto blocks = prob.linearize(o);
  const Vec per = -(o.U.col(0) - o.U.col(o.nodes() - 1));
  BorderRow phase;
  phase.W = integral_weights(o, prob.scheme(), derivative_at_gauss_points(ref, prob.scheme()));
  phase.rhs = -(phase.W.array() * o.U.array()).sum();
  BorderRow palc;
  palc.W = integral_weights(o, prob.scheme(), at_gauss_points(o, prob.scheme()));
  palc.wT = o.T;
  palc.wp = o.p;
  palc.rhs = 0.01;
  const Vec d1 = cs.solve(condense(blocks, n, m), per, phase, palc, n, m);
  const Vec d2 = ss.solve(blocks, per, phase, palc, n, m);
  REQUIRE(d1.size() == o.size());
  REQUIRE(d2.size() == o.size());
  CHECK(d1.lpNorm<Eigen::Infinity>() > 1e-3);  // a real correction, not a converged orbit
  return (d1 - d2).lpNorm<Eigen::Infinity>() / d1.lpNorm<Eigen::Infinity>();
}

PeriodicBranch lco_branch(LinearSolver route) {
  auto sys = wrap(DrivenNormalForm{});
  Vec params(1);
  params << 0.0;
  Settings s;
  s.p_min = 0.0;
  s.p_max = 1.5;
  EquilibriumProblem eq(sys, params, 0);
  Labeler labels;
  const auto run = run_equilibria(eq, s, labels, start_from_guess(eq, Vec::Zero(3), s));
  const SpecialPoint& hb = *run.branches[0].special_points(PointType::HB).at(0);
  PeriodicSettings ps;
  ps.ntst = 20;
  ps.ds = 0.05;
  ps.p_min = 0.0;
  ps.p_max = 1.5;
  ps.at = {1.0};
  ps.corrector.linear_solver = route;
  PeriodicProblem prob(sys, params, 0, ps.ncol);
  PeriodicContinuer pc(prob, ps, labels,
                       start_from_hopf(prob, hb.point.u, hb.point.p, hb.omega, hb.critical_vectors.col(0), ps, hb.label),
                       2);
  while (pc.advance()) {
  }
  return std::move(pc).take_branch();
}
}  // namespace

TEST_CASE("full sparse LU and condensation give the same Newton correction") {
  const int m = 4;
  PeriodicProblem prob(wrap(DrivenNormalForm{}), Vec::Zero(1), 0, m);
  CondensedSolver cs;
  SparseLuSolver ss;
  SUBCASE("at a constant orbit with x = 0 and then on a cycle (the sparse pattern grows)") {
    const Orbit cycle = guess(0.7, 12, m);
    Orbit flat = cycle;
    flat.U.setZero();
    flat.U.row(1).setConstant(0.3);  // x = 0 everywhere: the entry 2x of the Jacobian is zero
    CHECK(correction_difference(prob, flat, cycle, cs, ss) < 1e-9);
    const long before = ss.matrix_nonzeros();
    CHECK(correction_difference(prob, cycle, cycle, cs, ss) < 1e-9);
    CHECK(ss.matrix_nonzeros() > before);
  }
  SUBCASE("on a non-uniform mesh with ncol 2") {
    PeriodicProblem prob2(wrap(DrivenNormalForm{}), Vec::Zero(1), 0, 2);
    Orbit o = guess(0.5, 9, 2);
    o.mesh = o.mesh.array().square();  // intervals from h/9² to ~2h
    CHECK(correction_difference(prob2, o, o, cs, ss) < 1e-9);
  }
}

TEST_CASE("full sparse LU and condensation give the same LCO branch and timings") {
  const PeriodicBranch a = lco_branch(LinearSolver::condensed);
  const PeriodicBranch b = lco_branch(LinearSolver::sparse_lu);
  REQUIRE(a.points.size() == b.points.size());
  REQUIRE(a.points.size() > 10);
  REQUIRE(a.special.size() == b.special.size());
  for (std::size_t i = 0; i < a.special.size(); ++i) CHECK(a.special[i].label == b.special[i].label);
  double worst = 0.0;
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const Orbit &x = a.points[i].orbit, &y = b.points[i].orbit;
    REQUIRE(x.nodes() == y.nodes());
    worst = std::max({worst, std::abs(x.p - y.p) / std::max(1.0, std::abs(x.p)), std::abs(x.T - y.T) / x.T,
                      (x.U - y.U).lpNorm<Eigen::Infinity>() / std::max(1.0, x.U.lpNorm<Eigen::Infinity>())});
    CHECK(a.points[i].stable == b.points[i].stable);
  }
  CHECK(worst < 1e-9);
  SUBCASE("the timing split adds up") {
    for (const PeriodicTimings& t : {a.timings, b.timings}) {
      CHECK(t.total > 0.0);
      CHECK(t.jacobian > 0.0);
      CHECK(t.solve > 0.0);
      CHECK(t.floquet > 0.0);
      CHECK(t.mesh > 0.0);
      CHECK(t.rest() >= 0.0);
      CHECK(t.locate <= t.total);
      CHECK(t.linear_solves > t.newton_iterations);  // one more per point: the tangent
      CHECK(t.floquet_computations >= static_cast<long>(a.points.size()) - 1);
    }
  }
}
