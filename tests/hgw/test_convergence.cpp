// Convergence of the default discretisation (hgw-model.md §b): from the default mode counts,
// adding one mode to any single field changes neither the Hopf speed beyond 1e-3 (relative) nor
// the sign of l1, and doubling the quadrature points changes nothing to the bisection tolerance.
// The full study (1..6 modes per field, 11 configurations) is in the report of the model; here the
// configurations where convergence is slowest (α0 = 2.8°, in-plane-coupled flutter) and the
// paper's case file (default aero, ζ = 0.003, α0 = 0) are checked.
// Run: build-hgw/tests/test_hgw -ts=hgw-convergence
#include <doctest/doctest.h>

#include "tests/hgw/hgw_test_support.hpp"

using models::hgw::HgwModel;
using models::hgw::Options;
using hgw_test::set;

namespace {

struct Result {
  double V, l1;
};

Result hopf(Options o, std::initializer_list<std::pair<const char*, double>> sets) {
  const HgwModel m(o);
  Eigen::VectorXd p = m.default_params();
  for (const auto& [k, v] : sets) set(m, p, k, v);
  const auto h = hgw_test::hopf_in_V(m, p, 10, 25);
  set(m, p, "V", h.V);
  return {h.V, hgw_test::first_lyapunov(m, p, h.x)};
}

void check_converged(const char* aero, std::initializer_list<std::pair<const char*, double>> sets) {
  const Options base{.aero = aero};
  const Result r0 = hopf(base, sets);
  for (int field = 0; field < 3; ++field) {
    Options o = base;
    (field == 0 ? o.modes_v : field == 1 ? o.modes_w : o.modes_phi) += 1;
    const Result r = hopf(o, sets);
    CAPTURE(field);
    CHECK(std::abs(r.V - r0.V) <= 1e-3 * r0.V);
    CHECK((r.l1 < 0) == (r0.l1 < 0));
  }
  Options dq = base;
  dq.quadrature_points *= 2;
  CHECK(hopf(dq, sets).V == doctest::Approx(r0.V).epsilon(1e-9));
}

}  // namespace

TEST_SUITE("hgw-convergence") {

TEST_CASE("default modes converged: default aero zeta = 0.003 alpha0 = 0 (the paper's case file)") {
  check_converged("quasi_steady_theodorsen", {{"zeta", 0.003}});
}
TEST_CASE("default modes converged: default aero zeta = 0.003 alpha0 = 2.8 deg") {
  check_converged("quasi_steady_theodorsen", {{"zeta", 0.003}, {"alpha0_deg", 2.8}});
}
TEST_CASE("default modes converged: relative_wind alpha0 = 2.8 deg") {
  check_converged("relative_wind", {{"alpha0_deg", 2.8}});
}
TEST_CASE("default modes converged: relative_wind alpha0 = 2.8 deg beta_eta = 50 (subcritical)") {
  check_converged("relative_wind", {{"alpha0_deg", 2.8}, {"beta_eta", 50.0}});
}
TEST_CASE("3+3+3 is not converged at alpha0 = 2.8 deg: one more in-plane mode moves V_H by > 1e-3") {
  // Why the default is 4+4+4 and not 3+3+3.
  const Options o3{.modes_v = 3, .modes_w = 3, .modes_phi = 3, .aero = "quasi_steady_theodorsen"};
  Options o3w = o3;
  o3w.modes_w = 4;
  const double V3 = hopf(o3, {{"zeta", 0.003}, {"alpha0_deg", 2.8}}).V;
  const double V3w = hopf(o3w, {{"zeta", 0.003}, {"alpha0_deg", 2.8}}).V;
  CHECK(std::abs(V3w - V3) > 1e-3 * V3);
}

}  // TEST_SUITE
