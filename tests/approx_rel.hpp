// The one relative comparison of the test suite (issue 14).
//
// doctest's `Approx(x).epsilon(e)` passes when |a - x| < e·(1 + max(|a|, |x|)): for |x| ≪ 1 that is an
// absolute tolerance of about e, so `Approx(9.2e-6).epsilon(1e-6)` accepts 10 % and `Approx(0.02).epsilon(0.1)`
// accepts 0. Where a test claims "to a relative 1e-6" (or "within 5 %"), it says so with
//
//   CHECK_REL(actual, expected, rel);    // passes when |actual - expected| <= rel·|expected|
//   REQUIRE_REL(actual, expected, rel);  // same, stops the test case on failure
//
// On failure doctest prints both expressions, both values and the relative error, e.g.
//   ERROR: CHECK( within_relative_tolerance ) is NOT correct!
//   logged: h.l1 vs -6.28e-3: actual -0.0062807, expected -0.00628, relative error 1.115e-04 (allowed 8.000e-05)
// A NaN or an infinite value always fails. Absolute claims (a residual that should vanish, a located
// parameter to |Δp| ≤ 1e-6·max(1, |p|)) keep an explicit absolute check instead.
#pragma once

#include <doctest/doctest.h>
#include <fmt/format.h>

#include <cmath>
#include <string>

namespace aerobif_test {

/// |actual - expected| <= rel·|expected|, both finite.
inline bool within_rel(double actual, double expected, double rel) {
  return std::isfinite(actual) && std::isfinite(expected) && std::abs(actual - expected) <= rel * std::abs(expected);
}

/// |actual - expected| / |expected| (infinite when expected is 0 and actual is not).
inline double rel_error(double actual, double expected) {
  const double d = std::abs(actual - expected);
  return d == 0.0 ? 0.0 : d / std::abs(expected);
}

/// Relative tolerance of a reference printed with `decimals` decimal places: half a unit of its last digit
/// (targets.md's 18.18503 m/s: half_unit(18.18503, 5) = 2.7e-7; its l1 = -2.92e-2: half_unit(2.92e-2, 4) = 1.7e-3).
inline double half_unit(double reference, int decimals) {
  return 0.5 * std::pow(10.0, -decimals) / std::abs(reference);
}

/// The line printed when a relative check fails.
inline std::string rel_report(const char* actual_expr, const char* expected_expr, double actual, double expected,
                              double rel) {
  return fmt::format("{} vs {}: actual {:.10g}, expected {:.10g}, relative error {:.3e} (allowed {:.3e})",
                     actual_expr, expected_expr, actual, expected, rel_error(actual, expected), rel);
}

}  // namespace aerobif_test

#define AEROBIF_REL_CHECK_IMPL(LEVEL, actual, expected, rel)                                                     \
  do {                                                                                                           \
    const double aerobif_rel_a_ = static_cast<double>(actual);                                                   \
    const double aerobif_rel_x_ = static_cast<double>(expected);                                                 \
    const double aerobif_rel_r_ = static_cast<double>(rel);                                                      \
    const bool within_relative_tolerance = ::aerobif_test::within_rel(aerobif_rel_a_, aerobif_rel_x_, aerobif_rel_r_); \
    LEVEL##_MESSAGE(within_relative_tolerance,                                                                  \
                    ::aerobif_test::rel_report(#actual, #expected, aerobif_rel_a_, aerobif_rel_x_, aerobif_rel_r_)); \
  } while (false)

/// CHECK that |actual - expected| <= rel·|expected| (a purely relative tolerance).
#define CHECK_REL(actual, expected, rel) AEROBIF_REL_CHECK_IMPL(CHECK, actual, expected, rel)
/// REQUIRE that |actual - expected| <= rel·|expected|.
#define REQUIRE_REL(actual, expected, rel) AEROBIF_REL_CHECK_IMPL(REQUIRE, actual, expected, rel)
