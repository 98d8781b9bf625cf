// Perfect gas and the non-dimensional free stream of the Euler solver.
//
// Non-dimensionalisation: density by rho_inf, velocity by the free-stream speed of sound a_inf,
// pressure by rho_inf a_inf^2, lengths stay in mesh units [m]. Then rho_inf = 1, a_inf = 1,
// p_inf = 1 / gamma, |u_inf| = M, and the dynamic pressure is q_inf = M^2 / 2; "time" is
// pseudo-time in [m / a_inf] (steady solver only). Flow in the (x, z) plane of the mesh: x
// downstream, z up, y spanwise; alpha rotates the free stream from +x toward +z.
#pragma once

#include <array>
#include <cmath>

namespace cfd::solver {

inline constexpr double gamma_gas = 1.4;  ///< ratio of specific heats of air [-]
inline constexpr int n_vars = 5;          ///< rho, rho u, rho v, rho w, rho E

/// Conservative variables of one node (array of structs: an edge reads two whole nodes).
using Conserved = std::array<double, n_vars>;
/// Primitive variables rho, u, v, w, p (what is reconstructed and limited).
using Primitive = std::array<double, n_vars>;

inline double pressure(const Conserved& w) {
  const double ke = 0.5 * (w[1] * w[1] + w[2] * w[2] + w[3] * w[3]) / w[0];
  return (gamma_gas - 1) * (w[4] - ke);
}
inline Primitive to_primitive(const Conserved& w) {
  const double r = 1 / w[0];
  return {w[0], w[1] * r, w[2] * r, w[3] * r, pressure(w)};
}
inline Conserved to_conserved(const Primitive& q) {
  const double ke = 0.5 * q[0] * (q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  return {q[0], q[0] * q[1], q[0] * q[2], q[0] * q[3], q[4] / (gamma_gas - 1) + ke};
}
inline double sound_speed(const Primitive& q) { return std::sqrt(gamma_gas * q[4] / q[0]); }

/// Physical Euler flux through the area vector s (not unit) for the primitive state q.
inline Conserved euler_flux(const Primitive& q, const double* s) {
  const double un = q[1] * s[0] + q[2] * s[1] + q[3] * s[2];  // volume flux [m^3 / (m / a_inf)]
  const double rhoH = q[4] * gamma_gas / (gamma_gas - 1) + 0.5 * q[0] * (q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  const double m = q[0] * un;
  return {m, m * q[1] + q[4] * s[0], m * q[2] + q[4] * s[1], m * q[3] + q[4] * s[2], rhoH * un};
}

/// The free stream in these units.
struct FreeStream {
  double mach = 0.5;       ///< free-stream Mach number [-], > 0
  double alpha_deg = 0.0;  ///< angle of attack [deg]: rotation of u_inf from +x toward +z

  double alpha() const { return alpha_deg * 3.141592653589793 / 180.0; }
  Primitive primitive() const {
    return {1.0, mach * std::cos(alpha()), 0.0, mach * std::sin(alpha()), 1.0 / gamma_gas};
  }
  Conserved conserved() const { return to_conserved(primitive()); }
  double p() const { return 1.0 / gamma_gas; }
  double dynamic_pressure() const { return 0.5 * mach * mach; }  ///< q_inf = rho_inf |u_inf|^2 / 2
};

}  // namespace cfd::solver
