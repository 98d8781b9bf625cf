// Following eigenvalues along an equilibrium branch, for Hopf detection that nothing hides.
//
// The Hopf test of a step is the real part of a tracked *pair sum* λa + λb: a complex-conjugate
// pair (2 Re λ) or two real eigenvalues. Its zeros are the zeros of the bialternate-product
// determinant det(2A ⊙ I) = ∏_{i<j} (λi + λj) (Govaerts 2000, §4.4; Kuznetsov §10.2): Hopf points
// (λ = ±iω) and neutral saddles (λ = ±μ real), told apart after location. Unlike a count of
// unstable *complex* eigenvalues, the pair sum is continuous where the pair turns from real to
// complex, so a Hopf point next to a Bogdanov–Takens point or a fold, or with ω ≪ step, is seen
// even when the pair is complex only over a fraction of the step; and it needs no threshold on
// Im λ, so a stiff spectrum hides nothing. The product's sign is a parity check of the tracking.
//
// Two crossings in one step leave counts and signs unchanged. They are caught by following every
// eigenvalue individually (matching spectra point to point) — two pairs crossing in opposite
// directions — and, for one pair unstable and back, by two models of each tracked real part near
// the axis: the quadratic through three points, and the Hermite cubic from the eigenvalue's
// derivatives at both ends (first-order perturbation theory); either flags a step whose interior
// extremum comes near the axis for a shorter step.
#pragma once
#include <optional>
#include <vector>

#include "cont/spectrum.hpp"

namespace cont {

/// One-to-one matching of two spectra of the same size: `to[i]` is the index in `b` of the
/// eigenvalue that `a[i]` moved to, chosen greedily by increasing distance |a_i − b_j|.
/// `ambiguous[i]`: another eigenvalue of `b`, not `a[i]`'s match nor its conjugate, lies within
/// `margin` times the matched distance (the step is too long to tell which is which).
struct EigenMatch {
  std::vector<int> to;
  std::vector<bool> ambiguous;
};
EigenMatch match_eigenvalues(const CVec& a, const CVec& b, double margin);

/// Sign of det(2A ⊙ I) = ∏_{i<j} (λi + λj) from the eigenvalues: ∏ over conjugate pairs of
/// sign(Re λ) times ∏ over pairs of real eigenvalues of sign(λi + λj); ±1, or 0 when a factor
/// is within `zero` of 0.
int bialternate_sign(const CVec& values, double zero);

/// A pair of eigenvalues whose sum changes sign over a step.
struct PairCrossing {
  int a0 = -1, b0 = -1;  ///< indices in the spectrum at the step's start
  Complex za, zb;        ///< their values there
  double sum0 = 0.0, sum1 = 0.0;  ///< Re(λa + λb)/2 at both ends
  bool ambiguous = false;         ///< the matching of either eigenvalue across the step is ambiguous
  /// Both real and of opposite signs at both ends: a saddle stays a saddle, so the sum's zero is a
  /// neutral saddle, never a Hopf point (the pair cannot turn complex without colliding).
  bool saddle_throughout = false;
};

/// Every pair (conjugate or real–real at both ends) whose mean real part is on different sides
/// of `threshold` at the two ends of a step (the side convention of `count_unstable`).
std::vector<PairCrossing> pair_crossings(const CVec& v0, const CVec& v1, const EigenMatch& m,
                                         double threshold);

/// Follows a pair through the points of a location: at each spectrum, the conjugate or real–real
/// pair nearest the last one; returns its mean real part Re(λa + λb)/2.
class PairTracker {
 public:
  PairTracker(Complex za, Complex zb) : za_(za), zb_(zb) {}
  double operator()(const CVec& values);
  Complex a() const { return za_; }
  Complex b() const { return zb_; }
  /// Index of the pair's member with Im ≥ 0 in `values` after the last call.
  int index() const { return index_; }

 private:
  Complex za_, zb_;
  int index_ = -1;
};

/// Three points s_prev < 0 < h of one tracked real part (values v_prev, v0, v1, all on one side
/// of the axis): true when the quadratic through them has its extremum inside (0, h) and comes
/// closer to the axis than its own excursion beyond the nearer end — the step may hide a crossing
/// and back.
bool extremum_near_axis(double s_prev, double v_prev, double v0, double h, double v1);

/// d Re λ/ds = Re(p*A′q / p*q) of a simple eigenvalue λ of A (q, p its right and left
/// eigenvectors, by inverse iteration), A′ = dA/ds the derivative of the Jacobian along the branch.
double eigenvalue_real_slope(const Mat& A, const Mat& dA, Complex lambda);

/// The Hermite cubic on [0, h] with values v0, v1 and slopes d0, d1. Ends on one side: true when
/// it crosses the axis inside or comes closer to it than its own excursion beyond the nearer end
/// (the rule of extremum_near_axis, from derivatives instead of a third point). Ends on both
/// sides: true when it crosses three times (the step hides two more crossings).
bool cubic_near_axis(double v0, double d0, double h, double v1, double d1);

}  // namespace cont
