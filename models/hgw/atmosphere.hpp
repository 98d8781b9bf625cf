// International Standard Atmosphere, troposphere only (ISO 2533 / ICAO, 0–11 km).
#pragma once

namespace models::hgw {

/// Lowest and highest altitude (m) for which isa_density is defined: below −1 km or above the
/// tropopause (11 km, where the lapse rate changes) the troposphere formula does not apply.
inline constexpr double kIsaMinAltitude = -1000.0;
inline constexpr double kIsaMaxAltitude = 11000.0;

/// ρ(h) = ρ₀ (T/T₀)^(g₀/(R Lᵣ) − 1), T = T₀ − Lᵣ h, with ρ₀ = 1.225 kg/m³, T₀ = 288.15 K,
/// Lᵣ = 0.0065 K/m, g₀ = 9.80665 m/s², R = 287.05287 J/(kg·K). h in m, result in kg/m³
/// (1.00649 at 2 km). Throws std::domain_error outside [kIsaMinAltitude, kIsaMaxAltitude].
double isa_density(double altitude_m);

}  // namespace models::hgw
