// Cost of one evaluation (informational; the bounds are loose so that a loaded machine does not
// fail them, and only catch an accidental slowdown by orders of magnitude, e.g. a truncated
// rebuild of the parameter cache on every call). Run: build-hgw/tests/test_hgw -ts=hgw-timing
#include <doctest/doctest.h>

#include <chrono>

#include "tests/hgw/hgw_test_support.hpp"

using models::hgw::HgwModel;
using models::hgw::Options;
using hgw_test::set;

namespace {
template <class F>
double microseconds_per_call(F&& f, int reps) {
  f();  // warm up (fills the parameter cache and scratch)
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < reps; ++i) f();
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / reps;
}
}  // namespace

TEST_SUITE("hgw-timing") {
TEST_CASE("rhs takes microseconds and the jacobian tens of microseconds") {
  for (int n : {2, 4}) {
    const HgwModel m(Options{.modes_v = n, .modes_w = n, .modes_phi = n});
    Eigen::VectorXd p = m.default_params();
    set(m, p, "V", 17.0);
    set(m, p, "zeta", 0.003);
    const int N = m.dim();
    const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(N, -0.1, 0.1), a = Eigen::VectorXd::Ones(N);
    Eigen::VectorXd f(N);
    Eigen::MatrixXd J(N, N);
    const double t_rhs = microseconds_per_call([&] { m.rhs(x, p, f); }, 5000);
    const double t_jac = microseconds_per_call([&] { m.jacobian(x, p, J); }, 500);
    const double t_b = microseconds_per_call([&] { m.second_derivative(x, p, a, x, f); }, 200);
    const double t_c = microseconds_per_call([&] { m.third_derivative(x, p, a, x, a, f); }, 100);
    MESSAGE(n << "+" << n << "+" << n << " modes, 24 points: rhs " << t_rhs << " us, jacobian " << t_jac
              << " us, second_derivative " << t_b << " us, third_derivative " << t_c << " us");
    CHECK(t_rhs < 200.0);
    CHECK(t_jac < 5000.0);
  }
}
}
