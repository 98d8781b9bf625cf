// Building blocks of the HGW model: Gauss–Legendre rule, clamped-free and torsion modes,
// ISA density. Run: build-hgw/tests/test_hgw -ts=hgw-basis
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "models/hgw/atmosphere.hpp"
#include "models/hgw/basis.hpp"
#include "models/hgw/beam_modes.hpp"
#include "models/hgw/quadrature.hpp"
#include "tests/approx_rel.hpp"

using namespace models::hgw;

TEST_SUITE("hgw-basis") {

TEST_CASE("gauss_legendre_unit integrates degree 2n-1 exactly") {
  // ∫₀¹ ξ^k dξ = 1/(k+1); exact up to round-off (1e-14) for k ≤ 2n − 1, not for k = 2n.
  for (int n : {1, 2, 5, 16, 33}) {
    const GaussLegendre q = gauss_legendre_unit(n);
    double wsum = 0;
    for (double w : q.weights) wsum += w;
    CHECK(wsum == doctest::Approx(1.0).epsilon(1e-14));
    for (int k = 0; k <= 2 * n - 1; ++k) {
      double s = 0;
      for (int g = 0; g < n; ++g) s += q.weights[g] * std::pow(q.nodes[g], k);
      CHECK(s == doctest::Approx(1.0 / (k + 1)).epsilon(1e-13));
    }
    if (n <= 5) {  // degree 2n is not exact (for large n the miss drops below round-off)
      double s = 0;
      for (int g = 0; g < n; ++g) s += q.weights[g] * std::pow(q.nodes[g], 2 * n);
      CHECK(std::abs(s - 1.0 / (2 * n + 1)) > 1e-6);
    }
  }
}

TEST_CASE("clamped_free_root solves cos(l)cosh(l) = -1 with the spec's values") {
  CHECK(clamped_free_root(1) == doctest::Approx(1.8751040687).epsilon(1e-10));
  CHECK(clamped_free_root(2) == doctest::Approx(4.6940911330).epsilon(1e-10));
  CHECK(clamped_free_root(3) == doctest::Approx(7.8547574382).epsilon(1e-10));
  for (int i = 1; i <= 30; ++i) {
    const double l = clamped_free_root(i);
    CHECK(std::cos(l) + 1.0 / std::cosh(l) == doctest::Approx(0.0).epsilon(1e-14));
  }
}

TEST_CASE("clamped_free_mode: clamped root - free tip - |tip| = 2 - orthonormal - derivatives consistent") {
  // Boundary conditions X(0) = X'(0) = 0, X''(1) = X'''(1) = 0 to round-off relative to λ^k,
  // also for high modes where the naive cosh − σ sinh form loses all digits.
  for (int i : {1, 2, 3, 8, 20}) {
    const double l = clamped_free_root(i);
    CHECK(std::abs(clamped_free_mode(i, 0.0, 0)) < 1e-12);
    CHECK(std::abs(clamped_free_mode(i, 0.0, 1)) < 1e-12 * l);
    CHECK(std::abs(clamped_free_mode(i, 1.0, 2)) < 1e-10 * l * l);
    CHECK(std::abs(clamped_free_mode(i, 1.0, 3)) < 1e-10 * l * l * l);
    CHECK(std::abs(clamped_free_mode(i, 1.0, 0)) == doctest::Approx(2.0).epsilon(1e-12));
    // Beam equation X'''' = λ⁴ X.
    CHECK(clamped_free_mode(i, 0.37, 4) == doctest::Approx(std::pow(l, 4) * clamped_free_mode(i, 0.37, 0)).epsilon(1e-9));
    // Central difference of X vs X' (h = 1e-5: truncation ~h²λ³ ≪ tolerance 1e-6 relative).
    const double h = 1e-5, x = 0.61;
    const double fd = (clamped_free_mode(i, x + h) - clamped_free_mode(i, x - h)) / (2 * h);
    CHECK(fd == doctest::Approx(clamped_free_mode(i, x, 1)).epsilon(1e-6 * l));
  }
  // ∫₀¹ X_i X_j dξ = δ_ij by a converged 60-point rule.
  const ModalBasis B = make_modal_basis(6, 0, 6, 60);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      CHECK(B.XX(i, j) == doctest::Approx(i == j ? 1.0 : 0.0).epsilon(1e-12));
      CHECK(B.PP(i, j) == doctest::Approx(i == j ? 0.5 : 0.0).epsilon(1e-12));
      // ∫X″ᵢX″ⱼ = λᵢ⁴ δᵢⱼ (the stiffness integrals of the linear frequencies).
      const double li = clamped_free_root(i + 1);
      CHECK(B.XssXss(i, j) / std::pow(li, 4) == doctest::Approx(i == j ? 1.0 : 0.0).epsilon(1e-11));
    }
}

TEST_CASE("axial integrals A_jk(xi) match direct integration") {
  // Â_jk(ξ) = ∫₀^ξ X_j′X_k′: check one entry at one node by an independent composite Simpson
  // rule with 4000 panels (error ~ξh⁴ max|f''''|/180 ≈ 1e-11 for these λ).
  const ModalBasis B = make_modal_basis(3, 3, 1, 24);
  const int g = 17, j = 1, k = 2, nb = B.nb;
  const double xi = B.xi[g];
  const int n = 4000;
  double s = 0;
  for (int i = 0; i <= n; ++i) {
    const double t = xi * i / n, c = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    s += c * clamped_free_mode(j + 1, t, 1) * clamped_free_mode(k + 1, t, 1);
  }
  s *= xi / (3.0 * n);
  CHECK(B.A[(g * nb + j) * nb + k] == doctest::Approx(s).epsilon(1e-10));
  CHECK(B.A[(g * nb + j) * nb + k] == doctest::Approx(B.A[(g * nb + k) * nb + j]).epsilon(1e-15));
}

TEST_CASE("torsion modes: sin((2i-1) pi xi / 2) - zero at the root - free (zero slope) at the tip") {
  for (int i = 1; i <= 5; ++i) {
    CHECK(torsion_mode(i, 0.0) == doctest::Approx(0.0));
    CHECK(std::abs(torsion_mode(i, 1.0, 1)) < 1e-12 * i);
    CHECK(std::abs(torsion_mode(i, 1.0)) == doctest::Approx(1.0));
  }
}

TEST_CASE("isa_density: sea level 1.225 - 2 km 1.00649 - troposphere only") {
  // Reference values: ICAO standard atmosphere tables (ρ(2000 m) = 1.0066 kg/m³ to 4 digits).
  CHECK(isa_density(0.0) == doctest::Approx(1.225).epsilon(1e-15));
  // To half a unit of the 5th decimal (the closed form rho0 (T/T0)^(g0/(R L) - 1) gives 1.0064900826 and
  // 0.3639176427); Approx(0.36392).epsilon(1e-4) was absolute, 3.7e-4 relative.
  CHECK_REL(isa_density(2000.0), 1.00649, aerobif_test::half_unit(1.00649, 5));
  CHECK_REL(isa_density(11000.0), 0.36392, aerobif_test::half_unit(0.36392, 5));
  CHECK_THROWS_AS(isa_density(12000.0), std::domain_error);
}

}  // TEST_SUITE
