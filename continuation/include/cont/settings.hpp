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
  double ds = 0.01;       ///< initial pseudo-arclength step [DS]; its sign is ignored: runs go towards p_max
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
  /// A crossing pair is a Hopf pair (not a real pair: neutral saddle / BT) when Im λ exceeds
  /// hopf_omega_tolerance·max(1, max|λ|).
  double hopf_omega_tolerance = 1e-7;
  std::vector<double> at;   ///< user points (UZ) at these parameter values [UZR]
  Detect detect;
  bool switch_at_bp = true; ///< follow the branches emanating from every BP [ISW]
  int max_branches = 16;    ///< cap on the number of equilibrium branches in one run
  /// Successive tangents must satisfy t·t_prev ≥ min_tangent_cosine, else the step is cut
  /// (keeps the corrector from jumping between nearby branches).
  double min_tangent_cosine = 0.7;
};

}  // namespace cont
