// Equilibrium continuation on closed-form problems: every special point has an exact location.
// Tolerance: mission.md requires |Δp| ≤ 1e-6·max(1, |p|) at default settings; the location
// tolerance (1e-11 in arclength) leaves orders of magnitude of margin, so we check 1e-8.
#include <doctest/doctest.h>

#include <cont/equilibrium_run.hpp>

#include "problems.hpp"

using namespace cont;

namespace {
EquilibriumRun run_model(std::shared_ptr<System> sys, Vec params, int free, Vec guess,
                         Settings s) {
  EquilibriumProblem prob(sys, params, free);
  Labeler labels;
  BranchStart start = start_from_guess(prob, guess, s);
  return run_equilibria(prob, s, labels, start);
}
std::vector<const SpecialPoint*> all_of(const EquilibriumRun& r, PointType t) {
  std::vector<const SpecialPoint*> out;
  for (const auto& b : r.branches)
    for (const auto* sp : b.special_points(t)) out.push_back(sp);
  return out;
}
}  // namespace

TEST_CASE("fold of -p - x^2 is located at p = 0 and stability flips there") {
  // Start on the unstable branch x = −1 at p = −1; the run follows it to the fold and back
  // down the stable branch x = +1 to p = −1.
  Settings s;
  s.p_min = -1.0;
  s.p_max = 1.0;
  Vec params(1);
  params << -1.0;
  auto r = run_model(wrap(testproblems::Fold{}), params, 0, Vec::Constant(1, -1.0), s);
  auto folds = all_of(r, PointType::LP);
  REQUIRE(folds.size() == 1);
  CHECK(std::abs(folds[0]->point.p) < 1e-8);
  CHECK(std::abs(folds[0]->point.u[0]) < 1e-4);
  CHECK(folds[0]->located == Located::converged);
  const auto& pts = r.branches[0].points;
  CHECK(!pts[folds[0]->row - 1].stable);
  CHECK(pts[folds[0]->row + 1].stable);
  auto eps = all_of(r, PointType::EP);
  REQUIRE(eps.size() == 1);
  CHECK(eps[0]->point.p == doctest::Approx(-1.0).epsilon(1e-9));
  CHECK(eps[0]->point.u[0] == doctest::Approx(1.0).epsilon(1e-8));
}

TEST_CASE("transcritical branch point at (0 - 0) with switching onto x = p") {
  Settings s;
  s.p_min = -1.0;
  s.p_max = 1.0;
  s.ds = 0.05;
  Vec params(1);
  params << -1.0;
  auto r = run_model(wrap(testproblems::Transcritical{}), params, 0, Vec::Constant(1, 0.0), s);
  auto bps = all_of(r, PointType::BP);
  REQUIRE(bps.size() >= 1);
  CHECK(std::abs(bps[0]->point.p) < 1e-8);
  CHECK(std::abs(bps[0]->point.u[0]) < 1e-8);
  CHECK(bps[0]->located == Located::converged);
  // Branch 1 is x = 0; branches 2 and 3 leave the BP along x = p in both directions.
  REQUIRE(r.branches.size() == 3);
  for (int k = 1; k <= 2; ++k) {
    const Branch& b = r.branches[k];
    CHECK(b.from == "BP1");
    for (const Point& pt : b.points) CHECK(pt.u[0] == doctest::Approx(pt.p).epsilon(1e-8));
    CHECK(std::abs(b.points.back().p) == doctest::Approx(1.0).epsilon(1e-9));
  }
  // Exchange of stability: x = 0 is stable for p < 0, x = p stable for p > 0.
  CHECK(r.branches[0].points.front().stable);
  CHECK(!r.branches[0].points.back().stable);
  for (int k = 1; k <= 2; ++k) {
    const Point& end = r.branches[k].points.back();
    CHECK(end.stable == (end.p > 0));
  }
}

TEST_CASE("pitchfork at p = 0.3: both symmetric branches x = ±sqrt(p - 0.3) are followed once") {
  Settings s;
  s.p_min = 0.0;
  s.p_max = 1.0;
  s.ds = 0.02;
  Vec params(1);
  params << 0.0;
  auto r = run_model(wrap(testproblems::Pitchfork{}), params, 0, Vec::Zero(2), s);
  auto bps = all_of(r, PointType::BP);
  REQUIRE(bps.size() == 1);  // the emanating branches do not re-detect or re-follow BP1
  CHECK(bps[0]->point.p == doctest::Approx(0.3).epsilon(1e-8));
  REQUIRE(r.branches.size() == 3);
  int plus = 0, minus = 0;
  for (int k = 1; k <= 2; ++k) {
    const Branch& b = r.branches[k];
    CHECK(b.from == "BP1");
    const Point& end = b.points.back();
    CHECK(end.p == doctest::Approx(1.0).epsilon(1e-9));
    CHECK(std::abs(end.u[0]) == doctest::Approx(std::sqrt(0.7)).epsilon(1e-8));
    CHECK(end.stable);
    (end.u[0] > 0 ? plus : minus)++;
  }
  CHECK(plus == 1);
  CHECK(minus == 1);
  CHECK(!r.branches[0].points.back().stable);  // the trivial branch loses stability at the BP
}

TEST_CASE("Hopf normal form: HB at mu0 with omega and l1 = 2 sigma / omega") {
  for (double sigma : {-1.0, 0.5}) {
    CAPTURE(sigma);
    testproblems::HopfNormalForm hnf;
    hnf.sigma = sigma;
    Settings s;
    s.p_min = 0.0;
    s.p_max = 1.0;
    Vec params(1);
    params << 0.0;
    auto r = run_model(wrap(hnf), params, 0, Vec::Zero(3), s);
    auto hbs = all_of(r, PointType::HB);
    REQUIRE(hbs.size() == 1);
    CHECK(hbs[0]->label == "HB1");
    CHECK(hbs[0]->point.p == doctest::Approx(hnf.mu0).epsilon(1e-8));
    CHECK(hbs[0]->omega == doctest::Approx(hnf.omega).epsilon(1e-8));
    // l1 from finite-difference second/third derivatives (this model gives none): the FD error of
    // the ε^(1/5) third-difference stencil is ~1e-6 relative; check 1e-4.
    CHECK(hbs[0]->first_lyapunov == doctest::Approx(2 * sigma / hnf.omega).epsilon(1e-4));
    CHECK(hbs[0]->criticality == (sigma < 0 ? "supercritical" : "subcritical"));
    CHECK(hbs[0]->located == Located::converged);
  }
}

TEST_CASE("Brusselator: Hopf at b = 1 + a^2 with omega = a - exact derivatives give l1") {
  for (double a : {1.0, 2.0}) {
    CAPTURE(a);
    Settings s;
    s.p_min = 1.0;
    s.p_max = 3.0 + a * a;
    Vec params(2);
    params << a, 1.0;
    Vec guess(2);
    guess << a, 1.0 / a;
    auto sys = wrap(testproblems::Brusselator{});
    auto r = run_model(sys, params, 1, guess, s);
    auto hbs = all_of(r, PointType::HB);
    REQUIRE(hbs.size() == 1);
    const double b0 = 1 + a * a;
    CHECK(std::abs(hbs[0]->point.p - b0) <= 1e-8 * b0);
    CHECK(hbs[0]->omega == doctest::Approx(a).epsilon(1e-8));
    // Closed form of l1 for the Brusselator in Kuznetsov's normalisation: derived by hand from
    // the formula with q, p in closed form (see below), l1 = −(2 + a²)/(2a(1 + a²))·|q_x|²·…
    // Independent check instead: the same l1 from finite-difference B and C (System defaults)
    // must agree with the exact ones to the FD accuracy.
    struct NoDerivs {
      std::vector<std::string> names{"a", "b"};
      int dim() const { return 2; }
      const std::vector<std::string>& param_names() const { return names; }
      void rhs(CVecRef u, CVecRef p, VecRef f) const { testproblems::Brusselator{}.rhs(u, p, f); }
    };
    EquilibriumProblem prob_fd(wrap(NoDerivs{}), params, 1);
    SpecialPoint sp = *hbs[0];
    annotate_hopf(prob_fd, sp);
    CHECK(sp.first_lyapunov == doctest::Approx(hbs[0]->first_lyapunov).epsilon(1e-4));
    CHECK(hbs[0]->first_lyapunov < 0);  // the Brusselator's Hopf bifurcation is supercritical
  }
}

TEST_CASE("three states with two Hopf points at mu = 1 and mu = 3") {
  Settings s;
  s.p_min = 0.0;
  s.p_max = 4.0;
  Vec params(1);
  params << 0.0;
  auto r = run_model(wrap(testproblems::TwoHopf{}), params, 0, Vec::Zero(3), s);
  auto hbs = all_of(r, PointType::HB);
  REQUIRE(hbs.size() == 2);
  CHECK(hbs[0]->label == "HB1");
  CHECK(hbs[1]->label == "HB2");
  CHECK(hbs[0]->point.p == doctest::Approx(1.0).epsilon(1e-8));
  CHECK(hbs[1]->point.p == doctest::Approx(3.0).epsilon(1e-8));
  CHECK(hbs[0]->omega == doctest::Approx(1.5).epsilon(1e-8));
  CHECK(hbs[1]->omega == doctest::Approx(2.5).epsilon(1e-8));
  // The slaved z' = −z + x² adds B ≠ 0: l1 = 2σ/ω − (contribution of B). For z = x² slaved with
  // rate 1 the B-terms do not enter f_x, f_y (z does not feed back), so l1 stays 2σ/ω.
  CHECK(hbs[0]->first_lyapunov == doctest::Approx(-2.0 / 1.5).epsilon(1e-4));
  CHECK(hbs[1]->first_lyapunov == doctest::Approx(-2.0 / 2.5).epsilon(1e-4));
  const auto& pts = r.branches[0].points;
  CHECK(pts[hbs[0]->row + 1].n_unstable == 2);
  CHECK(pts[hbs[1]->row + 1].n_unstable == 0);
}

TEST_CASE("user points UZ at listed parameter values") {
  Settings s;
  s.p_min = 0.0;
  s.p_max = 1.0;
  s.at = {0.25, 0.6};
  Vec params(1);
  params << 0.0;
  auto r = run_model(wrap(testproblems::Pitchfork{}), params, 0, Vec::Zero(2), s);
  auto uz = r.branches[0].special_points(PointType::UZ);
  REQUIRE(uz.size() == 2);
  CHECK(uz[0]->point.p == doctest::Approx(0.25).epsilon(1e-10));
  CHECK(uz[1]->point.p == doctest::Approx(0.6).epsilon(1e-10));
  CHECK(uz[0]->label == "UZ1");
}

TEST_CASE("a start where Newton fails and a singular start Jacobian are StartErrors") {
  Settings s;
  Vec params(1);
  params << 1.0;  // −p − x² = 0 has no real root at p = 1
  EquilibriumProblem prob(wrap(testproblems::Fold{}), params, 0);
  CHECK_THROWS_AS(start_from_guess(prob, Vec::Constant(1, 0.5), s), StartError);
  params << 0.0;  // the fold itself: f_x = 0
  EquilibriumProblem prob0(wrap(testproblems::Fold{}), params, 0);
  CHECK_THROWS_AS(start_from_guess(prob0, Vec::Constant(1, 0.0), s), StartError);
}

TEST_CASE("a neutral saddle is not reported as a Hopf point") {
  Settings s;
  s.p_min = 0.0;
  s.p_max = 1.0;
  Vec params(1);
  params << 0.0;
  auto r = run_model(wrap(testproblems::NeutralSaddle{}), params, 0, Vec::Zero(2), s);
  CHECK(all_of(r, PointType::HB).empty());
  for (const Point& pt : r.branches[0].points) CHECK(pt.n_unstable == 1);
}

TEST_CASE("a Hopf crossing hidden behind a weakly damped pair is found at default settings") {
  Settings s;
  s.p_min = 0.0;
  s.p_max = 1.0;
  s.ds = 0.1;
  s.ds_max = 0.1;  // steps of 0.1: just past the crossing Re λ = 0.05 ≫ 1e-4
  Vec params(1);
  params << 0.0;
  auto r = run_model(wrap(testproblems::HiddenHopf{}), params, 0, Vec::Zero(4), s);
  auto hbs = all_of(r, PointType::HB);
  REQUIRE(hbs.size() == 1);
  CHECK(hbs[0]->point.p == doctest::Approx(0.5).epsilon(1e-8));
  CHECK(hbs[0]->omega == doctest::Approx(2.0).epsilon(1e-8));
}
