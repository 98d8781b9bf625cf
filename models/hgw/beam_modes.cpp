#include "models/hgw/beam_modes.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace models::hgw {

double clamped_free_root(int i) {
  if (i < 1) throw std::invalid_argument("clamped_free_root: i must be >= 1");
  // f(λ) = cos λ + 1/cosh λ = 0 is the same equation, well scaled for large λ.
  double lam = (i == 1) ? 1.8751 : (2.0 * i - 1.0) * std::numbers::pi / 2.0;
  for (int it = 0; it < 60; ++it) {
    const double ch = std::cosh(lam);
    const double f = std::cos(lam) + 1.0 / ch;
    const double df = -std::sin(lam) - std::tanh(lam) / ch;
    const double dl = f / df;
    lam -= dl;
    if (std::abs(dl) < 1e-15 * lam) break;
  }
  return lam;
}

double clamped_free_mode(int i, double xi, int k) {
  const double lam = clamped_free_root(i);
  const double x = lam * xi;
  const double E = std::exp(-lam), cl = std::cos(lam), sl = std::sin(lam);
  // 1 − σ = 2E(E + cos λ + sin λ)/(1 + E² + 2E cos λ), exact rewriting of the definition.
  const double den = 1.0 + E * E + 2.0 * E * cl;
  const double one_minus_sigma = 2.0 * E * (E + cl + sl) / den;
  const double sigma = 1.0 - one_minus_sigma;
  // cosh x − σ sinh x = ½(1 − σ)eˣ + ½(1 + σ)e⁻ˣ, with ½(1 − σ)eˣ = (E + cos λ + sin λ) e^{x−λ}/den.
  const double grow = (E + cl + sl) / den * std::exp(x - lam);
  const double decay = 0.5 * (1.0 + sigma) * std::exp(-x);
  const double hyper = grow + ((k % 2 == 0) ? decay : -decay);
  const double shift = k * std::numbers::pi / 2.0;  // d^k cos x = cos(x + kπ/2), same for sin
  const double trig = -std::cos(x + shift) + sigma * std::sin(x + shift);
  return std::pow(lam, k) * (hyper + trig);
}

double torsion_mode(int i, double xi, int k) {
  if (i < 1) throw std::invalid_argument("torsion_mode: i must be >= 1");
  const double kappa = (2.0 * i - 1.0) * std::numbers::pi / 2.0;
  return std::pow(kappa, k) * std::sin(kappa * xi + k * std::numbers::pi / 2.0);
}

}  // namespace models::hgw
