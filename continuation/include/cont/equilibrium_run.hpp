// A whole equilibrium run: the branch from the start, then every branch emanating from its
// branch points (in both directions), each followed once; Hopf points get l1.
#pragma once
#include <functional>
#include <vector>

#include "cont/equilibrium_continuer.hpp"

namespace cont {

struct RunObserver {
  std::function<void(const Branch&)> on_point;                        ///< after each accepted point
  std::function<void(const Branch&, const SpecialPoint&)> on_special; ///< after each located point
  std::function<bool()> interrupted;                                  ///< true: stop cleanly now
  std::function<void(const Branch&)> on_branch_done;                  ///< after each branch's end
};

struct EquilibriumRun {
  std::vector<Branch> branches;
  bool complete = true;  ///< false when any branch stopped early (step size, interrupt)
};

/// Runs from `start`; with settings.switch_at_bp, also every branch through every new BP.
EquilibriumRun run_equilibria(const EquilibriumProblem& prob, const Settings& s, Labeler& labels,
                              BranchStart start, int first_branch_id = 1,
                              const RunObserver& observer = {});

/// Fills HB data of a special point: ω, l1 and criticality (zero threshold relative to the
/// estimated numerical error of l1).
void annotate_hopf(const EquilibriumProblem& prob, SpecialPoint& sp);

}  // namespace cont
