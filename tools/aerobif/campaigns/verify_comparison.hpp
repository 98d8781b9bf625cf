// A settled run against the diagram's values at the point: relative differences of the period and
// of every peak-to-peak amplitude, and which of them are judged (big enough, and known well enough
// where the branch is interpolated).
#pragma once
#include <string>
#include <vector>

#include <cont/types.hpp>

#include "aerobif/campaigns/verify_branch_values.hpp"
#include "aerobif/campaigns/verify_context.hpp"
#include "aerobif/campaigns/verify_integration.hpp"

namespace aerobif::verify {

struct Comparison {
  double period_rel = kNaN;
  cont::Vec p2p_rel;           ///< per name (NaN where the branch amplitude is zero)
  std::vector<std::string> excluded;  ///< per name: why it is not judged ("" = judged)
  bool period_judged = true;
  double max_rel = kNaN;       ///< over the period and every judged amplitude
  std::string worst;
  int n_excluded_interpolation = 0;
};

/// Relative uncertainty of an interpolated branch value: |chosen − linear| / |chosen| (0 when
/// the values come from a stored orbit, NaN when only the linear interpolation was possible).
double interpolation_uncertainty(const BranchValues& b, double chosen, double linear);

/// The settled run against branch values. Judged: the period; the state amplitudes of at least 1e-6
/// of the largest state amplitude (smaller ones are at the noise level); the monitor amplitudes of
/// at least 1e-9 of the monitor's value whose relative difference the states' agreement does not
/// blur (agreement x value / amplitude <= `tolerance`: a monitor nearly constant on the orbit, such
/// as x² + y² on a circle, cannot be compared by its peak-to-peak); and of those, the ones whose
/// interpolation between branch points is known to better than `tolerance` (the check cannot be
/// sharper than the branch's own resolution at p).
Comparison compare(const RunOutput& r, const BranchValues& b, const Context& c, double tolerance);

}  // namespace aerobif::verify
