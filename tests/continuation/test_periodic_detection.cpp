// Event detection on periodic branches at the engine's default settings, on closed-form cases:
// several multipliers crossing in one step, a test function that jumps instead of vanishing, and
// a cycle family that ends at a saddle loop (homoclinic orbit) at a known parameter value.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include <cont/equilibrium_run.hpp>
#include <cont/po/periodic_continuer.hpp>

#include "problems.hpp"

using namespace cont;
using namespace cont::po;

namespace {
/// The unit circle (x, y) = (cos 2πt, sin 2πt), period T = 2π/ω, at p = 0, stepping towards
/// increasing p; the other n − 2 states zero.
PeriodicStart unit_circle_start(int n, const PeriodicSettings& ps, double omega) {
  PeriodicStart st;
  st.orbit.mesh = uniform_mesh(ps.ntst);
  st.orbit.m = ps.ncol;
  st.orbit.U = Mat::Zero(n, ps.ntst * ps.ncol + 1);
  for (int c = 0; c < st.orbit.nodes(); ++c) {
    const double t = double(c) / (st.orbit.nodes() - 1);
    st.orbit.U(0, c) = std::cos(2 * M_PI * t);
    st.orbit.U(1, c) = std::sin(2 * M_PI * t);
  }
  st.orbit.T = 2 * M_PI / omega;
  st.orbit.p = 0.0;
  st.tangent = st.orbit;
  st.tangent.U.setZero();
  st.tangent.T = 0.0;
  st.tangent.p = 1.0;
  st.reference = st.orbit;
  st.from = "start";
  return st;
}

/// The unit cycle (radial rate 1 − r², ω = 1) with decoupled transverse states
/// z_i' = s_i (p − c_i) z_i − z_i³: real multipliers e^{s_i (p − c_i) 2π}, each crossing +1 at p = c_i
/// (a pitchfork of cycles, BP), outwards for s_i = +1, inwards for s_i = −1. With `jump` the first
/// transverse rate is ±1/2 by the sign of p − c_1 instead: its multiplier jumps across the circle
/// at c_1 without passing through it (a discontinuity of the model, no bifurcation point).
struct CycleWithTransverseModes {
  std::vector<double> c, s;
  bool jump = false;
  std::vector<std::string> names{"p"};
  int dim() const { return 2 + static_cast<int>(c.size()); }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const double x = u[0], y = u[1], r2 = x * x + y * y;
    f[0] = (1 - r2) * x - y;
    f[1] = x + (1 - r2) * y;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const double z = u[2 + static_cast<int>(i)];
      const double rate = (jump && i == 0) ? (p[0] > c[i] ? 0.5 : -0.5) : s[i] * (p[0] - c[i]);
      f[2 + static_cast<int>(i)] = rate * z - z * z * z;
    }
  }
};

PeriodicBranch follow(const CycleWithTransverseModes& model, double p_max) {
  auto sys = wrap(model);
  Vec params(1);
  params << 0.0;
  PeriodicSettings ps;  // the engine's defaults
  ps.p_min = 0.0;
  ps.p_max = p_max;
  PeriodicProblem prob(sys, params, 0, ps.ncol);
  Labeler labels;
  PeriodicContinuer run(prob, ps, labels, unit_circle_start(model.dim(), ps, 1.0), 1);
  while (run.advance()) {
  }
  return std::move(run).take_branch();
}

std::vector<double> parameters_of(const PeriodicBranch& br, PointType type) {
  std::vector<double> out;
  for (const auto& sp : br.special)
    if (sp.type == type) out.push_back(sp.point.orbit.p);
  std::sort(out.begin(), out.end());
  return out;
}

/// H = y²/2 − x²/2 + x³/3 with x' = y, y' = x − x² + y (μ − H): dH/dt = y²(μ − H), so the level
/// H = μ is an attracting invariant curve. A saddle at 0 (H = 0), a focus at (1, 0) (H = −1/6) with
/// trace μ + 1/6: a supercritical Hopf at μ = −1/6, the cycles H = μ for −1/6 < μ < 0, and the
/// saddle loop H = 0 (a homoclinic orbit) at μ = 0 exactly. On a cycle div f = (μ − H) − y² = −y²,
/// so its non-trivial multiplier exp(−∫y² dt) < 1: every cycle of the family is stable.
struct SaddleLoopFamily {
  std::vector<std::string> names{"mu"};
  int dim() const { return 2; }
  const std::vector<std::string>& param_names() const { return names; }
  static double energy(double x, double y) { return 0.5 * y * y - 0.5 * x * x + x * x * x / 3.0; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const double x = u[0], y = u[1];
    f[0] = y;
    f[1] = x - x * x + y * (p[0] - energy(x, y));
  }
};
}  // namespace

TEST_CASE("three multipliers leaving the circle within one default step give three branch points") {
  // Crossings at p = 1, 1.02, 1.04, all outwards: the unstable count goes 0 -> 3 in one step of
  // the default ds_max (0.5), which a count change of at most a pair does not explain.
  const PeriodicBranch br = follow({{1.0, 1.02, 1.04}, {1.0, 1.0, 1.0}}, 2.0);
  const auto bp = parameters_of(br, PointType::BP);
  REQUIRE(bp.size() == 3);
  // Location tolerance: the bracket in arclength shrinks to 1e-10, p moves with arclength here.
  CHECK(bp[0] == doctest::Approx(1.0).epsilon(1e-8));
  CHECK(bp[1] == doctest::Approx(1.02).epsilon(1e-8));
  CHECK(bp[2] == doctest::Approx(1.04).epsilon(1e-8));
  CHECK(br.points.back().n_unstable == 3);
}

TEST_CASE("two multipliers crossing the circle in opposite directions within one step are both found") {
  // One multiplier leaves at p = 1, another (unstable from the start) enters at p = 1.04: the
  // unstable count is 1 on both sides of the pair of crossings.
  const PeriodicBranch br = follow({{1.0, 1.04}, {1.0, -1.0}}, 2.0);
  const auto bp = parameters_of(br, PointType::BP);
  REQUIRE(bp.size() == 2);
  CHECK(bp[0] == doctest::Approx(1.0).epsilon(1e-8));
  CHECK(bp[1] == doctest::Approx(1.04).epsilon(1e-8));
  for (const auto& pt : br.points) {
    const double p = pt.orbit.p;
    if (std::abs(p - 1.0) > 1e-6 && std::abs(p - 1.04) > 1e-6)
      CHECK(pt.n_unstable == ((p > 1.0) != (p > 1.04) ? 2 : 1));
  }
}

TEST_CASE("a multiplier that jumps across the circle is a warning and not a branch point") {
  // The rate ±1/2 switches at p = 0.5: |μ| − 1 goes from e^{−π} − 1 to e^{π} − 1 with no zero. The
  // located point's test function keeps the size of the jump, so no BP is reported; the one
  // regular crossing at p = 1.3 is.
  CycleWithTransverseModes model{{0.5, 1.3}, {1.0, 1.0}, true};
  const PeriodicBranch br = follow(model, 2.0);
  const auto bp = parameters_of(br, PointType::BP);
  REQUIRE(bp.size() == 1);
  CHECK(bp[0] == doctest::Approx(1.3).epsilon(1e-8));
  bool warned = false;
  for (const auto& w : br.warnings) warned = warned || w.find("without a zero") != std::string::npos;
  CHECK(warned);
}

TEST_CASE("a cycle family ending at a saddle loop stops at mu = 0 as a homoclinic approach") {
  auto sys = wrap(SaddleLoopFamily{});
  Vec params(1);
  params << -0.5;
  Labeler labels;
  Settings s;
  s.p_min = -0.5;
  s.p_max = 0.5;
  EquilibriumProblem eq(sys, params, 0);
  Vec guess(2);
  guess << 1.0, 0.0;
  const auto eqrun = run_equilibria(eq, s, labels, start_from_guess(eq, guess, s));
  const auto hbs = eqrun.branches[0].special_points(PointType::HB);
  REQUIRE(hbs.size() == 1);
  CHECK(hbs[0]->point.p == doctest::Approx(-1.0 / 6.0).epsilon(1e-8));
  PeriodicSettings ps;  // the engine's defaults
  ps.p_min = -0.5;
  ps.p_max = 0.5;
  PeriodicProblem prob(sys, params, 0, ps.ncol);
  PeriodicContinuer run(prob, ps, labels,
                        start_from_hopf(prob, hbs[0]->point.u, hbs[0]->point.p, hbs[0]->omega,
                                        hbs[0]->critical_vectors.col(0), ps, hbs[0]->label),
                        2);
  while (run.advance()) {
  }
  const PeriodicBranch br = std::move(run).take_branch();
  CAPTURE(br.stop_reason);
  CHECK(br.complete);
  CHECK(br.stop_reason.find("homoclinic approach") != std::string::npos);
  REQUIRE(!br.special.empty());
  CHECK(br.special.back().type == PointType::EP);
  // The end lies within the stop criterion's resolution (1e-4 of the branch's p extent, 1/6)
  // of the saddle loop, with a margin of 10 for the estimate of the remaining distance.
  const double p_end = br.points.back().orbit.p;
  CHECK(p_end < 0.0);
  CHECK(p_end > -10 * ps.homoclinic_p_resolution / 6.0);
  // Few points are spent where p no longer moves: within 1e-6 of the loop's parameter.
  int crowded = 0;
  for (const auto& pt : br.points) crowded += std::abs(pt.orbit.p) < 1e-6;
  CHECK(crowded <= 10);
  CHECK(br.points.size() < 200);
  for (std::size_t i = 1; i < br.points.size(); ++i) {
    const PeriodicPoint& pt = br.points[i];
    // The cycles are H = μ (to the collocation accuracy, far below 1e-6 on this mesh) …
    double worst = 0.0;
    for (int c = 0; c < pt.orbit.nodes(); ++c)
      worst = std::max(worst, std::abs(SaddleLoopFamily::energy(pt.orbit.U(0, c), pt.orbit.U(1, c)) - pt.orbit.p));
    CHECK(worst < 1e-6);
    // … and all stable: a point is either reported stable or its stability is unknown.
    if (pt.stability_known) CHECK(pt.stable);
    else CHECK(pt.floquet.trivial_error > ps.multiplier_error_limit);  // (its nearest-to-1 multiplier is off too)
  }
  for (const auto& sp : br.special) CHECK((sp.type == PointType::EP || sp.type == PointType::UZ));
}

TEST_CASE("where the multipliers are not trusted stability is unknown and the skipped crossing is a warning") {
  // The branch point at p = 1 of the transverse mode, with a trust limit no computation meets
  // (0: the trivial multiplier is never exactly 1): every point's stability is unknown, the
  // crossing is not reported as a BP, and the branch's warning says both.
  auto sys = wrap(CycleWithTransverseModes{{1.0}, {1.0}});
  Vec params(1);
  params << 0.0;
  PeriodicSettings ps;
  ps.p_min = 0.0;
  ps.p_max = 2.0;
  ps.multiplier_error_limit = 0.0;
  PeriodicProblem prob(sys, params, 0, ps.ncol);
  Labeler labels;
  PeriodicContinuer run(prob, ps, labels, unit_circle_start(3, ps, 1.0), 1);
  while (run.advance()) {
  }
  const PeriodicBranch br = std::move(run).take_branch();
  CHECK(br.complete);
  for (const auto& pt : br.points) CHECK(!pt.stability_known);
  CHECK(parameters_of(br, PointType::BP).empty());
  REQUIRE(br.warnings.size() == 1);
  CHECK(br.warnings[0].find("stability is unknown") != std::string::npos);
  CHECK(br.warnings[0].find("1 change of the unstable count not located") != std::string::npos);
}
