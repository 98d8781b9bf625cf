// The equilibrium at the verified point and its rightmost eigenvalue: where a perturbed start
// begins, the centre the inside/outside starts of an unstable orbit are scaled about, and the
// growth rate the simulation is compared with.
#pragma once
#include <string>

#include <cont/system.hpp>
#include <cont/types.hpp>

namespace aerobif::verify {

/// Damped Newton on f(u, p) = 0 from u; "" on success, else the reason.
std::string newton(const cont::System& sys, const cont::Vec& p, cont::Vec& u);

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

}  // namespace aerobif::verify
