// What `aerobif verify` will integrate: the starts (on the orbit; inside and outside an unstable
// one; the perturbed equilibrium), how long, what counts as settled and as escaped, and the branch
// values the single run of a stable orbit is compared with.
#pragma once
#include <optional>
#include <vector>

#include <cont/types.hpp>

#include "aerobif/campaigns/verify_branch_values.hpp"
#include "aerobif/campaigns/verify_context.hpp"
#include "aerobif/campaigns/equilibrium.hpp"
#include "aerobif/campaigns/verify_integration.hpp"
#include "aerobif/campaigns/verify_point.hpp"

namespace aerobif::verify {

/// The command line's numbers, checked (see VerifyOptions in commands/cmd_verify.hpp).
struct VerifySettings {
  int periods = 50;        ///< length of a run and of each extension, in periods
  int max_periods = 500;   ///< longest run in periods (--max-periods, or 10 x periods)
  bool max_periods_given = false;  ///< --max-periods given: no growth time is added
  double epsilon = 1e-2;   ///< unstable orbits: relative offset of the inside/outside starts
  double perturb = 1e-5;   ///< equilibria: perturbation relative to max(1, |u_eq|∞)
  double tolerance = 1e-3; ///< relative agreement required for "confirmed"
  double rtol = 1e-10, atol = 1e-12;  ///< CVODE tolerances
};

struct VerifyPlan {
  IntegrationPlan integration;
  std::vector<RunSetup> setups;
  std::optional<Leading> lead;  ///< equilibria and branch points: the rightmost eigenvalue at u_eq
  double delta = kNaN;          ///< the perturbation of the equilibrium
  int growth_periods = 0;  ///< periods added to the longest run for the growth from the perturbed equilibrium
  BranchValues reference;  ///< what the (single) run is compared with
};

/// The plan at point pt (c.params set), u_eq the equilibrium there and eq_scale = max(1, |u_eq|∞);
/// InputError where the Jacobian is not finite or there is no usable time scale.
VerifyPlan make_plan(const Context& c, const VerifyPoint& pt, const SampledOrbit* sampled, const cont::Vec& u_eq,
                     double eq_scale, const VerifySettings& s);

}  // namespace aerobif::verify
