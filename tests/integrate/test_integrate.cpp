// cont::integrate (CVODE) against closed forms, invariants and known stiff solutions; its failures
// are reported as statuses, never crashes.
//
// Tolerances: CVODE controls the local error per step (rtol·|u| + atol), not the global error,
// which accumulates over the steps (roughly linearly for these non-chaotic problems). Over the
// ≤ 10⁴ steps of these runs a global error of up to ~10³·rtol is what the method promises: checks
// at the default rtol = 1e-8 use 1e-5 relative to the solution's scale, and a run at
// rtol = 1e-11 must be 1000 times closer (tightening the tolerance buys digits).
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include <cont/integrate/integrate.hpp>

#include "systems.hpp"
#include "tests/approx_rel.hpp"

using namespace testsystems;
using cont::IntegrateStatus;
using cont::Method;
using cont::Vec;

namespace {
Vec vec(std::initializer_list<double> v) {
  Vec out(static_cast<int>(v.size()));
  int i = 0;
  for (double x : v) out[i++] = x;
  return out;
}
}  // namespace

TEST_CASE("output samples are uniform and end exactly at t_end" * doctest::test_suite("integrate")) {
  const auto t = cont::output_times({.t0 = 1.0, .t_end = 2.05, .dt_output = 0.1});
  REQUIRE(t.size() == 12);  // 1.0 … 2.0, then 2.05
  CHECK(t.front() == 1.0);
  CHECK(t[10] == doctest::Approx(2.0).epsilon(1e-15));
  CHECK(t.back() == 2.05);
  CHECK(cont::output_times({.t_end = 1.0}).size() == 2001);  // default dt = span/2000
  CHECK(cont::output_times({.t_end = 1.0, .dt_output = 0.25}).size() == 5);
}

TEST_CASE("linear oscillator matches cos and sin with BDF and Adams" * doctest::test_suite("integrate")) {
  const auto sys = cont::wrap(LinearOscillator{});
  const double w = 2.0;
  for (Method m : {Method::bdf, Method::adams}) {
    CAPTURE(cont::to_string(m));
    cont::Trajectory traj;
    const auto r = cont::integrate(*sys, vec({1.0, 0.5}), vec({w}),
                                   {.t_end = 10.0, .dt_output = 0.01, .method = m}, traj.recorder());
    REQUIRE(r.ok());
    CHECK(r.samples == 1001);
    CHECK(traj.t.size() == 1001);
    CHECK(r.t_reached == 10.0);
    CHECK(r.jacobian == cont::Derivative::exact);
    double err = 0.0;
    for (std::size_t k = 0; k < traj.t.size(); ++k) {
      const double t = traj.t[k];
      err = std::max(err, std::abs(traj.u[k][0] - (std::cos(w * t) + 0.25 * std::sin(w * t))));
      err = std::max(err, std::abs(traj.u[k][1] - (-w * std::sin(w * t) + 0.5 * std::cos(w * t))));
    }
    MESSAGE(cont::to_string(m), ": max error ", err, " at rtol 1e-8, ", r.stats.steps, " steps");
    CHECK(err < 1e-5);  // amplitude ~1.1
    if (m == Method::bdf) CHECK(r.stats.jacobian_evals > 0);
    else CHECK(r.stats.jacobian_evals == 0);
  }
}

TEST_CASE("linear decaying system matches its exponentials with a finite-difference Jacobian" *
          doctest::test_suite("integrate")) {
  const auto sys = cont::wrap(LinearDecay{});
  const double c = 3.0, x0 = 1.0, y0 = 2.0;
  cont::Trajectory traj;
  const auto r = cont::integrate(*sys, vec({x0, y0}), vec({c}), {.t_end = 20.0}, traj.recorder());
  REQUIRE(r.ok());
  CHECK(r.jacobian == cont::Derivative::finite_difference);
  double err = 0.0;
  for (std::size_t k = 0; k < traj.t.size(); ++k) {
    const double t = traj.t[k];
    const double y = y0 * std::exp(-2 * t), x = (x0 + c * y0) * std::exp(-t) - c * y0 * std::exp(-2 * t);
    // Each component relative to itself, with the atol floor (1e-10) the integrator works to.
    err = std::max(err, std::abs(traj.u[k][0] - x) / (std::abs(x) + 1e-4));
    err = std::max(err, std::abs(traj.u[k][1] - y) / (std::abs(y) + 1e-4));
  }
  MESSAGE("linear decay: max relative error ", err, " at rtol 1e-8");
  CHECK(err < 1e-5);
}

TEST_CASE("tightening rtol buys digits on the linear oscillator" * doctest::test_suite("integrate")) {
  const auto sys = cont::wrap(LinearOscillator{});
  for (Method m : {Method::bdf, Method::adams}) {
    CAPTURE(cont::to_string(m));
    const auto r = cont::integrate(*sys, cont::Vec::Unit(2, 0), cont::Vec::Constant(1, 2.0),
                                   {.t_end = 10.0, .rtol = 1e-11, .atol = 1e-13, .method = m});
    REQUIRE(r.ok());
    MESSAGE(cont::to_string(m), ": error at t = 10 with rtol 1e-11: ", std::abs(r.u_final[0] - std::cos(20.0)));
    CHECK(std::abs(r.u_final[0] - std::cos(20.0)) < 1e-8);
    CHECK(std::abs(r.u_final[1] + 2.0 * std::sin(20.0)) < 2e-8);
  }
}

TEST_CASE("energy of the undamped Duffing oscillator is conserved" * doctest::test_suite("integrate")) {
  const auto sys = cont::wrap(Duffing{});
  const double beta = 1.0;
  const Vec u0 = vec({1.5, 0.0});
  const double E0 = Duffing::energy(u0, beta);
  for (Method m : {Method::bdf, Method::adams}) {
    CAPTURE(cont::to_string(m));
    double drift = 0.0;
    const auto r = cont::integrate(*sys, u0, vec({beta}),
                                   {.t_end = 100.0, .rtol = 1e-10, .atol = 1e-12, .method = m},
                                   [&](double, cont::CVecRef u) {
                                     drift = std::max(drift, std::abs(Duffing::energy(u, beta) - E0) / E0);
                                     return true;
                                   });
    REQUIRE(r.ok());
    MESSAGE(cont::to_string(m), ": relative energy drift ", drift, " over ~25 periods, steps ", r.stats.steps);
    // ~25 periods, ~10⁴ steps at rtol 1e-10: 10⁴·rtol = 1e-6 bounds the accumulated error.
    // Measured: BDF 1.7e-7 (BDF damps oscillations slightly), Adams 8e-9.
    CHECK(drift < 1e-6);
  }
}

TEST_CASE("stiff Robertson kinetics: BDF with the exact Jacobian" * doctest::test_suite("integrate")) {
  const auto sys = cont::wrap(Robertson{});
  const auto r = cont::integrate(*sys, vec({1.0, 0.0, 0.0}), Vec(0),
                                 {.t_end = 40.0, .dt_output = 0.4, .rtol = 1e-10, .atol = 1e-16});
  REQUIRE(r.ok());
  CHECK(r.jacobian == cont::Derivative::exact);
  // Reference at t = 40 (Hairer & Wanner II, §IV.10; 7 digits): rounded to 7 digits it is up to 1.8e-7
  // off (u3), so 2e-7 relative. Relative: Approx(9.185535e-06).epsilon(1e-6) accepted u2 within 11 %.
  MESSAGE(fmt::format("Robertson u(40) = {:.10e} {:.10e} {:.10e}", r.u_final[0], r.u_final[1], r.u_final[2]));
  CHECK_REL(r.u_final[0], 7.158271e-01, 2e-7);
  CHECK_REL(r.u_final[1], 9.185535e-06, 2e-7);
  CHECK_REL(r.u_final[2], 2.841638e-01, 2e-7);
  // To 10 digits (scipy Radau, BDF and LSODA at rtol 1e-13 agree on them): the global error of CVODE at
  // rtol 1e-10 is the 10^3·rtol of the file's header at most; measured 7e-10, 2.2e-9, 1.8e-9.
  CHECK_REL(r.u_final[0], 7.1582706872e-01, 1e-7);
  CHECK_REL(r.u_final[1], 9.1855347646e-06, 1e-7);
  CHECK_REL(r.u_final[2], 2.8416374575e-01, 1e-7);
  CHECK(r.u_final.sum() == doctest::Approx(1.0).epsilon(1e-10));  // mass conservation
  MESSAGE("Robertson to t = 40: ", r.stats.steps, " steps, ", r.stats.jacobian_evals, " Jacobians");
  CHECK(r.stats.steps < 2000);
}

TEST_CASE("stiff Van der Pol mu = 1000: BDF succeeds where Adams runs out of steps" *
          doctest::test_suite("integrate")) {
  const auto sys = cont::wrap(VanDerPol{});
  const Vec u0 = vec({2.0, 0.0}), p = vec({1000.0});
  const auto bdf = cont::integrate(*sys, u0, p, {.t_end = 3000.0, .max_steps = 50000});
  REQUIRE(bdf.ok());
  MESSAGE("VdP mu=1000 BDF: ", bdf.stats.steps, " steps, ", bdf.stats.jacobian_evals, " Jacobians");
  CHECK(bdf.stats.steps < 50000);
  // Relaxation period of VdP for large μ: T ≈ (3 − 2 ln 2) μ + 7.014 μ^{−1/3} ≈ 1614.2: two
  // relaxation jumps per period, x back near +2 region: |x(3000)| in (1, 2.1).
  CHECK(std::abs(bdf.u_final[0]) > 1.0);
  CHECK(std::abs(bdf.u_final[0]) < 2.1);
  const auto adams = cont::integrate(*sys, u0, p, {.t_end = 3000.0, .method = Method::adams, .max_steps = 50000});
  CHECK(adams.status == IntegrateStatus::too_much_work);
  CHECK(adams.t_reached < 3000.0);
  CHECK(adams.t_reached > 0.0);
  CHECK(adams.stats.steps >= 50000);
  CHECK(!adams.message.empty());
}

TEST_CASE("f returning NaN is reported with the time reached" * doctest::test_suite("integrate")) {
  SUBCASE("NaN beyond x = 1") {
    const auto sys = cont::wrap(Cliff{});
    cont::Trajectory traj;
    const auto r = cont::integrate(*sys, vec({0.0, 0.0}), Vec(0), {.t_end = 2.0, .dt_output = 0.01},
                                   traj.recorder());
    CHECK(r.status == IntegrateStatus::non_finite);
    MESSAGE("cliff: ", r.message, " t_reached = ", r.t_reached);
    CHECK(r.t_reached == doctest::Approx(1.0).epsilon(1e-3));
    CHECK(r.t_last_sample <= r.t_reached);
    CHECK(r.t_last_sample > 0.98);
    CHECK(traj.t.size() == static_cast<std::size_t>(r.samples));
    CHECK(!r.message.empty());
  }
  SUBCASE("NaN from the start") {
    const auto sys = cont::wrap(AlwaysNaN{});
    const auto r = cont::integrate(*sys, vec({1.0}), Vec(0), {.t_end = 1.0});
    CHECK(r.status == IntegrateStatus::non_finite);
    CHECK(r.samples == 1);  // the initial state only
    CHECK(r.t_reached == 0.0);
  }
  SUBCASE("a non-finite initial state") {
    const auto sys = cont::wrap(LinearOscillator{});
    const auto r = cont::integrate(*sys, vec({NAN, 0.0}), vec({1.0}), {.t_end = 1.0});
    CHECK(r.status == IntegrateStatus::non_finite);
    CHECK(r.samples == 0);
  }
}

TEST_CASE("a blow-up ends the run cleanly before the singular time" * doctest::test_suite("integrate")) {
  const auto sys = cont::wrap(BlowUp{});
  const auto r = cont::integrate(*sys, vec({1.0}), Vec(0), {.t_end = 2.0, .dt_output = 0.01, .max_steps = 20000});
  CHECK(!r.ok());
  MESSAGE("blow-up: ", cont::to_string(r.status), ": ", r.message, " at t = ", r.t_reached);
  CHECK(r.t_reached < 1.0);
  CHECK(r.t_reached > 0.99);
}

TEST_CASE("the observer can stop the run at a sample" * doctest::test_suite("integrate")) {
  const auto sys = cont::wrap(LinearOscillator{});
  int seen = 0;
  const auto r = cont::integrate(*sys, vec({1.0, 0.0}), vec({1.0}), {.t_end = 10.0, .dt_output = 0.1},
                                 [&](double, cont::CVecRef) { return ++seen < 25; });
  CHECK(r.status == IntegrateStatus::stopped);
  CHECK(r.samples == 25);
  CHECK(r.t_reached == doctest::Approx(2.4));
  CHECK(r.u_final[0] == doctest::Approx(std::cos(2.4)).epsilon(1e-6));
}

TEST_CASE("inconsistent arguments throw" * doctest::test_suite("integrate")) {
  const auto sys = cont::wrap(LinearOscillator{});
  CHECK_THROWS_AS(cont::integrate(*sys, vec({1.0}), vec({1.0}), {}), std::invalid_argument);
  CHECK_THROWS_AS(cont::integrate(*sys, vec({1.0, 0.0}), vec({1.0}), {.t0 = 1.0, .t_end = 1.0}),
                  std::invalid_argument);
  CHECK_THROWS_AS(cont::integrate(*sys, vec({1.0, 0.0}), vec({1.0}), {.rtol = 0.0}), std::invalid_argument);
}
