// Collocation of periodic orbits on closed-form cases: the Hopf normal form has the circular
// orbit r = √(−μ/σ), period 2π/ω, and Floquet multipliers 1 (trivial), exp(−2μT) (radial) and
// exp(−T) for the decoupled z' = −z.
#include <doctest/doctest.h>

#include <cont/po/periodic_problem.hpp>

#include "problems.hpp"
#include "tests/approx_rel.hpp"

using namespace cont;
using namespace cont::po;

namespace {
Orbit circle(double r, double omega, double mu, int N, int m, double distort) {
  Orbit o;
  o.mesh = uniform_mesh(N);
  o.m = m;
  o.U.resize(3, N * m + 1);
  for (int c = 0; c < N * m + 1; ++c) {
    const int j = std::min(c / m, N - 1);
    const double t = o.mesh[j] + (c - j * m) * (o.mesh[j + 1] - o.mesh[j]) / m;
    const double rr = r * (1.0 + distort * std::sin(4 * M_PI * t));
    o.U.col(c) << rr * std::cos(2 * M_PI * t), rr * std::sin(2 * M_PI * t), distort;
  }
  o.T = 2 * M_PI / omega * (1.0 + distort);
  o.p = mu;
  return o;
}
}  // namespace

TEST_CASE("collocation corrects a distorted guess onto the Hopf normal-form cycle") {
  testproblems::HopfNormalForm hnf;  // mu0 = 0.5, omega = 2, sigma = −1
  const double mu = 0.75, r = std::sqrt((mu - hnf.mu0) / -hnf.sigma);
  const int N = 20, m = 4;
  Vec params(1);
  params << mu;
  PeriodicProblem prob(wrap(hnf), params, 0, m);
  Orbit o = circle(r, hnf.omega, mu, N, m, 0.05);
  const Orbit reference = circle(r, hnf.omega, mu, N, m, 0.0);
  // Fix p with the plane p = mu: tangent (0, 0, 1).
  Orbit tangent = o;
  tangent.U.setZero();
  tangent.T = 0.0;
  tangent.p = 1.0;
  const CorrectorResult cr = prob.correct(o, reference, reference, tangent, {});
  REQUIRE(cr.converged);
  CHECK(o.p == doctest::Approx(mu).epsilon(1e-12));
  // Collocation at Gauss points is superconvergent at mesh points (order 2m): with N = 20 the
  // radius and period are exact to ~1e-12.
  CHECK(o.T == doctest::Approx(2 * M_PI / hnf.omega).epsilon(1e-10));
  for (int c = 0; c < o.nodes(); c += m) CHECK(o.U.col(c).head(2).norm() == doctest::Approx(r).epsilon(1e-9));
  Orbit t;
  FloquetResult fl;
  REQUIRE(prob.tangent_and_floquet(o, reference, tangent, t, fl));
  REQUIRE(fl.ok);
  CHECK(fl.trivial_error < 1e-8);
  const double T = o.T;
  std::vector<double> mods;
  for (int i = 0; i < fl.multipliers.size(); ++i) if (i != fl.trivial) mods.push_back(std::abs(fl.multipliers[i]));
  std::sort(mods.begin(), mods.end());
  MESSAGE("multipliers ", mods[0], " (exact ", std::exp(-T), "), ", mods[1], " (", std::exp(-2 * (mu - hnf.mu0) * T), ")");
  // Relative: exp(-T) = 0.043 here, where Approx(...).epsilon(1e-6) was 2.3e-5 relative.
  CHECK_REL(mods[0], std::exp(-T), 1e-6);
  CHECK_REL(mods[1], std::exp(-2 * (mu - hnf.mu0) * T), 1e-6);
}
