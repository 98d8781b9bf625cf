// Where a simulated run went (the equilibrium, another one, a periodic orbit matched against the
// diagram's LCO branches at p, growth, decay, an irregular motion, a failed integration), in words
// for the terminal and as a kind for verify.json.
#pragma once
#include <optional>
#include <string>

#include <cont/types.hpp>

#include "aerobif/campaigns/verify_branch_values.hpp"
#include "aerobif/campaigns/verify_context.hpp"
#include "aerobif/campaigns/verify_integration.hpp"

namespace aerobif::verify {

/// An LCO of the diagram a run's amplitude was matched with.
struct Nearest {
  BranchValues lco;
  double rel = kNaN;  ///< relative difference of the peak-to-peak amplitude of the measure
};

/// The LCO of the diagram at the run's parameter whose peak-to-peak amplitude of name mi is nearest
/// to `a`, if within `within` (relative). A stable one within kStableMatch is taken first: a settled
/// motion is an attractor, and at a fold of cycles (LPC) the stable and the unstable orbit meet.
std::optional<Nearest> nearest_lco(const Context& c, double a, int mi, double within);

/// Where a run went.
struct Outcome {
  std::string kind;  ///< equilibrium | other_equilibrium | periodic | grows | decays | irregular | failed
  std::string text;
  double period = kNaN;
  cont::Vec p2p;     ///< per name, over the settled window
  std::optional<BranchValues> match;  ///< periodic: the nearest LCO of the diagram at p
  double match_rel = kNaN;
  std::optional<Nearest> near;  ///< not settled: the LCO of the diagram it is closest to (within 5 %)
  double distance = kNaN;  ///< equilibrium: |u_end − u_eq|∞
};

/// Classifies run r: u_eq the equilibrium at p (eq_scale = max(1, |u_eq|∞)), bound the escape
/// bound of the plan, mi the index of the measure compared.
Outcome classify(const RunOutput& r, const Context& c, const cont::Vec& u_eq, double eq_scale, double bound, int mi);

}  // namespace aerobif::verify
