// Linear flutter analysis of the HGW model (hgw-model.md §c, §e; targets.md rows 6, 16, 17):
// no continuation engine, Eigen only.
//
//  * state_space_sweep: eigenvalues of the state-space Jacobian J = ∂f/∂x of the model about its
//    equilibrium at each speed of a list, with MODE TRACKING across speeds, and the flutter
//    (Hopf) speed refined on the tracked mode. This is the linearisation of the model exactly as
//    the case defines it (its aerodynamic variant, ζ, α0, drag ...).
//  * k_method_sweep: the classical V–g k-method with Theodorsen's frequency-domain loads and the
//    full Theodorsen function C(k) (or C = 1) on the LINEAR beam (v and φ fields; w has no linear
//    aerodynamic coupling at α0 = 0 and is left out).
//
// Damping convention (both methods): g = 2 Re λ / |λ| — NASTRAN's structural-damping g, g = 2ζ
// for a lightly damped mode λ = ω(−ζ ± i√(1−ζ²)). In the k-method g is the artificial structural
// damping needed for harmonic motion, K(1 + ig)x = ω²(M₀ + A(k))x; g > 0 means unstable in both.
//
//   models::hgw::HgwModel wing({.preset = "hgw", .modes_v = 2, .modes_w = 2, .modes_phi = 2});
//   Eigen::VectorXd p = wing.default_params();
//   auto sweep = models::hgw::state_space_sweep(wing, p, models::hgw::linspace(10, 25, 200),
//                                               models::hgw::newton_equilibria(wing, p));
//   if (sweep.flutter.found) std::printf("%g m/s %g rad/s\n", sweep.flutter.V, sweep.flutter.omega);
#pragma once
#include <Eigen/Core>
#include <complex>
#include <functional>
#include <string>
#include <vector>

#include "models/hgw/hgw_model.hpp"

namespace models::hgw {

/// n equally spaced values from lo to hi inclusive (n ≥ 2).
std::vector<double> linspace(double lo, double hi, int n);

/// Equilibrium state x_eq(V) about which the model is linearised at speed V (p as given otherwise).
using EquilibriumAt = std::function<Eigen::VectorXd(double V)>;
/// x_eq = 0 for every V: exact for α0 = 0 with CD0 = 0 (no static load); otherwise the
/// linearisation about the undeformed wing.
EquilibriumAt rest_state(const HgwModel& m);
/// The true equilibrium at each V by Newton with the exact Jacobian, warm-started from the
/// nearest speed already solved (from rest at first, in steps of ≤ 10 % of V). Holds references
/// to m; throws std::runtime_error if Newton fails. Not thread-safe (one per sweep).
EquilibriumAt newton_equilibria(const HgwModel& m, const Eigen::VectorXd& p);

/// One tracked mode across the sweep (index j = sweep point).
struct TrackedMode {
  std::vector<std::complex<double>> lambda;  ///< state space: eigenvalue (Im ≥ 0); k-method: iω(1 + ig/2)
  std::vector<double> V;      ///< m/s (state space: the sweep speed; k-method: ωb/k of this mode)
  std::vector<double> g;      ///< 2 Re λ/|λ| (state space) or the k-method g
  std::vector<double> omega;  ///< rad/s (Im λ, or the k-method ω)
  Participation participation;  ///< of its eigenvector at the first sweep point
  std::string dominant;       ///< "v", "w" or "phi": largest share at the first sweep point
};

/// A zero crossing of a tracked mode's damping, refined.
struct FlutterPoint {
  bool found = false;
  double V = 0;        ///< m/s
  double omega = 0;    ///< rad/s
  double k = 0;        ///< reduced frequency ωb/V (k-method; also given for state space)
  int mode = -1;       ///< index into Sweep::modes
  int direction = 0;   ///< +1: g goes from < 0 to > 0 with increasing V (flutter); −1: restabilises
  Participation participation;  ///< of the critical eigenvector at V
  Eigen::VectorXcd eigenvector; ///< state-space (2 n_q) or modal (n_q, w zeros) eigenvector
};

struct Sweep {
  std::string method;            ///< "state_space" or "k"
  std::vector<double> abscissa;  ///< the sweep variable: V (m/s) or k
  std::vector<TrackedMode> modes;
  std::vector<FlutterPoint> crossings;  ///< all crossings, in order of increasing V
  FlutterPoint flutter;          ///< the first destabilising crossing (lowest V), if any
};

struct SweepOptions {
  /// Modes with |g| ≤ neutral_g at both ends of an interval are neutral (e.g. the in-plane modes
  /// with CD0 = 0, whose real parts are round-off of either sign): no crossing there.
  double neutral_g = 1e-9;
  double rel_tol = 1e-10;  ///< refinement: |ΔV| ≤ rel_tol·V (state space), |Δk| ≤ rel_tol·k (k-method)
};

/// Eigenvalues of J(x_eq(V), p with V) for each speed (ascending, > 0), tracked: the n_q
/// eigenvalues with the largest Im λ at each V (one of each conjugate pair), matched to the
/// previous speed's (linearly extrapolated) values by a greedy assignment on sorted distances.
/// The flutter speed: sign change of Re λ of a tracked mode, interpolated, then refined by the
/// Illinois (regula-falsi) method on Re λ of that mode to |ΔV| ≤ rel_tol·V.
Sweep state_space_sweep(const HgwModel& m, const Eigen::VectorXd& p, const std::vector<double>& speeds,
                        const EquilibriumAt& equilibrium, const SweepOptions& opt = {});

/// Theodorsen's function C(k) = H₁⁽²⁾(k) / (H₁⁽²⁾(k) + i H₀⁽²⁾(k)), H⁽²⁾ = J − iY (k > 0).
std::complex<double> theodorsen(double k);

/// Classical k-method (Theodorsen 1935; Bisplinghoff, Ashley & Halfman §5-6) on the linear beam
/// with the model's structural M₀ and K (no structural damping ζ: g is the damping required) and
/// the span integrals of its modes; ρ, b, L, x_ea from p. For harmonic motion at k = ωb/V
/// (h = −v down, α = φ) the loads are ω² A(k) x, and K x (1 + ig) = ω² (M₀ + A(k)) x gives, per
/// k, Z = (1 + ig)/ω². k_values in any order; the sweep is sorted by DEcreasing k (increasing V).
/// Modes tracked across k like state_space_sweep (on Z); crossings of g refined by Illinois in k.
/// full_theodorsen = false: C = 1, whose flutter point equals the state-space Hopf of the
/// quasi_steady_theodorsen variant linearised about q = 0 (hgw-model.md §c check).
Sweep k_method_sweep(const HgwModel& m, const Eigen::VectorXd& p, const std::vector<double>& k_values,
                     bool full_theodorsen = true, const SweepOptions& opt = {});

/// Greedy assignment: result[i] = index in `next` matched to `predicted[i]`, pairs taken in order
/// of increasing |predicted[i] − next[j]| (each used once). Sizes must be equal.
std::vector<int> match_modes(const Eigen::VectorXcd& predicted, const Eigen::VectorXcd& next);

}  // namespace models::hgw
