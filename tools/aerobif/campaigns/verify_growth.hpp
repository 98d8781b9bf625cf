// The growth (or decay) rate of a perturbed equilibrium from its simulation, to compare with the
// real part of the rightmost eigenvalue: successive peaks in the linear regime, or ln|u − u_eq|
// without oscillation.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "aerobif/campaigns/verify_integration.hpp"
#include "aerobif/campaigns/verify_json.hpp"

namespace aerobif::verify {

struct Growth {
  bool ok = false;
  std::string method;  ///< "peaks" | "log-linear"
  std::string signal;  ///< the state whose deviation from u_eq is analysed
  double rate = kNaN;  ///< least-squares slope of ln(amplitude) over the linear window
  double spread = kNaN;  ///< (max − min) of the pairwise rates, over |λ|
  std::vector<std::pair<double, double>> peaks;  ///< (t, amplitude) used
  double window_lo = kNaN, window_hi = kNaN;     ///< amplitudes accepted as linear
};

/// Peaks of s = u_k − u_eq,k with amplitude in [lo, hi] (the linear regime), from the start; slope of
/// ln(peak) in t. Without oscillation, ln|s| over the samples in the same window.
Growth growth_rate(const RunOutput& r, int k, double u_eq_k, bool oscillatory, double lo, double hi,
                   const std::string& name);

}  // namespace aerobif::verify
