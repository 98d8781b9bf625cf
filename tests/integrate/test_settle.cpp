// cont::settle: the Hopf normal form settles on its circle (radius √(−μ/σ), period 2π/ω to 1e-6),
// and synthetic histories are classified as equilibrium / periodic / growing / decaying.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include <cont/integrate/integrate.hpp>
#include <cont/integrate/settle.hpp>

#include "systems.hpp"
#include "tests/approx_rel.hpp"

using cont::SettleKind;
using cont::Trend;

namespace {
constexpr double pi = std::numbers::pi;

struct Sampled {
  std::vector<double> t, x;
};
template <class F>
Sampled sample(F f, double t_end, double dt) {
  Sampled s;
  for (int k = 0; k * dt <= t_end + 1e-12; ++k) {
    s.t.push_back(k * dt);
    s.x.push_back(f(k * dt));
  }
  return s;
}
}  // namespace

TEST_CASE("Hopf normal form settles on the circle of radius sqrt(-mu/sigma) with period 2pi/omega" *
          doctest::test_suite("integrate")) {
  // μ = 0.5, ω = 3, σ = −2: radius 0.5, period 2π/3. The radius converges like e^{−2μt}: from
  // r = 0.05 it is within 1e-12 of 0.5 after t ≈ 30; the run goes to t = 60 (≈ 29 periods).
  const double mu = 0.5, omega = 3.0, sigma = -2.0;
  const auto sys = cont::wrap(testsystems::Hopf{});
  cont::Vec u0(2), p(3);
  u0 << 0.05, 0.0;
  p << mu, omega, sigma;
  cont::Trajectory traj;
  const auto r = cont::integrate(*sys, u0, p, {.t_end = 60.0}, traj.recorder());
  REQUIRE(r.ok());
  const double radius = std::sqrt(-mu / sigma), period = 2 * pi / omega;
  std::vector<cont::Settled> parts;
  for (int i = 0; i < 2; ++i) {
    CAPTURE(i);
    const cont::Settled s = cont::settle(traj.t, traj.component(i));
    parts.push_back(s);
    REQUIRE(s.kind == SettleKind::periodic);
    CHECK(s.crossings_per_period == 1);
    CHECK(s.cycles == 5);
    // Mission-level accuracy: 1e-6 relative on both (default dt_output = 60/2000 = T/70).
    CHECK(std::abs(s.period - period) <= 1e-6 * period);
    CHECK(std::abs(s.max - radius) <= 1e-6 * radius);
    CHECK(std::abs(s.min + radius) <= 1e-6 * radius);
    CHECK(std::abs(s.mean) < 1e-6);
    CHECK(s.period_change < 1e-6);
    CHECK(s.amplitude_change < 1e-6);
    MESSAGE("state ", i, ": period error ", s.period / period - 1, ", max error ", s.max / radius - 1);
  }
  const cont::Settled all = cont::combine(parts);
  CHECK(all.kind == SettleKind::periodic);
  CHECK(all.period == doctest::Approx(period).epsilon(1e-6));
}

TEST_CASE("Hopf normal form below the bifurcation decays to the equilibrium" * doctest::test_suite("integrate")) {
  const auto sys = cont::wrap(testsystems::Hopf{});
  cont::Vec u0(2), p(3);
  u0 << 0.3, 0.0;
  p << -0.5, 3.0, -2.0;
  SUBCASE("long enough: equilibrium") {
    cont::Trajectory traj;
    REQUIRE(cont::integrate(*sys, u0, p, {.t_end = 80.0}, traj.recorder()).ok());
    const cont::Settled s = cont::settle(traj.t, traj.component(0), {.absolute_tolerance = 1e-9});
    CHECK(s.kind == SettleKind::equilibrium);
    CHECK(std::abs(s.mean) < 1e-9);
  }
  SUBCASE("too short: still decaying") {
    cont::Trajectory traj;
    REQUIRE(cont::integrate(*sys, u0, p, {.t_end = 15.0}, traj.recorder()).ok());
    const cont::Settled s = cont::settle(traj.t, traj.component(0));
    CHECK(s.kind == SettleKind::transient);
    CHECK(s.trend == Trend::decaying);
    // Only an estimate: the crossings of the mean of a decaying oscillation shift from cycle to
    // cycle (the zeros of e^{−λt}cos ωt are periodic; those of a level ≠ 0 are not). Measured 1 %.
    CHECK_REL(s.period, 2 * pi / 3, 0.02);
  }
}

TEST_CASE("settle classifies synthetic histories" * doctest::test_suite("integrate")) {
  SUBCASE("a constant is an equilibrium") {
    const Sampled s = sample([](double) { return 2.5; }, 10, 0.01);
    const cont::Settled r = cont::settle(s.t, s.x);
    CHECK(r.kind == SettleKind::equilibrium);
    CHECK(r.mean == doctest::Approx(2.5));
  }
  SUBCASE("offset sine: period - extremes and mean") {
    const Sampled s = sample([](double t) { return 4.0 + 0.3 * std::sin(1.7 * t + 0.2); }, 60, 0.02);
    const cont::Settled r = cont::settle(s.t, s.x);
    REQUIRE(r.kind == SettleKind::periodic);
    CHECK(r.period == doctest::Approx(2 * pi / 1.7).epsilon(1e-9));
    CHECK(r.max == doctest::Approx(4.3).epsilon(1e-9));
    CHECK(r.min == doctest::Approx(3.7).epsilon(1e-9));
    CHECK(r.mean == doctest::Approx(4.0).epsilon(1e-6));
  }
  SUBCASE("two upward mean crossings per period are grouped into one period") {
    // cos t + 0.9 cos 3t crosses its mean (0) upwards twice per 2π.
    const Sampled s = sample([](double t) { return std::cos(t) + 0.9 * std::cos(3 * t + 0.5); }, 100, 0.01);
    const cont::Settled r = cont::settle(s.t, s.x);
    REQUIRE(r.kind == SettleKind::periodic);
    CHECK(r.crossings_per_period >= 2);
    CHECK(r.period == doctest::Approx(2 * pi).epsilon(1e-8));
  }
  SUBCASE("a growing oscillation is transient - growing") {
    const Sampled s = sample([](double t) { return std::exp(0.02 * t) * std::sin(t); }, 100, 0.01);
    const cont::Settled r = cont::settle(s.t, s.x);
    CHECK(r.kind == SettleKind::transient);
    CHECK(r.trend == Trend::growing);
    CHECK(r.period == doctest::Approx(2 * pi).epsilon(1e-3));
  }
  SUBCASE("a monotone blow-up is transient - growing") {
    const Sampled s = sample([](double t) { return std::exp(t); }, 10, 0.01);
    const cont::Settled r = cont::settle(s.t, s.x);
    CHECK(r.kind == SettleKind::transient);
    CHECK(r.trend == Trend::growing);
  }
  SUBCASE("a monotone approach not yet converged is transient - decaying") {
    const Sampled s = sample([](double t) { return 1.0 + std::exp(-0.3 * t); }, 10, 0.01);
    const cont::Settled r = cont::settle(s.t, s.x);
    CHECK(r.kind == SettleKind::transient);
    CHECK(r.trend == Trend::decaying);
  }
  SUBCASE("amplitude below the absolute tolerance is an equilibrium") {
    const Sampled s = sample([](double t) { return 1e-13 * std::sin(t); }, 60, 0.01);
    CHECK(cont::settle(s.t, s.x).kind == SettleKind::equilibrium);
  }
  SUBCASE("a short record is transient") {
    const std::vector<double> t{0, 1, 2}, x{0, 1, 0};
    CHECK(cont::settle(t, x).kind == SettleKind::transient);
  }
}
