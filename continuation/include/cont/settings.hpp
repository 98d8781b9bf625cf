// Settings of equilibrium continuation; AUTO's names in brackets.
#pragma once
#include <limits>
#include <vector>

namespace cont {

/// Which special points are detected along equilibrium branches.
struct Detect {
  bool LP = true;
  bool HB = true;
  bool BP = true;
};

struct Settings {
  /// Initial pseudo-arclength step [DS]. Its sign is the direction of a start from a guess
  /// (start_from_guess): > 0 towards p_max, < 0 towards p_min (AUTO's DS < 0); the step size is |ds|.
  double ds = 0.01;
  double ds_min = 1e-8;   ///< smallest step before the run stops [DSMIN]
  double ds_max = 0.1;    ///< largest step [DSMAX]
  int max_points = 500;   ///< points per branch [NMX]
  double p_min = -std::numeric_limits<double>::infinity();  ///< parameter bounds [RL0]
  double p_max = std::numeric_limits<double>::infinity();   ///< [RL1]
  /// Newton converges when |Δ(u, p)|∞ ≤ tolerance·max(1, |(u, p)|∞) [EPSL, EPSU].
  double tolerance = 1e-10;
  int max_newton_iterations = 12;  ///< [ITNW]
  /// Special points: the bracket in arclength is shrunk until its width is at most
  /// locate_tolerance·max(1, |(u, p)|∞) [EPSS]; mission tolerance is 1e-6 on p.
  double locate_tolerance = 1e-11;
  int max_locate_iterations = 80;  ///< [ITMX]
  /// An eigenvalue counts as unstable when Re λ > stability_tolerance·max(1, max|λ|).
  double stability_tolerance = 1e-11;
  /// A located critical pair is a Hopf pair (±iω), not a real pair (a neutral saddle ±μ), when
  /// ω exceeds this many times the pair's own round-off κ·ε·‖A‖_F (κ = |p||q|/|p*q| the condition
  /// of the eigenvalue): a real pair ±μ comes out of the QR algorithm complex only when its
  /// members lie within about κ·ε·‖A‖ of each other, so 10 of it is clear of that noise (not a
  /// fraction of max|λ|, which a fast stable mode makes huge).
  double hopf_omega_accuracy_factor = 10.0;
  /// An eigenvalue's match across a step is ambiguous when another eigenvalue on the other side
  /// of the imaginary axis lies within this factor of the matched distance: nearest-neighbour
  /// matching is trusted only where the nearest is clearly nearest.
  double eigen_match_margin = 2.0;
  /// The interior-extremum guard (a tracked real part predicted to come near the axis and back
  /// inside one step) halves a step at most this many times: each halving cuts the three-point
  /// quadratic model's error about 8x, so after 6 (2.6e5x) its prediction stands.
  int extremum_guard_halvings = 6;
  /// A located point must satisfy its defining condition: the test function there is at most
  /// this fraction of its larger value at the step's ends. A smooth zero bracketed to
  /// locate_tolerance leaves ~1e-9 of it; a jump or a pole (no zero at all) leaves O(1).
  double located_test_fraction = 1e-6;
  std::vector<double> at;   ///< user points (UZ) at these parameter values [UZR]
  Detect detect;
  bool switch_at_bp = true; ///< follow the branches emanating from every BP [ISW]
  int max_branches = 16;    ///< cap on the number of equilibrium branches in one run
  /// A branch that runs into a pole or a vertical asymptote (|u| → ∞ as p → p*) would spend its
  /// max_points creeping towards p*: it is ended, incomplete, when over the last stall_window
  /// steps of arclength S the parameter moved less than stall_fraction·S and more slowly in the
  /// second half than in the first, while |u|₂ grew by at least S/2 to over 10·max(1, |u₀|₂)
  /// (u₀: the branch's first point). A fold or a branch point turns p round over a bounded |u|;
  /// a branch opening up (p − p₀ ∝ |u|²) moves p faster and faster. 0 disables the test.
  int stall_window = 20;
  double stall_fraction = 1e-2;
  /// A step that stays within 2·ds_min for this many accepted steps never recovers: the branch
  /// is ended, incomplete (instead of spending max_points at ds_min). Not counted when
  /// ds_max ≤ 4·ds_min (a fixed step chosen by the user). 0 disables the test.
  int min_step_patience = 20;
  /// Successive tangents must satisfy t·t_prev ≥ min_tangent_cosine, else the step is cut
  /// (keeps the corrector from jumping between nearby branches).
  double min_tangent_cosine = 0.7;
};

}  // namespace cont
