// An equilibrium found by Newton from a guess and its rightmost eigenvalue: where `aerobif
// simulate` with [simulate].perturb starts (campaigns/simulate_start), and, for `aerobif verify`,
// the equilibrium at the verified point, the centre the inside/outside starts of an unstable orbit
// are scaled about, and the growth rate the simulation is compared with.
#pragma once
#include <string>

#include <cont/system.hpp>
#include <cont/types.hpp>

namespace aerobif {

/// Damped Newton on f(u, p) = 0 from u (u is overwritten with the root); "" on success, else the
/// reason. `iterations`, when given: the Newton steps taken (0 when the guess is the equilibrium).
std::string find_equilibrium(const cont::System& sys, const cont::Vec& p, cont::Vec& u, int* iterations = nullptr);

/// The rightmost eigenvalue of ∂f/∂u at u and its eigenvector's real part (after rotating the
/// eigenvector so that its largest component is real), scaled to largest component 1.
struct Leading {
  cont::Complex lambda{0, 0};
  cont::Vec d;
  cont::CVec values;
  bool oscillatory = false;
  double t_ref = 1.0;      ///< reference period 2π/|Im λ| (or time constant 1/|λ| without oscillation)
  std::string t_ref_kind;  ///< "period" | "time_constant"
};

/// The rightmost eigenvalue of J, its eigenvector and the reference time of the runs.
Leading leading_mode(const cont::Mat& J);

}  // namespace aerobif
