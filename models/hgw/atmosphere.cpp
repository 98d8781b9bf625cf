#include "models/hgw/atmosphere.hpp"

#include <cmath>
#include <stdexcept>

namespace models::hgw {

double isa_density(double h) {
  if (!(h >= kIsaMinAltitude && h <= kIsaMaxAltitude))
    throw std::domain_error("isa_density: altitude outside the troposphere [-1000, 11000] m");
  constexpr double rho0 = 1.225, T0 = 288.15, lapse = 0.0065, g0 = 9.80665, R = 287.05287;
  const double T = T0 - lapse * h;
  return rho0 * std::pow(T / T0, g0 / (R * lapse) - 1.0);
}

}  // namespace models::hgw
