// The contract between a two-parameter defining system and the curve follower: an
// underdetermined system G(z) = 0 with one more unknown than equations, whose solution set is
// a curve, plus what the follower needs to report and test along it.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "cont/point.hpp"
#include "cont/types.hpp"

namespace cont {

/// One codimension-2 test function along a curve. A test fires when `value` changes sign
/// between two points, or (for spectrum counts) when `count` changes; it is located on `value`.
struct CurveTest {
  PointType type = PointType::EP;
  double value = 0.0;
  int count = 0;          ///< a spectral count (unused when counted = false)
  bool counted = false;   ///< fire on a change of count rather than of sign
  bool terminal = false;  ///< the curve ends at this point (BT on a Hopf curve)
  /// Counted (spectral) tests: how far this point is from the test's defining condition, as a
  /// fraction of the spectrum's scale (ZH: the smallest |λ| of the non-critical eigenvalues; HH,
  /// and ZH on a fold curve: the smallest |Re λ| of the non-critical complex ones; +∞ when there
  /// is none). A count also changes where two eigenvalues off the axis collide (a real pair
  /// turning complex): a located point is that point only when this is small. NaN: judge by
  /// |value| instead.
  double defect = std::nan("");
};

/// What is known at one point of the curve besides z: filled by the problem.
struct CurvePointData {
  double omega = std::nan("");  ///< Hopf curves: frequency of the critical pair
  double l1 = std::nan("");     ///< Hopf curves: first Lyapunov coefficient
  double kappa = std::nan("");  ///< Hopf curves: κ = ω² (negative past BT: neutral saddles)
  CVec eigenvalues;             ///< spectrum of ∂f/∂u, sorted by decreasing real part
  /// Eigenvalues other than the critical one(s) with positive real part: 0 means the curve is,
  /// locally, the boundary of the stable region (the first instability).
  int n_unstable_other = 0;
  std::vector<CurveTest> tests;
  /// LPC curves: the cycle's period and the extreme values of each state over it.
  double period = std::nan("");
  Vec min, max;
};

class CurveProblem {
 public:
  virtual ~CurveProblem() = default;
  /// Number of unknowns; there is one equation fewer.
  virtual int size() const = 0;
  virtual void residual(const Vec& z, Vec& G) const = 0;
  virtual void jacobian(const Vec& z, Mat& Gz) const = 0;
  /// Called on every accepted point: refresh normalising (bordering) vectors. The curve in
  /// (u, p_a, p_b) does not change, only how auxiliary unknowns are pinned.
  virtual void accept(const Vec& z) = 0;
  /// The two free parameters' values at z.
  virtual std::pair<double, double> parameters(const Vec& z) const = 0;
  /// State part of z.
  virtual Vec state(const Vec& z) const = 0;
  /// Stability, ω, l1 and the codim-2 test functions at z (a converged point).
  virtual CurvePointData evaluate(const Vec& z) const = 0;
  /// "HB" or "LP".
  virtual PointType curve_type() const = 0;
};

}  // namespace cont
