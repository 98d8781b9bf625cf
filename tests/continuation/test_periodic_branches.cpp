// Periodic-orbit continuation on closed-form cases. Mission tolerance on periodic branches:
// |Δp| ≤ 1e-5·max(1, |p|); the trivial Floquet multiplier within 1e-6 of 1.
#include <doctest/doctest.h>

#include <algorithm>

#include <cont/equilibrium_run.hpp>
#include <cont/po/period_doubling.hpp>
#include <cont/po/periodic_continuer.hpp>

#include "problems.hpp"

using namespace cont;
using namespace cont::po;

namespace {
/// A start on the circle (x, y) = r(cos 2πt, sin 2πt) in the first two of n states (the rest 0),
/// period T at p = 0, stepping towards increasing p.
PeriodicStart circle_start(int n, const PeriodicSettings& ps, double r, double T) {
  PeriodicStart st;
  st.orbit.mesh = uniform_mesh(ps.ntst);
  st.orbit.m = ps.ncol;
  st.orbit.U = Mat::Zero(n, ps.ntst * ps.ncol + 1);
  for (int c = 0; c < st.orbit.nodes(); ++c) {
    const double t = double(c) / (st.orbit.nodes() - 1);
    st.orbit.U(0, c) = r * std::cos(2 * M_PI * t);
    st.orbit.U(1, c) = r * std::sin(2 * M_PI * t);
  }
  st.orbit.T = T;
  st.orbit.p = 0.0;
  st.tangent = st.orbit;
  st.tangent.U.setZero();
  st.tangent.T = 0.0;
  st.tangent.p = 1.0;
  st.reference = st.orbit;
  st.from = "start";
  return st;
}

PeriodicBranch lco_from_first_hopf(std::shared_ptr<System> sys, Vec params, Vec guess, double lo,
                                   double hi, PeriodicSettings ps, Labeler& labels) {
  Settings s;
  s.p_min = lo;
  s.p_max = hi;
  EquilibriumProblem eq(sys, params, 0);
  const auto run = run_equilibria(eq, s, labels, start_from_guess(eq, guess, s));
  const auto hbs = run.branches[0].special_points(PointType::HB);
  REQUIRE(!hbs.empty());
  const SpecialPoint& hb = *hbs[0];
  PeriodicProblem prob(sys, params, 0, ps.ncol);
  ps.p_min = lo;
  ps.p_max = hi;
  PeriodicContinuer run_po(prob, ps, labels,
                           start_from_hopf(prob, hb.point.u, hb.point.p, hb.omega,
                                           hb.critical_vectors.col(0), ps, hb.label),
                           2);
  while (run_po.advance()) {
  }
  return std::move(run_po).take_branch();
}
}  // namespace

TEST_CASE("supercritical Hopf normal form: the LCO branch r = sqrt(mu - mu0) is stable") {
  testproblems::HopfNormalForm hnf;  // μ0 = 0.5, ω = 2, σ = −1
  Vec params(1);
  params << 0.0;
  Labeler labels;
  PeriodicSettings ps;
  ps.ntst = 20;
  ps.ds = 0.05;
  const PeriodicBranch br = lco_from_first_hopf(wrap(hnf), params, Vec::Zero(3), 0.0, 1.0, ps, labels);
  CHECK(br.from == "HB1");
  REQUIRE(br.points.size() > 5);
  CHECK(br.complete);
  CHECK(br.points.back().orbit.p == doctest::Approx(1.0).epsilon(1e-9));  // EP at the bound
  for (std::size_t i = 1; i < br.points.size(); ++i) {
    const Orbit& o = br.points[i].orbit;
    const double r = std::sqrt(o.p - hnf.mu0);
    CHECK(o.U.col(0).head(2).norm() == doctest::Approx(r).epsilon(1e-8));
    CHECK(o.T == doctest::Approx(M_PI).epsilon(1e-9));
    CHECK(br.points[i].stable);
    CHECK(br.points[i].floquet.trivial_error < 1e-6);
  }
}

TEST_CASE("Bautin normal form: subcritical cycles fold (LPC) at mu = -1/4 and become stable") {
  Vec params(1);
  params << -1.0;
  Labeler labels;
  PeriodicSettings ps;
  ps.ntst = 20;
  ps.ds = 0.05;
  const PeriodicBranch br = lco_from_first_hopf(wrap(testproblems::Bautin{}), params, Vec::Zero(2), -1.0, 1.0, ps, labels);
  std::vector<const PeriodicSpecialPoint*> lpc;
  for (const auto& sp : br.special)
    if (sp.type == PointType::LPC) lpc.push_back(&sp);
  REQUIRE(lpc.size() == 1);
  CHECK(lpc[0]->label == "LPC1");
  CHECK(lpc[0]->point.orbit.p == doctest::Approx(-0.25).epsilon(1e-5));
  CHECK(lpc[0]->point.orbit.U.col(0).norm() == doctest::Approx(std::sqrt(0.5)).epsilon(1e-4));
  CHECK(lpc[0]->located == Located::converged);
  CHECK(!br.points[lpc[0]->row - 1].stable);
  CHECK(br.points[lpc[0]->row + 1].stable);
}

TEST_CASE("a cycle branch joining two Hopf points ends at the second one without a false fold") {
  // r² = (mu − 1)(3 − mu), ω = 1 + mu/2: born at mu = 1, shrinks back onto the equilibrium at mu = 3.
  // Through zero amplitude the collocation system stays regular, so the end must be recognised (the
  // orbit's deviation from its mean flips sign) rather than continued onto the same cycles again.
  Vec params(1);
  params << 0.0;
  Labeler labels;
  PeriodicSettings ps;
  ps.ntst = 20;
  ps.ds = 0.05;
  ps.ds_max = 0.1;
  ps.max_points = 400;
  const PeriodicBranch br = lco_from_first_hopf(wrap(testproblems::TwoHopf{}), params, Vec::Zero(3), 0.0, 4.0, ps, labels);
  CAPTURE(br.stop_reason);
  CHECK(br.complete);
  CHECK(br.stop_reason.find("shrank onto an equilibrium") != std::string::npos);
  for (const auto& sp : br.special) CHECK(sp.type != PointType::LPC);
  double p_max = 0.0;
  for (std::size_t i = 1; i < br.points.size(); ++i) {
    const Orbit& o = br.points[i].orbit;
    p_max = std::max(p_max, o.p);
    const double g = (o.p - 1.0) * (3.0 - o.p);
    CHECK(o.U.col(0).head(2).norm() == doctest::Approx(std::sqrt(std::max(g, 0.0))).epsilon(1e-6));
    CHECK(o.T == doctest::Approx(2 * M_PI / (1 + 0.5 * o.p)).epsilon(1e-8));
  }
  CHECK(p_max > 2.9);  // it got to the second Hopf point
  CHECK(p_max < 3.0);
  // The branch did not start over (repeat from mu = 3 back to 1).
  CHECK(br.points.back().orbit.p > 2.9);
}

namespace {
PeriodicBranch follow_unit_cycle(bool torus, Labeler& labels, bool loop = false) {
  testproblems::TransverseCycle tc;
  tc.torus = torus;
  tc.loop = loop;
  auto sys = wrap(tc);
  Vec params(1);
  params << 0.0;
  PeriodicSettings ps;
  ps.ntst = 30;
  ps.ds = 0.05;
  ps.ds_max = 0.05;
  ps.p_min = 0.0;
  ps.p_max = 0.6;
  PeriodicProblem prob(sys, params, 0, ps.ncol);
  PeriodicStart st = circle_start(4, ps, 1.0, 2 * M_PI / tc.omega);
  PeriodicContinuer run(prob, ps, labels, st, 1);
  while (run.advance()) {
  }
  return std::move(run).take_branch();
}
}  // namespace

TEST_CASE("period doubling PD at p = 0.3 where a multiplier crosses -1") {
  Labeler labels;
  const PeriodicBranch br = follow_unit_cycle(false, labels);
  std::vector<const PeriodicSpecialPoint*> pd;
  for (const auto& sp : br.special)
    if (sp.type == PointType::PD) pd.push_back(&sp);
  REQUIRE(pd.size() == 1);
  CHECK(pd[0]->point.orbit.p == doctest::Approx(0.3).epsilon(1e-5));
  CHECK(pd[0]->multiplier.real() == doctest::Approx(-1.0).epsilon(1e-5));
  CHECK(br.points[pd[0]->row - 1].stable);
  CHECK(!br.points[pd[0]->row + 1].stable);
}

TEST_CASE("torus point NS at p = 0.3 where a complex pair leaves the unit circle") {
  Labeler labels;
  const PeriodicBranch br = follow_unit_cycle(true, labels);
  std::vector<const PeriodicSpecialPoint*> ns;
  for (const auto& sp : br.special)
    if (sp.type == PointType::NS) ns.push_back(&sp);
  REQUIRE(ns.size() == 1);
  CHECK(ns[0]->point.orbit.p == doctest::Approx(0.3).epsilon(1e-5));
  CHECK(std::abs(ns[0]->multiplier) == doctest::Approx(1.0).epsilon(1e-5));
  CHECK(std::arg(ns[0]->multiplier) != doctest::Approx(0.0));
}

namespace {
/// The unit cycle x, y (ω = 2, T = π) with a weakly unstable transverse focus (a, b): multipliers
/// e^{(0.002 ± 1.3i)π}, |μ| = 1.0063, outside for every p; and z' = 3(p − 0.3)z − z³, whose real
/// multiplier e^{3(p − 0.3)π} crosses +1 at p = 0.3 (a pitchfork of cycles, BP). The count of
/// unstable multipliers goes 2 -> 3 and the pair already outside is nearer the circle than the
/// crossing one after a step.
struct CycleWithUnstablePair {
  std::vector<std::string> names{"p"};
  int dim() const { return 5; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const double x = u[0], y = u[1], r2 = x * x + y * y;
    f[0] = (1 - r2) * x - 2.0 * y;
    f[1] = 2.0 * x + (1 - r2) * y;
    f[2] = 0.002 * u[2] - 1.3 * u[3];
    f[3] = 1.3 * u[2] + 0.002 * u[3];
    f[4] = 3.0 * (p[0] - 0.3) * u[4] - u[4] * u[4] * u[4];
  }
};
}  // namespace

TEST_CASE("branch point of cycles at p = 0.3 found when a complex pair is already outside the circle") {
  auto sys = wrap(CycleWithUnstablePair{});
  Vec params(1);
  params << 0.0;
  PeriodicSettings ps;
  ps.ntst = 20;
  ps.ds = 0.05;
  ps.ds_max = 0.05;
  ps.p_min = 0.0;
  ps.p_max = 0.6;
  PeriodicProblem prob(sys, params, 0, ps.ncol);
  PeriodicStart st = circle_start(5, ps, 1.0, M_PI);
  Labeler labels;
  PeriodicContinuer run(prob, ps, labels, st, 1);
  while (run.advance()) {
  }
  const PeriodicBranch br = std::move(run).take_branch();
  std::vector<const PeriodicSpecialPoint*> bp;
  for (const auto& sp : br.special) {
    CHECK(sp.type != PointType::NS);  // the pair never crosses
    if (sp.type == PointType::BP) bp.push_back(&sp);
  }
  REQUIRE(bp.size() == 1);
  CHECK(bp[0]->point.orbit.p == doctest::Approx(0.3).epsilon(1e-5));
  CHECK(bp[0]->multiplier.real() == doctest::Approx(1.0).epsilon(1e-5));
  CHECK(bp[0]->multiplier.imag() == 0.0);
}

TEST_CASE("mesh refinement: the period error falls at the collocation order") {
  // Brusselator (a = 1) LCO at b = 2.5 located as a UZ point for NTST = 5, 10, 20 (uniform
  // mesh, NCOL = 2 so the error is far above round-off) against NTST = 160. Gauss collocation
  // is superconvergent at the mesh points: the period converges like h^(2m) = h^4, so halving
  // h divides the error by ~16; we require at least 12.
  auto run_at = [](int ntst) {
    auto sys = wrap(testproblems::Brusselator{});
    Vec params(2);
    params << 1.0, 1.0;
    Settings s;
    s.p_min = 1.0;
    s.p_max = 3.0;
    EquilibriumProblem eq(sys, params, 1);
    Labeler labels;
    Vec guess(2);
    guess << 1.0, 1.0;
    const auto run = run_equilibria(eq, s, labels, start_from_guess(eq, guess, s));
    const SpecialPoint& hb = *run.branches[0].special_points(PointType::HB).at(0);
    PeriodicSettings ps;
    ps.ntst = ntst;
    ps.ncol = 2;
    ps.adapt_every = 0;
    ps.ds = 0.05;
    ps.ds_max = 0.1;
    ps.p_min = 1.0;
    ps.p_max = 3.0;
    ps.at = {2.5};
    PeriodicProblem prob(sys, params, 1, ps.ncol);
    PeriodicContinuer pc(prob, ps, labels,
                         start_from_hopf(prob, hb.point.u, hb.point.p, hb.omega, hb.critical_vectors.col(0), ps, hb.label), 2);
    while (pc.advance()) {
    }
    for (const auto& sp : pc.branch().special)
      if (sp.type == PointType::UZ) return sp.point.orbit.T;
    return std::nan("");
  };
  const double ref = run_at(160);
  const double e5 = std::abs(run_at(5) - ref), e10 = std::abs(run_at(10) - ref), e20 = std::abs(run_at(20) - ref);
  CAPTURE(e5);
  CAPTURE(e10);
  CAPTURE(e20);
  CHECK(e5 / e10 > 12.0);
  CHECK(e10 / e20 > 12.0);
  CHECK(e20 < 5e-4 * ref);  // NCOL = 2, NTST = 20 on an orbit of period ~7
}

TEST_CASE("branch switching at PD onto the doubled orbit of transverse radius sqrt(p - 0.3)") {
  Labeler labels;
  const PeriodicBranch br = follow_unit_cycle(false, labels);
  const PeriodicSpecialPoint* pd = nullptr;
  for (const auto& sp : br.special)
    if (sp.type == PointType::PD) pd = &sp;
  REQUIRE(pd != nullptr);
  testproblems::TransverseCycle tc;
  Vec params(1);
  params << 0.0;
  PeriodicProblem prob(wrap(tc), params, 0, 4);
  PeriodicSettings ps;
  ps.ntst = 60;
  ps.ds = 0.02;
  ps.ds_max = 0.05;
  ps.p_min = 0.0;
  ps.p_max = 0.6;
  PeriodicContinuer run(prob, ps, labels, start_from_period_doubling(prob, pd->point.orbit, pd->label), 2);
  while (run.advance()) {
  }
  const PeriodicBranch& d = run.branch();
  CHECK(d.from == pd->label);
  REQUIRE(d.points.size() > 5);
  CHECK(d.points.back().orbit.p == doctest::Approx(0.6).epsilon(1e-9));
  for (std::size_t i = 1; i < d.points.size(); ++i) {
    const Orbit& o = d.points[i].orbit;
    CHECK(o.T == doctest::Approx(2 * M_PI).epsilon(1e-8));  // twice the period 2π/ω, ω = 2
    const double r = std::hypot(o.U(2, 0), o.U(3, 0));
    CHECK(r == doctest::Approx(std::sqrt(o.p - 0.3)).epsilon(1e-6));
    CHECK(d.points[i].stable);  // the doubled orbit of a supercritical PD is stable
  }
}

TEST_CASE("a period-doubled branch joining two PD points ends at the second one") {
  // l1 = 2.5(p − 0.3)(0.7 − p): PD at p = 0.3 and 0.7, doubled orbit of transverse radius √l1
  // between them. At 0.7 it is the unit cycle traced twice again; past it the same doubled orbits
  // would follow shifted by half a period.
  Labeler labels;
  const PeriodicBranch br = follow_unit_cycle(false, labels, true);
  std::vector<const PeriodicSpecialPoint*> pd;
  for (const auto& sp : br.special)
    if (sp.type == PointType::PD) pd.push_back(&sp);
  REQUIRE(pd.size() == 1);  // the base branch runs to p = 0.6 only
  testproblems::TransverseCycle tc;
  tc.loop = true;
  Vec params(1);
  params << 0.0;
  PeriodicProblem prob(wrap(tc), params, 0, 4);
  PeriodicSettings ps;
  ps.ntst = 60;
  ps.ds = 0.02;
  ps.ds_max = 0.05;
  ps.p_min = 0.0;
  ps.p_max = 1.0;
  ps.max_points = 300;
  PeriodicContinuer run(prob, ps, labels, start_from_period_doubling(prob, pd[0]->point.orbit, pd[0]->label), 2);
  while (run.advance()) {
  }
  const PeriodicBranch& d = run.branch();
  CAPTURE(d.stop_reason);
  CHECK(d.complete);
  CHECK(d.stop_reason.find("period-doubling point near p = 0.7") != std::string::npos);
  double p_max = 0.0;
  for (std::size_t i = 1; i < d.points.size(); ++i) {
    const Orbit& o = d.points[i].orbit;
    p_max = std::max(p_max, o.p);
    const double r = std::hypot(o.U(2, 0), o.U(3, 0));
    CHECK(r == doctest::Approx(std::sqrt(std::max(0.0, 2.5 * (o.p - 0.3) * (0.7 - o.p)))).epsilon(1e-6));
  }
  CHECK(p_max > 0.65);
  CHECK(p_max < 0.7);
  CHECK(d.points.back().orbit.p > 0.65);  // it did not go round again
}

namespace {
/// Cycles r² = 2 ± √(1 − mu²) (ω = 1): a closed family in (mu, r) with folds at mu = ±1 and no
/// Hopf point, the rate of r being r(1 − mu² − (r² − 2)²).
struct CycleIsola {
  std::vector<std::string> names{"mu"};
  int dim() const { return 2; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const double x = u[0], y = u[1], r2 = x * x + y * y;
    const double g = 1.0 - p[0] * p[0] - (r2 - 2.0) * (r2 - 2.0);
    f[0] = g * x - y;
    f[1] = g * y + x;
  }
};
}  // namespace

TEST_CASE("a closed family of cycles is followed once round and stops where it returns") {
  auto sys = wrap(CycleIsola{});
  Vec params(1);
  params << 0.0;
  PeriodicSettings ps;
  ps.ntst = 20;
  ps.ds = 0.05;
  ps.ds_max = 0.1;
  ps.p_min = -2.0;
  ps.p_max = 2.0;
  ps.max_points = 500;
  PeriodicProblem prob(sys, params, 0, ps.ncol);
  // mu = 0 on the outer half (r² = 3)
  PeriodicStart st = circle_start(2, ps, std::sqrt(3.0), 2 * M_PI);
  Labeler labels;
  PeriodicContinuer run(prob, ps, labels, st, 1);
  while (run.advance()) {
  }
  const PeriodicBranch& br = run.branch();
  CAPTURE(br.stop_reason);
  CHECK(br.complete);
  CHECK(br.stop_reason.find("closed family") != std::string::npos);
  std::vector<double> folds;
  for (const auto& sp : br.special)
    if (sp.type == PointType::LPC) folds.push_back(sp.point.orbit.p);
  REQUIRE(folds.size() == 2);  // once round: mu = 1 and mu = -1, not again
  std::sort(folds.begin(), folds.end());
  CHECK(folds[0] == doctest::Approx(-1.0).epsilon(1e-5));
  CHECK(folds[1] == doctest::Approx(1.0).epsilon(1e-5));
  for (const auto& pt : br.points) {
    const double r2 = pt.orbit.U.col(0).squaredNorm(), mu = pt.orbit.p;
    CHECK(std::abs(mu * mu + (r2 - 2) * (r2 - 2) - 1.0) < 1e-6);
  }
  CHECK(br.points.size() < 250);
}
