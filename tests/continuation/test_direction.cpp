// Continuation downwards (AUTO's DS < 0): start_from_guess orients the start's tangent towards
// decreasing p when Settings::ds < 0, and a run from the top of the range finds the same special
// points as one from the bottom, located to the same tolerance.
#include <doctest/doctest.h>

#include <cont/equilibrium_run.hpp>

#include "problems.hpp"
#include "tests/approx_rel.hpp"

using namespace cont;

namespace {
EquilibriumRun run_from(std::shared_ptr<System> sys, Vec params, int free, Vec guess, Settings s) {
  EquilibriumProblem prob(sys, params, free);
  Labeler labels;
  return run_equilibria(prob, s, labels, start_from_guess(prob, guess, s));
}
const SpecialPoint* first_of(const EquilibriumRun& r, PointType t) {
  for (const auto& b : r.branches)
    for (const auto* sp : b.special_points(t)) return sp;
  return nullptr;
}
}  // namespace

TEST_CASE("a negative ds points the start's tangent towards decreasing p with step size |ds|") {
  Vec params(2);
  params << 1.0, 3.0;  // Brusselator a = 1, b = 3: equilibrium (1, 3)
  EquilibriumProblem prob(wrap(testproblems::Brusselator{}), params, 1);
  Settings s;
  s.ds = -0.02;
  const BranchStart down = start_from_guess(prob, Vec::Constant(2, 1.0), s);
  CHECK(down.t[prob.n()] < 0);
  CHECK(down.y[prob.n()] == 3.0);
  s.ds = 0.02;
  const BranchStart up = start_from_guess(prob, Vec::Constant(2, 1.0), s);
  CHECK(up.t[prob.n()] > 0);
  CHECK((up.t + down.t).norm() < 1e-12);  // the same tangent, turned round
}

TEST_CASE("Brusselator down from b = 3 finds the HB at b = 2 as up from b = 1 and ends at the bottom") {
  Settings s;
  s.p_min = 1.0;
  s.p_max = 3.0;
  s.ds = 0.02;
  s.ds_max = 0.1;
  Vec lo(2), hi(2);
  lo << 1.0, 1.0;
  hi << 1.0, 3.0;
  const auto up = run_from(wrap(testproblems::Brusselator{}), lo, 1, Vec::Constant(2, 1.0), s);
  s.ds = -0.02;
  const auto down = run_from(wrap(testproblems::Brusselator{}), hi, 1, Vec::Constant(2, 1.0), s);
  const SpecialPoint* hb_up = first_of(up, PointType::HB);
  const SpecialPoint* hb_down = first_of(down, PointType::HB);
  REQUIRE(hb_up);
  REQUIRE(hb_down);
  // Hopf at b = 1 + a² = 2 with ω = a = 1; the mission tolerance is |Δp| ≤ 1e-6·max(1, |p|).
  CHECK(std::abs(hb_down->point.p - 2.0) <= 1e-6 * 2.0);
  CHECK(std::abs(hb_down->point.p - hb_up->point.p) <= 1e-6 * 2.0);
  CHECK_REL(hb_down->omega, 1.0, 1e-8);
  CHECK(hb_down->located == Located::converged);
  const auto& pts = down.branches[0].points;
  CHECK(pts.front().p == 3.0);
  CHECK(!pts.front().stable);  // b > 2: unstable focus
  const SpecialPoint* ep = first_of(down, PointType::EP);
  REQUIRE(ep);
  CHECK_REL(ep->point.p, 1.0, 1e-9);
  CHECK(pts.back().stable);
}

TEST_CASE("pitchfork down from p = 1 finds the BP at p = c and both emanating branches") {
  Settings s;
  s.p_min = -1.0;
  s.p_max = 1.0;
  s.ds = -0.05;
  Vec params(1);
  params << 1.0;
  const auto down = run_from(wrap(testproblems::Pitchfork{}), params, 0, Vec::Zero(2), s);
  const SpecialPoint* bp = first_of(down, PointType::BP);
  REQUIRE(bp);
  CHECK(std::abs(bp->point.p - testproblems::Pitchfork{}.c) <= 1e-8);
  CHECK(down.branches.size() == 3);  // the trivial branch and x = ±√(p − c)
}
