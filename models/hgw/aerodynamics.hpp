// Quasi-steady strip aerodynamics with cubic stall and drag (hgw-model.md §c), per unit span.
//
// Section motion at a station: v̇ (up, m/s), ẇ (aft, m/s), φ (nose-up, rad), φ̇ (rad/s).
// Relative wind: U_t = V − ẇ, U_p = v̇, U = √(U_t² + U_p²). Semichord b, elastic-axis parameter
// a = x_ea/b − 1, C_L(α) = C_Lα α − C_L3 α³, C_D(α) = C_D0 + C_D2 α².
// Loads: F_v up (N/m), F_w aft (N/m), M nose-up about the elastic axis (N·m/m).
// The non-circulatory acceleration terms of the default variant are NOT here: they are the
// constant added mass πρb²[[1, ba], [ba, b²(⅛ + a²)]] in (v, φ), assembled into M(q).
#pragma once
#include <cmath>
#include <numbers>

#include "models/hgw/parameters.hpp"

namespace models::hgw {

/// The `aero` option.
enum class AeroVariant {
  quasi_steady_theodorsen,  ///< default: Theodorsen with C(k) = 1, in the relative wind
  relative_wind,            ///< lift at the quarter chord only, in the relative wind
  qs0                       ///< free-stream dynamic pressure, α = α0 + φ − v̇/V
};

template <class S>
struct StripLoad {
  S Fv, Fw, M;
};

template <class S>
StripLoad<S> strip_load(AeroVariant variant, const Resolved& R, const S& vd, const S& wd,
                        const S& ph, const S& phd) {
  using std::atan2;
  using std::sqrt;
  const double rb = R.rho * R.b;
  const double arm = R.b * (0.5 + R.a);  // quarter chord ahead of the EA: lift moment arm
  auto CL = [&](const S& al) { return R.CLa * al - R.CL3 * al * al * al; };
  auto CD = [&](const S& al) { return R.CD0 + R.CD2 * al * al; };
  StripLoad<S> out;
  if (variant == AeroVariant::qs0) {
    const S al = R.alpha0 + ph - vd / R.V;
    const double q = rb * R.V * R.V;
    out.Fv = q * CL(al);
    out.Fw = q * CD(al);
    out.M = arm * out.Fv;
    return out;
  }
  const S Ut = R.V - wd;
  const S& Up = vd;
  const S U = sqrt(Ut * Ut + Up * Up);
  S al = R.alpha0 + ph - atan2(Up, Ut);
  if (variant == AeroVariant::quasi_steady_theodorsen)
    al += R.b * (0.5 - R.a) * phd / U;  // ¾-chord downwash of the pitch rate
  // L′ = ρU²bC_L normal and D′ = ρU²bC_D parallel to the relative wind: with cos = U_t/U and
  // sin = U_p/U the U² · (1/U) combine into one factor ρbU.
  const S cl = CL(al), cd = CD(al);
  const S rbU = rb * U;
  out.Fv = rbU * (cl * Ut - cd * Up);
  out.Fw = rbU * (cl * Up + cd * Ut);
  out.M = arm * rbU * U * cl;
  if (variant == AeroVariant::quasi_steady_theodorsen) {
    // Non-circulatory velocity terms (Theodorsen with h = −v): lift πρb²Uφ̇ at mid-chord and
    // the pitch-rate moment −πρb³U(½ − a)φ̇. Net pitch damping 2πρUb³a(½ − a)φ̇ is stabilising.
    const S pU = std::numbers::pi * R.rho * R.b * R.b * U * phd;
    out.Fv += pU;
    out.M -= R.b * (0.5 - R.a) * pU;
  }
  return out;
}

}  // namespace models::hgw
