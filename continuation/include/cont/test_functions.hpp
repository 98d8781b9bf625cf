// Test functions whose zeros are the special points of equilibrium branches.
//
// LP: the parameter component of the tangent, dp/ds (changes sign at a fold).
// BP: a minimally augmented (bordered) function of the branch Jacobian A = [f_u f_p; tᵀ], which is
//     singular exactly at a branch point (Govaerts, "Numerical Methods for Bifurcations of
//     Dynamical Equilibria", SIAM 2000, §3.2); smooth, with a simple zero — unlike det A, whose
//     size can overflow for large n — so the secant location converges superlinearly.
// HB: the real part of the tracked complex eigenvalue that crossed the imaginary axis. Detection
//     itself is by the change in the number of unstable complex eigenvalues, never by following
//     only the eigenvalue nearest the axis (weakly damped modes there would hide a crossing).
#pragma once
#include <optional>

#include "cont/equilibrium_problem.hpp"
#include "cont/spectrum.hpp"

namespace cont {

/// Sign of det [f_y; tᵀ] at y (±1; 0 when exactly singular).
int branch_determinant_sign(const EquilibriumProblem& prob, const Vec& y, const Vec& t);

/// Bordered BP test function with borders fixed at construction from the singular vectors of
/// the branch Jacobian at a reference point (the end of the bracketing step).
class BranchPointTest {
 public:
  BranchPointTest(const EquilibriumProblem& prob, const Vec& y_ref, const Vec& t_ref);
  double operator()(const Vec& y, const Vec& t) const;

 private:
  const EquilibriumProblem& prob_;
  Vec b_, c_;
};

/// Real part of the eigenvalue nearest (in the complex plane) to a tracked one; updates the track.
class HopfTracker {
 public:
  explicit HopfTracker(Complex lambda) : lambda_(lambda) {}
  double operator()(const Spectrum& s);
  Complex current() const { return lambda_; }

 private:
  Complex lambda_;
};

/// The eigenvalue (Im > omega_floor) that crossed the imaginary axis between two spectra,
/// matched by nearest neighbour; an eigenvalue counts as unstable when Re λ > re_threshold (the
/// stability tolerance), so neutral modes whose real part is round-off never "cross". nullopt
/// when no such crossing is found.
std::optional<Complex> crossing_eigenvalue(const Spectrum& before, const Spectrum& after,
                                           double omega_floor, double re_threshold);

}  // namespace cont
